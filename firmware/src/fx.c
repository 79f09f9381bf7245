/* SPDX-License-Identifier: Apache-2.0 */
/* fx.c — the saturating fixed-point helpers that are not inline in fx.h: the divisions,
 * the two-factor Q16 product, the integer square root and the table interpolation (see
 * fx.h for formats and rounding). */
#include "fx.h"

uint64_t fx_div_round_u64(uint64_t num, uint64_t den)
{
    uint64_t r;
    if (den == 0U) {
        r = (num == 0U) ? 0U : UINT64_MAX;
    } else {
        uint64_t q = num / den;
        uint64_t rem = num - (q * den);
        /* round half up: rem >= den - rem, written without overflow */
        r = q + ((rem >= (den - rem)) ? 1U : 0U);
    }
    return r;
}

int64_t fx_div_round_s64(int64_t num, int64_t den)
{
    int64_t r;
    if (den == 0) {
        if (num > 0) {
            r = INT64_MAX;
        } else if (num < 0) {
            r = FX_INT64_MIN;
        } else {
            r = 0;
        }
    } else {
        const uint64_t int64_min_mag = (uint64_t)INT64_MAX + 1U;
        uint64_t mag = fx_div_round_u64(fx_abs_u64(num), fx_abs_u64(den));
        if ((num < 0) != (den < 0)) {
            r = (mag >= int64_min_mag) ? FX_INT64_MIN : -(int64_t)mag;
        } else {
            r = (mag > (uint64_t)INT64_MAX) ? INT64_MAX : (int64_t)mag;
        }
    }
    return r;
}

uint32_t fx_mul2_q16_sat_u32(uint32_t x, int32_t a_q16, int32_t b_q16)
{
    const uint64_t a = (a_q16 > 0) ? (uint64_t)a_q16 : 0U;
    const uint64_t b = (b_q16 > 0) ? (uint64_t)b_q16 : 0U;
    const uint64_t p = fx_mul_sat_u64(fx_mul_sat_u64((uint64_t)x, a), b);
    const uint64_t r = fx_rshift_round_u64(p, 32U);
    return (r > (uint64_t)UINT32_MAX) ? UINT32_MAX : (uint32_t)r;
}

int32_t fx_interp_q16(const int32_t x_bp[], const int32_t y_q16[], uint32_t n, int32_t x)
{
    int32_t r;
    if (n == 0U) {
        r = 0;
    } else if (x <= x_bp[0]) {
        r = y_q16[0];
    } else if (x >= x_bp[n - 1U]) {
        r = y_q16[n - 1U];
    } else {
        uint32_t i = 1U;
        /* x_bp[0] < x < x_bp[n-1]: find the segment [x_bp[i-1], x_bp[i]) holding x. */
        while ((i < (n - 1U)) && (x >= x_bp[i])) {
            i++;
        }
        {
            int64_t dx = (int64_t)x - (int64_t)x_bp[i - 1U];
            int64_t span = (int64_t)x_bp[i] - (int64_t)x_bp[i - 1U];
            int64_t dy = (int64_t)y_q16[i] - (int64_t)y_q16[i - 1U];
            r = fx_sat_s32((int64_t)y_q16[i - 1U] + fx_div_round_s64(dy * dx, span));
        }
    }
    return r;
}

uint32_t fx_isqrt_u32(uint32_t x)
{
    uint32_t rem = x;
    uint32_t root = 0U;
    uint32_t bit = (uint32_t)1U << 30U;
    /* Digit by digit in base 4: bit walks the even powers of two from 2^30 down. */
    while (bit > rem) {
        bit >>= 2U;
    }
    while (bit != 0U) {
        if (rem >= (root + bit)) {
            rem -= root + bit;
            root = (root >> 1U) + bit;
        } else {
            root >>= 1U;
        }
        bit >>= 2U;
    }
    return root;
}
