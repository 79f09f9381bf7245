/* SPDX-License-Identifier: Apache-2.0 */
/* leaky_int.c — leaky integrator 1/(s + w_c), exact zero-order hold (see leaky_int.h). */
#include <stddef.h>
#include "leaky_int.h"
#include "fx.h"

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

int32_t leaky_int_process(leaky_int_t *s, int32_t acc_umps2)
{
    int32_t v = 0;
    if (s != NULL) {
        const int32_t a = fx_clamp_s32(acc_umps2, -LEAKY_INT_IN_MAX, LEAKY_INT_IN_MAX);
        const int64_t v0 = fx_clamp_s64(s->v_q14, -LEAKY_INT_STATE_MAX, LEAKY_INT_STATE_MAX);
        /* u = a / w_c, Q14: |a * kinv| < 2^24 * 2^31 = 2^55; |u| < 2^37.7. */
        const int64_t u = fx_rshift_round_s64((int64_t)a * (int64_t)LEAKY_INT_KINV_Q31,
                                              LEAKY_INT_KINV_FRAC_BITS - LEAKY_INT_STATE_FRAC_BITS);
        /* |u - v0| < 2^37.7 + 2^38 < 2^38.9; times eps (< 2^23.4) < 2^62.3: no overflow. */
        const int64_t step = fx_rshift_round_s64((u - v0) * (int64_t)LEAKY_INT_EPS_Q33,
                                                 LEAKY_INT_EPS_FRAC_BITS);
        /* |step| <= |u - v0| * eps < 2^30: the sum cannot overflow. */
        const int64_t v1 = fx_clamp_s64(v0 + step, -LEAKY_INT_STATE_MAX, LEAKY_INT_STATE_MAX);
        s->v_q14 = v1;
        v = fx_sat_s32(fx_rshift_round_s64(v1, LEAKY_INT_STATE_FRAC_BITS));
    }
    return v;
}
