/* SPDX-License-Identifier: Apache-2.0 */
/* fx.h — saturating fixed-point helpers; the only place in firmware/ where arithmetic
 * that can overflow is done. Every other module calls these.
 *
 * Conventions: saturate, never wrap (one exception: a filter's stored state word, in
 * biquad and leaky_int, is read modulo its format by fx_wrap_s32/_s64, so that a
 * corrupted word cannot overflow the arithmetic; every word they write is in the format
 * and reads back unchanged); 64-bit intermediates; rounding is half away from
 * zero (symmetric, so a negated input gives the negated result), except in the 1 kHz
 * velocity estimator (leaky_int, vabs_est), which rounds half up through
 * fx_floor_shift_s64 (same 0.5 LSB bound, no sign branch; each module's header says
 * which); right shifts of negative values are done on magnitudes or on the value offset
 * by 2^63 (2^31) as unsigned, never with >> on a signed operand.
 * Q-format names: _q15 = value * 2^15, _q16 = value * 2^16, _q30 = value * 2^30.
 */
#ifndef FX_H
#define FX_H

#include <stdint.h>

/* INT64_MIN spelled so that no literal exceeds INT64_MAX (cppcheck reads the libc macro
 * as an unsigned constant and reports MISRA 7.2 on it). */
#define FX_INT64_MIN ((int64_t)(-INT64_MAX - 1))

/* The helpers of the per-sample and per-control-step paths are static inline here, so
 * that each call compiles to the few instructions it needs (no call, no 64-bit helper
 * call where the operands are 32-bit); the rest is in fx.c. */

/* int64 -> int32, saturating to [INT32_MIN, INT32_MAX]. */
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

/* int64 -> [lo, hi]; requires lo <= hi (if not, returns lo). The usual case, x inside,
 * is one unsigned compare: x - lo <= hi - lo in two's complement (C99 6.3.1.3 defines
 * the conversions; an x below lo wraps to an offset above every width). */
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

/* int32 -> [lo, hi]; requires lo <= hi (if not, returns lo). */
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

/* a + b and a - b, saturating to int32. */
static inline int32_t fx_add_s32(int32_t a, int32_t b)
{
    return fx_sat_s32((int64_t)a + (int64_t)b);
}

static inline int32_t fx_sub_s32(int32_t a, int32_t b)
{
    return fx_sat_s32((int64_t)a - (int64_t)b);
}

/* a + b, saturating to [INT64_MIN, INT64_MAX] (for 64-bit multiply-accumulate chains). */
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

/* |x| as uint32 (exact: |INT32_MIN| = 2^31 fits). */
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

/* |x| as int32, saturating: |INT32_MIN| -> INT32_MAX. */
static inline int32_t fx_abs_s32(int32_t x)
{
    return fx_sat_s32((int64_t)fx_abs_u32(x));
}

/* Magnitude of an int64 as uint64 (exact for every input). */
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

/* Unsigned x / 2^shift rounded half up; shift in 0..63 (larger: 63). */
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

/* x / 2^shift rounded half away from zero; shift in 0..62 (larger: treated as 62).
 * Exact for every int64 input (no overflow: the rounding is done on the magnitude). */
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

/* 32-bit counterpart: x / 2^shift rounded half away from zero; shift in 0..31 (larger:
 * treated as 31). Exact for every int32 input: the magnitude plus the half fits a uint32
 * and, for shift >= 1, the result (|r| <= 2^30) fits an int32. */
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

/* floor(x / 2^shift), shift in 0..63 (larger: 63), exact for every int64 x. The building
 * block of the hot paths' round-half-up, floor((x + 2^(shift-1)) / 2^shift): the same
 * 0.5 LSB bound as half away from zero without its sign branches (the two differ only on
 * an exact tie of a negative value). Done on x + 2^63 as unsigned (C99 6.3.1.3), so no
 * >> touches a signed operand; both terms of the difference are below 2^63. Five
 * Cortex-M4 instructions for a constant shift (arm-none-eabi-gcc -O2, shift 14: ADD, two
 * LSRS, ORR, SUB), fewer where a rounding half is folded into the offset. */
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

/* 32-bit counterpart: floor(x / 2^shift), shift in 0..31 (larger: 31), exact for every
 * int32 x (three Cortex-M4 instructions for a constant shift, arm-none-eabi-gcc -O2:
 * ADD, LSRS, ADD). */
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

/* x read modulo 2^bits into [-2^(bits-1), 2^(bits-1) - 1], bits in 1..63: the identity
 * inside that range. bits 0 or >= 64 return x unchanged (int64 itself is the format, read
 * modulo 2^64). For a state word that a module keeps in a narrower range than its type
 * (leaky_int): a corrupted word is brought into the format instead of being checked (the
 * conventions above). Done on the low bits as unsigned: the difference of two values
 * below 2^63. One SBFX on the high word of an int64 on the Cortex-M4. */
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

/* 32-bit counterpart: x read modulo 2^bits into [-2^(bits-1), 2^(bits-1) - 1], bits in
 * 1..31; bits 0 or >= 32 return x unchanged. For the biquad's state words (int29 in an
 * int32): one SBFX on the Cortex-M4 for a constant width. */
static inline int32_t fx_wrap_s32(int32_t x, uint32_t bits)
{
    int32_t r = x;
    if ((bits != 0U) && (bits < 32U)) {
        const uint32_t sign = (uint32_t)1U << (bits - 1U);
        const uint32_t mask = (sign << 1U) - 1U;
        const uint32_t offset = ((uint32_t)x & mask) ^ sign;   /* x + 2^(bits-1) mod 2^bits */
        r = (int32_t)offset - (int32_t)sign;
    }
    return r;
}

/* (a * b) / 2^shift rounded half away from zero, saturated to int32. The product is
 * exact in 64 bits for any int32 a, b. */
static inline int32_t fx_mul_shift_s32(int32_t a, int32_t b, uint32_t shift)
{
    return fx_sat_s32(fx_rshift_round_s64((int64_t)a * (int64_t)b, shift));
}

/* a * b saturated to uint64 (for unsigned gain chains). No division: the operands are
 * split into 32-bit halves; if both high halves are non-zero the product is >= 2^64,
 * otherwise it is lo*lo + (cross << 32) with one cross term, each checked for carry. */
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

/* Leading zero bits of x, 0..32 (x == 0 gives 32): the compiler's builtin, which is
 * undefined at 0, behind a guard; gcc folds the guard into the one CLZ instruction on the
 * Cortex-M4 (whose CLZ gives 32 at 0). gcc and clang, the hosts' compilers, both provide it. */
static inline uint32_t fx_clz_u32(uint32_t x)
{
    /* MISRA Ref 1.2.1 [compiler builtin] */
    return (x == 0U) ? 32U : (uint32_t)__builtin_clz(x);
}

/* Smaller / larger of two values. */
static inline int32_t fx_min_s32(int32_t a, int32_t b)
{
    return (a < b) ? a : b;
}

static inline int32_t fx_max_s32(int32_t a, int32_t b)
{
    return (a > b) ? a : b;
}

static inline uint16_t fx_max_u16(uint16_t a, uint16_t b)
{
    return (a > b) ? a : b;
}

static inline uint16_t fx_min_u16(uint16_t a, uint16_t b)
{
    return (a < b) ? a : b;
}

/* num / den rounded half up, 32 bits (no 64-bit division). The caller guarantees den > 0
 * and num + den / 2 < 2^32. */
static inline uint32_t fx_div_round_u32(uint32_t num, uint32_t den)
{
    return (num + (den / 2U)) / den;
}

/* round(x * a * b / 2^32), half up, for two Q16 factors a and b (a negative one counts as
 * 0), saturated to uint32: the products exact in 64 bits or saturated, never wrapped. */
uint32_t fx_mul2_q16_sat_u32(uint32_t x, int32_t a_q16, int32_t b_q16);

/* num / den and num % den (into *rem) for any uint64 num and uint32 den > 0, exact, with
 * 32-bit divisions only (the Cortex-M4's UDIV; no 64-bit division helper): a dividend
 * below 2^32 by one 32-bit division; a larger one the high word
 * by den, then the remainder and the low word by long division in two base-2^16 digits
 * of the normalised divisor (each digit estimated from den's top 16 bits and corrected
 * at most twice). den == 0 gives UINT64_MAX and *rem = 0. rem may be NULL (the remainder
 * is then not stored). */
uint64_t fx_divmod_u64_u32(uint64_t num, uint32_t den, uint32_t *rem);

/* num / den rounded half up, exact, for any uint64 num and uint32 den > 0 (by
 * fx_divmod_u64_u32: no 64-bit division); den == 0 gives UINT64_MAX (0 / 0 = 0). */
uint64_t fx_div_round_u64_u32(uint64_t num, uint32_t den);

/* floor(sqrt(x)) for any uint32 x, exact: Newton's iteration y <- (y + x / y) / 2 in
 * integers from 2^ceil(bits(x) / 2) >= sqrt(x), which falls monotonically to the floor
 * and stops when it would rise: one 32-bit division per step, at most 6 divisions (measured
 * over every uint32 x; the worst is x = 16785408). */
uint32_t fx_isqrt_u32(uint32_t x);

/* Linear interpolation in a breakpoint table, clamped beyond both ends.
 * x_bp: n strictly increasing breakpoints (any unit); y_q16: n values, Q16.
 * n == 0 gives 0. The interpolated step is rounded half away from zero to the nearest
 * Q16 LSB, exact for any int32 table: |dy| * dx < 2^32 * 2^32 in 64 bits, divided by the
 * span (< 2^32) with fx_div_round_u64_u32 (no 64-bit division). */
int32_t fx_interp_q16(const int32_t x_bp[], const int32_t y_q16[], uint32_t n, int32_t x);

#endif /* FX_H */
