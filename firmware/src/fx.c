/* fx.c — saturating fixed-point helpers (see fx.h for formats and rounding). */
#include "fx.h"

/* INT64_MIN spelled so that no literal exceeds INT64_MAX (cppcheck reads the libc macro
 * as an unsigned constant and reports MISRA 7.2 on it). */
#define FX_INT64_MIN ((int64_t)(-INT64_MAX - 1))

int32_t fx_sat_s32(int64_t x)
{
    int32_t r;
    if (x > (int64_t)INT32_MAX) {
        r = INT32_MAX;
    } else if (x < (int64_t)INT32_MIN) {
        r = (int32_t)INT32_MIN;
    } else {
        r = (int32_t)x;
    }
    return r;
}

int64_t fx_clamp_s64(int64_t x, int64_t lo, int64_t hi)
{
    int64_t r = x;
    if ((lo > hi) || (x < lo)) {
        r = lo;
    } else if (x > hi) {
        r = hi;
    } else {
        /* inside [lo, hi]: unchanged */
    }
    return r;
}

int32_t fx_clamp_s32(int32_t x, int32_t lo, int32_t hi)
{
    return (int32_t)fx_clamp_s64((int64_t)x, (int64_t)lo, (int64_t)hi);
}

int32_t fx_add_s32(int32_t a, int32_t b)
{
    return fx_sat_s32((int64_t)a + (int64_t)b);
}

int32_t fx_sub_s32(int32_t a, int32_t b)
{
    return fx_sat_s32((int64_t)a - (int64_t)b);
}

int64_t fx_add_s64(int64_t a, int64_t b)
{
    int64_t r;
    if ((b > 0) && (a > (INT64_MAX - b))) {
        r = INT64_MAX;
    } else if ((b < 0) && (a < ((-INT64_MAX - 1) - b))) {
        r = FX_INT64_MIN;
    } else {
        r = a + b;
    }
    return r;
}

uint32_t fx_abs_u32(int32_t x)
{
    uint32_t r;
    if (x < 0) {
        r = (uint32_t)(-((int64_t)x));
    } else {
        r = (uint32_t)x;
    }
    return r;
}

int32_t fx_abs_s32(int32_t x)
{
    return fx_sat_s32((int64_t)fx_abs_u32(x));
}

uint64_t fx_abs_u64(int64_t x)
{
    uint64_t r;
    if (x < 0) {
        /* -(x + 1) is representable for every negative x; add the 1 back unsigned. */
        r = (uint64_t)(-(x + 1)) + 1U;
    } else {
        r = (uint64_t)x;
    }
    return r;
}

uint64_t fx_rshift_round_u64(uint64_t x, uint32_t shift)
{
    uint64_t r;
    uint32_t s = (shift > 63U) ? 63U : shift;
    if (s == 0U) {
        r = x;
    } else {
        uint32_t half_bit = s - 1U;
        uint64_t half = (uint64_t)1U << half_bit;
        /* (x >> s) plus one when the dropped bits are at least half: no overflow. */
        r = (x >> s) + (((x & ((half << 1U) - 1U)) >= half) ? 1U : 0U);
    }
    return r;
}

int64_t fx_rshift_round_s64(int64_t x, uint32_t shift)
{
    uint32_t s = (shift > 62U) ? 62U : shift;
    uint64_t mag = fx_rshift_round_u64(fx_abs_u64(x), s);
    int64_t r;
    /* s >= 1 keeps mag <= 2^62 + 1; s == 0 returns x unchanged. */
    if (s == 0U) {
        r = x;
    } else if (x < 0) {
        r = -(int64_t)mag;
    } else {
        r = (int64_t)mag;
    }
    return r;
}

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

int32_t fx_mul_shift_s32(int32_t a, int32_t b, uint32_t shift)
{
    return fx_sat_s32(fx_rshift_round_s64((int64_t)a * (int64_t)b, shift));
}

uint64_t fx_mul_sat_u64(uint64_t a, uint64_t b)
{
    uint64_t r;
    if ((a != 0U) && (b > (UINT64_MAX / a))) {
        r = UINT64_MAX;
    } else {
        r = a * b;
    }
    return r;
}

int32_t fx_min_s32(int32_t a, int32_t b)
{
    return (a < b) ? a : b;
}

int32_t fx_max_s32(int32_t a, int32_t b)
{
    return (a > b) ? a : b;
}

uint16_t fx_max_u16(uint16_t a, uint16_t b)
{
    return (a > b) ? a : b;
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
