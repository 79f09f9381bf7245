/* SPDX-License-Identifier: Apache-2.0 */
/* test_skyhook.c — skyhook.c against a double-precision reference of the same laws.
 *
 * Reference (written here, not taken from the code under test):
 *   F = b_sky * |v_abs| [* tanh(|v_rel| / V_o)] when v_abs * v_rel > 0, else 0 (newtons,
 *   velocities converted from um/s, V_o from mm/s); I = 1000 * F / K_F mA, clipped to
 *   [0, 2000]. K_F = 0 gives 2000 for F > 0.
 * Error bounds asserted (derived in skyhook.h):
 *   tanh_q15: |out - 32768 tanh(x)| <= 1 LSB everywhere, <= 0.7 LSB below the ceiling.
 *   sa:       |I - clip(I_exact)| <= 0.5 mA (exact rounding half up).
 *   nj:       |I - clip(I_exact)| <= 0.55 mA = 0.5 (rounding) + 2000.5 mA * 2.1e-5 (tanh
 *             relative error) + intermediate rounding; this is "within 1 mA" of the law.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <math.h>
#include <cmocka.h>

#include "cs_types.h"
#include "skyhook.h"

#define I_MAX 2000.0
#define SA_TOL_MA (0.5 + 1e-9)
#define NJ_TOL_MA 0.55

/* Deterministic inputs: 64-bit LCG (Knuth MMIX constants). */
static uint64_t lcg_state = 0x9E3779B97F4A7C15ULL;
static uint64_t lcg_next(void)
{
    lcg_state = lcg_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return lcg_state >> 11; /* 53 well-mixed bits */
}
static double lcg_unit(void)
{
    return (double)lcg_next() / 9007199254740992.0; /* [0, 1) */
}
/* log-uniform integer in [1, hi] */
static uint64_t lcg_log(double hi)
{
    double v = floor(exp(lcg_unit() * log(hi)));
    return (v < 1.0) ? 1U : (uint64_t)v;
}

static double clip_ma(double i)
{
    return (i < 0.0) ? 0.0 : ((i > I_MAX) ? I_MAX : i);
}

static int ref_gate(int32_t vabs, int32_t vrel)
{
    return ((double)vabs * (double)vrel) > 0.0;
}

/* Unclipped currents, mA (may be huge or infinite for K_F = 0). */
static double ref_sa_raw(uint32_t bsky, uint16_t kf, int32_t vabs, int32_t vrel)
{
    double f;
    if (!ref_gate(vabs, vrel)) {
        return 0.0;
    }
    f = (double)bsky * fabs((double)vabs) * 1e-6;
    if (kf == 0U) {
        return (f > 0.0) ? INFINITY : 0.0;
    }
    return 1000.0 * f / (double)kf;
}

static double ref_nj_raw(uint32_t bsky, uint16_t vo, uint16_t kf, int32_t vabs, int32_t vrel)
{
    double f;
    double t;
    if (!ref_gate(vabs, vrel)) {
        return 0.0;
    }
    t = (vo == 0U) ? 1.0 : tanh(fabs((double)vrel) * 1e-6 / ((double)vo * 1e-3));
    f = (double)bsky * fabs((double)vabs) * 1e-6 * t;
    if (kf == 0U) {
        return (f > 0.0) ? INFINITY : 0.0;
    }
    return 1000.0 * f / (double)kf;
}

static double max_sa_err;
static double max_nj_err;

static void check_sa(uint32_t bsky, uint16_t kf, int32_t vabs, int32_t vrel)
{
    double ref = clip_ma(ref_sa_raw(bsky, kf, vabs, vrel));
    uint16_t got = skyhook_sa_current_ma(bsky, kf, vabs, vrel);
    double err = fabs((double)got - ref);
    if (err > max_sa_err) {
        max_sa_err = err;
    }
    if (err > SA_TOL_MA) {
        print_error("sa bsky=%u kf=%u vabs=%d vrel=%d: got %u ref %.6f\n", bsky, kf, vabs,
                    vrel, got, ref);
    }
    assert_true(err <= SA_TOL_MA);
    assert_true(got <= CS_I_MAX_MA);
}

static void check_nj(uint32_t bsky, uint16_t vo, uint16_t kf, int32_t vabs, int32_t vrel)
{
    double ref = clip_ma(ref_nj_raw(bsky, vo, kf, vabs, vrel));
    uint16_t got = skyhook_nj_current_ma(bsky, vo, kf, vabs, vrel);
    double err = fabs((double)got - ref);
    if (err > max_nj_err) {
        max_nj_err = err;
    }
    if (err > NJ_TOL_MA) {
        print_error("nj bsky=%u vo=%u kf=%u vabs=%d vrel=%d: got %u ref %.6f\n", bsky, vo, kf,
                    vabs, vrel, got, ref);
    }
    assert_true(err <= NJ_TOL_MA);
    assert_true(got <= CS_I_MAX_MA);
}

/* ---- tanh ---------------------------------------------------------------------------- */

/* Dense sweep: every Q16 input from 0 to 9.0 (all three table segments, every
 * breakpoint and the tail), plus the extremes. Asserts the header's bound and that the
 * function is monotone. */
static void test_tanh_bound_dense_sweep(void **state)
{
    double max_err = 0.0;
    double max_err_below_ceiling = 0.0;
    uint16_t prev = 0U;
    uint32_t x;
    (void)state;
    for (x = 0U; x <= (9U << 16U); x++) {
        double ref = 32768.0 * tanh((double)x / 65536.0);
        uint16_t got = skyhook_tanh_q15(x);
        double err = fabs((double)got - ref);
        if (err > max_err) {
            max_err = err;
        }
        if ((ref <= 32767.0) && (err > max_err_below_ceiling)) {
            max_err_below_ceiling = err;
        }
        assert_true(got >= prev);
        prev = got;
    }
    printf("tanh_q15: max |err| %.4f LSB; below the ceiling %.4f LSB\n", max_err,
           max_err_below_ceiling);
    assert_true(max_err <= 1.0);
    assert_true(max_err_below_ceiling <= 0.7);
}

static void test_tanh_extremes(void **state)
{
    static const uint32_t xs[] = {
        0U, 1U, 2U, 3U, 511U, 512U, 513U, (2U << 16U) - 1U, 2U << 16U, (4U << 16U) - 1U,
        4U << 16U, (8U << 16U) - 1U, 8U << 16U, (8U << 16U) + 1U, 20U << 16U, 1U << 31U,
        UINT32_MAX - 1U, UINT32_MAX
    };
    size_t i;
    uint32_t k;
    (void)state;
    assert_int_equal(skyhook_tanh_q15(0U), 0);
    for (i = 0U; i < (sizeof xs / sizeof xs[0]); i++) {
        double ref = 32768.0 * tanh((double)xs[i] / 65536.0);
        uint16_t got = skyhook_tanh_q15(xs[i]);
        assert_true(fabs((double)got - ref) <= 1.0);
        assert_true(got <= 32767U);
    }
    assert_int_equal(skyhook_tanh_q15(UINT32_MAX), 32767);
    assert_int_equal(skyhook_tanh_q15(1U << 31U), 32767);
    /* A sparse sweep over the whole uint32 range. */
    for (k = 0U; k < 100000U; k++) {
        uint32_t xx = (uint32_t)(lcg_next() & 0xFFFFFFFFU);
        double ref = 32768.0 * tanh((double)xx / 65536.0);
        assert_true(fabs((double)skyhook_tanh_q15(xx) - ref) <= 1.0);
    }
}

/* ---- sign gate and zero crossings --------------------------------------------------- */

static void test_gate_zero_crossings(void **state)
{
    static const int32_t v[] = { INT32_MIN, -1000000, -1, 0, 1, 1000000, INT32_MAX };
    size_t i;
    size_t j;
    (void)state;
    for (i = 0U; i < (sizeof v / sizeof v[0]); i++) {
        for (j = 0U; j < (sizeof v / sizeof v[0]); j++) {
            uint16_t sa = skyhook_sa_current_ma(UINT32_MAX, 1200U, v[i], v[j]);
            uint16_t nj = skyhook_nj_current_ma(UINT32_MAX, 100U, 1200U, v[i], v[j]);
            int on = ((v[i] > 0) && (v[j] > 0)) || ((v[i] < 0) && (v[j] < 0));
            /* the largest gain: every active sa case saturates (>= 3579 mA at 1 um/s);
             * nj saturates at |v_rel| >= 1 m/s (tanh(10) = 1) */
            assert_int_equal(sa, on ? 2000 : 0);
            if (!on) {
                assert_int_equal(nj, 0);
            } else if ((v[j] >= 1000000) || (v[j] <= -1000000)) {
                assert_int_equal(nj, 2000);
            } else {
                /* |v_rel| = 1 um/s: decided by the reference in check_nj below */
            }
            check_sa(UINT32_MAX, 1200U, v[i], v[j]);
            check_nj(UINT32_MAX, 100U, 1200U, v[i], v[j]);
        }
    }
    /* either velocity exactly zero: zero, whatever the gains (K_F = 0 included) */
    assert_int_equal(skyhook_sa_current_ma(50000U, 0U, 0, 5), 0);
    assert_int_equal(skyhook_sa_current_ma(50000U, 0U, 5, 0), 0);
    assert_int_equal(skyhook_nj_current_ma(50000U, 0U, 0U, 0, 5), 0);
    assert_int_equal(skyhook_nj_current_ma(50000U, 0U, 0U, 5, 0), 0);
    assert_int_equal(skyhook_nj_current_ma(50000U, 100U, 0U, -5, 0), 0);
    /* b_sky = 0: F = 0 */
    assert_int_equal(skyhook_sa_current_ma(0U, 0U, 5, 5), 0);
    assert_int_equal(skyhook_nj_current_ma(0U, 100U, 0U, -5, -5), 0);
}

/* ---- docs/design.md §5.6 defaults, K_F = 1200 ----------------------------------------- */

static void test_design_defaults_kf1200(void **state)
{
    (void)state;
    /* 50000 N*s/m * 0.02 m/s = 1000 N; / 1200 N/A = 833.33 mA */
    assert_int_equal(skyhook_sa_current_ma(50000U, 1200U, 20000, 1), 833);
    assert_int_equal(skyhook_sa_current_ma(50000U, 1200U, -20000, -1), 833);
    assert_int_equal(skyhook_sa_current_ma(50000U, 1200U, 20000, -1), 0);
    /* 0.1 m/s: 5000 N -> 4167 mA -> saturated */
    assert_int_equal(skyhook_sa_current_ma(50000U, 1200U, 100000, 1), 2000);
    /* 1000 N -> 833.33 mA (ties at 0.5 mA: 50000 * 0.0012 m/s = 60 N -> 50 mA exactly;
     * 50000 * 0.000012 = 0.6 N -> 0.5 mA exactly -> rounds up to 1) */
    assert_int_equal(skyhook_sa_current_ma(50000U, 1200U, 1200, 7), 50);
    assert_int_equal(skyhook_sa_current_ma(50000U, 1200U, 12, 7), 1);
    assert_int_equal(skyhook_sa_current_ma(50000U, 1200U, 11, 7), 0);
    /* nj: |v_rel| = V_o = 0.1 m/s: tanh(1) = 0.761594; 833.33 * tanh(1) = 634.66 */
    check_nj(50000U, 100U, 1200U, 20000, 100000);
    assert_int_equal(skyhook_nj_current_ma(50000U, 100U, 1200U, 20000, 100000), 635);
    /* far beyond V_o the nj law equals sa */
    assert_int_equal(skyhook_nj_current_ma(50000U, 100U, 1200U, 20000, 2000000),
                     skyhook_sa_current_ma(50000U, 1200U, 20000, 2000000));
    /* V_o = 0: tanh = 1 */
    assert_int_equal(skyhook_nj_current_ma(50000U, 0U, 1200U, 20000, 1), 833);
}

/* ---- grids and sweeps against the reference ------------------------------------------ */

static void test_grid_integer_extremes(void **state)
{
    static const uint32_t bs[] = { 0U, 1U, 1000U, 50000U, 90000U, 3000000U, UINT32_MAX };
    static const uint16_t kfs[] = { 0U, 1U, 100U, 1200U, 5000U, 65535U };
    static const uint16_t vos[] = { 0U, 1U, 10U, 100U, 1000U, 65535U };
    static const int32_t vs[] = {
        INT32_MIN, INT32_MIN + 1, -100000000, -1000000, -123457, -1000, -100, -1, 0, 1, 7,
        99, 1000, 4321, 99999, 100000, 800000, 1000000, 100000000, INT32_MAX - 1, INT32_MAX
    };
    size_t a, b, c, d, e;
    (void)state;
    for (a = 0U; a < (sizeof bs / sizeof bs[0]); a++) {
        for (b = 0U; b < (sizeof kfs / sizeof kfs[0]); b++) {
            for (d = 0U; d < (sizeof vs / sizeof vs[0]); d++) {
                for (e = 0U; e < (sizeof vs / sizeof vs[0]); e++) {
                    check_sa(bs[a], kfs[b], vs[d], vs[e]);
                    for (c = 0U; c < (sizeof vos / sizeof vos[0]); c++) {
                        check_nj(bs[a], vos[c], kfs[b], vs[d], vs[e]);
                    }
                }
            }
        }
    }
}

/* Random cases aimed at the unclipped range: b_sky is chosen so that the exact current
 * falls in 0..2100 mA, with |v_rel| / V_o spanning 1e-8 .. 100 (both the first-chord path
 * and every table segment). Tests the relative accuracy of the tanh chain. */
static void test_random_unclipped(void **state)
{
    uint32_t n;
    uint32_t done = 0U;
    (void)state;
    for (n = 0U; n < 400000U; n++) {
        uint16_t kf = (uint16_t)lcg_log(65535.0);
        uint16_t vo = (uint16_t)lcg_log(65535.0);
        int32_t vabs = (int32_t)lcg_log(2147483647.0);
        int32_t vrel = (int32_t)lcg_log(2147483647.0);
        double target = lcg_unit() * 2100.0;
        double t = tanh((double)vrel * 1e-3 / (double)vo);
        double bsky = target * (double)kf / ((double)vabs * 1e-3 * t);
        if ((n & 1U) != 0U) {
            vabs = -vabs;
            vrel = -vrel;
        }
        if ((bsky >= 1.0) && (bsky <= 4294967295.0)) {
            check_nj((uint32_t)bsky, vo, kf, vabs, vrel);
            check_sa((uint32_t)bsky, kf, vabs, vrel);
            done++;
        }
        /* and a fully random case */
        check_nj((uint32_t)(lcg_next() & 0xFFFFFFFFU), vo, kf, vabs, vrel);
    }
    printf("unclipped cases: %u; max error sa %.4f mA, nj %.4f mA\n", done, max_sa_err,
           max_nj_err);
    assert_true(done > 100000U);
}

/* Dense sweep of v_rel through both table-segment boundaries and the 1/128 chord edge,
 * at the docs/design.md §5.6 values, with an unclipped gain. */
static void test_nj_dense_vrel_sweep(void **state)
{
    int32_t v;
    (void)state;
    /* bsky 50000, vabs 0.03 m/s -> 1500 N -> 1250 mA at tanh = 1 */
    for (v = -900000; v <= 900000; v += 7) {
        check_nj(50000U, 100U, 1200U, 30000, v);
        check_nj(50000U, 100U, 1200U, -30000, v);
    }
    for (v = 0; v <= 2000; v++) { /* x < 0.02: chord, first segments */
        check_nj(4000000U, 100U, 1200U, 30000, v);
    }
}

/* ---- continuity across the switching surfaces ----------------------------------------- */

/* Adjacent inputs (1 um/s apart) change the nj current by at most the Lipschitz bound of
 * the exact law plus 1 mA of rounding:
 *   across v_rel: |dI/dv_rel| <= G / (1000 V_o) per um/s, G = b_sky |v_abs| / (1000 K_F) mA;
 *   across v_abs: |dI/dv_abs| <= b_sky tanh(|v_rel| / V_o) / (1000 K_F) per um/s.
 * The sa law, by contrast, jumps by the whole current at v_rel = 0 (checked, so this
 * test can tell a discontinuous law from a continuous one). */
static void test_nj_continuous_across_surfaces(void **state)
{
    static const int32_t vabs_set[] = { 1000, 30000, 100000, -30000, -1000 };
    size_t i;
    int32_t v;
    uint32_t worst = 0U;
    (void)state;
    for (i = 0U; i < (sizeof vabs_set / sizeof vabs_set[0]); i++) {
        int32_t va = vabs_set[i];
        double g = 50000.0 * fabs((double)va) / (1000.0 * 1200.0);
        double bound = g / (1000.0 * 100.0) + 1.0;
        for (v = -5000; v < 5000; v++) {
            uint16_t i0 = skyhook_nj_current_ma(50000U, 100U, 1200U, va, v);
            uint16_t i1 = skyhook_nj_current_ma(50000U, 100U, 1200U, va, v + 1);
            uint32_t dd = (i0 > i1) ? (uint32_t)(i0 - i1) : (uint32_t)(i1 - i0);
            if (dd > worst) {
                worst = dd;
            }
            assert_true((double)dd <= bound);
        }
    }
    /* across v_abs = 0 at |v_rel| = 0.1 m/s (tanh(1)) */
    {
        double bound = 50000.0 * tanh(1.0) / (1000.0 * 1200.0) + 1.0;
        for (v = -5000; v < 5000; v++) {
            uint16_t i0 = skyhook_nj_current_ma(50000U, 100U, 1200U, v, 100000);
            uint16_t i1 = skyhook_nj_current_ma(50000U, 100U, 1200U, v + 1, 100000);
            uint32_t dd = (i0 > i1) ? (uint32_t)(i0 - i1) : (uint32_t)(i1 - i0);
            assert_true((double)dd <= bound);
        }
    }
    /* at the surface itself: 0 on the inactive side, a tiny current on the active side */
    assert_int_equal(skyhook_nj_current_ma(50000U, 100U, 1200U, 30000, 0), 0);
    assert_true(skyhook_nj_current_ma(50000U, 100U, 1200U, 30000, 1) <= 1U);
    /* sa jumps: 1250 mA on one side of v_rel = 0, 0 on the other */
    assert_int_equal(skyhook_sa_current_ma(50000U, 1200U, 30000, 1), 1250);
    assert_int_equal(skyhook_sa_current_ma(50000U, 1200U, 30000, -1), 0);
    printf("nj: largest step between adjacent v_rel: %u mA\n", worst);
}

/* ---- the no-jerk tanh argument ------------------------------------------------------- */

/* skyhook_arg_q32 against the host's own 64-bit division, floor(a * 2^32 / den): exact for
 * every V_o (den = 1000 V_o, both the base-2^8 long division below 2^24 and the wide
 * division above it), at the edges of each integer part and at random a < 8 den. */
static void check_arg(uint32_t a, uint32_t den)
{
    const uint64_t ref = ((uint64_t)a << 32U) / (uint64_t)den;
    const uint64_t got = skyhook_arg_q32(a, den);
    if (got != ref) {
        print_error("arg a=%u den=%u: got %llu ref %llu\n", a, den, (unsigned long long)got,
                    (unsigned long long)ref);
    }
    assert_true(got == ref);
}

static void test_nj_arg_exact(void **state)
{
    uint32_t vo;
    uint32_t den;
    (void)state;
    for (vo = 1U; vo <= 65535U; vo++) {
        const uint32_t d = vo * 1000U;
        uint32_t q;
        int k;
        for (q = 0U; q < 8U; q++) {
            check_arg(q * d, d);
            check_arg((q * d) + 1U, d);
            check_arg(((q + 1U) * d) - 1U, d);
        }
        check_arg(d / 128U, d);
        for (k = 0; k < 8; k++) {
            check_arg((uint32_t)(lcg_next() % (8ULL * d)), d);
        }
    }
    /* Every a for small divisors; both sides of the 2^24 switch to the wide division. */
    for (den = 1U; den <= 300U; den++) {
        uint32_t a;
        for (a = 0U; a < 8U * den; a++) {
            check_arg(a, den);
        }
    }
    for (den = (1U << 24U) - 4U; den <= (1U << 24U) + 4U; den++) {
        check_arg(0U, den);
        check_arg(den - 1U, den);
        check_arg((8U * den) - 1U, den);
        check_arg((uint32_t)(lcg_next() % (8ULL * den)), den);
    }
}

/* ---- saturation ------------------------------------------------------------------------ */

static void test_saturation_2000(void **state)
{
    int32_t va;
    (void)state;
    /* sa at K_F = 1200, b_sky = 50000: 2000 mA at |v_abs| = 0.048 m/s exactly. */
    assert_int_equal(skyhook_sa_current_ma(50000U, 1200U, 48000, 1), 2000);
    assert_int_equal(skyhook_sa_current_ma(50000U, 1200U, 47999, 1), 2000); /* 1999.96 */
    assert_int_equal(skyhook_sa_current_ma(50000U, 1200U, 47987, 1), 1999); /* 1999.46 */
    for (va = 47000; va <= 49000; va++) {
        check_sa(50000U, 1200U, va, 1);
        check_nj(50000U, 100U, 1200U, va, 10000000);
    }
    assert_int_equal(skyhook_sa_current_ma(UINT32_MAX, 1U, INT32_MIN, INT32_MIN), 2000);
    assert_int_equal(skyhook_nj_current_ma(UINT32_MAX, 65535U, 65535U, INT32_MIN, -1), 2000);
    assert_int_equal(skyhook_nj_current_ma(UINT32_MAX, 1U, 1U, INT32_MAX, INT32_MAX), 2000);
    /* K_F = 0: saturates whenever F > 0 */
    assert_int_equal(skyhook_sa_current_ma(1U, 0U, 1, 1), 2000);
    assert_int_equal(skyhook_nj_current_ma(1U, 65535U, 0U, -1, -1), 2000);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tanh_bound_dense_sweep),
        cmocka_unit_test(test_tanh_extremes),
        cmocka_unit_test(test_gate_zero_crossings),
        cmocka_unit_test(test_design_defaults_kf1200),
        cmocka_unit_test(test_grid_integer_extremes),
        cmocka_unit_test(test_random_unclipped),
        cmocka_unit_test(test_nj_dense_vrel_sweep),
        cmocka_unit_test(test_nj_continuous_across_surfaces),
        cmocka_unit_test(test_nj_arg_exact),
        cmocka_unit_test(test_saturation_2000),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
