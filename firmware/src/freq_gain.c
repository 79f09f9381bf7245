/* SPDX-License-Identifier: Apache-2.0 */
/* freq_gain.c — the skyhook level's frequency factor (see freq_gain.h for formats): init;
 * the step is inline in freq_gain.h. */
#include <stddef.h>
#include "freq_gain.h"
#include "fx.h"

/* FREQ_GAIN_W2_Q8 is (2 pi * 3.5 Hz)^2 * 2^8: change both together. */
#if (FREQ_GAIN_REF_MHZ != 3500U)
#error "FREQ_GAIN_W2_Q8 is designed for w_ref = 2 pi * 3.5 Hz"
#endif

void freq_gain_init(freq_gain_t *s)
{
    if (s != NULL) {
        s->ms_v = 0;
        s->ms_a = 0;
    }
}
