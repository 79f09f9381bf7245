/* SPDX-License-Identifier: Apache-2.0 */
/* test_schedule.c — schedule.c against a plain reference of docs/design.md §5.4.
 *
 * Reference (written here): the whole input history in an array; at step k the window is
 * j = k-999 .. k (j < 0 counts as a zero sample), each sample as given (clipped to +-1 m,
 * beyond any real input), MA = round(sum / 1000) half away from zero; edges from the raw history (|d_k| > 10000 and |d_{k-1}| <= 10000,
 * |d_{-1}| = 0), count = edges at j = k-199 .. k; multipliers by double-precision linear
 * interpolation of Marcu's Tables 8.3/8.4 (2.3 exact); b_sky = nominal * m_mean * m_peak.
 * Bounds asserted:
 *   MA+, MA-, peak count: exact (MA within 0.5 um of the exact mean, by rounding).
 *   m_mean: 0.5 LSB Q16;  m_peak: 0.7 LSB Q16 (2.3 is stored rounded).
 *   b_sky: 0.5 + nominal * (m_mean * e_p + m_peak * e_m + e_m * e_p), e_m = 0.5 / 2^16,
 *          e_p = 0.7 / 2^16 (N*s/m); UINT32_MAX where the exact value is above it.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <string.h>
#include <math.h>
#include <stdlib.h>
#include <cmocka.h>

#include "schedule.h"

#define MAX_STEPS 6000
#define Q16 65536.0
#define EM (0.5 / Q16)
#define EP (0.7 / Q16)

/* ---- reference ------------------------------------------------------------------------ */

typedef struct {
    int32_t d[MAX_STEPS];
    int n;
} ref_t;

static double round_half_away(double x)
{
    return (x < 0.0) ? -floor(-x + 0.5) : floor(x + 0.5);
}

static double ref_clip(int32_t d)
{
    double c = (double)d;
    return (c > 1e6) ? 1e6 : ((c < -1e6) ? -1e6 : c);
}

static double ref_interp(const double *x, const double *y, int n, double v)
{
    int i;
    if (v <= x[0]) {
        return y[0];
    }
    if (v >= x[n - 1]) {
        return y[n - 1];
    }
    for (i = 1; i < n; i++) {
        if (v <= x[i]) {
            return y[i - 1] + (y[i] - y[i - 1]) * (v - x[i - 1]) / (x[i] - x[i - 1]);
        }
    }
    return y[n - 1];
}

static double ref_mean_mult(double mean_um)
{
    static const double x[6] = { -13.0, -6.5, -1.3, 1.3, 6.5, 13.0 };
    static const double y[6] = { 20.0, 5.0, 1.0, 1.0, 5.0, 20.0 };
    return ref_interp(x, y, 6, mean_um / 1000.0);
}

static double ref_peak_mult(double peaks)
{
    static const double x[5] = { 0.0, 1.0, 2.0, 3.0, 10.0 };
    static const double y[5] = { 1.0, 1.5, 2.0, 2.3, 3.0 };
    return ref_interp(x, y, 5, peaks);
}

typedef struct {
    double ma_pos;
    double ma_neg;
    double ma_pos_exact; /* unquantised mean of max(d, 0) */
    double ma_neg_exact;
    int count;
    double m_mean;
    double m_peak;
    double bsky;
} ref_out_t;

static int ref_above(int32_t d)
{
    return fabs((double)d) > 10000.0;
}

static void ref_eval(const ref_t *r, double nominal, ref_out_t *o)
{
    int k = r->n - 1;
    int j;
    double sp = 0.0;
    double sn = 0.0;
    double ep = 0.0;
    double en = 0.0;
    o->count = 0;
    for (j = k - 999; j <= k; j++) {
        if (j >= 0) {
            double q = ref_clip(r->d[j]);
            sp += (q > 0.0) ? q : 0.0;
            sn += (q < 0.0) ? q : 0.0;
            ep += (r->d[j] > 0) ? (double)r->d[j] : 0.0;
            en += (r->d[j] < 0) ? (double)r->d[j] : 0.0;
        }
    }
    for (j = k - 199; j <= k; j++) {
        if (j >= 0) {
            int prev_above = (j == 0) ? 0 : ref_above(r->d[j - 1]);
            if (ref_above(r->d[j]) && !prev_above) {
                o->count++;
            }
        }
    }
    o->ma_pos = round_half_away(sp / 1000.0);
    o->ma_neg = round_half_away(sn / 1000.0);
    o->ma_pos_exact = ep / 1000.0;
    o->ma_neg_exact = en / 1000.0;
    /* the multiplier is taken at the exact mean, not at the rounded ma_pos / ma_neg
     * (docs/design.md §5.4: MA is the window mean itself) */
    o->m_mean = fmax(ref_mean_mult(sp / 1000.0), ref_mean_mult(sn / 1000.0));
    o->m_peak = ref_peak_mult((double)o->count);
    o->bsky = nominal * o->m_mean * o->m_peak;
}

/* ---- harness ---------------------------------------------------------------------------- */

static schedule_state_t st;
static ref_t ref;
static schedule_out_t last;

static void start(void)
{
    schedule_init(&st);
    ref.n = 0;
}

/* One step of both; asserts every field against the reference. */
static void step(int32_t d, uint32_t nominal)
{
    ref_out_t o;
    double tol;
    assert_true(ref.n < MAX_STEPS);
    ref.d[ref.n++] = d;
    ref_eval(&ref, (double)nominal, &o);
    memset(&last, 0xA5, sizeof last);
    schedule_step(&st, d, nominal, &last);
    if (((double)last.ma_pos_um != o.ma_pos) || ((double)last.ma_neg_um != o.ma_neg)
        || ((int)last.peak_count != o.count)) {
        print_error("step %d d=%d: ma+ %d/%g ma- %d/%g count %u/%d\n", ref.n - 1, d,
                    last.ma_pos_um, o.ma_pos, last.ma_neg_um, o.ma_neg, last.peak_count,
                    o.count);
    }
    assert_true((double)last.ma_pos_um == o.ma_pos);
    assert_true((double)last.ma_neg_um == o.ma_neg);
    assert_int_equal(last.peak_count, o.count);
    assert_true(fabs((double)last.m_mean_q16 - o.m_mean * Q16) <= 0.5 + 1e-9);
    assert_true(fabs((double)last.m_peak_q16 - o.m_peak * Q16) <= 0.7 + 1e-9);
    if (o.bsky >= 4294967295.5) {
        assert_true(last.bsky_nspm == UINT32_MAX);
    } else {
        tol = 0.5 + (double)nominal * (o.m_mean * EP + o.m_peak * EM + EM * EP) + 1e-6;
        if (fabs((double)last.bsky_nspm - o.bsky) > tol) {
            print_error("step %d: bsky %u ref %.3f tol %.3f\n", ref.n - 1, last.bsky_nspm,
                        o.bsky, tol);
        }
        assert_true(fabs((double)last.bsky_nspm - o.bsky) <= tol);
    }
}

/* The moving means against the exact mean. */
static void check_exact_mean(void)
{
    ref_out_t o;
    ref_eval(&ref, 50000.0, &o);
    assert_true(fabs((double)last.ma_pos_um - o.ma_pos_exact) <= 0.5 + 1e-9);
    assert_true(fabs((double)last.ma_neg_um - o.ma_neg_exact) <= 0.5 + 1e-9);
}

/* ---- tests ----------------------------------------------------------------------------- */

static void test_ram_budget(void **state)
{
    (void)state;
    assert_int_equal(sizeof(((schedule_state_t *)0)->ring_um), 4000);
    assert_int_equal(sizeof(((schedule_state_t *)0)->edge_bits), 25);
    printf("sizeof(schedule_state_t) = %u bytes\n", (unsigned)sizeof(schedule_state_t));
    assert_true(sizeof(schedule_state_t) <= 4096U);   /* the window and a few counters */
}

/* The window starts full of zeros: one sample of 5000 um gives a mean of 5 um, not 5000. */
static void test_zeros_filled_start(void **state)
{
    (void)state;
    start();
    step(5000, 50000U);
    assert_int_equal(last.ma_pos_um, 5);
    assert_int_equal(last.ma_neg_um, 0);
    assert_int_equal(last.peak_count, 0);
    assert_int_equal(last.m_mean_q16, 65536);
    assert_int_equal(last.m_peak_q16, 65536);
    assert_int_equal(last.bsky_nspm, 50000U);
    step(-3001, 50000U); /* stored -1501 (half away) -> -3.002 -> -3 */
    assert_int_equal(last.ma_neg_um, -3);
    assert_int_equal(last.ma_pos_um, 5);
}

/* An impulse enters at step 3 and leaves exactly 1000 steps later (step 1003). */
static void test_window_wrap_exact_step(void **state)
{
    int k;
    (void)state;
    start();
    for (k = 0; k < 2600; k++) {
        int32_t d = (k == 3) ? 30000 : ((k == 1500) ? -40001 : 0);
        step(d, 50000U);
        if ((k >= 3) && (k <= 1002)) {
            assert_int_equal(last.ma_pos_um, 30);
        }
        if (k == 1003) {
            assert_int_equal(last.ma_pos_um, 0);
        }
        if ((k >= 1500) && (k <= 2499)) {
            assert_int_equal(last.ma_neg_um, -40); /* -20001 (half away) * 2 / 1000 */
        }
        if (k == 2500) {
            assert_int_equal(last.ma_neg_um, 0);
        }
    }
    /* a constant 20 mm: full mean after 1000 steps, and it stays there across wraps */
    start();
    for (k = 0; k < 3500; k++) {
        step(20000, 50000U);
        if (k == 998) {
            assert_int_equal(last.ma_pos_um, 19980);
        }
        if (k >= 999) {
            assert_int_equal(last.ma_pos_um, 20000);
            assert_int_equal(last.m_mean_q16, 20 * 65536);
        }
    }
}

/* A peak expires exactly 1 s after its edge: counted at e .. e+199, gone at e+200. */
static void test_peak_expires_at_1s(void **state)
{
    int k;
    (void)state;
    start();
    for (k = 0; k < 600; k++) {
        int32_t d = ((k >= 10) && (k < 400)) ? 10001 : 0; /* stays above: one edge only */
        step(d, 50000U);
        if (k < 10) {
            assert_int_equal(last.peak_count, 0);
        } else if (k <= 209) {
            assert_int_equal(last.peak_count, 1);
            assert_int_equal(last.m_peak_q16, 98304); /* 1.5 */
        } else {
            assert_int_equal(last.peak_count, 0);
        }
    }
}

/* |d| = 10000 exactly is not above; repeated crossings each count; negative excursions
 * count (|d|); going from +above to -above directly is no new edge. */
static void test_threshold_and_repeated_crossings(void **state)
{
    int k;
    (void)state;
    start();
    for (k = 0; k < 50; k++) {
        step((k % 2 == 0) ? 10000 : -10000, 50000U);
        assert_int_equal(last.peak_count, 0);
    }
    for (k = 0; k < 400; k++) { /* 10001 / 10000 alternating: an edge every other step */
        step((k % 2 == 0) ? 10001 : 10000, 50000U);
    }
    assert_int_equal(last.peak_count, 100);
    assert_int_equal(last.m_peak_q16, 3 * 65536);
    for (k = 0; k < 400; k++) { /* negative excursions */
        step((k % 4 == 0) ? -10001 : -10000, 50000U);
    }
    assert_int_equal(last.peak_count, 50);
    start();
    step(20000, 50000U);
    assert_int_equal(last.peak_count, 1);
    step(-20000, 50000U); /* still above in |d| */
    assert_int_equal(last.peak_count, 1);
    step(0, 50000U);
    step(-20000, 50000U);
    assert_int_equal(last.peak_count, 2);
    step(INT32_MIN, 50000U);
    assert_int_equal(last.peak_count, 2);
    for (k = 0; k < 3; k++) {
        step(0, 50000U);
        step(-10001, 50000U);
    }
    assert_int_equal(last.peak_count, 5);
    assert_true(fabs((double)last.m_peak_q16 - 2.5 * 65536.0) <= 0.7);
}

/* A long mixed signal: offsets, sines, bursts above the threshold, both signs. Every
 * field at every step against the reference, and the means against the unquantised
 * mean. */
static void test_long_signal_vs_reference(void **state)
{
    int k;
    (void)state;
    start();
    for (k = 0; k < MAX_STEPS; k++) {
        double t = (double)k / 200.0;
        double off = (k < 2000) ? 0.0 : ((k < 4000) ? 7000.0 : -9000.0);
        double amp = (k % 1700 < 600) ? 4000.0 : 12000.0;
        double dd = off + amp * sin(2.0 * 3.14159265358979 * 3.7 * t)
                    + 900.0 * sin(2.0 * 3.14159265358979 * 0.31 * t + 1.0);
        step((int32_t)lround(dd), 50000U);
        check_exact_mean();
    }
}

/* schedule_step_mult: the multipliers and the count of the long signal against the
 * reference at every step (the same bounds as schedule_step's), and the neutral result
 * without a state; a NULL out still advances the state. */
static void test_step_mult_vs_reference(void **state)
{
    schedule_state_t sm;
    schedule_mult_t m;
    int k;
    (void)state;
    schedule_init(&sm);
    ref.n = 0;
    for (k = 0; k < MAX_STEPS; k++) {
        ref_out_t o;
        double t = (double)k / 200.0;
        double off = (k < 2000) ? 0.0 : ((k < 4000) ? 11000.0 : -8000.0);
        double amp = (k % 1300 < 500) ? 3000.0 : 14000.0;
        int32_t d = (int32_t)lround(off + amp * sin(2.0 * 3.14159265358979 * 2.9 * t)
                                    + 700.0 * sin(2.0 * 3.14159265358979 * 0.23 * t));
        ref.d[ref.n++] = d;
        ref_eval(&ref, 50000.0, &o);
        memset(&m, 0xA5, sizeof m);
        if ((k % 97) == 5) {
            schedule_step_mult(&sm, d, NULL);
            continue;
        }
        schedule_step_mult(&sm, d, &m);
        assert_int_equal(m.peak_count, o.count);
        assert_true(fabs((double)m.m_mean_q16 - o.m_mean * Q16) <= 0.5 + 1e-9);
        assert_true(fabs((double)m.m_peak_q16 - o.m_peak * Q16) <= 0.7 + 1e-9);
    }
    memset(&m, 0x5A, sizeof m);
    schedule_step_mult(NULL, 20000, &m);
    assert_int_equal(m.peak_count, 0);
    assert_int_equal(m.m_mean_q16, 65536);
    assert_int_equal(m.m_peak_q16, 65536);
    schedule_step_mult(NULL, 0, NULL);
}

/* Table 8.3 at every window sum from 1.2e6 to 13.1e6 um (both sloped segments, their
 * breakpoints and beyond, 1 um of sum = 1 nm of mean), positive and negative: d_k =
 * s (c + 1 + floor(k / 1000)) makes the sum grow by exactly s each step once the window
 * is full. m_mean against the double-precision table on the exact mean sum / 1000 within
 * 0.5 LSB: a rounding one LSB off at any sum is outside it (no value is a tie). */
static void test_mean_table_every_sum(void **state)
{
    static schedule_state_t sw;
    (void)state;
    for (int sign = -1; sign <= 1; sign += 2) {
        schedule_mult_t m;
        const int32_t c = 1199;
        int64_t sum = 0;
        int32_t k;
        schedule_init(&sw);
        for (k = 0; sum < 13100000; k++) {
            const int32_t d = sign * (c + 1 + (k / 1000));
            sum = (k < 1000) ? (sum + (c + 1)) : (sum + 1);
            schedule_step_mult(&sw, d, &m);
            if (k >= 999) {
                const double want = ref_mean_mult((double)(sign * sum) / 1000.0) * Q16;
                if (fabs((double)m.m_mean_q16 - want) > 0.5 + 1e-9) {
                    fail_msg("sum %lld: m_mean %d, table %.6f", (long long)(sign * sum),
                             (int)m.m_mean_q16, want);
                }
            }
        }
    }
}

static void test_mean_table_ends_and_breakpoints(void **state)
{
    static const int32_t xs[] = {
        INT32_MIN, -1000000, -13001, -13000, -12999, -9750, -6501, -6500, -6499, -3900, -1301,
        -1300, -1299, 0, 1299, 1300, 1301, 3900, 6499, 6500, 6501, 9750, 12999, 13000, 13001,
        65534, 1000000, INT32_MAX
    };
    size_t i;
    int32_t x;
    (void)state;
    for (i = 0U; i < (sizeof xs / sizeof xs[0]); i++) {
        double r = ref_mean_mult((double)xs[i]) * Q16;
        assert_true(fabs((double)schedule_mean_multiplier_q16(xs[i]) - r) <= 0.5 + 1e-9);
    }
    assert_int_equal(schedule_mean_multiplier_q16(-13000), 20 * 65536);
    assert_int_equal(schedule_mean_multiplier_q16(-6500), 5 * 65536);
    assert_int_equal(schedule_mean_multiplier_q16(-1300), 65536);
    assert_int_equal(schedule_mean_multiplier_q16(1300), 65536);
    assert_int_equal(schedule_mean_multiplier_q16(6500), 5 * 65536);
    assert_int_equal(schedule_mean_multiplier_q16(13000), 20 * 65536);
    assert_int_equal(schedule_mean_multiplier_q16(INT32_MIN), 20 * 65536);
    assert_int_equal(schedule_mean_multiplier_q16(INT32_MAX), 20 * 65536);
    for (x = -20000; x <= 20000; x++) {
        double r = ref_mean_mult((double)x) * Q16;
        assert_true(fabs((double)schedule_mean_multiplier_q16(x) - r) <= 0.5 + 1e-9);
    }
}

static void test_peak_table_ends_and_breakpoints(void **state)
{
    uint32_t p;
    (void)state;
    for (p = 0U; p <= 250U; p++) {
        double r = ref_peak_mult((double)p) * Q16;
        assert_true(fabs((double)schedule_peak_multiplier_q16(p) - r) <= 0.7 + 1e-9);
    }
    assert_int_equal(schedule_peak_multiplier_q16(0U), 65536);
    assert_int_equal(schedule_peak_multiplier_q16(1U), 98304);
    assert_int_equal(schedule_peak_multiplier_q16(2U), 131072);
    assert_int_equal(schedule_peak_multiplier_q16(3U), 150733); /* 2.3 * 2^16 = 150732.8 */
    assert_int_equal(schedule_peak_multiplier_q16(10U), 196608);
    assert_int_equal(schedule_peak_multiplier_q16(11U), 196608);
    assert_int_equal(schedule_peak_multiplier_q16(UINT32_MAX), 196608);
    assert_int_equal(schedule_peak_multiplier_q16(0x80000000U), 196608);
}

/* b_sky is the product of both multipliers: a 7 mm offset (m_mean 5.19) and 4 peaks
 * (m_peak 2.4) at once; also at other nominals. */
static void test_bsky_product(void **state)
{
    int k;
    (void)state;
    start();
    for (k = 0; k < 1000; k++) {
        step(7000, 50000U);
    }
    for (k = 0; k < 4; k++) {
        step(7000, 50000U);
        step(15000, 50000U);
    }
    assert_int_equal(last.peak_count, 4);
    /* window: 996 samples of 7000 and 4 of 15000 -> MA+ = 7032 um;
     * m_mean = 5 + 15 * (7.032 - 6.5) / 6.5, m_peak = 2.3 + 0.7 / 7 = 2.4 */
    assert_int_equal(last.ma_pos_um, 7032);
    assert_true(fabs((double)last.bsky_nspm
                     - 50000.0 * (5.0 + 15.0 * (7.032 - 6.5) / 6.5) * 2.4) <= 20.0);
    step(7000, 90000U);
    step(7000, 1U);
    step(7000, 0U);
    assert_int_equal(last.bsky_nspm, 0U);
    step(7000, 12345678U);
}

/* Huge d saturates the window samples (1 m -> mean 1e6 um, multiplier 20) and a huge
 * nominal saturates b_sky to UINT32_MAX. */
static void test_saturation_huge_inputs(void **state)
{
    int k;
    (void)state;
    start();
    for (k = 0; k < 1100; k++) {
        step((k % 2 == 0) ? INT32_MAX : INT32_MIN, UINT32_MAX);
        assert_int_equal(last.bsky_nspm, UINT32_MAX);
    }
    assert_int_equal(last.ma_pos_um, 500000);  /* 500 samples of 1e6 / 1000 */
    assert_int_equal(last.ma_neg_um, -500000);
    start();
    for (k = 0; k < 1000; k++) {
        step(INT32_MAX, 1000U);
    }
    assert_int_equal(last.ma_pos_um, 1000000);
    assert_int_equal(last.m_mean_q16, 20 * 65536);
    assert_int_equal(last.bsky_nspm, 20000U); /* 1000 * 20 * 1 (one edge, long gone) */
    step(65533, 1000U);
    step(-65535, 1000U);
    /* nominal just big enough to saturate with the multipliers: 2^32 / 20 */
    step(INT32_MAX, 214748365U);
    assert_int_equal(last.bsky_nspm, UINT32_MAX);
    step(INT32_MAX, 214748364U);
    assert_true(last.bsky_nspm < UINT32_MAX);
}

/* Total on a corrupted state: out-of-range indices restart at slot 0 and the edge count
 * stays within 0..200 instead of writing outside the ring or wrapping. */
static void test_corrupted_state_stays_in_bounds(void **state)
{
    int k;
    (void)state;
    /* A ring index out of range restarts the schedule: fill and both sums as well, so
     * the mean is that of the one new sample. */
    schedule_init(&st);
    st.fill = SCHED_WINDOW_STEPS;
    st.pos_sum_um = 123456789U;
    st.neg_sum_mag_um = 987654321U;
    st.head = 60000U;
    schedule_step(&st, 20000, 50000U, &last);
    assert_int_equal(st.head, 1);
    assert_int_equal(st.edge_pos, 1);
    assert_int_equal(st.fill, 1);
    assert_int_equal(st.pos_sum_um, 20000);
    assert_int_equal(st.neg_sum_mag_um, 0);
    assert_int_equal(last.ma_pos_um, 20);      /* 20000 um / 1000 steps */
    assert_int_equal(last.ma_neg_um, 0);
    assert_int_equal(last.peak_count, 1);      /* the sample's own rising edge */
    /* The same for a bitmap index out of range. */
    st.fill = SCHED_WINDOW_STEPS;
    st.neg_sum_mag_um = 5U;
    st.edge_pos = 250U;
    schedule_step(&st, -20000, 50000U, &last);
    assert_int_equal(st.head, 1);
    assert_int_equal(st.edge_pos, 1);
    assert_int_equal(st.fill, 1);
    assert_int_equal(st.pos_sum_um, 0);
    assert_int_equal(st.neg_sum_mag_um, 20000);
    assert_int_equal(last.peak_count, 1);
    /* A full window (the stale-bit branch is live) with an edge bit set but a count of
     * 0: the expiring edge must not wrap the count below 0 (to 200 after the clamp). */
    schedule_init(&st);
    st.fill = SCHED_WINDOW_STEPS;
    st.edge_count = 0U;
    st.edge_bits[0] = 0xFFU;
    schedule_step(&st, 0, 50000U, &last);
    assert_int_equal(last.peak_count, 0);
    st.edge_count = 255U;          /* above the 200 the bitmap can hold */
    for (k = 0; k < 10; k++) {
        schedule_step(&st, (k % 2 == 0) ? 0 : 20000, 50000U, &last);
        assert_true(last.peak_count <= 200U);
    }
}

/* hsac slews toward m_mean * m_peak without clipping it (schedule_slew_q16's contract):
 * whatever the state holds (random sums, counts and bits, indices in or out of range),
 * the multipliers schedule_step_mult gives stay within Tables 8.3 and 8.4, 1.0..20.0 and
 * 1.0..3.0, so their product is within [1.0, 60.0]. */
static void test_mult_in_range_for_any_state(void **state)
{
    uint64_t x = 0x243F6A8885A308D3ULL;   /* xorshift64 */
    int k;
    (void)state;
    for (k = 0; k < 20000; k++) {
        schedule_mult_t m;
        size_t i;
        uint8_t *bytes = (uint8_t *)&st;
        int64_t prod;
        for (i = 0; i < sizeof st; i++) {
            x ^= x << 13U;
            x ^= x >> 7U;
            x ^= x << 17U;
            bytes[i] = (uint8_t)x;
        }
        if ((k % 4) != 0) {
            st.head = (uint16_t)(st.head % SCHED_WINDOW_STEPS);   /* sums kept as they are */
            st.edge_pos = (uint8_t)(st.edge_pos % SCHED_PEAK_MEMORY_STEPS);
        }
        if ((k % 8) == 1) {
            st.pos_sum_um = ((k % 16) == 1) ? UINT32_MAX : 0x80000000U;
            st.neg_sum_mag_um = UINT32_MAX;
        }
        schedule_step_mult(&st, (int32_t)(uint32_t)x, &m);
        assert_true((m.m_mean_q16 >= 65536) && (m.m_mean_q16 <= 20 * 65536));
        assert_true((m.m_peak_q16 >= 65536) && (m.m_peak_q16 <= 3 * 65536));
        prod = ((int64_t)m.m_mean_q16 * m.m_peak_q16) / 65536;
        assert_true((prod >= 65536) && (prod <= SCHED_M_MAX_Q16));
    }
}

/* A corrupted ring slot or sum: the running sums wrap modulo 2^32 (defined; the int32
 * sums they replace overflowed, undefined, here) and MA+/MA- are their magnitudes / 1000,
 * rounded half up, from a 64-bit reference. */
static void test_corrupted_sums_wrap_defined(void **state)
{
    const uint64_t two32 = 4294967296ULL;
    uint64_t neg_ref;
    int64_t ma_ref;
    (void)state;
    schedule_init(&st);
    st.fill = SCHED_WINDOW_STEPS;
    st.ring_um[0] = INT32_MIN;             /* leaves the window now: |min(x, 0)| = 2^31 */
    st.neg_sum_mag_um = 5U;
    schedule_step(&st, 20000, 50000U, &last);
    neg_ref = ((uint64_t)5U + two32 - 2147483648ULL) % two32;
    assert_int_equal(st.neg_sum_mag_um, neg_ref);
    assert_int_equal(st.pos_sum_um, 20000);
    ma_ref = -(int64_t)((neg_ref + 500U) / 1000U);
    assert_int_equal(last.ma_neg_um, ma_ref);
    assert_int_equal(last.ma_pos_um, 20);
    /* Table 8.3 is flat beyond 13 mm for any magnitude: 2^31 + 5 um reads 20.0. */
    assert_int_equal(last.m_mean_q16, 20 * 65536);
    /* The positive sum wraps on the sample leaving too. */
    schedule_init(&st);
    st.fill = SCHED_WINDOW_STEPS;
    st.ring_um[0] = INT32_MAX;
    st.pos_sum_um = 5U;
    schedule_step(&st, 0, 50000U, &last);
    assert_int_equal(st.pos_sum_um, ((uint64_t)5U + two32 - 2147483647ULL) % two32);
    assert_int_equal(last.ma_pos_um,
                     (int64_t)((((uint64_t)5U + two32 - 2147483647ULL) % two32 + 500U) / 1000U));
    /* A positive sum past 2^32 wraps too; the largest magnitude's mean, rounded. */
    schedule_init(&st);
    st.fill = SCHED_WINDOW_STEPS;
    st.ring_um[0] = -7;
    st.pos_sum_um = UINT32_MAX;
    schedule_step(&st, 1000, 50000U, &last);
    assert_int_equal(st.pos_sum_um, ((uint64_t)UINT32_MAX + 1000U) % two32);
    assert_int_equal(st.neg_sum_mag_um, (two32 - 7U) % two32);
    assert_int_equal(last.ma_neg_um, -(int64_t)(((two32 - 7U) + 500U) / 1000U));
    st.pos_sum_um = UINT32_MAX;            /* 4294967.295: rounds down */
    st.fill = 0U;
    schedule_step(&st, 0, 50000U, &last);
    assert_int_equal(last.ma_pos_um, 4294967);   /* the largest MA there is */
}

static void test_null_and_reset(void **state)
{
    schedule_out_t o;
    schedule_state_t fresh;
    schedule_out_t o1;
    schedule_out_t o2;
    int k;
    (void)state;
    schedule_init(NULL);
    schedule_reset(NULL);
    memset(&o, 0x5A, sizeof o);
    schedule_step(NULL, 20000, 50000U, &o);
    assert_int_equal(o.ma_pos_um, 0);
    assert_int_equal(o.ma_neg_um, 0);
    assert_int_equal(o.peak_count, 0);
    assert_int_equal(o.m_mean_q16, 65536);
    assert_int_equal(o.m_peak_q16, 65536);
    assert_int_equal(o.bsky_nspm, 50000U);
    schedule_step(NULL, 0, 0U, NULL);
    /* NULL out still advances the state */
    start();
    for (k = 0; k < 10; k++) {
        schedule_step(&st, 20000, 50000U, NULL);
        ref.d[ref.n++] = 20000;
    }
    step(20000, 50000U);
    assert_int_equal(last.ma_pos_um, 220);
    /* reset gives the same behaviour as a fresh init, also after more than a window of
     * history (the O(1) reset leaves the old samples and edge bits in place): for longer
     * than the window and the peak memory, so every stale slot comes round. */
    for (k = 0; k < 1500; k++) {
        schedule_step(&st, (k % 3 == 0) ? 25000 : ((k % 3 == 1) ? -40000 : 5000), 50000U, NULL);
    }
    schedule_reset(&st);
    schedule_init(&fresh);
    /* The struct's padding is not written by schedule_step: the same bytes in both. */
    memset(&o1, 0, sizeof o1);
    memset(&o2, 0, sizeof o2);
    for (k = 0; k < 2300; k++) {
        int32_t d = (k % 7 == 0) ? 15000 : -3000;
        schedule_step(&st, d, 50000U, &o1);
        schedule_step(&fresh, d, 50000U, &o2);
        assert_memory_equal(&o1, &o2, sizeof o1);
    }
    /* and agree with the model from an empty window */
    for (k = 0; k < 1500; k++) {
        schedule_step(&st, 30000, 50000U, NULL);
    }
    schedule_reset(&st);
    ref.n = 0;
    for (k = 0; k < 1300; k++) {
        int32_t d = (k % 5 == 0) ? 12000 : -2000;
        step(d, 50000U);
    }
}

/* The slew (schedule.h) against its definition in real numbers: a rise of at most m/128
 * per step (e-fold in 128 steps = 0.64 s), a fall of at most m/1024 (5.12 s), never past
 * the target; the Q16 floors make each step at most 1 LSB shorter (compounded: the
 * shortfall grows at most 3 LSB per step on the way to 3x). */
static void test_slew(void **state)
{
    (void)state;
    int32_t m = 65536;
    double ref = 1.0;
    int k;
    /* Up from 1 to 3: ln 3 * 128 = 140.6 steps of the continuous law, a few more here. */
    for (k = 0; k < 400; k++) {
        const int32_t prev = m;
        (void)schedule_slew_q16(&m, 3 * 65536);
        assert_true((m - prev) <= (prev / 128) && m <= 3 * 65536);
        ref = fmin(3.0, ref * (1.0 + 1.0 / 128.0));
        assert_true(fabs(m / 65536.0 - ref) <= 3.0 * (double)(k + 1) / 65536.0);
        if (m == 3 * 65536) {
            break;
        }
    }
    print_message("  1 -> 3 in %d steps (ln 3 / ln(1 + 1/128) = %.1f)\n", k + 1,
                  log(3.0) / log(1.0 + 1.0 / 128.0));
    assert_true(abs(k + 1 - (int)ceil(log(3.0) / log(1.0 + 1.0 / 128.0))) <= 2);
    /* Down from 3 to 1 takes about 1024 * ln 3 = 1125 steps. */
    for (k = 0; k < 3000; k++) {
        const int32_t prev = m;
        (void)schedule_slew_q16(&m, 65536);
        assert_true((prev - m) <= (prev / 1024) && m >= 65536);
        if (m == 65536) {
            break;
        }
    }
    print_message("  3 -> 1 in %d steps (ln 3 / -ln(1 - 1/1024) = %.1f)\n", k + 1,
                  log(3.0) / -log(1.0 - 1.0 / 1024.0));
    assert_true(abs(k + 1 - (int)ceil(log(3.0) / -log(1.0 - 1.0 / 1024.0))) <= 5);
    /* Clip: a corrupted state is brought into [1, 60] first (the target is in range by
     * contract). */
    m = -5;
    assert_int_equal(schedule_slew_q16(&m, 65536), 65536);
    m = INT32_MAX;
    assert_int_equal(schedule_slew_q16(&m, SCHED_M_MAX_Q16), SCHED_M_MAX_Q16);
    m = INT32_MIN;
    assert_int_equal(schedule_slew_q16(&m, 2 * 65536), 65536 + 512);   /* 1.0 + 1/128 */
    assert_int_equal(schedule_slew_q16(NULL, 5 * 65536), 65536);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ram_budget),
        cmocka_unit_test(test_zeros_filled_start),
        cmocka_unit_test(test_window_wrap_exact_step),
        cmocka_unit_test(test_peak_expires_at_1s),
        cmocka_unit_test(test_threshold_and_repeated_crossings),
        cmocka_unit_test(test_long_signal_vs_reference),
        cmocka_unit_test(test_step_mult_vs_reference),
        cmocka_unit_test(test_mean_table_every_sum),
        cmocka_unit_test(test_mean_table_ends_and_breakpoints),
        cmocka_unit_test(test_peak_table_ends_and_breakpoints),
        cmocka_unit_test(test_bsky_product),
        cmocka_unit_test(test_slew),
        cmocka_unit_test(test_saturation_huge_inputs),
        cmocka_unit_test(test_corrupted_state_stays_in_bounds),
        cmocka_unit_test(test_mult_in_range_for_any_state),
        cmocka_unit_test(test_corrupted_sums_wrap_defined),
        cmocka_unit_test(test_null_and_reset),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
