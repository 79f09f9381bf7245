/* SPDX-License-Identifier: Apache-2.0 */
/* test_freq_gain.c — freq_gain.c against a double-precision model of its definition
 * (exponential means of v^2 and a^2, f = clip(sqrt(<a^2>/<v^2>) / (2 pi 3.5 Hz), 0.2,
 * 1)), and its purpose: on a sine of frequency f0 (v and its derivative a) the factor
 * settles at f0 / 3.5 Hz, clipped. Bound vs the double model: 7e-4 relative + 1 Q16 LSB
 * (freq_gain.h) plus 2 LSB for the model's unrounded means. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include "freq_gain.h"

#define PI 3.14159265358979323846
#define FS 200.0

typedef struct { double ms_v, ms_a; } ref_fg_t;

static double w_ref(void) { return 2.0 * PI * (double)FREQ_GAIN_REF_MHZ * 1e-3; }

static double ref_step(ref_fg_t *r, double v, double a)
{
    const double alpha = ldexp(1.0, -(int)FREQ_GAIN_TAU_SHIFT);
    double f = 1.0;
    r->ms_v += alpha * (v * v - r->ms_v);
    r->ms_a += alpha * (a * a - r->ms_a);
    if (r->ms_v > 0.0) {
        f = fmin(fmax(sqrt(r->ms_a / r->ms_v) / w_ref(), 0.2), 1.0);
    }
    return f;
}

static void test_constants_are_the_formula(void **state)
{
    (void)state;
    assert_int_equal(FREQ_GAIN_W2_Q8, (uint32_t)llround(w_ref() * w_ref() * 256.0));
    assert_int_equal(FREQ_GAIN_F_MIN_Q16, (int32_t)llround(0.2 * 65536.0));
}

static void test_vs_double_model(void **state)
{
    (void)state;
    freq_gain_t fg;
    ref_fg_t ref = { 0.0, 0.0 };
    double worst = 0.0;
    int in_between = 0;
    uint64_t lcg = 0x0123456789ABCDEFULL;
    freq_gain_init(&fg);
    for (int k = 0; k < 40000; k++) {
        const double t = (double)k / FS;
        /* A cab on the road: 1.3 Hz and 4 Hz parts whose mix drifts over 200 s, noise. */
        const double mix = 0.5 + 0.5 * sin(2.0 * PI * t / 200.0);
        double v, a;
        int32_t vq, aq, f;
        double fr;
        lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
        v = 1.5e5 * (1.0 - mix) * sin(2.0 * PI * 1.3 * t) + 6.0e4 * mix * sin(2.0 * PI * 4.0 * t)
            + ((double)(lcg >> 40) / 16777216.0 - 0.5) * 2.0e3;
        a = 1.5e5 * (1.0 - mix) * 2.0 * PI * 1.3 * cos(2.0 * PI * 1.3 * t)
            + 6.0e4 * mix * 2.0 * PI * 4.0 * cos(2.0 * PI * 4.0 * t)
            + ((double)((lcg >> 16) & 0xFFFFFFU) / 16777216.0 - 0.5) * 4.0e4;
        vq = (int32_t)llround(v);
        aq = (int32_t)llround(a);
        f = freq_gain_step(&fg, vq, aq);
        fr = ref_step(&ref, (double)vq, (double)aq);
        if (k > 2000) {
            const double err = fabs((double)f - fr * 65536.0);
            worst = fmax(worst, err);
            assert_true(err <= 7e-4 * fr * 65536.0 + 3.0);
            if ((fr > 0.25) && (fr < 0.95)) {
                in_between++;
            }
        }
    }
    print_message("  worst |f - model| = %.2f Q16 LSB, %d steps off the clips\n", worst, in_between);
    assert_true(in_between > 20000);   /* the division path was exercised */
}

static double settle_on_sine(double f0_hz)
{
    freq_gain_t fg;
    int32_t f = 0;
    freq_gain_init(&fg);
    const double w = 2.0 * PI * f0_hz;
    for (int k = 0; k < 20000; k++) {   /* 100 s: 20 time constants */
        const double t = (double)k / FS;
        f = freq_gain_step(&fg, (int32_t)llround(2.0e5 * sin(w * t)),
                           (int32_t)llround(2.0e5 * w * cos(w * t)));
    }
    return (double)f / 65536.0;
}

static void test_reads_the_frequency_of_a_sine(void **state)
{
    (void)state;
    const double f0[] = { 0.5, 1.0, 1.5, 2.5, 3.5, 7.0 };
    for (unsigned i = 0; i < sizeof f0 / sizeof f0[0]; i++) {
        const double want = fmin(fmax(f0[i] / 3.5, 0.2), 1.0);
        const double got = settle_on_sine(f0[i]);
        print_message("  %.1f Hz: f = %.4f (want %.4f)\n", f0[i], got, want);
        /* The 5 s mean of a sine's square still ripples at 2 f0 by about 1/(2 f0 tau). */
        assert_true(fabs(got - want) <= 0.01 * want / f0[i] + 2e-3);
    }
}

static void test_rest_extremes_and_null(void **state)
{
    (void)state;
    freq_gain_t fg;
    freq_gain_init(&fg);
    assert_int_equal(freq_gain_step(&fg, 0, 0), FREQ_GAIN_ONE_Q16);   /* no motion: full gain */
    for (int k = 0; k < 5000; k++) {
        const int32_t x = ((k & 1) != 0) ? INT32_MIN : INT32_MAX;
        const int32_t f = freq_gain_step(&fg, x, ((k & 2) != 0) ? x : 0);
        assert_true((f >= FREQ_GAIN_F_MIN_Q16) && (f <= FREQ_GAIN_ONE_Q16));
    }
    for (int k = 0; k < 5000; k++) {   /* a constant velocity: no acceleration */
        (void)freq_gain_step(&fg, 3000000, 0);
    }
    assert_int_equal(freq_gain_step(&fg, 3000000, 0), FREQ_GAIN_F_MIN_Q16);
    assert_int_equal(freq_gain_step(NULL, 1000, 1000), FREQ_GAIN_ONE_Q16);
    /* A corrupted state is clipped, never overflows: f stays in range. */
    fg.ms_v = INT64_MIN;
    fg.ms_a = INT64_MAX;
    {
        const int32_t f = freq_gain_step(&fg, INT32_MAX, INT32_MIN);
        assert_true((f >= FREQ_GAIN_F_MIN_Q16) && (f <= FREQ_GAIN_ONE_Q16));
        assert_true((fg.ms_v >= 0) && (fg.ms_v <= FREQ_GAIN_MS_V_MAX));
        assert_true((fg.ms_a >= 0) && (fg.ms_a <= FREQ_GAIN_MS_A_MAX));
    }
    freq_gain_init(NULL);
}

/* Evidence: <v^2> of at least (5 mm/s)^2 = 25e6 um^2/s^2, the boundary included; none
 * right after init or for NULL. One step of v adds v^2 / 1024 (rounded) to the mean. */
static void test_evidence(void **state)
{
    (void)state;
    freq_gain_t s;
    freq_gain_init(&s);
    assert_false(freq_gain_evident(&s));
    assert_false(freq_gain_evident(NULL));
    s.ms_v = 24999999;
    assert_false(freq_gain_evident(&s));
    s.ms_v = 25000000;
    assert_true(freq_gain_evident(&s));
    freq_gain_init(&s);
    (void)freq_gain_step(&s, 160000, 0);     /* 160 mm/s: 2.56e10 / 1024 = 25e6 */
    assert_true(freq_gain_evident(&s));
    freq_gain_init(&s);
    (void)freq_gain_step(&s, 159990, 0);     /* just below */
    assert_false(freq_gain_evident(&s));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_constants_are_the_formula),
        cmocka_unit_test(test_vs_double_model),
        cmocka_unit_test(test_reads_the_frequency_of_a_sine),
        cmocka_unit_test(test_rest_extremes_and_null),
        cmocka_unit_test(test_evidence),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
