/* SPDX-License-Identifier: Apache-2.0 */
/* test_endstop.c — endstop.c against a double-precision reference of Marcu (2009) Eq. 8.2.
 *
 * Reference (written here): Zone 2 = |d| >= zone and d * v_rel > 0 (strictly);
 *   I = I_sat * clip(8750 * d^2 - 2, 0, 1), d in metres, I_sat = min(i_sat, 2000) mA.
 * Bound asserted: |I - I_ref| <= 0.5 mA (the firmware is exact up to its final rounding),
 * i.e. within 1 mA.
 * Also compares Eq. 8.2 (as the firmware computes it) with Marcu's exponential Eq. 8.1
 *   I = 2 (exp((d - 0.015)/0.005) + exp((-0.015 - d)/0.005) - 1) A, clipped to [0, 2] A,
 * over Zone 2 up to saturation, and reports the largest difference.
 * The predicted travel, the rattle term and the stop's need against double-precision
 * references of their formulas (below), within the bounds endstop.h states.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <math.h>
#include <stdlib.h>
#include <cmocka.h>

#include "cs_types.h"
#include "endstop.h"

#define TOL_MA (0.5 + 1e-9)

static double ref_eq82_ma(int32_t zone_um, uint16_t i_sat_ma, int32_t d_um, int32_t vrel)
{
    double isat = (i_sat_ma > 2000U) ? 2000.0 : (double)i_sat_ma;
    double d = (double)d_um * 1e-6;
    double p;
    int toward = ((double)d_um * (double)vrel) > 0.0;
    if ((fabs((double)d_um) < (double)zone_um) || !toward) {
        return 0.0;
    }
    p = 8750.0 * d * d - 2.0;
    p = (p < 0.0) ? 0.0 : ((p > 1.0) ? 1.0 : p);
    return isat * p;
}

static double ref_eq81_ma(double d_m)
{
    double i = 2.0 * (exp((d_m - 0.015) / 0.005) + exp((-0.015 - d_m) / 0.005) - 1.0);
    i = (i < 0.0) ? 0.0 : ((i > 2.0) ? 2.0 : i);
    return 1000.0 * i;
}

static void check(const endstop_cfg_t *cfg, int32_t d, int32_t v)
{
    double ref = ref_eq82_ma(cfg->zone_um, cfg->i_sat_ma, d, v);
    uint16_t got = endstop_current_ma(cfg, d, v);
    if (fabs((double)got - ref) > TOL_MA) {
        print_error("zone=%d isat=%u d=%d v=%d: got %u ref %.6f\n", cfg->zone_um,
                    cfg->i_sat_ma, d, v, got, ref);
    }
    assert_true(fabs((double)got - ref) <= TOL_MA);
    assert_true(got <= CS_I_MAX_MA);
}

static void test_init_defaults(void **state)
{
    endstop_cfg_t cfg = { 0, 0U };
    (void)state;
    endstop_init(&cfg);
    assert_int_equal(cfg.zone_um, 15000);
    assert_int_equal(cfg.i_sat_ma, 2000);
    endstop_init(NULL); /* ignored, must not crash */
    assert_int_equal(endstop_current_ma(NULL, 19000, 1), 0);
}

/* Every d from -25 mm to +25 mm, three velocity signs, against the reference. */
static void test_sweep_vs_reference(void **state)
{
    endstop_cfg_t cfg;
    int32_t d;
    (void)state;
    endstop_init(&cfg);
    for (d = -25000; d <= 25000; d++) {
        check(&cfg, d, 1);
        check(&cfg, d, -1);
        check(&cfg, d, 0);
        check(&cfg, d, INT32_MAX);
        check(&cfg, d, INT32_MIN);
    }
    /* Every saturation current 0..2000 mA across the polynomial's range (the quotient by
     * 4e9 is taken in 32-bit pieces; every i_sat must round as the exact value does: a
     * remainder off by one in the split changes a single (i_sat, d) pair). */
    {
        uint16_t isat;
        for (isat = 0U; isat <= (uint16_t)CS_I_MAX_MA; isat++) {
            cfg.i_sat_ma = isat;
            for (d = 15000; d <= 18600; d++) {
                check(&cfg, d, 1);
                check(&cfg, -d, -1);
            }
        }
    }
}

/* The zone edge: |d| = zone is Zone 2, |d| = zone - 1 is Zone 1. At the default 15 mm the
 * polynomial is still negative (8750 * 0.015^2 - 2 = -0.03125), so both give 0; a 17 mm
 * zone shows the gate itself (Eq. 8.2 is 0.52875 there, 1057.5 mA). */
static void test_zone_boundary(void **state)
{
    endstop_cfg_t cfg;
    (void)state;
    endstop_init(&cfg);
    assert_int_equal(endstop_current_ma(&cfg, 15000, 1), 0);
    assert_int_equal(endstop_current_ma(&cfg, -15000, -1), 0);
    assert_int_equal(endstop_current_ma(&cfg, 14999, 1), 0);
    assert_int_equal(endstop_current_ma(&cfg, -14999, -1), 0);
    check(&cfg, 15000, 1);
    check(&cfg, -15000, -1);
    /* first positive current: 8750 d^2 = 2 at d = 15.119 mm */
    assert_int_equal(endstop_current_ma(&cfg, 15119, 1), 0);   /* ref 0.00 */
    assert_true(endstop_current_ma(&cfg, 15120, 1) <= 1U);
    cfg.zone_um = 17000;
    assert_int_equal(endstop_current_ma(&cfg, 16999, 1), 0);
    assert_int_equal(endstop_current_ma(&cfg, -16999, -1), 0);
    assert_true(endstop_current_ma(&cfg, 17000, 1) >= 1057U);
    assert_true(endstop_current_ma(&cfg, -17000, -1) >= 1057U);
    check(&cfg, 17000, 1);
    check(&cfg, -17000, -1);
    check(&cfg, 16999, 1);
    /* zone <= 0: always Zone 2 (the polynomial is 0 near d = 0 anyway) */
    cfg.zone_um = 0;
    check(&cfg, 0, 1);
    check(&cfg, 16000, 1);
    cfg.zone_um = INT32_MIN;
    check(&cfg, INT32_MIN, -1);
    /* zone beyond every |d|: never on */
    cfg.zone_um = INT32_MAX;
    assert_int_equal(endstop_current_ma(&cfg, INT32_MAX - 1, 1), 0);
    assert_int_equal(endstop_current_ma(&cfg, INT32_MIN, -1), 2000); /* |INT32_MIN| > MAX */
}

/* Direction gate: only d * v_rel > 0 strictly. */
static void test_direction_gate(void **state)
{
    endstop_cfg_t cfg;
    (void)state;
    endstop_init(&cfg);
    assert_true(endstop_current_ma(&cfg, 17000, 1) > 1000U);     /* extension, toward + stop */
    assert_true(endstop_current_ma(&cfg, -17000, -1) > 1000U);   /* compression, toward - */
    assert_int_equal(endstop_current_ma(&cfg, 17000, -1), 0);    /* moving away */
    assert_int_equal(endstop_current_ma(&cfg, -17000, 1), 0);    /* moving away */
    assert_int_equal(endstop_current_ma(&cfg, 17000, 0), 0);     /* at rest */
    assert_int_equal(endstop_current_ma(&cfg, -17000, 0), 0);
    assert_int_equal(endstop_current_ma(&cfg, 30000, INT32_MIN), 0);
    assert_int_equal(endstop_current_ma(&cfg, -30000, INT32_MIN), 2000);
    /* symmetric in d */
    assert_int_equal(endstop_current_ma(&cfg, 16500, 5), endstop_current_ma(&cfg, -16500, -5));
}

/* On the stop: |d| >= 25 mm and moving further into it, strictly; the gap's boundary
 * both ways, both stops, at rest, moving away, the integer extremes. */
static void test_on_stop(void **state)
{
    (void)state;
    assert_int_equal(ENDSTOP_STOP_UM, 25000);
    assert_int_equal(ENDSTOP_RATTLE_LIMIT_UM_DEFAULT, 25000);   /* the stops themselves */
    assert_true(endstop_on_stop(25000, 1));
    assert_false(endstop_on_stop(24999, 1));
    assert_true(endstop_on_stop(-25000, -1));
    assert_false(endstop_on_stop(-24999, -1));
    assert_false(endstop_on_stop(25000, 0));      /* at rest on the stop */
    assert_false(endstop_on_stop(-25000, 0));
    assert_false(endstop_on_stop(30000, -1));     /* leaving the stop */
    assert_false(endstop_on_stop(-30000, 1));
    assert_true(endstop_on_stop(INT32_MAX, INT32_MAX));
    assert_true(endstop_on_stop(INT32_MIN, INT32_MIN));
    assert_false(endstop_on_stop(INT32_MIN, INT32_MAX));
    assert_false(endstop_on_stop(0, INT32_MAX));
}

/* Saturation: the polynomial reaches 1 at d = sqrt(3/8750) = 18.5164 mm. */
static void test_saturation(void **state)
{
    endstop_cfg_t cfg;
    int32_t d;
    (void)state;
    endstop_init(&cfg);
    for (d = 18517; d <= 60000; d++) {
        assert_int_equal(endstop_current_ma(&cfg, d, 1), 2000);
        assert_int_equal(endstop_current_ma(&cfg, -d, -1), 2000);
    }
    assert_true(endstop_current_ma(&cfg, 18500, 1) < 2000U);
    check(&cfg, 18516, 1);
    check(&cfg, 18500, 1);
    /* I_sat below the driver limit scales the curve; above it is capped at 2000 */
    cfg.i_sat_ma = 1000U;
    assert_int_equal(endstop_current_ma(&cfg, 19000, 1), 1000);
    check(&cfg, 17000, 1);
    check(&cfg, 18000, 1);
    cfg.i_sat_ma = 65535U;
    assert_int_equal(endstop_current_ma(&cfg, 19000, 1), 2000);
    check(&cfg, 17500, 1);
    cfg.i_sat_ma = 0U;
    assert_int_equal(endstop_current_ma(&cfg, 19000, 1), 0);
}

static void test_integer_extremes(void **state)
{
    static const int32_t ds[] = { INT32_MIN, INT32_MIN + 1, -65535, -20000, -19999, 0,
                                  19999, 20000, 65535, INT32_MAX - 1, INT32_MAX };
    static const int32_t vs[] = { INT32_MIN, -1, 0, 1, INT32_MAX };
    endstop_cfg_t cfg;
    size_t i;
    size_t j;
    (void)state;
    endstop_init(&cfg);
    for (i = 0U; i < (sizeof ds / sizeof ds[0]); i++) {
        for (j = 0U; j < (sizeof vs / sizeof vs[0]); j++) {
            check(&cfg, ds[i], vs[j]);
        }
    }
    assert_int_equal(endstop_current_ma(&cfg, INT32_MIN, INT32_MIN), 2000);
    assert_int_equal(endstop_current_ma(&cfg, INT32_MAX, INT32_MAX), 2000);
    assert_int_equal(endstop_current_ma(&cfg, INT32_MAX, INT32_MIN), 0);
}

/* Eq. 8.2 approximates Eq. 8.1 (Marcu 2009 §8.3: "yields a similar response", Figure 8.3). Over
 * Zone 2 from 15 mm to the saturation of both curves (18.52 mm), in 1 um steps. */
static void test_eq82_approximates_eq81(void **state)
{
    endstop_cfg_t cfg;
    int32_t d;
    double max_diff = 0.0;
    int32_t at = 0;
    (void)state;
    endstop_init(&cfg);
    for (d = 15000; d <= 18600; d++) {
        double e81 = ref_eq81_ma((double)d * 1e-6);
        double diff = fabs((double)endstop_current_ma(&cfg, d, 1) - e81);
        double diff_neg = fabs((double)endstop_current_ma(&cfg, -d, -1) - ref_eq81_ma((double)-d * 1e-6));
        if (diff > max_diff) {
            max_diff = diff;
            at = d;
        }
        if (diff_neg > max_diff) {
            max_diff = diff_neg;
            at = -d;
        }
    }
    printf("Eq. 8.2 vs Eq. 8.1 over Zone 2 up to saturation: max |diff| %.1f mA at d = %d um\n",
           max_diff, at);
    assert_true(max_diff < 500.0);
}

/* ---- predicted travel and rattle space: double-precision references ------------- */

static double ref_predict_um(double t_ms, int32_t d, int32_t v)
{
    double vc = fmin(fmax((double)v, -4194304.0), 4194304.0);
    double p = (double)d + vc * fmin(t_ms, 100.0) * 1e-3;
    return fmin(fmax(p, -2147483648.0), 2147483647.0);
}

/* F = m v^2 / (2 s) - k (x_lim + x) / 2, x = sign(v) d clipped to [-1 m, x_lim],
 * s = x_lim - x; s < s_min gives I_sat; I = F / K_F clipped to [0, I_sat]. SI units.
 * The configuration's clips (endstop.h): x_lim to [0, 100 mm], s_min at least 1 mm. */
static double ref_rattle_ma(const endstop_cfg_t *c, int32_t d, int32_t v, double kf)
{
    const double isat = fmin((double)c->i_sat_ma, 2000.0);
    /* Lengths in whole um, as the header defines them (the s < s_min test is exact). */
    const double xlim_um = fmin(fmax((double)c->rattle_limit_um, 0.0), 100000.0);
    const double smin_um = fmax((double)c->rattle_min_um, 1000.0);
    double x_um, s_um, vm, f;
    if ((c->rattle_mass_kg == 0U) || (v == 0)) {
        return 0.0;
    }
    x_um = fmin(fmax((v > 0) ? (double)d : -(double)d, -1e6), xlim_um);
    s_um = xlim_um - x_um;
    if ((s_um < smin_um) || (kf == 0.0)) {
        return isat;
    }
    vm = fmin(fabs((double)v) * 1e-6, 1.4);
    f = (double)c->rattle_mass_kg * vm * vm / (2.0 * s_um * 1e-6)
        - (double)c->rattle_k_n_per_mm * 1e3 * (xlim_um + x_um) * 1e-6 / 2.0;
    return fmin(fmax(f, 0.0) / kf * 1000.0, isat);
}

static void test_predict_vs_reference(void **state)
{
    static const int32_t ds[] = { 0, 1, -1, 12000, -12000, 30000, INT32_MAX, INT32_MIN };
    static const int32_t vs[] = { 0, 1, -1, 20, -20, 19, 450000, -450000, 4194304, INT32_MIN,
                                  INT32_MAX };
    static const uint16_t ts[] = { 0U, 1U, 25U, 100U, 101U, 65535U };
    endstop_cfg_t cfg;
    (void)state;
    endstop_init(&cfg);
    assert_int_equal(cfg.lookahead_ms, 25U);
    for (size_t k = 0U; k < sizeof ts / sizeof ts[0]; k++) {
        cfg.lookahead_ms = ts[k];
        for (size_t i = 0U; i < sizeof ds / sizeof ds[0]; i++) {
            for (size_t j = 0U; j < sizeof vs / sizeof vs[0]; j++) {
                const double ref = ref_predict_um((double)ts[k], ds[i], vs[j]);
                const int32_t got = endstop_predict_um(&cfg, ds[i], vs[j]);
                /* round half away from zero of the travel: within 0.5 um. */
                assert_true(fabs((double)got - ref) <= 0.5 + 1e-9);
            }
        }
    }
    /* The issue this solves (55 mph bump): 15 mm crossed at 0.45 m/s is 26.25 mm in 25 ms. */
    cfg.lookahead_ms = 25U;
    assert_int_equal(endstop_predict_um(&cfg, 15000, 450000), 26250);
    assert_int_equal(endstop_predict_um(NULL, 15000, 450000), 15000);
}

static void test_rattle_vs_reference(void **state)
{
    endstop_cfg_t cfg;
    uint64_t lcg = 0x5851F42D4C957F2DULL;
    double worst = 0.0;
    int active = 0;
    (void)state;
    endstop_init(&cfg);
    for (int n = 0; n < 300000; n++) {
        int32_t d, v;
        uint16_t kf;
        double ref, got;
        lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
        d = (int32_t)((lcg >> 33) % 70001U) - 35000;
        v = (int32_t)((lcg >> 13) % 3000001U) - 1500000;
        kf = (uint16_t)(((n % 3) == 0) ? 1200U : (100U + (uint16_t)((lcg >> 50) % 4000U)));
        if ((n % 1000) == 0) {          /* vary the configuration too, clips included */
            cfg.rattle_mass_kg = (uint16_t)(300U + (uint16_t)((lcg >> 20) % 1700U));
            cfg.rattle_k_n_per_mm = (uint16_t)((lcg >> 40) % 200U);
            cfg.rattle_min_um = (int32_t)((lcg >> 30) % 4000U) - 500;
            cfg.rattle_limit_um = (int32_t)((lcg >> 45) % 40000U) + 5000;
        }
        ref = ref_rattle_ma(&cfg, d, v, (double)kf);
        got = (double)endstop_rattle_current_ma(&cfg, d, v, kf);
        worst = fmax(worst, fabs(got - ref));
        if (fabs(got - ref) > 3000.0 / (double)kf + 0.5) {
            fail_msg("d %d v %d kf %u m %u k %u min %d lim %d: got %.0f ref %.3f", d, v, kf,
                     cfg.rattle_mass_kg, cfg.rattle_k_n_per_mm, cfg.rattle_min_um,
                     cfg.rattle_limit_um, got, ref);
        }
        if ((ref > 0.0) && (ref < 1999.0)) {
            active++;
        }
    }
    print_message("  rattle: worst |fixed - double| %.3f mA, %d cases strictly inside\n",
                  worst, active);
    assert_true(active > 10000);
}

static void test_rattle_physics(void **state)
{
    endstop_cfg_t cfg;
    (void)state;
    endstop_init(&cfg);
    /* A free rebound of 0.45 m/s at d = 10 mm toward the +25 mm stop: 926 * 0.2025 / 0.030
     * = 6250.5 N, less the spring's 33000 * 0.035 / 2 = 577.5 N: 5673 N > 2 A * 1200. */
    assert_int_equal(endstop_rattle_current_ma(&cfg, 10000, 450000, 1200U), 2000U);
    /* Slow and far from the limit: the spring alone stops it, no current. */
    assert_int_equal(endstop_rattle_current_ma(&cfg, 0, 50000, 1200U), 0U);
    /* At 0.2 m/s: toward +25 mm, 926 * 0.04 / 0.030 - 577.5 = 657.2 N (548 mA); toward the
     * other stop, 35 mm away, 926 * 0.04 / 0.070 - 247.5 = 281.6 N (235 mA). */
    assert_true(abs((int)endstop_rattle_current_ma(&cfg, 10000, 200000, 1200U) - 548) <= 3);
    assert_true(abs((int)endstop_rattle_current_ma(&cfg, 10000, -200000, 1200U) - 235) <= 3);
    /* Within rattle_min of the limit, or beyond it: I_sat; 1.5 mm short, slow: nothing. */
    assert_int_equal(endstop_rattle_current_ma(&cfg, 24500, 1, 1200U), 2000U);
    assert_int_equal(endstop_rattle_current_ma(&cfg, 23500, 1, 1200U), 0U);
    assert_int_equal(endstop_rattle_current_ma(&cfg, -40000, -1, 1200U), 2000U);
    /* No motion, no mass, no configuration: nothing. */
    assert_int_equal(endstop_rattle_current_ma(&cfg, 22500, 0, 1200U), 0U);
    assert_int_equal(endstop_rattle_current_ma(NULL, 22500, 1, 1200U), 0U);
    cfg.rattle_mass_kg = 0U;
    assert_int_equal(endstop_rattle_current_ma(&cfg, 22500, 1, 1200U), 0U);
    /* Extreme inputs stay in range. */
    endstop_init(&cfg);
    cfg.i_sat_ma = 5000U;
    cfg.rattle_limit_um = INT32_MAX;
    cfg.rattle_min_um = INT32_MIN;
    assert_true(endstop_rattle_current_ma(&cfg, INT32_MIN, INT32_MIN, 1U) <= CS_I_MAX_MA);
    assert_true(endstop_rattle_current_ma(&cfg, INT32_MAX, INT32_MAX, 65535U) <= CS_I_MAX_MA);
}

/* ---- the stop's need: double-precision reference ------------------------------ */

/* The closed form of endstop.h in SI units (N/m, N/m^3, m, m/s, J), on the clipped inputs:
 * e = clip(|d| - 25 mm, 0, 50 mm), |v| <= 1.4 m/s, m <= 2000 kg; T = W(e) + m v^2 / 2,
 * y = e_f^2 = (sqrt(k1^2 + 4 k3 T) - k1) / k3, F = sqrt(y) (k1 + k3 y) - (k1 e + k3 e^3);
 * I = F / K_F clipped to [0, I_sat]. */
static double ref_stop_force_n(double m_kg, double e_m, double v_mps)
{
    const double k1 = 2e5;   /* N/m, plant/params/table-3.2.toml [bump_stop] k_linear */
    const double k3 = 2e9;   /* N/m^3, k_cubic */
    const double t = (k1 * e_m * e_m / 2.0) + (k3 * e_m * e_m * e_m * e_m / 4.0)
                     + (m_kg * v_mps * v_mps / 2.0);
    const double y = (sqrt(k1 * k1 + 4.0 * k3 * t) - k1) / k3;
    return sqrt(y) * (k1 + k3 * y) - (k1 * e_m + k3 * e_m * e_m * e_m);
}

static double ref_stop_need_ma(const endstop_cfg_t *c, int32_t d, int32_t v, double kf)
{
    const double isat = fmin((double)c->i_sat_ma, 2000.0);
    double e, f;
    if ((c->rattle_mass_kg == 0U) || (v == 0)) {
        return 0.0;
    }
    if (kf == 0.0) {
        return isat;
    }
    e = fmin(fmax(fabs((double)d) - 25000.0, 0.0), 50000.0) * 1e-6;
    f = ref_stop_force_n(fmin((double)c->rattle_mass_kg, 2000.0), e,
                         fmin(fabs((double)v), 1.4e6) * 1e-6);
    return fmin(fmax(f, 0.0) / kf * 1000.0, isat);
}

/* The bound endstop.h states: 0.5 N of force plus the final 0.5 mA. */
static double stop_need_tol_ma(uint16_t kf)
{
    return 500.0 / (double)kf + 0.5 + 1e-9;
}

typedef struct {
    double worst_ma;      /* largest |I - I_ref| */
    double worst_ratio;   /* largest |I - I_ref| / bound */
    double worst_n;       /* largest (|I - I_ref| - 0.5) K_F / 1000: force seen beyond rounding */
    long inside;          /* cases with 0 < I_ref < I_sat - 1 */
} stop_stats_t;

static void stop_check(stop_stats_t *st, const endstop_cfg_t *cfg, int32_t d, int32_t v,
                       uint16_t kf)
{
    const double ref = ref_stop_need_ma(cfg, d, v, (double)kf);
    const uint16_t got = endstop_stop_need_ma(cfg, d, v, kf);
    const double err = fabs((double)got - ref);
    if (err > stop_need_tol_ma(kf)) {
        fail_msg("d %d v %d kf %u m %u isat %u: got %u ref %.4f", d, v, kf,
                 cfg->rattle_mass_kg, cfg->i_sat_ma, got, ref);
    }
    assert_true(got <= CS_I_MAX_MA);
    st->worst_ma = fmax(st->worst_ma, err);
    st->worst_ratio = fmax(st->worst_ratio, err / stop_need_tol_ma(kf));
    st->worst_n = fmax(st->worst_n, (err - 0.5) * (double)kf / 1000.0);
    if ((ref > 0.0) && (ref < (fmin((double)cfg->i_sat_ma, 2000.0) - 1.0))) {
        st->inside++;
    }
}

/* Dense grid: |d| 0..85 mm (e from -25 mm, below the gap, to 60 mm, beyond the 50 mm
 * clip) both signs, v -1.5..1.5 m/s (beyond the 1.4 m/s clip), masses 1..2000 kg, K_F
 * 100..20000 N/A; a fine grid of small e and v (where F ~ sqrt(2 k1 KE) is most sensitive);
 * then random inputs over the same ranges, configurations varied. */
static void test_stop_need_vs_reference(void **state)
{
    static const uint16_t masses[] = { 1U, 37U, 300U, 926U, 1500U, 2000U, 2001U, 65535U };
    static const uint16_t kfs[] = { 100U, 1200U, 4567U, 20000U };
    static const int32_t small_v[] = { 1, -1, 2, 3, 7, 10, -30, 100, 999, 1000, 1999, -3000 };
    endstop_cfg_t cfg;
    stop_stats_t st = { 0.0, 0.0, 0.0, 0L };
    uint64_t lcg = 0x2545F4914F6CDD1DULL;
    (void)state;
    endstop_init(&cfg);
    for (size_t im = 0U; im < sizeof masses / sizeof masses[0]; im++) {
        cfg.rattle_mass_kg = masses[im];
        for (int32_t i = 0; i <= 340; i++) {
            const int32_t d = ((i % 2) == 0) ? (i * 250) : -(i * 250);
            for (int32_t v = -1500000; v <= 1500000; v += 25000) {
                for (size_t ik = 0U; ik < sizeof kfs / sizeof kfs[0]; ik++) {
                    stop_check(&st, &cfg, d, v + 1, kfs[ik]);
                }
            }
        }
        for (int32_t d = 24990; d <= 25300; d++) {
            for (size_t iv = 0U; iv < sizeof small_v / sizeof small_v[0]; iv++) {
                stop_check(&st, &cfg, d, small_v[iv], 100U);
                stop_check(&st, &cfg, -d, small_v[iv], 1200U);
            }
        }
    }
    endstop_init(&cfg);
    for (int n = 0; n < 400000; n++) {
        int32_t d, v;
        uint16_t kf;
        lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
        d = (int32_t)((lcg >> 33) % 170001U) - 85000;
        v = (int32_t)((lcg >> 13) % 3000001U) - 1500000;
        if ((n % 7) == 0) {
            v /= 1000;                     /* slow strokes: 0..1.5 mm/s */
        }
        kf = (uint16_t)(100U + (uint16_t)((lcg >> 50) % 19901U));
        if ((n % 1000) == 0) {
            cfg.rattle_mass_kg = (uint16_t)(1U + (uint16_t)((lcg >> 20) % 2000U));
            cfg.i_sat_ma = (uint16_t)(((lcg >> 40) % 4U) == 0U ? 750U : 2000U);
        }
        stop_check(&st, &cfg, d, v, kf);
    }
    print_message("  stop need: worst |fixed - double| %.4f mA, %.3f of the bound, %.4f N beyond "
                  "the 0.5 mA rounding; %ld cases strictly inside\n",
                  st.worst_ma, st.worst_ratio, st.worst_n, st.inside);
    assert_true(st.inside > 100000L);
}

/* The force itself, resolved to 1 mN with K_F = 1 N/A (I = F * 1000 mA, up to 2 N): the
 * small-energy end, where the square roots' errors weigh most (F ~ sqrt(2 k1 KE)). */
static void test_stop_need_small_force(void **state)
{
    endstop_cfg_t cfg;
    double worst = 0.0;
    (void)state;
    endstop_init(&cfg);
    for (uint16_t m = 1U; m <= 2000U; m = (uint16_t)(m * 3U)) {
        cfg.rattle_mass_kg = m;
        for (int32_t e = 0; e <= 2000; e++) {
            for (int32_t v = 1; v <= 3000; v = (v * 5) / 4 + 1) {
                const double ref = ref_stop_need_ma(&cfg, 25000 + e, v, 1.0);
                const double got = (double)endstop_stop_need_ma(&cfg, 25000 + e, v, 1U);
                worst = fmax(worst, fabs(got - ref));
                if (fabs(got - ref) > 500.5) {
                    fail_msg("m %u e %d v %d: got %.0f ref %.3f mN", m, e, v, got, ref);
                }
            }
        }
    }
    print_message("  stop need, F < 2 N: worst |fixed - double| %.1f mN\n", worst);
}

static void test_stop_need_cases(void **state)
{
    endstop_cfg_t cfg;
    uint16_t i;
    (void)state;
    endstop_init(&cfg);
    assert_int_equal(cfg.rattle_mass_kg, 926U);
    /* The sanity figures (double model): m 926 kg from the gap's edge at 0.38 m/s, KE
     * 66.9 J: e_f 16.7 mm, F = F_free = 12.67 kN; 2 A at K_F 1200, 633 mA at 20000. */
    assert_int_equal(endstop_stop_need_ma(&cfg, 25000, 380000, 1200U), 2000U);
    i = endstop_stop_need_ma(&cfg, 25000, 380000, 20000U);
    assert_true((i >= 632U) && (i <= 634U));
    /* e 8.3 mm at 0.05 m/s: 250.4 N, 208.7 mA at K_F 1200; e 12 mm at 0.1 m/s: 826.8 N. */
    i = endstop_stop_need_ma(&cfg, 33300, 50000, 1200U);
    assert_true((i >= 208U) && (i <= 209U));
    i = endstop_stop_need_ma(&cfg, -37000, -100000, 1200U);
    assert_true((i >= 688U) && (i <= 690U));
    i = endstop_stop_need_ma(&cfg, 37000, 100000, 1000U);    /* 826.8 mA */
    assert_true((i >= 826U) && (i <= 828U));
    /* Neither direction nor side is looked at: only |d| and |v|. */
    assert_int_equal(endstop_stop_need_ma(&cfg, 37000, -100000, 1000U), i);
    assert_int_equal(endstop_stop_need_ma(&cfg, -37000, 100000, 1000U), i);
    /* Below the gap e = 0: the strike from the gap's edge. */
    assert_int_equal(endstop_stop_need_ma(&cfg, 0, 380000, 20000U),
                     endstop_stop_need_ma(&cfg, 25000, 380000, 20000U));
    assert_int_equal(endstop_stop_need_ma(&cfg, -24999, 380000, 20000U),
                     endstop_stop_need_ma(&cfg, 25000, 380000, 20000U));
    /* Deep on the stop and slow: little to add (50 mm, 0.01 m/s: 2.71 N, 2.3 mA). */
    i = endstop_stop_need_ma(&cfg, 75000, 10000, 1200U);
    assert_true((i >= 2U) && (i <= 3U));
    /* No motion, no configuration, no mass: nothing; K_F 0: I_sat. */
    assert_int_equal(endstop_stop_need_ma(&cfg, 30000, 0, 1200U), 0U);
    assert_int_equal(endstop_stop_need_ma(&cfg, 30000, 0, 0U), 0U);
    assert_int_equal(endstop_stop_need_ma(NULL, 30000, 380000, 1200U), 0U);
    assert_int_equal(endstop_stop_need_ma(NULL, 30000, 380000, 0U), 0U);
    assert_int_equal(endstop_stop_need_ma(&cfg, 30000, 1, 0U), 2000U);
    cfg.i_sat_ma = 1000U;
    assert_int_equal(endstop_stop_need_ma(&cfg, 30000, 1, 0U), 1000U);
    /* I_sat below the driver limit: respected (12.67 kN / 1200 would be 10.6 A). */
    assert_int_equal(endstop_stop_need_ma(&cfg, 25000, 380000, 1200U), 1000U);
    i = endstop_stop_need_ma(&cfg, 33300, 50000, 1200U);
    assert_true((i >= 208U) && (i <= 209U));
    cfg.i_sat_ma = 0U;
    assert_int_equal(endstop_stop_need_ma(&cfg, 25000, 380000, 1200U), 0U);
    cfg.i_sat_ma = 65535U;
    assert_int_equal(endstop_stop_need_ma(&cfg, 25000, 380000, 1200U), 2000U);
    endstop_init(&cfg);
    cfg.rattle_mass_kg = 0U;
    assert_int_equal(endstop_stop_need_ma(&cfg, 30000, 380000, 1200U), 0U);
    assert_int_equal(endstop_stop_need_ma(&cfg, 30000, 380000, 0U), 0U);
    /* The mass clip: above 2000 kg as 2000 kg. */
    cfg.rattle_mass_kg = 65535U;
    i = endstop_stop_need_ma(&cfg, 30000, 100000, 20000U);
    cfg.rattle_mass_kg = 2000U;
    assert_int_equal(endstop_stop_need_ma(&cfg, 30000, 100000, 20000U), i);
}

/* Integer extremes: defined (the sanitizer tree runs these), in range, and equal to the
 * clipped inputs' results (|d| beyond 75 mm is e = 50 mm, |v| beyond 1.4 m/s is 1.4 m/s). */
static void test_stop_need_extremes(void **state)
{
    static const int32_t ds[] = { INT32_MIN, INT32_MIN + 1, -75001, -75000, -25000, -1, 0, 1,
                                  24999, 25000, 75000, 75001, INT32_MAX - 1, INT32_MAX };
    static const int32_t vs[] = { INT32_MIN, INT32_MIN + 1, -1400001, -1, 0, 1, 1400000,
                                  INT32_MAX };
    static const uint16_t kfs[] = { 0U, 1U, 100U, 1200U, 65535U };
    static const uint16_t masses[] = { 0U, 1U, 926U, 2000U, 65535U };
    endstop_cfg_t cfg;
    stop_stats_t st = { 0.0, 0.0, 0.0, 0L };
    (void)state;
    endstop_init(&cfg);
    for (size_t im = 0U; im < sizeof masses / sizeof masses[0]; im++) {
        cfg.rattle_mass_kg = masses[im];
        for (size_t i = 0U; i < sizeof ds / sizeof ds[0]; i++) {
            for (size_t j = 0U; j < sizeof vs / sizeof vs[0]; j++) {
                for (size_t k = 0U; k < sizeof kfs / sizeof kfs[0]; k++) {
                    if (kfs[k] == 0U) {
                        const uint16_t got = endstop_stop_need_ma(&cfg, ds[i], vs[j], 0U);
                        assert_true(fabs((double)got - ref_stop_need_ma(&cfg, ds[i], vs[j], 0.0))
                                    < 1e-9);
                    } else {
                        stop_check(&st, &cfg, ds[i], vs[j], kfs[k]);
                    }
                }
            }
        }
    }
    cfg.rattle_mass_kg = 2000U;
    assert_int_equal(endstop_stop_need_ma(&cfg, INT32_MIN, INT32_MIN, 65535U),
                     endstop_stop_need_ma(&cfg, 75000, 1400000, 65535U));
    assert_int_equal(endstop_stop_need_ma(&cfg, INT32_MAX, INT32_MAX, 65535U),
                     endstop_stop_need_ma(&cfg, 75000, 1400000, 65535U));
    /* The largest force on the clipped inputs, 107.9 kN (2000 kg at 1.4 m/s, 50 mm in):
     * 1646 mA at K_F 65535. */
    assert_true(abs((int)endstop_stop_need_ma(&cfg, INT32_MIN, INT32_MAX, 65535U) - 1646) <= 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_init_defaults),
        cmocka_unit_test(test_sweep_vs_reference),
        cmocka_unit_test(test_zone_boundary),
        cmocka_unit_test(test_direction_gate),
        cmocka_unit_test(test_on_stop),
        cmocka_unit_test(test_saturation),
        cmocka_unit_test(test_integer_extremes),
        cmocka_unit_test(test_eq82_approximates_eq81),
        cmocka_unit_test(test_predict_vs_reference),
        cmocka_unit_test(test_rattle_vs_reference),
        cmocka_unit_test(test_rattle_physics),
        cmocka_unit_test(test_stop_need_vs_reference),
        cmocka_unit_test(test_stop_need_small_force),
        cmocka_unit_test(test_stop_need_cases),
        cmocka_unit_test(test_stop_need_extremes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
