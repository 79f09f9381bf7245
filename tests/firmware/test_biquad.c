/* SPDX-License-Identifier: Apache-2.0 */
/* test_biquad.c — biquad.c with each generated Butterworth coefficient set (15 Hz and
 * 40 Hz; every test runs once per set, the group named by the set) against
 *   - the analytic Butterworth magnitude |H(f)| = 1 / sqrt(1 + (tan(pi f/fs) / tan(pi fc/fs))^4),
 *   - a double-precision Direct Form I biquad with the exact (unquantised) design
 *     coefficients computed here from fc and fs (bilinear transform, prewarped),
 * fed with the same integer input. Error bound, sample by sample, derived here from the
 * formats of biquad.h: 0.5 LSB output rounding + 2^-4 * sum |h_E| (state requantisation
 * with second-order error feedback, h_E the impulse response of (1 - z^-1)^2 / A(z)) +
 * max|x| * sum |h_Q - h| (the Q32 coefficients against the exact ones), computed in
 * double from the design; about 0.77 LSB (15 Hz) and 0.67 LSB (40 Hz) at full scale,
 * i.e. within 1 LSB, tighter than the 2 LSB of docs/design.md §3. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include "biquad.h"
#include "biquad_coeffs.h"

/* C99 has no M_PI. */
#define PI 3.14159265358979323846

/* The coefficient set under test: the group's state. */
typedef struct {
    double fc_hz;
    double stated_bound_lsb;   /* biquad.h's figure for |x| <= 2^24 */
    void (*load)(biquad_coeffs_t *c);
} filter_t;
static const filter_t lp15 = { (double)BIQUAD_LP15_FC_HZ, 0.77, biquad_coeffs_lp15 };
static const filter_t lp40 = { (double)BIQUAD_LP40_FC_HZ, 0.67, biquad_coeffs_lp40 };
static const filter_t *g_filter = &lp15;

#define FC (g_filter->fc_hz)
#define FS ((double)BIQUAD_LP15_FS_HZ)
/* Format of biquad.h: coefficients Q32, state Q4. */
#define COEF_SCALE 4294967296.0
#define STATE_LSB  (1.0 / 16.0)
/* Largest engineering value the sensor chain feeds: 10 V * 980665 (um/s^2)/V. */
#define CHAIN_MAX 9806650

/* ---- double-precision reference ------------------------------------------------ */
typedef struct { double b0, b1, b2, a1, a2; } ref_coef_t;
typedef struct { ref_coef_t c; double x1, x2, y1, y2; } ref_bq_t;

static ref_coef_t ref_design(void)
{
    const double k = tan(PI * FC / FS);
    const double q = 1.0 / sqrt(2.0);
    const double n = 1.0 / (1.0 + k / q + k * k);
    ref_coef_t c;
    c.b0 = k * k * n;
    c.b1 = 2.0 * c.b0;
    c.b2 = c.b0;
    c.a1 = 2.0 * (k * k - 1.0) * n;
    c.a2 = (1.0 - k / q + k * k) * n;
    return c;
}

static void ref_init_with(ref_bq_t *r, ref_coef_t c)
{
    r->c = c;
    r->x1 = r->x2 = r->y1 = r->y2 = 0.0;
}

static void ref_init(ref_bq_t *r)
{
    ref_init_with(r, ref_design());
}

static double ref_process(ref_bq_t *r, double x)
{
    double y = r->c.b0 * x + r->c.b1 * r->x1 + r->c.b2 * r->x2 - r->c.a1 * r->y1 - r->c.a2 * r->y2;
    r->x2 = r->x1;
    r->x1 = x;
    r->y2 = r->y1;
    r->y1 = y;
    return y;
}

static double butter_mag(double f)
{
    double ratio = tan(PI * f / FS) / tan(PI * FC / FS);
    return 1.0 / sqrt(1.0 + pow(ratio, 4.0));
}

static void fx_init(biquad_t *f)
{
    biquad_coeffs_t c;
    g_filter->load(&c);
    biquad_init(f, &c);
}

/* Deterministic pseudo-random inputs. */
static uint64_t lcg_state = 0x9E3779B97F4A7C15ULL;
static uint64_t lcg_next(void)
{
    lcg_state = lcg_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return lcg_state;
}
static int32_t lcg_range(int32_t lo, int32_t hi)
{
    uint64_t span = (uint64_t)((int64_t)hi - (int64_t)lo) + 1U;
    return (int32_t)((int64_t)lo + (int64_t)((lcg_next() >> 11) % span));
}

/* ---- coefficients ----------------------------------------------------------------- */
static double round_half_away(double x)
{
    return (x < 0.0) ? -floor(-x + 0.5) : floor(x + 0.5);
}

/* The design quantised by the rule of biquad_coeffs.h, computed here: each value rounded
 * to Q32, b1 from the DC-gain identity. As a double-precision coefficient set. */
static ref_coef_t ref_quantised(void)
{
    ref_coef_t c = ref_design();
    double b0 = round_half_away(c.b0 * COEF_SCALE);
    double d1 = round_half_away((c.a1 + 2.0) * COEF_SCALE);
    double d2 = round_half_away((c.a2 - 1.0) * COEF_SCALE);
    ref_coef_t q;
    q.b0 = b0 / COEF_SCALE;
    q.b1 = (d1 + d2 - 2.0 * b0) / COEF_SCALE;
    q.b2 = q.b0;
    q.a1 = d1 / COEF_SCALE - 2.0;
    q.a2 = d2 / COEF_SCALE + 1.0;
    return q;
}

static void test_coeffs_are_the_design(void **state)
{
    (void)state;
    ref_coef_t c = ref_design();
    biquad_coeffs_t q;
    g_filter->load(&q);
    /* Each coefficient is the design value rounded to Q32 ... */
    assert_int_equal(q.b0, (int32_t)round_half_away(c.b0 * COEF_SCALE));
    assert_int_equal(q.b2, (int32_t)round_half_away(c.b2 * COEF_SCALE));
    assert_int_equal(q.d1, (int32_t)round_half_away((c.a1 + 2.0) * COEF_SCALE));
    assert_int_equal(q.d2, (int32_t)round_half_away((c.a2 - 1.0) * COEF_SCALE));
    /* ... except b1, adjusted (by at most 2 LSB) so that the DC gain is exactly 1:
     * sum(b) = 1 + a1 + a2 = d1 + d2. */
    assert_true(fabs((double)q.b1 - c.b1 * COEF_SCALE) <= 2.0);
    assert_int_equal((int64_t)q.b0 + q.b1 + q.b2, (int64_t)q.d1 + q.d2);
    /* The design itself: Butterworth poles, Q = 1/sqrt(2), unity DC gain. */
    assert_true(fabs((c.b0 + c.b1 + c.b2) / (1.0 + c.a1 + c.a2) - 1.0) < 1e-12);
}

/* ---- the error bound, from the format ---------------------------------------------- */
#define IMPULSE_LEN 6000   /* the slowest poles (r = 0.935 at 15 Hz) decay by e^-400 */

/* sum |h_E| and sum |h_Q - h| (see the file comment), by running the impulse through the
 * double-precision filters. */
static void ref_error_sums(double *sum_noise, double *sum_coef)
{
    ref_coef_t q = ref_quantised();
    ref_coef_t noise = q;
    ref_bq_t e;
    ref_bq_t hq;
    ref_bq_t h;
    double sn = 0.0;
    double sc = 0.0;
    noise.b0 = 1.0;
    noise.b1 = -2.0;
    noise.b2 = 1.0;
    ref_init_with(&e, noise);
    ref_init_with(&hq, q);
    ref_init(&h);
    for (int n = 0; n < IMPULSE_LEN; n++) {
        double u = (n == 0) ? 1.0 : 0.0;
        sn += fabs(ref_process(&e, u));
        sc += fabs(ref_process(&hq, u) - ref_process(&h, u));
    }
    *sum_noise = sn;
    *sum_coef = sc;
}

/* The bound for inputs up to max_abs_x; the 1e-9 covers the reference's own rounding. */
static double error_bound(double max_abs_x)
{
    double sn;
    double sc;
    ref_error_sums(&sn, &sc);
    return 0.5 + STATE_LSB * sn + max_abs_x * sc + 1e-9;
}

static void test_error_bound_is_the_stated_one(void **state)
{
    (void)state;
    double sn;
    double sc;
    double full = error_bound(16777216.0);
    ref_error_sums(&sn, &sc);
    print_message("  sum |h_E| = %.3f, sum |h_Q - h| = %.3g: bound %.3f LSB at |x| <= 2^24\n",
                  sn, sc, full);
    assert_true(full <= g_filter->stated_bound_lsb);
    assert_true(full < 1.0);
}

/* ---- frequency response against the analytic magnitude ------------------------------ */
/* Steady-state amplitude of the response to A sin(2 pi f n / fs): settle, then project
 * on sin and cos over a whole number of periods. */
static double measured_gain(double f, double amp)
{
    biquad_t bq;
    fx_init(&bq);
    const int settle = 2000;             /* >= 130 time constants of the poles (r = 0.935 at 15 Hz) */
    const int periods = (f < 1.0) ? 1 : (int)f;
    const int n_meas = (int)lround((double)periods * FS / f);
    double s = 0.0, c = 0.0;
    for (int n = 0; n < settle + n_meas; n++) {
        double ph = 2.0 * PI * f * (double)n / FS;
        int32_t x = (int32_t)lround(amp * sin(ph));
        int32_t y = biquad_process(&bq, x);
        if (n >= settle) {
            s += (double)y * sin(ph);
            c += (double)y * cos(ph);
        }
    }
    return 2.0 * sqrt(s * s + c * c) / ((double)n_meas * amp);
}

static void test_magnitude_vs_analytic(void **state)
{
    (void)state;
    static const double freqs[] = { 0.5, 2.0, 5.0, 10.0, 12.5, 15.0, 20.0, 25.0, 40.0, 50.0,
                                    100.0, 125.0, 200.0, 250.0 };
    const double amp = 4.0e6;
    for (size_t i = 0; i < sizeof freqs / sizeof freqs[0]; i++) {
        double g = measured_gain(freqs[i], amp);
        double h = butter_mag(freqs[i]);
        /* Per-sample error <= 1 LSB of output + 0.5 LSB input rounding: the projected
         * amplitude is within 2 LSB, i.e. 2/amp relative. */
        print_message("  f = %6.1f Hz: |H| fixed %.9f analytic %.9f (%+.4f dB)\n",
                      freqs[i], g, h, 20.0 * log10(g));
        assert_true(fabs(g - h) <= 2.0 / amp);
    }
    /* -3 dB at fc: 20 log10(1/sqrt(2)) = -3.0103 dB. */
    assert_true(fabs(20.0 * log10(measured_gain(FC, amp)) + 3.0103) < 1e-3);
}

static void test_dc_gain_exactly_one(void **state)
{
    (void)state;
    static const int32_t levels[] = { 1, -1, 7, 1000, -1000, 49998, -50000, 999969,
                                      CHAIN_MAX, -CHAIN_MAX, BIQUAD_IN_MAX - 1000000 };
    for (size_t i = 0; i < sizeof levels / sizeof levels[0]; i++) {
        biquad_t bq;
        int32_t y = 0;
        fx_init(&bq);
        for (int n = 0; n < 3000; n++) {
            y = biquad_process(&bq, levels[i]);
        }
        assert_int_equal(y, levels[i]);
    }
}

/* ---- sample by sample against the double reference --------------------------------- */
typedef int32_t (*gen_fn)(int n);

static int32_t gen_step(int n) { (void)n; return CHAIN_MAX; }
static int32_t gen_negstep(int n) { return (n < 1500) ? -CHAIN_MAX : CHAIN_MAX; }
static int32_t gen_alt(int n) { return (n % 2) ? CHAIN_MAX : -CHAIN_MAX; }
static int32_t gen_square33(int n) { return ((n / 33) % 2) ? CHAIN_MAX : -CHAIN_MAX; }
static int32_t gen_sin15(int n) { return (int32_t)lround(CHAIN_MAX * sin(2.0 * PI * 15.0 * n / FS + 0.3)); }
static int32_t gen_sin3(int n) { return (int32_t)lround(CHAIN_MAX * sin(2.0 * PI * 3.0 * n / FS)); }
static int32_t gen_chirp(int n)
{
    double t = n / FS;   /* 0.5 Hz -> 100 Hz over 4 s */
    return (int32_t)lround(CHAIN_MAX * sin(2.0 * PI * (0.5 * t + 12.4375 * t * t)));
}
static int32_t gen_random(int n) { (void)n; return lcg_range(-CHAIN_MAX, CHAIN_MAX); }
static int32_t gen_small(int n) { (void)n; return lcg_range(-3, 3); }
static int32_t gen_full_range(int n) { (void)n; return lcg_range(-BIQUAD_IN_MAX / 2, BIQUAD_IN_MAX / 2); }
/* Near the top of the state: the 4.3 % overshoot of a step from 0 to 0.952 * 2^24 peaks
 * at 0.993 * 2^24, inside the state range, so no saturation. */
static int32_t gen_big_step(int n) { return (n < 100) ? 0 : 15978300; }

/* Largest |fixed - double| over the sequence, and the largest |x| in it. */
static double max_err(gen_fn g, int len, double *max_abs_x)
{
    biquad_t bq;
    ref_bq_t ref;
    double worst = 0.0;
    double xmax = 0.0;
    fx_init(&bq);
    ref_init(&ref);
    for (int n = 0; n < len; n++) {
        int32_t x = g(n);
        double e = fabs((double)biquad_process(&bq, x) - ref_process(&ref, (double)x));
        worst = (e > worst) ? e : worst;
        xmax = (fabs((double)x) > xmax) ? fabs((double)x) : xmax;
    }
    *max_abs_x = xmax;
    return worst;
}

static void test_vs_double_reference(void **state)
{
    (void)state;
    struct { const char *name; gen_fn g; int len; } cases[] = {
        { "full-scale step", gen_step, 3000 },
        { "step -FS to +FS", gen_negstep, 3000 },
        { "alternating +-FS", gen_alt, 3000 },
        { "square 15 Hz +-FS", gen_square33, 10000 },
        { "sine 15 Hz FS", gen_sin15, 4000 },
        { "sine 3 Hz FS", gen_sin3, 4000 },
        { "chirp 0.5-100 Hz FS", gen_chirp, 4000 },
        { "uniform random FS", gen_random, 50000 },
        { "random +-3 LSB", gen_small, 20000 },
        { "random +-2^23", gen_full_range, 50000 },
        { "step 0 to 0.952 * 2^24", gen_big_step, 3000 },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        double xmax;
        double e = max_err(cases[i].g, cases[i].len, &xmax);
        double bound = error_bound(xmax);
        print_message("  %-22s max |fixed - double| = %.3f LSB (bound %.3f)\n", cases[i].name,
                      e, bound);
        assert_true(e <= bound);
    }
}

/* ---- extremes: saturate, never wrap ------------------------------------------------ */
static int32_t sat_in(int32_t x)
{
    return (x > BIQUAD_IN_MAX) ? BIQUAD_IN_MAX : ((x < BIQUAD_IN_MIN) ? BIQUAD_IN_MIN : x);
}

static void test_extreme_inputs(void **state)
{
    (void)state;
    biquad_t bq;
    int32_t y = 0;
    fx_init(&bq);
    /* INT32_MAX step: input saturates to BIQUAD_IN_MAX; the 4 % overshoot saturates the
     * state at just under 2^24; the output never leaves [0, 2^24] and settles at the
     * saturated input. */
    for (int n = 0; n < 3000; n++) {
        y = biquad_process(&bq, INT32_MAX);
        assert_true((y >= 0) && (y <= (1 << 24)));
    }
    assert_int_equal(y, BIQUAD_IN_MAX);
    /* Then INT32_MIN: the full 2^25 swing, to BIQUAD_IN_MIN. */
    for (int n = 0; n < 3000; n++) {
        y = biquad_process(&bq, INT32_MIN);
        assert_true((y >= -(1 << 24)) && (y <= (1 << 24)));
    }
    assert_int_equal(y, BIQUAD_IN_MIN);
    /* Alternating rails at the Nyquist rate: no saturation inside, so the output is the
     * linear response to the saturated inputs (within the bound), decaying to 0
     * (|H(fs/2)| = 0). */
    {
        ref_bq_t ref;
        const double bound = error_bound(16777216.0);
        ref_init(&ref);
        biquad_reset(&bq);
        for (int n = 0; n < 3000; n++) {
            int32_t x = (n % 2) ? INT32_MAX : INT32_MIN;
            double r = ref_process(&ref, (double)sat_in(x));
            y = biquad_process(&bq, x);
            assert_true(fabs((double)y - r) <= bound);
        }
        assert_true(abs(y) <= 1);
    }
    /* Inputs beyond the saturation give exactly the response to the saturated input. */
    {
        biquad_t a, b;
        fx_init(&a);
        fx_init(&b);
        for (int n = 0; n < 2000; n++) {
            int32_t x = lcg_range(INT32_MIN, INT32_MAX);
            assert_int_equal(biquad_process(&a, x), biquad_process(&b, sat_in(x)));
        }
    }
}

/* Every word biquad_process stores is inside the state format. */
static void assert_state_in_format(const biquad_t *bq)
{
    const int32_t w[4] = { bq->x1_q4, bq->x2_q4, bq->y1_q4, bq->y2_q4 };
    for (int i = 0; i < 4; i++) {
        assert_true((w[i] >= BIQUAD_STATE_MIN) && (w[i] <= BIQUAD_STATE_MAX));
    }
}

/* Any coefficients and any stored state: defined, bounded output, and the state back in
 * the format from the second sample on (biquad.h; the sanitiser build of this test traps
 * any signed overflow). */
static void test_arbitrary_coeffs_and_state(void **state)
{
    (void)state;
    for (int k = 0; k < 20000; k++) {
        biquad_t bq;
        biquad_coeffs_t c;
        c.b0 = lcg_range(INT32_MIN, INT32_MAX);
        c.b1 = (k % 3 == 0) ? INT32_MIN : lcg_range(INT32_MIN, INT32_MAX);
        c.b2 = (k % 5 == 0) ? INT32_MAX : lcg_range(INT32_MIN, INT32_MAX);
        c.d1 = (k % 7 == 0) ? INT32_MIN : lcg_range(INT32_MIN, INT32_MAX);
        c.d2 = (k % 11 == 0) ? INT32_MIN : lcg_range(INT32_MIN, INT32_MAX);
        biquad_init(&bq, &c);
        bq.x1_q4 = lcg_range(INT32_MIN, INT32_MAX);
        bq.x2_q4 = INT32_MIN;
        bq.y1_q4 = (k % 2) ? INT32_MAX : INT32_MIN;
        bq.y2_q4 = (int32_t)lcg_next();
        bq.e1 = (uint32_t)lcg_next();
        bq.e2 = UINT32_MAX;
        for (int n = 0; n < 8; n++) {
            int32_t y = biquad_process(&bq, lcg_range(INT32_MIN, INT32_MAX));
            assert_true((y >= -(1 << 24)) && (y <= (1 << 24)));
            if (n >= 1) {
                assert_state_in_format(&bq);
            }
        }
    }
}

/* The output is the new state word y0 (Q4) rounded half away from zero to units, on
 * every sample, ties included (one in 16 samples of a random signal): checked against
 * the rounding done here in double precision on the stored y0. */
static void test_output_rounds_state_half_away(void **state)
{
    (void)state;
    biquad_t f;
    int ties = 0;
    fx_init(&f);
    for (int n = 0; n < 20000; n++) {
        const int32_t x = lcg_range(-CHAIN_MAX, CHAIN_MAX);
        const int32_t y = biquad_process(&f, x);
        const double y0 = (double)f.y1_q4 / 16.0;
        assert_true((double)y == round_half_away(y0));
        ties += ((f.y1_q4 % 16) == 8) || ((f.y1_q4 % 16) == -8);
    }
    assert_true(ties > 500);
}

/* A stored word outside the state format (a corrupted state) is read as it is and
 * rewritten within two samples (biquad.h): after the first sample x1 and y1 are in the
 * format, after the second every word is, and the output stays in range throughout. */
static void test_corrupted_state_rewritten_in_two_samples(void **state)
{
    (void)state;
    for (int k = 0; k < 2000; k++) {
        biquad_t b;
        const int32_t wrap = 1 << 29;
        fx_init(&b);
        for (int n = 0; n < 50; n++) {
            (void)biquad_process(&b, lcg_range(-CHAIN_MAX, CHAIN_MAX));
        }
        b.x1_q4 = (b.x1_q4 < 0) ? b.x1_q4 + wrap : b.x1_q4 - wrap;
        b.x2_q4 = (k % 3 == 0) ? INT32_MIN : lcg_range(INT32_MIN, INT32_MAX);
        b.y1_q4 = (k % 2 == 0) ? INT32_MAX : lcg_range(INT32_MIN, INT32_MAX);
        b.y2_q4 = (b.y2_q4 < 0) ? b.y2_q4 + wrap : b.y2_q4 - wrap;
        for (int n = 0; n < 20; n++) {
            const int32_t y = biquad_process(&b, lcg_range(-CHAIN_MAX, CHAIN_MAX));
            assert_true((y >= -(1 << 24)) && (y <= (1 << 24)));
            assert_true((b.x1_q4 >= BIQUAD_STATE_MIN) && (b.x1_q4 <= BIQUAD_STATE_MAX));
            assert_true((b.y1_q4 >= BIQUAD_STATE_MIN) && (b.y1_q4 <= BIQUAD_STATE_MAX));
            if (n >= 1) {
                assert_state_in_format(&b);
            }
        }
    }
}

/* After any excitation, zero input brings the output back to exactly 0 (no limit cycle
 * visible at the output). */
static void test_zero_input_returns_to_zero(void **state)
{
    (void)state;
    biquad_t bq;
    fx_init(&bq);
    for (int trial = 0; trial < 50; trial++) {
        for (int n = 0; n < 200; n++) {
            (void)biquad_process(&bq, lcg_range(-CHAIN_MAX, CHAIN_MAX));
        }
        for (int n = 0; n < 600; n++) {
            (void)biquad_process(&bq, 0);
        }
        for (int n = 0; n < 100; n++) {
            assert_int_equal(biquad_process(&bq, 0), 0);
        }
    }
}

static void test_reset_and_null(void **state)
{
    (void)state;
    biquad_t a, b;
    fx_init(&a);
    fx_init(&b);
    for (int n = 0; n < 100; n++) {
        (void)biquad_process(&a, lcg_range(-CHAIN_MAX, CHAIN_MAX));
    }
    biquad_reset(&a);
    assert_int_equal(a.b0, b.b0);   /* reset keeps the coefficients */
    assert_int_equal(a.neg_d2, b.neg_d2);
    for (int n = 0; n < 500; n++) {
        int32_t x = lcg_range(-CHAIN_MAX, CHAIN_MAX);
        assert_int_equal(biquad_process(&a, x), biquad_process(&b, x));
    }
    assert_int_equal(biquad_process(NULL, 12345), 0);
    biquad_reset(NULL);
    {
        biquad_coeffs_t c;
        g_filter->load(&c);
        biquad_init(NULL, &c);
    }
    biquad_init(&a, NULL);            /* NULL coefficients: instance untouched */
    assert_int_equal(a.b0, b.b0);
    biquad_coeffs_lp15(NULL);
    biquad_coeffs_lp40(NULL);
}

static int use_lp15(void **state) { (void)state; g_filter = &lp15; return 0; }
static int use_lp40(void **state) { (void)state; g_filter = &lp40; return 0; }

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_coeffs_are_the_design),
        cmocka_unit_test(test_error_bound_is_the_stated_one),
        cmocka_unit_test(test_magnitude_vs_analytic),
        cmocka_unit_test(test_dc_gain_exactly_one),
        cmocka_unit_test(test_vs_double_reference),
        cmocka_unit_test(test_extreme_inputs),
        cmocka_unit_test(test_arbitrary_coeffs_and_state),
        cmocka_unit_test(test_output_rounds_state_half_away),
        cmocka_unit_test(test_corrupted_state_rewritten_in_two_samples),
        cmocka_unit_test(test_zero_input_returns_to_zero),
        cmocka_unit_test(test_reset_and_null),
    };
    int failed = cmocka_run_group_tests_name("biquad 15 Hz", tests, use_lp15, NULL);
    failed += cmocka_run_group_tests_name("biquad 40 Hz", tests, use_lp40, NULL);
    return failed;
}
