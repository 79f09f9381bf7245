/* SPDX-License-Identifier: Apache-2.0 */
/* fx.h — saturating fixed-point helpers; the only place in firmware/ where arithmetic
 * that can overflow is done. Every other module calls these.
 *
 * Conventions: saturate, never wrap (two exceptions, both for a filter's stored state:
 * leaky_int reads its state word modulo its format by fx_wrap_s64, and biquad sums its
 * products modulo 2^64 and 2^32, so that a corrupted word cannot overflow the arithmetic;
 * every word they write is in the format, where both are exact); 64-bit intermediates;
 * rounding is half away from
 * zero (symmetric, so a negated input gives the negated result), except in the 1 kHz
 * velocity estimator (leaky_int, vabs_est), which rounds half up through
 * fx_floor_shift_s64 (same 0.5 LSB bound, no sign branch; each module's header says
 * which); right shifts of negative values are done on magnitudes or on the value offset
 * by 2^63 (2^31) as unsigned, never with >> on a signed operand.
 * Q-format names: _q15 = value * 2^15, _q16 = value * 2^16, _q30 = value * 2^30.
 */
#ifndef FX_H
#define FX_H

#include <stddef.h>
#include <stdint.h>

/* INT64_MIN spelled so that no literal exceeds INT64_MAX (cppcheck reads the libc macro
 * as an unsigned constant and reports MISRA 7.2 on it). */
#define FX_INT64_MIN ((int64_t)(-INT64_MAX - 1))

/* The helpers of the per-sample and per-control-step paths are static inline here, so
 * that each call compiles to the few instructions it needs (no call, no 64-bit helper
 * call where the operands are 32-bit): every saturating helper, the two-factor Q16
 * product, the 64-by-32-bit division's 32-bit case and the square root; the division's
 * wide case and the square root's start table are in fx.c. */

/**
 * @brief  Narrow an int64 to int32, saturating.
 * @param[in] x  any int64.
 * @return x clipped to [INT32_MIN, INT32_MAX]; exact inside.
 */
static inline int32_t fx_sat_s32(int64_t x)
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

/**
 * @brief  Clip an int64 to [lo, hi]. The usual case, x inside, is one unsigned compare:
 *         x - lo <= hi - lo in two's complement (C99 6.3.1.3 defines the conversions; an x
 *         below lo wraps to an offset above every width).
 * @param[in] x   any int64.
 * @param[in] lo  lower bound; must be <= hi.
 * @param[in] hi  upper bound.
 * @return x clipped to [lo, hi] (exact); lo if lo > hi.
 */
static inline int64_t fx_clamp_s64(int64_t x, int64_t lo, int64_t hi)
{
    const uint64_t off = (uint64_t)x - (uint64_t)lo;
    const uint64_t width = (uint64_t)hi - (uint64_t)lo;
    int64_t r = x;
    if (lo > hi) {
        r = lo;
    } else if (off <= width) {
        /* inside [lo, hi]: unchanged */
    } else if (x < lo) {
        r = lo;
    } else {
        r = hi;
    }
    return r;
}

/**
 * @brief  Clip an int32 to [lo, hi].
 * @param[in] x   any int32.
 * @param[in] lo  lower bound; must be <= hi.
 * @param[in] hi  upper bound.
 * @return x clipped to [lo, hi] (exact); lo if lo > hi.
 */
static inline int32_t fx_clamp_s32(int32_t x, int32_t lo, int32_t hi)
{
    int32_t r = x;
    if ((lo > hi) || (x < lo)) {
        r = lo;
    } else if (x > hi) {
        r = hi;
    } else {
        /* inside [lo, hi]: unchanged */
    }
    return r;
}

/**
 * @brief  a + b, saturating to int32.
 * @param[in] a  any int32.
 * @param[in] b  any int32.
 * @return the exact sum (computed in 64 bits) clipped to [INT32_MIN, INT32_MAX].
 */
static inline int32_t fx_add_s32(int32_t a, int32_t b)
{
    return fx_sat_s32((int64_t)a + (int64_t)b);
}

/**
 * @brief  a - b, saturating to int32.
 * @param[in] a  any int32.
 * @param[in] b  any int32.
 * @return the exact difference (computed in 64 bits) clipped to [INT32_MIN, INT32_MAX].
 */
static inline int32_t fx_sub_s32(int32_t a, int32_t b)
{
    return fx_sat_s32((int64_t)a - (int64_t)b);
}

/**
 * @brief  a + b, saturating to [INT64_MIN, INT64_MAX] (for 64-bit multiply-accumulate chains).
 * @param[in] a  any int64.
 * @param[in] b  any int64.
 * @return the exact sum, or INT64_MAX / INT64_MIN where it would overflow (checked before
 *         adding: no wrap, no undefined behaviour).
 */
static inline int64_t fx_add_s64(int64_t a, int64_t b)
{
    int64_t r;
    if ((b > 0) && (a > (INT64_MAX - b))) {
        r = INT64_MAX;
    } else if ((b < 0) && (a < (FX_INT64_MIN - b))) {
        r = FX_INT64_MIN;
    } else {
        r = a + b;
    }
    return r;
}

/**
 * @brief  Magnitude of an int32 as uint32.
 * @param[in] x  any int32.
 * @return |x|, exact for every input (|INT32_MIN| = 2^31 fits).
 */
static inline uint32_t fx_abs_u32(int32_t x)
{
    uint32_t r;
    if (x < 0) {
        /* -(x + 1) is representable for every negative x; add the 1 back unsigned. */
        r = (uint32_t)(-(x + 1)) + 1U;
    } else {
        r = (uint32_t)x;
    }
    return r;
}

/**
 * @brief  Magnitude of an int32 as int32, saturating.
 * @param[in] x  any int32.
 * @return |x|; |INT32_MIN| saturates to INT32_MAX.
 */
static inline int32_t fx_abs_s32(int32_t x)
{
    return fx_sat_s32((int64_t)fx_abs_u32(x));
}

/**
 * @brief  Magnitude of an int64 as uint64.
 * @param[in] x  any int64.
 * @return |x|, exact for every input (|INT64_MIN| = 2^63 fits).
 */
static inline uint64_t fx_abs_u64(int64_t x)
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

/**
 * @brief  Unsigned x / 2^shift rounded half up.
 * @param[in] x      any uint64.
 * @param[in] shift  0..63 (larger: 63); 0 returns x.
 * @return (x >> shift) + 1 when the dropped bits are at least half an LSB, else x >> shift;
 *         exact, no overflow.
 */
static inline uint64_t fx_rshift_round_u64(uint64_t x, uint32_t shift)
{
    uint64_t r;
    const uint32_t s = (shift > 63U) ? 63U : shift;
    if (s == 0U) {
        r = x;
    } else {
        const uint32_t half_bit = s - 1U;
        const uint64_t half = (uint64_t)1U << half_bit;
        /* (x >> s) plus one when the dropped bits are at least half: no overflow. */
        r = (x >> s) + (((x & ((half << 1U) - 1U)) >= half) ? 1U : 0U);
    }
    return r;
}

/**
 * @brief  x / 2^shift rounded half away from zero.
 * @param[in] x      any int64.
 * @param[in] shift  0..62 (larger: treated as 62); 0 returns x.
 * @return the rounded quotient, exact for every int64 input (the rounding is done on the
 *         magnitude: |x| + half fits a uint64, the rounded magnitude is at most 2^62 + 1).
 */
static inline int64_t fx_rshift_round_s64(int64_t x, uint32_t shift)
{
    const uint32_t s = (shift > 62U) ? 62U : shift;
    int64_t r = x;
    /* s == 0 returns x unchanged. For s >= 1: |x| <= 2^63 and the half <= 2^61, so the
     * sum fits a uint64 and the rounded magnitude is at most 2^62 + 1. */
    if (s != 0U) {
        const uint32_t half_bit = s - 1U;
        const uint64_t half = (uint64_t)1U << half_bit;
        const uint64_t mag = (fx_abs_u64(x) + half) >> s;
        r = (x < 0) ? -(int64_t)mag : (int64_t)mag;
    }
    return r;
}

/**
 * @brief  32-bit counterpart of fx_rshift_round_s64: x / 2^shift rounded half away from zero.
 * @param[in] x      any int32.
 * @param[in] shift  0..31 (larger: treated as 31); 0 returns x.
 * @return the rounded quotient, exact for every int32 input: the magnitude plus the half
 *         fits a uint32 and, for shift >= 1, the result (|r| <= 2^30) fits an int32.
 */
static inline int32_t fx_rshift_round_s32(int32_t x, uint32_t shift)
{
    const uint32_t s = (shift > 31U) ? 31U : shift;
    int32_t r = x;
    if (s != 0U) {
        const uint32_t mag = (fx_abs_u32(x) + ((uint32_t)1U << (s - 1U))) >> s;
        r = (x < 0) ? -(int32_t)mag : (int32_t)mag;
    }
    return r;
}

/**
 * @brief  floor(x / 2^shift). The building block of the hot paths' round-half-up,
 *         floor((x + 2^(shift-1)) / 2^shift): the same 0.5 LSB bound as half away from zero
 *         without its sign branches (the two differ only on an exact tie of a negative
 *         value). Done on x + 2^63 as unsigned (C99 6.3.1.3), so no >> touches a signed
 *         operand; both terms of the difference are below 2^63. Five Cortex-M4 instructions
 *         for a constant shift (arm-none-eabi-gcc -O2, shift 14: ADD, two LSRS, ORR, SUB),
 *         fewer where a rounding half is folded into the offset.
 * @param[in] x      any int64.
 * @param[in] shift  0..63 (larger: 63); 0 returns x.
 * @return floor(x / 2^shift), exact for every int64 x (rounds toward minus infinity).
 */
static inline int64_t fx_floor_shift_s64(int64_t x, uint32_t shift)
{
    const uint32_t s = (shift > 63U) ? 63U : shift;
    const uint64_t offset = (uint64_t)1U << 63U;
    int64_t r = x;
    if (s != 0U) {
        const uint64_t q = ((uint64_t)x + offset) >> s;   /* floor((x + 2^63) / 2^s) */
        const uint64_t offset_q = offset >> s;
        r = (int64_t)q - (int64_t)offset_q;
    }
    return r;
}

/**
 * @brief  32-bit counterpart of fx_floor_shift_s64: floor(x / 2^shift) (three Cortex-M4
 *         instructions for a constant shift, arm-none-eabi-gcc -O2: ADD, LSRS, ADD).
 * @param[in] x      any int32.
 * @param[in] shift  0..31 (larger: 31); 0 returns x.
 * @return floor(x / 2^shift), exact for every int32 x.
 */
static inline int32_t fx_floor_shift_s32(int32_t x, uint32_t shift)
{
    const uint32_t s = (shift > 31U) ? 31U : shift;
    const uint32_t offset = (uint32_t)1U << 31U;
    int32_t r = x;
    if (s != 0U) {
        const uint32_t q = ((uint32_t)x + offset) >> s;   /* floor((x + 2^31) / 2^s) */
        const uint32_t offset_q = offset >> s;
        r = (int32_t)q - (int32_t)offset_q;
    }
    return r;
}

/**
 * @brief  x read modulo 2^bits into [-2^(bits-1), 2^(bits-1) - 1]: the identity inside that
 *         range. For a state word that a module keeps in a narrower range than its type
 *         (leaky_int): a corrupted word is brought into the format instead of being checked
 *         (the conventions above). Done on the low bits as unsigned: the difference of two
 *         values below 2^63. One SBFX on the high word of an int64 on the Cortex-M4.
 * @param[in] x     any int64.
 * @param[in] bits  width of the format, 1..63; 0 or >= 64 return x unchanged (int64 itself
 *                  is the format, read modulo 2^64).
 * @return x mod 2^bits as a signed bits-wide value (wraps by design: an exception to
 *         saturation, see the conventions above).
 */
static inline int64_t fx_wrap_s64(int64_t x, uint32_t bits)
{
    int64_t r = x;
    if ((bits != 0U) && (bits < 64U)) {
        const uint32_t top = bits - 1U;
        const uint64_t sign = (uint64_t)1U << top;
        const uint64_t mask = (sign << 1U) - 1U;
        const uint64_t offset = ((uint64_t)x & mask) ^ sign;   /* x + 2^(bits-1) mod 2^bits */
        r = (int64_t)offset - (int64_t)sign;
    }
    return r;
}

/**
 * @brief  (a * b) / 2^shift rounded half away from zero, saturated to int32.
 * @param[in] a      any int32 (e.g. a Q15/Q16 value).
 * @param[in] b      any int32.
 * @param[in] shift  0..62 (larger: 62), the product's fraction bits to drop.
 * @return the rounded quotient (fx_rshift_round_s64 of the product, exact in 64 bits for any
 *         int32 a, b) clipped to [INT32_MIN, INT32_MAX].
 */
static inline int32_t fx_mul_shift_s32(int32_t a, int32_t b, uint32_t shift)
{
    return fx_sat_s32(fx_rshift_round_s64((int64_t)a * (int64_t)b, shift));
}

/**
 * @brief  a * b saturated to uint64 (for unsigned gain chains). No division: the operands
 *         are split into 32-bit halves; if both high halves are non-zero the product is
 *         >= 2^64, otherwise it is lo*lo + (cross << 32) with one cross term, each checked
 *         for carry.
 * @param[in] a  any uint64.
 * @param[in] b  any uint64.
 * @return the exact product, or UINT64_MAX when it is >= 2^64.
 */
static inline uint64_t fx_mul_sat_u64(uint64_t a, uint64_t b)
{
    const uint64_t lo_mask = 0xFFFFFFFFU;
    const uint64_t a_hi = a >> 32U;
    const uint64_t b_hi = b >> 32U;
    const uint64_t a_lo = a & lo_mask;
    const uint64_t b_lo = b & lo_mask;
    uint64_t r = UINT64_MAX;
    if ((a_hi == 0U) || (b_hi == 0U)) {
        /* One of the two cross products is 0, the other < 2^64. */
        const uint64_t cross = (a_hi * b_lo) + (a_lo * b_hi);
        if (cross <= lo_mask) {
            const uint64_t low = a_lo * b_lo;
            const uint64_t sum = low + (cross << 32U);
            r = (sum < low) ? UINT64_MAX : sum;
        }
    }
    return r;
}

/**
 * @brief  Leading zero bits of x: the compiler's builtin, which is undefined at 0, behind a
 *         guard; gcc folds the guard into the one CLZ instruction on the Cortex-M4 (whose
 *         CLZ gives 32 at 0). gcc and clang, the hosts' compilers, both provide it.
 * @param[in] x  any uint32.
 * @return 0..32; x == 0 gives 32.
 */
static inline uint32_t fx_clz_u32(uint32_t x)
{
    /* MISRA Ref 1.2.1 [compiler builtin] */
    return (x == 0U) ? 32U : (uint32_t)__builtin_clz(x);
}

/**
 * @brief  Smaller of two values.
 * @param[in] a  any int32.
 * @param[in] b  any int32.
 * @return min(a, b), exact.
 */
static inline int32_t fx_min_s32(int32_t a, int32_t b)
{
    return (a < b) ? a : b;
}

/**
 * @brief  Larger of two values.
 * @param[in] a  any int32.
 * @param[in] b  any int32.
 * @return max(a, b), exact.
 */
static inline int32_t fx_max_s32(int32_t a, int32_t b)
{
    return (a > b) ? a : b;
}

/**
 * @brief  Larger of two values.
 * @param[in] a  any uint16.
 * @param[in] b  any uint16.
 * @return max(a, b), exact.
 */
static inline uint16_t fx_max_u16(uint16_t a, uint16_t b)
{
    return (a > b) ? a : b;
}

/**
 * @brief  Smaller of two values.
 * @param[in] a  any uint16.
 * @param[in] b  any uint16.
 * @return min(a, b), exact.
 */
static inline uint16_t fx_min_u16(uint16_t a, uint16_t b)
{
    return (a < b) ? a : b;
}

/**
 * @brief  num / den rounded half up, 32 bits (no 64-bit division).
 * @param[in] num  dividend; the caller guarantees num + den / 2 < 2^32 (not checked).
 * @param[in] den  divisor; the caller guarantees den > 0 (not checked).
 * @return (num + floor(den / 2)) / den, truncated: the quotient rounded half up.
 */
static inline uint32_t fx_div_round_u32(uint32_t num, uint32_t den)
{
    return (num + (den / 2U)) / den;
}

/**
 * @brief  round(x * a * b / 2^32), half up, for two Q16 factors a and b.
 * @param[in] x      any uint32 (any unit; the result has the same).
 * @param[in] a_q16  factor, Q16.16; a negative one counts as 0.
 * @param[in] b_q16  factor, Q16.16; a negative one counts as 0.
 * @return the rounded product saturated to uint32: the products exact in 64 bits or
 *         saturated, never wrapped.
 */
static inline uint32_t fx_mul2_q16_sat_u32(uint32_t x, int32_t a_q16, int32_t b_q16)
{
    const uint32_t a = (a_q16 > 0) ? (uint32_t)a_q16 : 0U;
    const uint32_t b = (b_q16 > 0) ? (uint32_t)b_q16 : 0U;
    /* x * a < 2^63 exactly; with p = hi * 2^32 + lo (hi < 2^31), (p * b + 2^31) / 2^32 is
     * hi * b + (lo * b + 2^31) / 2^32 (floors), each term below 2^63: no overflow. Every
     * factor is 32 bits wide, so each product is one 32 x 32 -> 64-bit multiply. */
    const uint64_t p = (uint64_t)x * (uint64_t)a;
    const uint32_t hi = (uint32_t)(p >> 32U);
    const uint32_t lo = (uint32_t)p;
    const uint64_t r = ((uint64_t)hi * (uint64_t)b)
                       + ((((uint64_t)lo * (uint64_t)b) + ((uint64_t)1U << 31U)) >> 32U);
    return (r > (uint64_t)UINT32_MAX) ? UINT32_MAX : (uint32_t)r;
}

/**
 * @brief  The wide case of fx_divmod_u64_u32, out of line in fx.c: the high word by den,
 *         then the remainder and the low word by long division in two base-2^16 digits of
 *         the normalised divisor (each digit estimated from den's top 16 bits and corrected
 *         at most twice). 32-bit divisions only (the Cortex-M4's UDIV).
 * @param[in]  num  dividend; the caller guarantees num > UINT32_MAX (not checked; a smaller
 *                  one is still divided exactly).
 * @param[in]  den  divisor; the caller guarantees den > 0 (not checked).
 * @param[out] rem  num % den; the caller guarantees it is not NULL (not checked).
 * @return floor(num / den), exact.
 */
uint64_t fx_divmod_wide_u64_u32(uint64_t num, uint32_t den, uint32_t *rem);

/**
 * @brief  num / den and num % den with 32-bit divisions only (no 64-bit division helper):
 *         a dividend below 2^32 (the usual case on the control path) by one 32-bit
 *         division, inline; a larger one by fx_divmod_wide_u64_u32.
 * @param[in]  num  any uint64.
 * @param[in]  den  divisor; 0 gives UINT64_MAX and *rem = 0.
 * @param[out] rem  num % den; NULL allowed (the remainder is then not stored).
 * @return floor(num / den), exact; UINT64_MAX for den == 0.
 */
static inline uint64_t fx_divmod_u64_u32(uint64_t num, uint32_t den, uint32_t *rem)
{
    uint64_t q = UINT64_MAX;
    uint32_t r = 0U;
    /* den == 0 keeps q = UINT64_MAX, r = 0. */
    if (den != 0U) {
        if (num <= (uint64_t)UINT32_MAX) {
            const uint32_t n32 = (uint32_t)num;
            const uint32_t q32 = n32 / den;
            r = n32 - (q32 * den);
            q = (uint64_t)q32;
        } else {
            q = fx_divmod_wide_u64_u32(num, den, &r);
        }
    }
    if (rem != NULL) {
        *rem = r;
    }
    return q;
}

/**
 * @brief  num / den rounded half up, exact (by fx_divmod_u64_u32: no 64-bit division;
 *         inline, one 32-bit division for a dividend below 2^32).
 * @param[in] num  any uint64.
 * @param[in] den  divisor; 0 gives UINT64_MAX (0 / 0 = 0).
 * @return the quotient rounded half up; UINT64_MAX for den == 0 (0 for 0 / 0).
 */
static inline uint64_t fx_div_round_u64_u32(uint64_t num, uint32_t den)
{
    uint64_t r;
    if (den == 0U) {
        r = (num == 0U) ? 0U : UINT64_MAX;
    } else {
        uint32_t rem;
        const uint64_t q = fx_divmod_u64_u32(num, den, &rem);
        /* round half up: rem >= den - rem, written without overflow */
        r = q + ((rem >= (den - rem)) ? 1U : 0U);
    }
    return r;
}

/* fx_isqrt_u32's start (fx.c): entry i is isqrt((i + 17) * 2^26 - 1), the largest floor of
 * the square root of a word in [2^30, 2^32) whose top six bits are i + FX_ISQRT_TOP_MIN. */
#define FX_ISQRT_TABLE_N   48U
#define FX_ISQRT_TOP_SHIFT 26U
#define FX_ISQRT_TOP_MIN   16U
extern const uint16_t fx_isqrt_start_table[FX_ISQRT_TABLE_N];

/**
 * @brief  floor(sqrt(x)): a start from a 48-entry table by x's top six bits after an even
 *         normalising shift (CLZ), at most 3.1 % above sqrt(x), then exactly two Newton
 *         steps y <- (y + x / y) / 2 in integers, which leave y at the floor or one above,
 *         and one 32 x 32 -> 64-bit square that decides: two 32-bit divisions, no loop
 *         (checked against the definition over every uint32 x). Inline: freq_gain calls it
 *         once per side and control step.
 * @param[in] x  any uint32.
 * @return floor(sqrt(x)), exact, 0..65535.
 */
static inline uint32_t fx_isqrt_u32(uint32_t x)
{
    uint32_t y = 0U;
    if (x != 0U) {
        /* x * 4^k in [2^30, 2^32): its top six bits pick a start y0 >= isqrt(x * 4^k), so
         * y0 >> k >= isqrt(x) (>= 1), at most 3.1 % above sqrt(x). Two Newton steps
         * y <- (y + x / y) / 2 from above keep y >= isqrt(x)
         * (AM-GM on the floors) and bring the excess below 1.2e-7 * sqrt(x) < 1, so y is
         * isqrt(x) or isqrt(x) + 1: the square decides (y <= 65536: exact in 64 bits). y +
         * x / y < 2^18: no overflow. */
        const uint32_t shift = fx_clz_u32(x) & ~1U;
        const uint32_t top = (x << shift) >> FX_ISQRT_TOP_SHIFT;
        y = (uint32_t)fx_isqrt_start_table[top - FX_ISQRT_TOP_MIN] >> (shift / 2U);
        y = (y + (x / y)) >> 1U;
        y = (y + (x / y)) >> 1U;
        if (((uint64_t)y * (uint64_t)y) > (uint64_t)x) {
            y -= 1U;
        }
    }
    return y;
}

#endif /* FX_H */
