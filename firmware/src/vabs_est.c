/* SPDX-License-Identifier: Apache-2.0 */
/* vabs_est.c — absolute-velocity estimator (s + w_a) / (s + w_c)^2 (see vabs_est.h). */
#include <stddef.h>
#include "vabs_est.h"
#include "fx.h"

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

int32_t vabs_est_process(vabs_est_t *s, int32_t acc_umps2)
{
    int32_t v = 0;
    if (s != NULL) {
        const int32_t y1_umps = leaky_int_process(&s->li1, acc_umps2);
        const int32_t y2_um = leaky_int_process(&s->li2, y1_umps);
        /* |y2| <= 2^24, K < 2^25: the product < 2^49, exact in 64 bits. */
        const int32_t zero_umps = fx_mul_shift_s32(y2_um, VABS_EST_K_Q24, VABS_EST_K_FRAC_BITS);
        v = fx_add_s32(y1_umps, zero_umps);
    }
    return v;
}
