/* test_hsac.c — one side's controller (hsac.c) against a double-precision model of
 * DESIGN.md §4 written here: skyhook, no-jerk skyhook (tanh), endstop Eq. 8.2, the
 * 5 s moving means, the 1 s peak counter, Tables 8.3/8.4, I = max(I_nj, I_es).
 * Bounds (the modules' own, carried through): current exact in off/on, within 0.5 mA in
 * sa, 1 mA in nj, 1.1 mA in hsac (nj's 1 mA plus the b_sky rounding at most 2000 mA *
 * 2e-5); b_sky within 1 N*s/m + 1e-5 of its value. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>
#include "hsac.h"

#define WINDOW 1000
#define PEAK_MEMORY 200

typedef struct {
    double d_m[WINDOW];
    int head;
    long step;
    double prev_abs_d_m;
    long edges[4096];
    int n_edges;
} ref_sched_t;

static double ref_interp(const double *x, const double *y, int n, double v)
{
    if (v <= x[0]) {
        return y[0];
    }
    if (v >= x[n - 1]) {
        return y[n - 1];
    }
    for (int i = 1; i < n; i++) {
        if (v < x[i]) {
            return y[i - 1] + (v - x[i - 1]) / (x[i] - x[i - 1]) * (y[i] - y[i - 1]);
        }
    }
    return y[n - 1];
}

static double ref_t83(double mean_mm)
{
    static const double x[] = { -13, -6.5, -1.3, 1.3, 6.5, 13 };
    static const double y[] = { 20, 5, 1, 1, 5, 20 };
    return ref_interp(x, y, 6, mean_mm);
}

static double ref_t84(double peaks)
{
    static const double x[] = { 0, 1, 2, 3, 10 };
    static const double y[] = { 1, 1.5, 2, 2.3, 3 };
    return ref_interp(x, y, 5, peaks);
}

/* Returns b_sky for step with displacement d_m, nominal in N*s/m. */
static double ref_sched_step(ref_sched_t *r, double d_m, double nominal)
{
    r->d_m[r->head] = d_m;
    r->head = (r->head + 1) % WINDOW;
    double pos = 0.0, neg = 0.0;
    for (int j = 0; j < WINDOW; j++) {
        pos += fmax(r->d_m[j], 0.0);
        neg += fmin(r->d_m[j], 0.0);
    }
    double m_mean = fmax(ref_t83(pos / WINDOW * 1e3), ref_t83(neg / WINDOW * 1e3));
    if (fabs(d_m) > 0.010 && r->prev_abs_d_m <= 0.010) {
        r->edges[r->n_edges++] = r->step;
    }
    r->prev_abs_d_m = fabs(d_m);
    int count = 0;
    for (int e = 0; e < r->n_edges; e++) {
        if (r->step - r->edges[e] < PEAK_MEMORY) {
            count++;
        }
    }
    r->step++;
    return nominal * m_mean * ref_t84(count);
}

static double ref_clip_a(double i_a)
{
    return fmin(fmax(i_a, 0.0), 2.0);
}

static double ref_sa_a(double bsky, double kf, double vabs, double vrel)
{
    return (vabs * vrel > 0.0) ? ref_clip_a(bsky * fabs(vabs) / kf) : 0.0;
}

static double ref_nj_a(double bsky, double vo, double kf, double vabs, double vrel)
{
    return (vabs * vrel > 0.0) ? ref_clip_a(bsky * fabs(vabs) * tanh(fabs(vrel) / vo) / kf) : 0.0;
}

static double ref_es_a(double d, double vrel)
{
    if (fabs(d) < 0.015 || d * vrel <= 0.0) {
        return 0.0;
    }
    return ref_clip_a(2.0 * (8750.0 * d * d - 2.0));
}

/* A road-like trajectory: two sines, a slow lean and bursts that reach the endstop
 * zone; velocities consistent with d and a cab velocity out of phase with it. */
static void trajectory(long k, double *d, double *vrel, double *vabs)
{
    double t = k / 200.0;
    double lean = 0.006 * sin(2 * M_PI * 0.05 * t);
    double burst = (fmod(t, 7.0) < 1.5) ? 0.012 : 0.004;
    double w1 = 2 * M_PI * 3.7, w2 = 2 * M_PI * 1.3;
    *d = lean + burst * sin(w1 * t) + 0.003 * sin(w2 * t);
    *vrel = burst * w1 * cos(w1 * t) + 0.003 * w2 * cos(w2 * t);
    *vabs = 0.5 * burst * w1 * cos(w1 * t - 1.0) + 0.02 * sin(2 * M_PI * 0.4 * t);
}

static void run_mode(cs_mode_t mode, uint32_t bsky, uint16_t vo)
{
    static hsac_side_t side;
    static ref_sched_t ref;
    cs_config_t cfg;
    cfg_defaults(&cfg);
    cfg.mode = mode;
    cfg.bsky_nspm = bsky;
    cfg.vo_mmps = vo;
    hsac_init(&side);
    memset(&ref, 0, sizeof ref);
    int endstop_steps = 0;
    for (long k = 0; k < 6000; k++) {
        double d, vrel, vabs;
        trajectory(k, &d, &vrel, &vabs);
        int32_t d_um = (int32_t)lround(d * 1e6);
        int32_t vrel_umps = (int32_t)lround(vrel * 1e6);
        int32_t vabs_umps = (int32_t)lround(vabs * 1e6);
        double dq = d_um * 1e-6, vq = vrel_umps * 1e-6, aq = vabs_umps * 1e-6;
        double bsky_sched = ref_sched_step(&ref, dq, bsky);
        double want_a, want_bsky = bsky, tol_ma = 1.1;
        switch (mode) {
        case CS_MODE_OFF: want_a = 0.0; tol_ma = 0.0; break;
        case CS_MODE_ON: want_a = cfg.on_current_ma / 1000.0; tol_ma = 0.0; break;
        case CS_MODE_SA: want_a = ref_sa_a(bsky, 1200.0, aq, vq); tol_ma = 0.5 + 1e-9; break;
        case CS_MODE_NJ: want_a = ref_nj_a(bsky, vo * 1e-3, 1200.0, aq, vq); tol_ma = 1.0; break;
        default:
            want_bsky = bsky_sched;
            want_a = fmax(ref_nj_a(bsky_sched, vo * 1e-3, 1200.0, aq, vq), ref_es_a(dq, vq));
            break;
        }
        hsac_out_t out;
        hsac_step(&side, &cfg, d_um, vrel_umps, vabs_umps, &out);
        if (fabs(out.current_ma - want_a * 1000.0) > tol_ma ||
            fabs(out.bsky_nspm - want_bsky) > 1.0 + want_bsky * 1e-5) {
            fail_msg("mode %d step %ld: got %u mA b_sky %u, want %.2f mA b_sky %.1f", mode, k,
                     out.current_ma, out.bsky_nspm, want_a * 1000.0, want_bsky);
        }
        if (mode == CS_MODE_HSAC) {
            double i_es = ref_es_a(dq, vq);
            double i_nj = ref_nj_a(bsky_sched, vo * 1e-3, 1200.0, aq, vq);
            /* the flag follows the level that set the current, away from ties */
            if (fabs(i_es - i_nj) > 0.003) {
                assert_int_equal(out.endstop_active, i_es > i_nj);
            }
            endstop_steps += out.endstop_active ? 1 : 0;
        } else {
            assert_false(out.endstop_active);
        }
    }
    if (mode == CS_MODE_HSAC) {
        assert_true(endstop_steps > 0);   /* the trajectory does reach Zone 2 */
    }
}

static void test_off(void **s) { (void)s; run_mode(CS_MODE_OFF, 50000U, 100U); }
static void test_on(void **s) { (void)s; run_mode(CS_MODE_ON, 50000U, 100U); }
static void test_sa(void **s) { (void)s; run_mode(CS_MODE_SA, 50000U, 100U); }
static void test_sa_90k(void **s) { (void)s; run_mode(CS_MODE_SA, 90000U, 100U); }
static void test_nj_vo10(void **s) { (void)s; run_mode(CS_MODE_NJ, 50000U, 10U); }
static void test_nj_vo100(void **s) { (void)s; run_mode(CS_MODE_NJ, 50000U, 100U); }
static void test_nj_vo1000(void **s) { (void)s; run_mode(CS_MODE_NJ, 90000U, 1000U); }
static void test_hsac(void **s) { (void)s; run_mode(CS_MODE_HSAC, 50000U, 100U); }
static void test_hsac_low_gain(void **s) { (void)s; run_mode(CS_MODE_HSAC, 5000U, 100U); }

/* Entering Zone 2 never drops the current: max() over the two levels. */
static void test_entering_zone2_never_drops_current(void **state)
{
    (void)state;
    static hsac_side_t side;
    cs_config_t cfg;
    cfg_defaults(&cfg);
    hsac_init(&side);
    hsac_out_t before, after;
    /* moving toward the stop at +0.3 m/s with the cab moving up: nj is active */
    hsac_step(&side, &cfg, 14998, 300000, 20000, &before);
    hsac_step(&side, &cfg, 15000, 300000, 20000, &after);
    assert_true(before.current_ma > 0);
    assert_true(after.current_ma >= before.current_ma);
    /* At 17 mm Eq. 8.2 gives 2 * (8750 * 0.017^2 - 2) = 1.0575 A: with a slow cab the
     * endstop level sets the current, with a fast one no-jerk does, and the other level
     * never pulls it down. */
    hsac_out_t slow, fast;
    hsac_step(&side, &cfg, 17000, 300000, 10000, &slow);   /* nj: 50000*0.01/1200 ~ 0.4 A */
    hsac_step(&side, &cfg, 17000, 300000, 60000, &fast);   /* nj: ~2 A (saturated) */
    assert_true(slow.endstop_active);
    assert_true(fabs(slow.current_ma - 1057.5) <= 1.0);
    assert_false(fast.endstop_active);
    assert_true(fast.current_ma >= 1058);
}

static void test_null_and_bad_mode(void **state)
{
    (void)state;
    static hsac_side_t side;
    cs_config_t cfg;
    hsac_out_t out = { 0 };
    cfg_defaults(&cfg);
    hsac_init(&side);
    hsac_step(NULL, &cfg, 0, 0, 0, &out);
    hsac_step(&side, NULL, 0, 0, 0, &out);
    hsac_step(&side, &cfg, 0, 0, 0, NULL);
    cfg.mode = (cs_mode_t)9;
    out.current_ma = 77U;
    hsac_step(&side, &cfg, 16000, 100000, 100000, &out);
    assert_int_equal(out.current_ma, 0);
    hsac_init(NULL);
    hsac_reset(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_off),
        cmocka_unit_test(test_on),
        cmocka_unit_test(test_sa),
        cmocka_unit_test(test_sa_90k),
        cmocka_unit_test(test_nj_vo10),
        cmocka_unit_test(test_nj_vo100),
        cmocka_unit_test(test_nj_vo1000),
        cmocka_unit_test(test_hsac),
        cmocka_unit_test(test_hsac_low_gain),
        cmocka_unit_test(test_entering_zone2_never_drops_current),
        cmocka_unit_test(test_null_and_bad_mode),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
