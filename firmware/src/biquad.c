/* biquad.c — one 2nd-order IIR section in fixed point (see biquad.h). */
#include <stddef.h>
#include "biquad.h"
#include "biquad_coeffs.h"
#include "fx.h"

void biquad_coeffs_lp15(biquad_coeffs_t *c)
{
    if (c != NULL) {
        c->b0 = (int32_t)BIQUAD_LP15_B0_Q33;
        c->b1 = (int32_t)BIQUAD_LP15_B1_Q33;
        c->b2 = (int32_t)BIQUAD_LP15_B2_Q33;
        c->d1 = (int32_t)BIQUAD_LP15_D1_Q33;
        c->d2 = (int32_t)BIQUAD_LP15_D2_Q33;
        c->coef_frac_bits = BIQUAD_LP15_COEF_FRAC_BITS;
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
        c->coef_frac_bits = BIQUAD_LP40_COEF_FRAC_BITS;
    }
}

/* State to rest (shared by init and reset). */
static void biquad_clear(biquad_t *f)
{
    f->x1 = 0;
    f->x2 = 0;
    f->y1_q8 = 0;
    f->y2_q8 = 0;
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
        f->c = *c;
        biquad_clear(f);
    }
}

int32_t biquad_process(biquad_t *f, int32_t x)
{
    int32_t y = 0;
    if (f != NULL) {
        /* Saturate everything that enters a product, so each product is < 2^63:
         * |x * 2^8| < 2^32 and |y_q8| < 2^32, coefficients are int32. */
        const int32_t x0 = fx_clamp_s32(x, -BIQUAD_IN_MAX, BIQUAD_IN_MAX);
        const int32_t x1 = fx_clamp_s32(f->x1, -BIQUAD_IN_MAX, BIQUAD_IN_MAX);
        const int32_t x2 = fx_clamp_s32(f->x2, -BIQUAD_IN_MAX, BIQUAD_IN_MAX);
        const int64_t y1 = fx_clamp_s64(f->y1_q8, -BIQUAD_STATE_MAX, BIQUAD_STATE_MAX);
        const int64_t y2 = fx_clamp_s64(f->y2_q8, -BIQUAD_STATE_MAX, BIQUAD_STATE_MAX);
        const uint32_t one_u = (uint32_t)1U << BIQUAD_STATE_FRAC_BITS;
        const int64_t one = (int64_t)one_u;   /* 1.0 in the state format */
        int64_t acc;
        int64_t y0;

        /* Accumulator: Q(coef_frac_bits + 8). */
        acc = (int64_t)f->c.b0 * ((int64_t)x0 * one);
        acc = fx_add_s64(acc, (int64_t)f->c.b1 * ((int64_t)x1 * one));
        acc = fx_add_s64(acc, (int64_t)f->c.b2 * ((int64_t)x2 * one));
        acc = fx_add_s64(acc, -((int64_t)f->c.d1 * y1));
        acc = fx_add_s64(acc, -((int64_t)f->c.d2 * y2));

        /* y[n] = 2 y[n-1] - y[n-2] + acc / 2^coef_frac_bits; |2 y1 - y2| < 3 * 2^32. */
        y0 = fx_add_s64((2 * y1) - y2, fx_rshift_round_s64(acc, f->c.coef_frac_bits));
        y0 = fx_clamp_s64(y0, -BIQUAD_STATE_MAX, BIQUAD_STATE_MAX);

        f->x2 = x1;
        f->x1 = x0;
        f->y2_q8 = y1;
        f->y1_q8 = y0;
        y = fx_sat_s32(fx_rshift_round_s64(y0, BIQUAD_STATE_FRAC_BITS));
    }
    return y;
}
