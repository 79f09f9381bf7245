/* SPDX-License-Identifier: Apache-2.0 */
/* leaky_int.c — leaky integrator 1/(s + w_c), exact zero-order hold (see leaky_int.h). */
#include <stddef.h>
#include "leaky_int.h"

void leaky_int_reset(leaky_int_t *s)
{
    if (s != NULL) {
        s->v_q14 = 0;
    }
}

void leaky_int_init(leaky_int_t *s)
{
    if (s != NULL) {
        s->v_q14 = 0;
    }
}
