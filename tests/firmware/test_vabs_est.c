/* SPDX-License-Identifier: Apache-2.0 */
/* test_vabs_est.c — vabs_est.c against a double-precision model of the same cascade
 * (two exact-ZOH leaky integrators 1/(s + w_c) and the zero (w_a - w_c)), and its
 * purpose against the continuous-time transfer function: behind an AC coupling
 * s/(s + w_a) (simulated here by its own bilinear discretisation), the estimate of a
 * sinusoidal cab velocity has the gain and phase of s^2/(s + w_c)^2 (vabs_est.h).
 * Error bound vs the double model: 5 um/s sample by sample (vabs_est.h). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include "vabs_est.h"
#include "cs_sensor_cal.h"

#define PI 3.14159265358979323846
#define FS 1000.0
#define TOL_UMPS 5.0

static double wc(void) { return 2.0 * PI * (double)LEAKY_INT_FC_MHZ * 1e-3; }
static double wa(void) { return 2.0 * PI * (double)CS_CAL_ACC_HIGHPASS_MHZ * 1e-3; }

typedef struct { double p, g, k, y1, y2; } ref_est_t;

static void ref_init(ref_est_t *r)
{
    r->p = exp(-wc() / FS);
    r->g = (1.0 - r->p) / wc();
    r->k = wa() - wc();
    r->y1 = 0.0;
    r->y2 = 0.0;
}

static double ref_process(ref_est_t *r, double a)
{
    r->y1 = r->p * r->y1 + r->g * a;
    r->y2 = r->p * r->y2 + r->g * r->y1;
    return r->y1 + r->k * r->y2;
}

static void test_zero_constant_is_the_formula(void **state)
{
    (void)state;
    assert_true(VABS_EST_K_Q24 == llround(ldexp(wa() - wc(), (int)VABS_EST_K_FRAC_BITS)));
}

static void test_vs_double_model(void **state)
{
    (void)state;
    vabs_est_t est;
    ref_est_t ref;
    double worst = 0.0;
    double peak = 0.0;
    uint64_t lcg = 0x9E3779B97F4A7C15ULL;
    vabs_est_init(&est);
    ref_init(&ref);
    for (int n = 0; n < 60000; n++) {
        const double t = (double)n / FS;
        int32_t a;
        double r;
        lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
        /* 1 g at 0.7 Hz, 0.3 g at 6 Hz, a 0.2 g step at 20 s, noise of +-0.05 g. */
        a = (int32_t)llround(9.8e6 * sin(2.0 * PI * 0.7 * t) + 2.9e6 * sin(2.0 * PI * 6.0 * t)
                             + ((t > 20.0) ? 2.0e6 : 0.0)
                             + ((double)(lcg >> 40) / 16777216.0 - 0.5) * 1.0e6);
        r = ref_process(&ref, (double)a);
        worst = fmax(worst, fabs((double)vabs_est_process(&est, a) - r));
        peak = fmax(peak, fabs(r));
    }
    print_message("  worst |fixed - double| = %.2f um/s (peak %.0f um/s)\n", worst, peak);
    assert_true(worst <= TOL_UMPS);
    assert_true(peak > 2.0e6);   /* the path was exercised at full scale */
}

/* A cab velocity v = V sin(w t) measured through the AC coupling: after the transient
 * the estimate is |H| V sin(w t + phase(H)), H = (jw)^2 / (jw + w_c)^2. */
static void check_sine(double f_hz)
{
    const double w = 2.0 * PI * f_hz;
    const double v_amp = 0.1e6;                     /* 0.1 m/s, in um/s */
    const double kb = 2.0 * FS;                     /* bilinear s -> kb (1 - z^-1)/(1 + z^-1) */
    const double hp_b = kb / (kb + wa());
    const double hp_a = (wa() - kb) / (kb + wa());
    double hp_x1 = 0.0, hp_y1 = 0.0;
    double sum_ss = 0.0, sum_sc = 0.0, n_fit = 0.0;
    double complex_re, complex_im, gain, phase, want_gain, want_phase;
    vabs_est_t est;
    vabs_est_init(&est);
    for (int n = 0; n < 40000; n++) {
        const double t = (double)n / FS;
        const double a = v_amp * w * cos(w * t);    /* true acceleration, um/s^2 */
        const double am = hp_b * (a - hp_x1) - hp_a * hp_y1;
        int32_t v;
        hp_x1 = a;
        hp_y1 = am;
        v = vabs_est_process(&est, (int32_t)llround(am));
        if (t >= 20.0) {                            /* 25 time constants of 1/w_c */
            /* Fit v = c1 sin(w t') + c2 cos(w t') at the sample's end, t' = t + 1 ms. */
            const double tp = t + 1.0 / FS;
            sum_ss += (double)v * sin(w * tp);
            sum_sc += (double)v * cos(w * tp);
            n_fit += 1.0;
        }
    }
    complex_re = 2.0 * sum_ss / n_fit;              /* in-phase with the true velocity */
    complex_im = 2.0 * sum_sc / n_fit;
    gain = sqrt(complex_re * complex_re + complex_im * complex_im) / v_amp;
    phase = atan2(complex_im, complex_re);
    want_gain = 1.0 / (1.0 + (wc() / w) * (wc() / w));
    want_phase = 2.0 * atan(wc() / w);
    print_message("  %.1f Hz: gain %.4f (want %.4f), lead %.2f deg (want %.2f)\n", f_hz, gain,
                  want_gain, phase * 180.0 / PI, want_phase * 180.0 / PI);
    /* The discretisations (ZOH integrators, bilinear high-pass, 1 ms) shift the phase by
     * about w T / 2 and the gain by less than 0.5 %. */
    assert_true(fabs(gain - want_gain) <= 0.005);
    assert_true(fabs(phase - want_phase) <= 0.5 * w / FS + 0.2 * PI / 180.0);
}

static uint64_t lcg_state = 0x9E3779B97F4A7C15ULL;
static int64_t lcg_range(int64_t lo, int64_t hi)
{
    lcg_state = lcg_state * 6364136223846793005ULL + 1442695040888963407ULL;
    const uint64_t span = (uint64_t)(hi - lo) + 1U;
    return lo + (int64_t)((lcg_state >> 11) % span);
}

/* One step from states li1, li2 and input a: the output is y1 + round_half_up(y2 K /
 * 2^24), y1 and y2 the two integrators' outputs (run here on copies of the states), the
 * rounding done exactly on 128 bits. Returns 1 when y2 K / 2^24 is an exact tie. */
static int check_zero_term(int64_t li1_q14, int64_t li2_q14, int32_t a)
{
    vabs_est_t est;
    leaky_int_t c1 = { li1_q14 };
    leaky_int_t c2 = { li2_q14 };
    const int32_t y1 = leaky_int_process(&c1, a);
    const int32_t y2 = leaky_int_process(&c2, y1);
    const __int128 p = (__int128)y2 * VABS_EST_K_Q24 + ((__int128)1 << 23);
    const __int128 d = (__int128)1 << 24;
    const __int128 q = (p / d) - (((p % d) != 0 && p < 0) ? 1 : 0);   /* floor */
    est.li1.v_q14 = li1_q14;
    est.li2.v_q14 = li2_q14;
    const int32_t v = vabs_est_process(&est, a);
    assert_true((__int128)v == (__int128)y1 + q);
    assert_true(fabs((double)v) < pow(2.0, 25.6));   /* the header's bound, any state */
    return ((((__int128)y2 * VABS_EST_K_Q24) % d + d) % d) == (d / 2);
}

/* The zero term (w_a - w_c) y2 is rounded half up to 1 um/s (vabs_est.h), ties included:
 * y2 K / 2^24 is a tie exactly when y2 = +-2^23 (K odd), reached here by holding both
 * integrators at the level whose second output is 2^23 um. */
static void test_zero_term_rounds_half_up(void **state)
{
    (void)state;
    const int64_t lim = (int64_t)1 << 38;
    int ties = 0;
    assert_true((VABS_EST_K_Q24 % 2) == 1);
    for (int k = 0; k < 200000; k++) {
        (void)check_zero_term(lcg_range(-lim, lim - 1), lcg_range(-lim, lim - 1),
                              (int32_t)lcg_range(INT32_MIN, INT32_MAX));
    }
    for (int sgn = -1; sgn <= 1; sgn += 2) {
        /* y1 = 2^23 / (w_c 0.7958 s) um/s in li1, fed by a = y1 w_c: y2 stays at 2^23. */
        const double y1 = 8388608.0 * wc();
        const int64_t li1 = (int64_t)llround(sgn * y1 * 16384.0);
        const int64_t li2 = (int64_t)sgn * ((int64_t)8388608 * 16384);
        const int32_t a = (int32_t)llround(sgn * y1 * wc());
        for (int64_t d = -64; d <= 64; d++) {
            ties += check_zero_term(li1, li2 + d, a);
        }
    }
    print_message("  %d exact ties of the zero term\n", ties);
    assert_true(ties > 100);
}

static void test_undoes_the_ac_coupling(void **state)
{
    (void)state;
    check_sine(0.5);
    check_sine(1.5);
    check_sine(3.5);
}

static void test_reset_and_null(void **state)
{
    (void)state;
    vabs_est_t est;
    vabs_est_init(&est);
    for (int n = 0; n < 1000; n++) {
        (void)vabs_est_process(&est, 1000000);
    }
    assert_true(vabs_est_process(&est, 0) != 0);
    vabs_est_reset(&est);
    assert_int_equal(vabs_est_process(&est, 0), 0);
    assert_int_equal(vabs_est_process(NULL, 1000000), 0);
    vabs_est_init(NULL);
    vabs_est_reset(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_zero_constant_is_the_formula),
        cmocka_unit_test(test_vs_double_model),
        cmocka_unit_test(test_undoes_the_ac_coupling),
        cmocka_unit_test(test_zero_term_rounds_half_up),
        cmocka_unit_test(test_reset_and_null),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
