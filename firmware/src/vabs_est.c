/* SPDX-License-Identifier: Apache-2.0 */
/* vabs_est.c — absolute-velocity estimator (s + w_a) / (s + w_c)^2 (see vabs_est.h). */
#include <stddef.h>
#include "vabs_est.h"

void vabs_est_init(vabs_est_t *s)
{
    if (s != NULL) {
        leaky_int_init(&s->li1);
        leaky_int_init(&s->li2);
    }
}

void vabs_est_reset(vabs_est_t *s)
{
    vabs_est_init(s);
}
