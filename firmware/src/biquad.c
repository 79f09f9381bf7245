/* SPDX-License-Identifier: Apache-2.0 */
/* biquad.c — one 2nd-order IIR section in fixed point (see biquad.h). */
#include <stddef.h>
#include "biquad.h"
#include "biquad_coeffs.h"
#include "fx.h"

#if BIQUAD_COEFFS_FRAC_BITS != BIQUAD_COEF_FRAC_BITS
#error "biquad_coeffs.h is generated for another coefficient format than biquad.h's"
#endif
/* The accumulator is Q(32 + 4): its high word is the state format. */
#if (BIQUAD_COEF_FRAC_BITS != 32U) || \
    (BIQUAD_STATE_MAX != ((1 << (BIQUAD_STATE_BITS - 1U)) - 1)) || \
    (BIQUAD_IN_MAX != (BIQUAD_STATE_MAX >> BIQUAD_STATE_FRAC_BITS))
#error "biquad.h: the formats do not line up"
#endif

void biquad_coeffs_lp15(biquad_coeffs_t *c)
{
    if (c != NULL) {
        c->b0 = (int32_t)BIQUAD_LP15_B0_Q32;
        c->b1 = (int32_t)BIQUAD_LP15_B1_Q32;
        c->b2 = (int32_t)BIQUAD_LP15_B2_Q32;
        c->d1 = (int32_t)BIQUAD_LP15_D1_Q32;
        c->d2 = (int32_t)BIQUAD_LP15_D2_Q32;
    }
}

void biquad_coeffs_lp40(biquad_coeffs_t *c)
{
    if (c != NULL) {
        c->b0 = (int32_t)BIQUAD_LP40_B0_Q32;
        c->b1 = (int32_t)BIQUAD_LP40_B1_Q32;
        c->b2 = (int32_t)BIQUAD_LP40_B2_Q32;
        c->d1 = (int32_t)BIQUAD_LP40_D1_Q32;
        c->d2 = (int32_t)BIQUAD_LP40_D2_Q32;
    }
}

/* State to rest (shared by init and reset). */
static void biquad_clear(biquad_t *f)
{
    f->x1_q4 = 0;
    f->x2_q4 = 0;
    f->y1_q4 = 0;
    f->y2_q4 = 0;
    f->e1 = 0U;
    f->e2 = 0U;
}

void biquad_reset(biquad_t *f)
{
    if (f != NULL) {
        biquad_clear(f);
    }
}

void biquad_init(biquad_t *f, const biquad_coeffs_t *c)
{
    if ((f != NULL) && (c != NULL)) {
        f->b0 = c->b0;
        f->b1 = c->b1;
        f->b2 = c->b2;
        /* Negated here so that the sample is one multiply-accumulate chain. */
        f->neg_d1 = fx_sub_s32(0, c->d1);
        f->neg_d2 = fx_sub_s32(0, c->d2);
        biquad_clear(f);
    }
}

int32_t biquad_process(biquad_t *f, int32_t x)
{
    int32_t y = 0;
    if (f != NULL) {
        const uint32_t in_one_u = (uint32_t)1U << BIQUAD_STATE_FRAC_BITS;
        const int32_t in_one = (int32_t)in_one_u;   /* 1 unit in the state format */
        /* Every operand of a product is in the int29 range, every coefficient an int32,
         * each error term < 2^32: |acc| < 2^62 (biquad.h). */
        const int32_t x0 = fx_clamp_s32(x, BIQUAD_IN_MIN, BIQUAD_IN_MAX) * in_one;
        const int32_t x1 = fx_wrap_s32(f->x1_q4, BIQUAD_STATE_BITS);
        const int32_t x2 = fx_wrap_s32(f->x2_q4, BIQUAD_STATE_BITS);
        const int32_t y1 = fx_wrap_s32(f->y1_q4, BIQUAD_STATE_BITS);
        const int32_t y2 = fx_wrap_s32(f->y2_q4, BIQUAD_STATE_BITS);
        const int64_t acc = ((int64_t)f->b0 * (int64_t)x0)
                            + ((int64_t)f->b1 * (int64_t)x1)
                            + ((int64_t)f->b2 * (int64_t)x2)
                            + ((int64_t)f->neg_d1 * (int64_t)y1)
                            + ((int64_t)f->neg_d2 * (int64_t)y2)
                            + (2 * (int64_t)f->e1) - (int64_t)f->e2;
        /* floor(acc / 2^32) is the high word of acc's two's complement bits read as a
         * signed value (C99 6.3.1.3 defines the conversion to uint64); |.| < 5 * 2^27 + 2. */
        const uint64_t acc_bits = (uint64_t)acc;
        const uint32_t hi = (uint32_t)(acc_bits >> 32U);
        const uint32_t not_hi = ~hi;
        const int32_t step = (hi >= 0x80000000U) ? (-(int32_t)not_hi - 1) : (int32_t)hi;
        /* |2 y1 - y2| <= 3 * 2^28: the sum is exact in int32. */
        const int32_t y0 = fx_clamp_s32(((2 * y1) - y2) + step, BIQUAD_STATE_MIN,
                                        BIQUAD_STATE_MAX);

        f->e2 = f->e1;
        f->e1 = (uint32_t)acc_bits;
        f->x2_q4 = x1;
        f->x1_q4 = x0;
        f->y2_q4 = y1;
        f->y1_q4 = y0;
        /* Rounded half away from zero without a branch: floor((y0 + 8 - neg) / 16), where
         * neg = 1 for y0 < 0 moves only an exact negative tie down (|y0| < 2^28: no
         * overflow). */
        const uint32_t sign_bit = (uint32_t)y0 >> 31U;
        const int32_t neg = (int32_t)sign_bit;
        y = fx_floor_shift_s32((y0 + (in_one / 2)) - neg, BIQUAD_STATE_FRAC_BITS);
    }
    return y;
}
