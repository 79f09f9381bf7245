/* SPDX-License-Identifier: Apache-2.0 */
/* test_fx.c — fx.h / fx.c against exact references: 128-bit integer arithmetic for the
 * rounding and saturating helpers. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include "fx.h"

typedef __int128 i128;

/* Reference: n / d rounded half away from zero, exact in 128 bits. */
static i128 ref_div_round(i128 n, i128 d)
{
    i128 an = (n < 0) ? -n : n;
    i128 ad = (d < 0) ? -d : d;
    i128 q = (2 * an + ad) / (2 * ad);
    return ((n < 0) != (d < 0)) ? -q : q;
}

static i128 ref_sat(i128 x, i128 lo, i128 hi)
{
    return (x < lo) ? lo : ((x > hi) ? hi : x);
}

/* Deterministic test inputs: a 64-bit LCG (Knuth MMIX constants). */
static uint64_t lcg_state = 0x2545F4914F6CDD1DULL;
static uint64_t lcg_next(void)
{
    lcg_state = lcg_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return lcg_state;
}

static const int64_t edge_s64[] = {
    0, 1, -1, 2, -2, 3, -3, 7, -7, 8, -8, INT32_MAX, INT32_MIN, (int64_t)INT32_MAX + 1,
    (int64_t)INT32_MIN - 1, INT64_MAX, INT64_MIN, INT64_MAX - 1, INT64_MIN + 1,
    1LL << 40, -(1LL << 40), (1LL << 62), -(1LL << 62)
};
#define N_EDGE (sizeof edge_s64 / sizeof edge_s64[0])

static void test_sat_and_clamp(void **state)
{
    (void)state;
    for (size_t i = 0; i < N_EDGE; i++) {
        int64_t x = edge_s64[i];
        assert_true((i128)fx_sat_s32(x) == ref_sat(x, INT32_MIN, INT32_MAX));
        assert_true((i128)fx_clamp_s64(x, -5, 9) == ref_sat(x, -5, 9));
    }
    /* every pair of edge bounds (lo > hi gives lo), and random ones, at every edge x */
    for (size_t i = 0; i < N_EDGE; i++) {
        for (size_t j = 0; j < N_EDGE; j++) {
            for (size_t k = 0; k < N_EDGE; k++) {
                const int64_t x = edge_s64[i];
                const int64_t lo = edge_s64[j];
                const int64_t hi = edge_s64[k];
                const i128 want = (lo > hi) ? (i128)lo : ref_sat(x, lo, hi);
                assert_true((i128)fx_clamp_s64(x, lo, hi) == want);
            }
        }
    }
    for (int k = 0; k < 200000; k++) {
        const int64_t x = (int64_t)lcg_next() >> (lcg_next() % 64U);
        const int64_t a = (int64_t)lcg_next() >> (lcg_next() % 64U);
        const int64_t b = (int64_t)lcg_next() >> (lcg_next() % 64U);
        const int64_t lo = (a < b) ? a : b;
        const int64_t hi = (a < b) ? b : a;
        assert_true((i128)fx_clamp_s64(x, lo, hi) == ref_sat(x, lo, hi));
    }
    assert_int_equal(fx_clamp_s32(5, 9, -5), 9);          /* lo > hi: lo */
    assert_int_equal(fx_clamp_s32(-100, -5, 9), -5);
    assert_int_equal(fx_clamp_s32(100, -5, 9), 9);
}

static void test_add_sub_abs(void **state)
{
    (void)state;
    const int32_t v[] = { 0, 1, -1, 1000, -1000, INT32_MAX, INT32_MIN, INT32_MAX - 1,
                          INT32_MIN + 1 };
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        for (size_t j = 0; j < sizeof v / sizeof v[0]; j++) {
            i128 a = v[i];
            i128 b = v[j];
            assert_true((i128)fx_add_s32(v[i], v[j]) == ref_sat(a + b, INT32_MIN, INT32_MAX));
            assert_true((i128)fx_sub_s32(v[i], v[j]) == ref_sat(a - b, INT32_MIN, INT32_MAX));
        }
        i128 mag = (v[i] < 0) ? -(i128)v[i] : (i128)v[i];
        assert_true((i128)fx_abs_u32(v[i]) == mag);
        assert_true((i128)fx_abs_s32(v[i]) == ref_sat(mag, 0, INT32_MAX));
    }
    for (size_t i = 0; i < N_EDGE; i++) {
        for (size_t j = 0; j < N_EDGE; j++) {
            i128 sum = (i128)edge_s64[i] + edge_s64[j];
            assert_true((i128)fx_add_s64(edge_s64[i], edge_s64[j]) == ref_sat(sum, INT64_MIN, INT64_MAX));
        }
    }
    for (int k = 0; k < 100000; k++) {
        int64_t a = (int64_t)lcg_next();
        int64_t b = (int64_t)lcg_next();
        assert_true((i128)fx_add_s64(a, b) == ref_sat((i128)a + b, INT64_MIN, INT64_MAX));
    }
    assert_true(fx_abs_u64(INT64_MIN) == (uint64_t)1 << 63);
    assert_true(fx_abs_u64(-5) == 5U);
}

static void test_rshift_round(void **state)
{
    (void)state;
    for (uint32_t s = 0; s <= 64; s++) {
        uint32_t es = (s > 62U) ? 62U : s;
        for (size_t i = 0; i < N_EDGE; i++) {
            int64_t x = edge_s64[i];
            i128 ref = (es == 0U) ? (i128)x : ref_div_round(x, (i128)1 << es);
            assert_true((i128)fx_rshift_round_s64(x, s) == ref);
        }
        for (int k = 0; k < 2000; k++) {
            int64_t x = (int64_t)lcg_next();
            i128 ref = (es == 0U) ? (i128)x : ref_div_round(x, (i128)1 << es);
            assert_true((i128)fx_rshift_round_s64(x, s) == ref);
            uint64_t ux = lcg_next();
            uint32_t us = (s > 63U) ? 63U : s;
            i128 uref = (us == 0U) ? (i128)ux
                : (((i128)ux + ((i128)1 << (us - 1U))) >> us);
            assert_true((i128)fx_rshift_round_u64(ux, s) == uref);
        }
    }
    /* The 32-bit form: every shift, the edges and random values, against the same
     * exact reference. */
    for (uint32_t s = 0; s <= 40; s++) {
        uint32_t es = (s > 31U) ? 31U : s;
        const int32_t e32[] = { 0, 1, -1, 2, -2, 3, -3, 63, -63, 64, -64, 65, -65,
                                INT32_MAX, INT32_MIN, INT32_MAX - 1, INT32_MIN + 1 };
        for (size_t i = 0; i < sizeof e32 / sizeof e32[0]; i++) {
            i128 ref = (es == 0U) ? (i128)e32[i] : ref_div_round(e32[i], (i128)1 << es);
            assert_true((i128)fx_rshift_round_s32(e32[i], s) == ref);
        }
        for (int k = 0; k < 2000; k++) {
            int32_t x = (int32_t)(uint32_t)lcg_next();
            i128 ref = (es == 0U) ? (i128)x : ref_div_round(x, (i128)1 << es);
            assert_true((i128)fx_rshift_round_s32(x, s) == ref);
        }
    }
    assert_int_equal(fx_rshift_round_s32(-192, 7), -2);   /* -1.5 -> -2 */
    assert_int_equal(fx_rshift_round_s32(191, 7), 1);     /* 1.49 -> 1  */
    /* half rounds away from zero, symmetrically */
    assert_int_equal(fx_rshift_round_s64(3, 1), 2);
    assert_int_equal(fx_rshift_round_s64(-3, 1), -2);
    assert_int_equal(fx_rshift_round_s64(-5, 2), -1);
}

/* Exact reference: the compiler's 64-bit division and remainder. */
static void check_divmod(uint64_t n, uint32_t d)
{
    uint32_t rem = 12345U;
    const uint64_t q = fx_divmod_u64_u32(n, d, &rem);
    assert_true(q == n / d);
    assert_true(rem == (uint32_t)(n % d));
    /* half up: (2n + d) / 2d, in 128 bits */
    assert_true((i128)fx_div_round_u64_u32(n, d) == ((2 * (i128)n + d) / (2 * (i128)d)));
}

/* How far the digit estimate of fx_divmod_u64_u32's method (the partial remainder's top
 * 32 bits over the normalised divisor's top 16) overshoots the true base-2^16 digit, the
 * larger of the two digits, from 128-bit arithmetic. Knuth's bound is 2: a case with 2
 * takes the second correction. */
static uint32_t ref_digit_overshoot(uint64_t n, uint32_t den)
{
    uint32_t s = 0U;
    while (((den << s) & 0x80000000U) == 0U) {
        s++;
    }
    const unsigned __int128 d = (unsigned __int128)(den << s);
    const unsigned __int128 d_hi = d >> 16;
    const unsigned __int128 top = (unsigned __int128)((n >> 32) % den);
    const unsigned __int128 num = ((top << 32) | (n & 0xFFFFFFFFU)) << s;   /* < d * 2^32 */
    const unsigned __int128 u1 = num >> 32;
    const unsigned __int128 q1 = (num >> 16) / d;
    const unsigned __int128 u2 = (num >> 16) - (q1 * d);
    const unsigned __int128 q0 = ((u2 << 16) | (num & 0xFFFFU)) / d;
    const unsigned __int128 o1 = (u1 / d_hi) - q1;
    const unsigned __int128 o0 = (u2 / d_hi) - q0;
    return (uint32_t)((o1 > o0) ? o1 : o0);
}

/* floor(x / 2^s) by the exact reference: the truncating quotient, one less when a
 * negative x leaves a remainder. */
static i128 ref_floor_shift(i128 x, uint32_t s)
{
    const i128 d = (i128)1 << s;
    i128 q = x / d;
    if (((x % d) != 0) && (x < 0)) {
        q -= 1;
    }
    return q;
}

/* x modulo 2^b into [-2^(b-1), 2^(b-1) - 1]. */
static i128 ref_wrap(i128 x, uint32_t b)
{
    const i128 m = (i128)1 << b;
    i128 r = x % m;
    if (r < 0) {
        r += m;
    }
    return (r >= (m / 2)) ? (r - m) : r;
}

static void test_floor_shift_and_wrap(void **state)
{
    (void)state;
    for (uint32_t s = 0; s <= 70; s++) {
        const uint32_t es = (s > 63U) ? 63U : s;
        const uint32_t es32 = (s > 31U) ? 31U : s;
        /* wrap widths 0 and >= 64 are the whole type: the identity */
        const uint32_t eb = ((s == 0U) || (s > 63U)) ? 64U : s;
        for (size_t i = 0; i < N_EDGE; i++) {
            const int64_t x = edge_s64[i];
            assert_true((i128)fx_floor_shift_s64(x, s) == ref_floor_shift(x, es));
            assert_true((i128)fx_wrap_s64(x, s) == ref_wrap(x, eb));
        }
        for (int k = 0; k < 2000; k++) {
            const int64_t x = (int64_t)lcg_next();
            const int32_t x32 = (int32_t)(uint32_t)lcg_next();
            assert_true((i128)fx_floor_shift_s64(x, s) == ref_floor_shift(x, es));
            assert_true((i128)fx_floor_shift_s32(x32, s) == ref_floor_shift(x32, es32));
            assert_true((i128)fx_wrap_s64(x, s) == ref_wrap(x, eb));
        }
        assert_true((i128)fx_floor_shift_s32(INT32_MIN, s) == ref_floor_shift(INT32_MIN, es32));
        assert_true((i128)fx_floor_shift_s32(INT32_MAX, s) == ref_floor_shift(INT32_MAX, es32));
        assert_true((i128)fx_floor_shift_s32(-1, s) == ref_floor_shift(-1, es32));
    }
    /* floor, not truncation: -1/2 -> -1, -3/4 -> -1, and half up once the half is added */
    assert_true(fx_floor_shift_s64(-1, 1) == -1);
    assert_int_equal(fx_floor_shift_s32(-3, 2), -1);
    assert_int_equal(fx_floor_shift_s32(-24 + 8, 4), -1);   /* -1.5 + 0.5 -> -1 */
    /* in range: unchanged; one past the top: the bottom */
    assert_true(fx_wrap_s64(((int64_t)1 << 38) - 1, 39U) == ((int64_t)1 << 38) - 1);
    assert_true(fx_wrap_s64((int64_t)1 << 38, 39U) == -((int64_t)1 << 38));
    /* the whole type: every int64 unchanged, the extremes included */
    assert_true(fx_wrap_s64(INT64_MIN, 64U) == INT64_MIN);
    assert_true(fx_wrap_s64(INT64_MAX, 64U) == INT64_MAX);
}

static void test_divmod_u64_u32(void **state)
{
    (void)state;
    static const uint32_t edge_den[] = {
        1U, 2U, 3U, 7U, 1000U, 0x7FFFU, 0x8000U, 0xFFFFU, 0x10000U, 0x10001U, 0x7FFFFFFFU,
        0x80000000U, 0x80000001U, 0xFFFFFFFEU, 0xFFFFFFFFU, 4000000000U, 65535000U, 6500000U,
        0xFFFFFEU, 0xFFFFFFU, 0x1000000U, 0x1000001U, 100000U, 2500000U
    };
    for (size_t i = 0; i < N_EDGE; i++) {
        for (size_t j = 0; j < sizeof edge_den / sizeof edge_den[0]; j++) {
            const uint64_t n = (uint64_t)edge_s64[i];
            const uint32_t d = edge_den[j];
            check_divmod(n, d);
            check_divmod(n + d, d);
            check_divmod(n - 1U, d);
            /* remainders d - 1 and d / 2 (the rounding edges) */
            check_divmod(((n / d) * d) + (d - 1U), d);
            check_divmod(((n / d) * d) + (d / 2U), d);
        }
    }
    /* The 32-bit dividend path and its edge: every den against 2^32 - 1 and 2^32. */
    for (size_t j = 0; j < sizeof edge_den / sizeof edge_den[0]; j++) {
        check_divmod(UINT32_MAX, edge_den[j]);
        check_divmod((uint64_t)UINT32_MAX + 1U, edge_den[j]);
        check_divmod((uint64_t)UINT32_MAX - edge_den[j], edge_den[j]);
    }
    for (int k = 0; k < 200000; k++) {
        const uint64_t n = lcg_next() >> (lcg_next() % 64U);
        const uint32_t d = (uint32_t)(lcg_next() >> 32U) >> (lcg_next() % 32U);
        if (d != 0U) {
            check_divmod(n, d);
        }
    }
    {
        /* The two-correction path: normalised divisors with the smallest top half (0x8000)
         * and a large low half, and the word edges; partial remainders at d - 1, d_hi and
         * its neighbours, numerators near 2^64 - 1. */
        static const uint32_t corr_den[] = {
            0x8000FFFFU, 0x8000FFFEU, 0x8000C000U, 0x80008000U, 0x80000001U, 0x80000000U,
            0xFFFFFFFFU, 0x4000FFFFU, 0x00008000U, 0x0000FFFFU, 0x00010000U, 0x00018001U
        };
        uint32_t two_corrections = 0U;
        for (size_t j = 0; j < sizeof corr_den / sizeof corr_den[0]; j++) {
            const uint32_t d = corr_den[j];
            const uint32_t d_hi16 = 0x8000U;
            const uint64_t r_tab[] = { 0U, 1U, d - 1U, d / 2U, d_hi16, d_hi16 - 1U, d_hi16 + 1U,
                                       (uint64_t)d_hi16 << 16U, d - d_hi16 };
            for (uint64_t k = 0U; k < 64U; k++) {
                check_divmod(UINT64_MAX - k, d);
                two_corrections += (ref_digit_overshoot(UINT64_MAX - k, d) == 2U) ? 1U : 0U;
            }
            for (uint64_t qa = 0U; qa < 512U; qa++) {
                /* quotients whose low word is near the digit edges */
                const uint64_t q_tab[] = { 0xFFFFFFFFU - qa, 0xFFFF0000U + qa, 0x7FFF8000U + qa,
                                           (qa << 23U) | 0x7FFFU, 0xFFFFFFFFFFFFFFFFU / d - qa };
                for (size_t a = 0; a < sizeof q_tab / sizeof q_tab[0]; a++) {
                    for (size_t b = 0; b < sizeof r_tab / sizeof r_tab[0]; b++) {
                        const uint64_t r = r_tab[b] % d;
                        if (q_tab[a] <= ((UINT64_MAX - r) / d)) {
                            const uint64_t n = (q_tab[a] * d) + r;
                            check_divmod(n, d);
                            two_corrections += (ref_digit_overshoot(n, d) == 2U) ? 1U : 0U;
                        }
                    }
                }
            }
        }
        print_message("divmod: %u targeted cases take the second correction\n", two_corrections);
        assert_true(two_corrections > 0U);
    }
    {
        /* rem may be NULL: the same quotient, nothing stored */
        assert_true(fx_divmod_u64_u32(UINT64_MAX, 0x8000FFFFU, NULL) == UINT64_MAX / 0x8000FFFFU);
        assert_true(fx_divmod_u64_u32(5U, 0U, NULL) == UINT64_MAX);
    }
    {
        uint32_t rem = 7U;
        assert_true(fx_divmod_u64_u32(5U, 0U, &rem) == UINT64_MAX);
        assert_int_equal(rem, 0U);
    }
    assert_true(fx_div_round_u64_u32(5U, 0U) == UINT64_MAX);
    assert_true(fx_div_round_u64_u32(0U, 0U) == 0U);
    assert_true(fx_div_round_u64_u32(UINT64_MAX, 2U) == ((uint64_t)1 << 63));
    assert_true(fx_div_round_u64_u32(UINT64_MAX, 1U) == UINT64_MAX);
}

static void test_mul_shift(void **state)
{
    (void)state;
    const int32_t v[] = { 0, 1, -1, 3, -3, 46341, -46341, INT32_MAX, INT32_MIN, 1 << 15 };
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        for (size_t j = 0; j < sizeof v / sizeof v[0]; j++) {
            for (uint32_t s = 0; s < 40; s += 3) {
                i128 p = (i128)v[i] * v[j];
                i128 ref = (s == 0U) ? p : ref_div_round(p, (i128)1 << s);
                assert_true((i128)fx_mul_shift_s32(v[i], v[j], s) == ref_sat(ref, INT32_MIN, INT32_MAX));
            }
        }
    }
    assert_true(fx_mul_sat_u64(UINT64_MAX, 2U) == UINT64_MAX);
    assert_true(fx_mul_sat_u64(0U, UINT64_MAX) == 0U);
    assert_true(fx_mul_sat_u64(1ULL << 31, 1ULL << 32) == 1ULL << 63);
    assert_true(fx_mul_sat_u64(1ULL << 32, 1ULL << 32) == UINT64_MAX);
    assert_true(fx_mul_sat_u64(UINT64_MAX, 1U) == UINT64_MAX);
    assert_true(fx_mul_sat_u64(1U, UINT64_MAX) == UINT64_MAX);
    assert_true(fx_mul_sat_u64(0xFFFFFFFFULL, 0xFFFFFFFFULL) == 0xFFFFFFFE00000001ULL);
    assert_true(fx_mul_sat_u64(0x100000000ULL, 0xFFFFFFFFULL) == 0xFFFFFFFF00000000ULL);
    assert_true(fx_mul_sat_u64(0x1FFFFFFFFULL, 0x80000000ULL) == 0xFFFFFFFF80000000ULL);
    assert_true(fx_mul_sat_u64(0x200000000ULL, 0x80000000ULL) == UINT64_MAX);
    assert_true(fx_mul_sat_u64(0x1FFFFFFFFULL, 0xFFFFFFFFULL) == UINT64_MAX);   /* carry out of the sum */
    /* Against the 128-bit product, operands of every width (the carry cases sit where
     * the product is near 2^64). */
    for (int k = 0; k < 200000; k++) {
        uint64_t a = lcg_next() >> (lcg_next() % 64U);
        uint64_t b = lcg_next() >> (lcg_next() % 64U);
        unsigned __int128 p = (unsigned __int128)a * b;
        uint64_t ref = (p > UINT64_MAX) ? UINT64_MAX : (uint64_t)p;
        assert_true(fx_mul_sat_u64(a, b) == ref);
    }
}

static void test_min_max(void **state)
{
    (void)state;
    assert_int_equal(fx_min_s32(INT32_MIN, INT32_MAX), INT32_MIN);
    assert_int_equal(fx_max_s32(INT32_MIN, INT32_MAX), INT32_MAX);
    assert_int_equal(fx_max_u16(7U, 65535U), 65535U);
    assert_int_equal(fx_max_u16(7U, 3U), 7U);
    assert_int_equal(fx_min_u16(7U, 65535U), 7U);
    assert_int_equal(fx_min_u16(7U, 3U), 3U);
    assert_int_equal(fx_min_u16(0U, 0U), 0U);
}

/* The two-factor Q16 product and the 32-bit rounding division against exact integer
 * references: the product split at bit 16 so that no intermediate overflows 64 bits
 * (cases that would saturate are checked by the fixed points at the end). */
static void test_mul2_q16_and_div_round_u32(void **state)
{
    (void)state;
    uint64_t lcg = 0x853C49E6748FEA9BULL;
    /* Every operand range, saturation included, against 128-bit arithmetic. */
    for (int i = 0; i < 200000; i++) {
        const uint32_t x = (uint32_t)(lcg_next() >> 32U) >> (lcg_next() % 32U);
        const int32_t a = (int32_t)(uint32_t)(lcg_next() >> 32U) >> (lcg_next() % 32U);
        const int32_t b = (int32_t)(uint32_t)(lcg_next() >> 32U) >> (lcg_next() % 32U);
        const unsigned __int128 ua = (a > 0) ? (unsigned __int128)a : 0U;
        const unsigned __int128 ub = (b > 0) ? (unsigned __int128)b : 0U;
        const unsigned __int128 p = (unsigned __int128)x * ua * ub;
        const unsigned __int128 want = (p + ((unsigned __int128)1 << 31)) >> 32;
        assert_true(fx_mul2_q16_sat_u32(x, a, b) == ((want > UINT32_MAX) ? UINT32_MAX : (uint32_t)want));
    }
    assert_true(fx_mul2_q16_sat_u32(UINT32_MAX, INT32_MAX, INT32_MAX) == UINT32_MAX);
    assert_true(fx_mul2_q16_sat_u32(UINT32_MAX, INT32_MIN, INT32_MAX) == 0U);
    for (int i = 0; i < 200000; i++) {
        uint32_t x, num, den;
        int32_t a, b;
        lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
        x = (uint32_t)(lcg >> 32) & 0x000FFFFFU;            /* < 2^20 */
        a = (int32_t)((lcg >> 12) & 0x3FFFFFU) - 0x80000;    /* -8 .. 56 in Q16 */
        b = (int32_t)((lcg >> 40) & 0x3FFFFFU) - 0x80000;
        {
            /* x * a * b < 2^20 * 2^22 * 2^22 = 2^64: split exactly through the >> 32 */
            const uint64_t ua = (a > 0) ? (uint64_t)a : 0U;
            const uint64_t ub = (b > 0) ? (uint64_t)b : 0U;
            const uint64_t xa = (uint64_t)x * ua;                       /* < 2^42 */
            const uint64_t hi = (xa >> 16) * ub;                        /* < 2^48 */
            const uint64_t lo = (xa & 0xFFFFU) * ub;                    /* < 2^38 */
            /* (hi * 2^16 + lo) / 2^32 = (hi + lo / 2^16) / 2^16, rounded half up */
            const uint64_t want = ((hi << 16) + lo + (1ULL << 31)) >> 32;
            if ((hi >> 47) == 0U) {                                     /* no overflow */
                const uint64_t w = (want > UINT32_MAX) ? UINT32_MAX : want;
                assert_true(fx_mul2_q16_sat_u32(x, a, b) == (uint32_t)w);
            }
        }
        num = (uint32_t)(lcg >> 33);                                    /* < 2^31 */
        den = 1U + (uint32_t)((lcg >> 7) % 2000000U);
        assert_true(fx_div_round_u32(num, den)
                    == (uint32_t)(((uint64_t)num * 2U + den) / (2U * (uint64_t)den)));
    }
    assert_int_equal(fx_mul2_q16_sat_u32(UINT32_MAX, 60 * 65536, 3 * 65536), UINT32_MAX);
    assert_int_equal(fx_mul2_q16_sat_u32(50000U, 65536, 65536), 50000U);
    assert_int_equal(fx_mul2_q16_sat_u32(50000U, -1, 65536), 0U);
}

/* floor(sqrt(x)) by its definition: r^2 <= x < (r + 1)^2, in 64-bit arithmetic. */
static void check_isqrt(uint32_t x)
{
    const uint64_t r = fx_isqrt_u32(x);
    assert_true(r * r <= (uint64_t)x);
    assert_true((r + 1U) * (r + 1U) > (uint64_t)x);
}

static void test_isqrt(void **state)
{
    (void)state;
    uint64_t lcg = 0x243F6A8885A308D3ULL;
    for (uint32_t x = 0U; x < (1U << 20U); x++) {
        check_isqrt(x);
    }
    for (int i = 0; i < 200000; i++) {
        lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
        check_isqrt((uint32_t)(lcg >> 32));
    }
    /* the start table is what its comment says: entry i is isqrt((i + 17) * 2^26 - 1) */
    for (uint32_t i = 0U; i < FX_ISQRT_TABLE_N; i++) {
        const uint64_t top_max = (((uint64_t)i + FX_ISQRT_TOP_MIN + 1U) << FX_ISQRT_TOP_SHIFT) - 1U;
        const uint64_t r = fx_isqrt_start_table[i];
        assert_true((r * r <= top_max) && ((r + 1U) * (r + 1U) > top_max));
    }
    /* freq_gain's whole domain: a Q16 ratio times 2^16 */
    for (uint32_t r = 0U; r <= 0xFFFFU; r++) {
        check_isqrt(r << 16U);
    }
    /* the edges of the start table's buckets: top six bits 16..63 after an even shift */
    for (uint32_t k = 0U; k <= 30U; k += 2U) {
        for (uint64_t top = 16U; top <= 64U; top++) {
            const uint64_t edge = ((top << 26U) - 1U) >> k;
            check_isqrt((uint32_t)edge);
            check_isqrt((uint32_t)(edge + 1U));
        }
    }
    /* every perfect square and its neighbours (where a Newton step could stop short) */
    for (uint32_t k = 1U; k <= 65535U; k++) {
        check_isqrt(k * k);
        check_isqrt(k * k - 1U);
        check_isqrt(k * k + 1U);
    }
    check_isqrt(UINT32_MAX);
    check_isqrt(0xFFFE0001U);          /* 65535^2 */
    check_isqrt(0xFFFE0000U);
    assert_int_equal(fx_isqrt_u32(UINT32_MAX), 65535U);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sat_and_clamp),
        cmocka_unit_test(test_add_sub_abs),
        cmocka_unit_test(test_rshift_round),
        cmocka_unit_test(test_floor_shift_and_wrap),
        cmocka_unit_test(test_divmod_u64_u32),
        cmocka_unit_test(test_mul_shift),
        cmocka_unit_test(test_min_max),
        cmocka_unit_test(test_isqrt),
        cmocka_unit_test(test_mul2_q16_and_div_round_u32),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
