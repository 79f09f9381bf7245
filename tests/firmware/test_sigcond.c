/* SPDX-License-Identifier: Apache-2.0 */
/* test_sigcond.c — the whole six-channel chain (sigcond.c) against a double-precision
 * reference of the same chain written here and fed with the same ADC counts:
 *   counts -> V_s = 4 (counts * 5 V / 65536 - 2.5 V) -> V_s * sensitivity (unrounded)
 *   -> Butterworth biquad with the exact design coefficients (15 Hz on the
 *   displacements, 40 Hz on relative velocity and acceleration) -> every 5th sample;
 *   filtered acceleration -> the velocity estimator's cascade of two exact-ZOH leaky
 *   integrators 1/(s + w_c) and its zero: v = y1 + (w_a - w_c) y2 (vabs_est.h);
 *   a rail sample (cs_sensor_cal.h limits) on a displacement or relative-velocity channel
 *   replaced by the channel's last good value (a fault); on an accelerometer used as read
 *   for the first SIGCOND_OVERRANGE_MAX_SAMPLES of a run (an over-range), held and a
 *   fault from then on.
 * Error bounds, derived from the module bounds:
 *   d, v_rel: 0.5 LSB input rounding * 1.0906 (sum |h| of either low-pass: the same
 *             impulse response shape, scaled in time) + 1 LSB of the
 *             biquad = 1.55 -> 2 LSB (um, um/s);
 *   v_abs:    1.55 um/s^2 at the estimator input * its DC gain w_a / w_c^2 (1.99 s)
 *             + 5 um/s of the estimator (vabs_est.h) = 8.1 -> 9 um/s. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include "sigcond.h"
#include "cs_sensor_cal.h"
#include "biquad_coeffs.h"
#include "leaky_int.h"

/* C99 has no M_PI. */
#define PI 3.14159265358979323846

#define TOL_EU     2.0
#define TOL_VABS   9.0
#define NCH        HAL_ADC_CHANNELS
#define FS         ((double)BIQUAD_LP15_FS_HZ)

/* ---- double-precision reference chain -------------------------------------------- */
typedef struct { double b0, b1, b2, a1, a2, x1, x2, y1, y2; } ref_bq_t;
typedef struct {
    ref_bq_t lp[NCH];
    double p, g, k, y1[2], y2[2];  /* velocity estimators: two leaky integrators each */
    double last_good[NCH];
    unsigned run[NCH];          /* consecutive rail samples */
    unsigned phase;
    unsigned mask, ovr;
} ref_chain_t;

typedef struct { double d[2], vrel[2], vabs[2]; unsigned mask, ovr; } ref_out_t;

static const double ref_per_v[NCH] = {
    CS_CAL_DISP_UM_PER_V, CS_CAL_DISP_UM_PER_V, CS_CAL_VREL_UMPS_PER_V,
    CS_CAL_VREL_UMPS_PER_V, CS_CAL_ACC_UMPS2_PER_V, CS_CAL_ACC_UMPS2_PER_V
};

static void ref_init(ref_chain_t *r)
{
    const double q = 1.0 / sqrt(2.0);
    const double wc = 2.0 * PI * (double)LEAKY_INT_FC_MHZ * 1e-3;
    memset(r, 0, sizeof *r);
    for (unsigned ch = 0; ch < NCH; ch++) {
        /* 15 Hz on the displacements, 40 Hz on the velocity paths (sigcond.h). */
        const bool displacement = (ch == HAL_CH_LLV) || (ch == HAL_CH_RLV);
        const double fc = displacement ? (double)BIQUAD_LP15_FC_HZ : (double)BIQUAD_LP40_FC_HZ;
        const double k = tan(PI * fc / FS);
        const double n = 1.0 / (1.0 + k / q + k * k);
        r->lp[ch].b0 = k * k * n;
        r->lp[ch].b1 = 2.0 * k * k * n;
        r->lp[ch].b2 = k * k * n;
        r->lp[ch].a1 = 2.0 * (k * k - 1.0) * n;
        r->lp[ch].a2 = (1.0 - k / q + k * k) * n;
    }
    r->p = exp(-wc / (double)LEAKY_INT_FS_HZ);
    r->g = (1.0 - r->p) / wc;
    r->k = 2.0 * PI * (double)CS_CAL_ACC_HIGHPASS_MHZ * 1e-3 - wc;
}

static double ref_bq(ref_bq_t *f, double x)
{
    double y = f->b0 * x + f->b1 * f->x1 + f->b2 * f->x2 - f->a1 * f->y1 - f->a2 * f->y2;
    f->x2 = f->x1;
    f->x1 = x;
    f->y2 = f->y1;
    f->y1 = y;
    return y;
}

static bool ref_is_rail(uint16_t c)
{
    return (c <= CS_CAL_RAIL_LOW_COUNTS) || (c >= CS_CAL_RAIL_HIGH_COUNTS);
}

static bool ref_sample(ref_chain_t *r, const uint16_t counts[NCH], ref_out_t *o)
{
    double y[NCH];
    for (unsigned ch = 0; ch < NCH; ch++) {
        const bool accel = (ch == HAL_CH_ACC_L) || (ch == HAL_CH_ACC_R);
        double v_adc = (double)counts[ch] * (CS_CAL_ADC_FULL_SCALE_MV * 1e-3) / 65536.0;
        double reading = CS_CAL_BOX_DIVIDER * (v_adc - CS_CAL_BOX_OFFSET_MV * 1e-3) * ref_per_v[ch];
        double x = r->last_good[ch];
        r->run[ch] = ref_is_rail(counts[ch]) ? r->run[ch] + 1U : 0U;
        if (r->run[ch] == 0U) {
            r->last_good[ch] = reading;
            x = reading;
        } else if (accel && (r->run[ch] <= SIGCOND_OVERRANGE_MAX_SAMPLES)) {
            r->ovr |= 1U << ch;
            x = reading;
        } else {
            r->mask |= 1U << ch;
        }
        y[ch] = ref_bq(&r->lp[ch], x);
    }
    for (unsigned side = 0; side < 2; side++) {
        const unsigned ch = (side == 0U) ? HAL_CH_ACC_L : HAL_CH_ACC_R;
        r->y1[side] = r->p * r->y1[side] + r->g * y[ch];
        r->y2[side] = r->p * r->y2[side] + r->g * r->y1[side];
    }
    r->phase++;
    if (r->phase == 5U) {
        o->d[0] = y[HAL_CH_LLV];
        o->d[1] = y[HAL_CH_RLV];
        o->vrel[0] = y[HAL_CH_VREL_L];
        o->vrel[1] = y[HAL_CH_VREL_R];
        o->vabs[0] = r->y1[0] + r->k * r->y2[0];
        o->vabs[1] = r->y1[1] + r->k * r->y2[1];
        o->mask = r->mask;
        o->ovr = r->ovr;
        r->mask = 0U;
        r->ovr = 0U;
        r->phase = 0U;
        return true;
    }
    return false;
}

/* ---- test signals: sensor volts -> counts (rail-safe: |V_s| <= 9 V < 9.9 V) ---------- */
static uint16_t volts_to_counts(double v_s)
{
    double c = floor((v_s / CS_CAL_BOX_DIVIDER + CS_CAL_BOX_OFFSET_MV * 1e-3)
                     / (CS_CAL_ADC_FULL_SCALE_MV * 1e-3) * 65536.0 + 0.5);
    return (uint16_t)((c < 0.0) ? 0.0 : ((c > 65535.0) ? 65535.0 : c));
}

static void gen_counts(int n, uint16_t counts[NCH])
{
    double t = (double)n / FS;
    const double w = 2.0 * PI;
    counts[HAL_CH_LLV] = volts_to_counts(8.0 * sin(w * 1.3 * t) + 0.5 * sin(w * 40.0 * t));
    counts[HAL_CH_RLV] = volts_to_counts(6.0 * sin(w * 0.7 * t + 1.0) + 2.0 * sin(w * 9.0 * t));
    counts[HAL_CH_VREL_L] = volts_to_counts(8.5 * sin(w * 2.1 * t));
    counts[HAL_CH_VREL_R] = volts_to_counts(4.0 * sin(w * 12.0 * t) + 4.0 * sin(w * 60.0 * t));
    counts[HAL_CH_ACC_L] = volts_to_counts(8.0 * sin(w * 0.9 * t));
    counts[HAL_CH_ACC_R] = volts_to_counts(5.0 * sin(w * 3.0 * t + 0.4) + 3.0 * sin(w * 25.0 * t));
}

static void check_out(const sigcond_out_t *o, const ref_out_t *r, double *worst_eu, double *worst_v)
{
    for (unsigned s = 0; s < 2; s++) {
        double e1 = fabs((double)o->d_um[s] - r->d[s]);
        double e2 = fabs((double)o->vrel_umps[s] - r->vrel[s]);
        double e3 = fabs((double)o->vabs_umps[s] - r->vabs[s]);
        *worst_eu = fmax(*worst_eu, fmax(e1, e2));
        *worst_v = fmax(*worst_v, e3);
        assert_true(e1 <= TOL_EU);
        assert_true(e2 <= TOL_EU);
        assert_true(e3 <= TOL_VABS);
    }
    assert_int_equal(o->rail_fault_mask, r->mask);
    assert_int_equal(o->overrange_mask, r->ovr);
}

/* Field-by-field equality (the struct has padding after the mask). */
static void assert_out_equal(const sigcond_out_t *a, const sigcond_out_t *b)
{
    for (unsigned s = 0; s < 2; s++) {
        assert_int_equal(a->d_um[s], b->d_um[s]);
        assert_int_equal(a->vrel_umps[s], b->vrel_umps[s]);
        assert_int_equal(a->vabs_umps[s], b->vabs_umps[s]);
    }
    assert_int_equal(a->rail_fault_mask, b->rail_fault_mask);
    assert_int_equal(a->overrange_mask, b->overrange_mask);
}

/* ---- tests ------------------------------------------------------------------------- */
static void test_chain_vs_reference(void **state)
{
    (void)state;
    static sigcond_t sc;
    ref_chain_t ref;
    double worst_eu = 0.0, worst_v = 0.0;
    double peak_vabs = 0.0;
    unsigned outputs = 0;
    sigcond_init(&sc);
    ref_init(&ref);
    for (int n = 0; n < 20000; n++) {       /* 20 s, 4000 control steps */
        uint16_t counts[NCH];
        sigcond_out_t o;
        ref_out_t r;
        gen_counts(n, counts);
        bool due = sigcond_sample(&sc, counts, &o);
        bool rdue = ref_sample(&ref, counts, &r);
        assert_int_equal(due, rdue);
        if (due) {
            /* The signals move by up to 330 um, 56 mm/s per sample: publishing the 4th or
             * 6th sample instead of the 5th would break the bounds below. */
            check_out(&o, &r, &worst_eu, &worst_v);
            peak_vabs = fmax(peak_vabs, fabs(r.vabs[0]));
            outputs++;
        }
    }
    print_message("  %u outputs: max error d/v_rel %.3f LSB, v_abs %.3f um/s (|v_abs| up to %.0f um/s)\n",
                  outputs, worst_eu, worst_v, peak_vabs);
    assert_int_equal(outputs, 4000U);
    assert_true(peak_vabs > 1e6);   /* the integrator path was really exercised */
}

static void test_decimation_phase(void **state)
{
    (void)state;
    static sigcond_t sc;
    uint16_t counts[NCH];
    sigcond_out_t o, sentinel;
    memset(&sentinel, 0xA5, sizeof sentinel);
    sigcond_init(&sc);
    for (int n = 1; n <= 100; n++) {
        gen_counts(n, counts);
        memcpy(&o, &sentinel, sizeof o);
        bool due = sigcond_sample(&sc, counts, &o);
        assert_int_equal(due, (n % 5) == 0);
        if (!due) {
            assert_memory_equal(&o, &sentinel, sizeof o);    /* out untouched */
        } else {
            assert_true(o.rail_fault_mask == 0U);   /* written: no fault, not 0xA5 */
        }
    }
    /* Reset in mid-period: counting restarts from 1. */
    for (int n = 1; n <= 3; n++) {
        assert_false(sigcond_sample(&sc, counts, &o));
    }
    sigcond_reset(&sc);
    for (int n = 1; n <= 12; n++) {
        assert_int_equal(sigcond_sample(&sc, counts, &o), (n % 5) == 0);
    }
    /* Init as well. */
    sigcond_init(&sc);
    for (int n = 1; n <= 12; n++) {
        assert_int_equal(sigcond_sample(&sc, counts, &o), (n % 5) == 0);
    }
}

/* Fault injection: which channel goes to which count at which sample (1-based). */
typedef struct { int n; unsigned ch; uint16_t counts; } fault_t;
static const fault_t faults[] = {
    { 1, HAL_CH_ACC_R, 0U },          /* before any good sample: held value is 0      */
    { 2, HAL_CH_ACC_R, 65535U },
    { 5, HAL_CH_LLV, 65535U },        /* on the output sample itself: in that output  */
    { 6, HAL_CH_RLV, 0U },            /* first sample of the next window              */
    { 12, HAL_CH_VREL_L, 327U },      /* low limit, inclusive                         */
    { 13, HAL_CH_VREL_L, 328U },      /* just inside: a good sample                   */
    { 17, HAL_CH_VREL_R, 65208U },    /* high limit, inclusive                        */
    { 18, HAL_CH_VREL_R, 65207U },    /* just inside: a good sample                   */
    { 400, HAL_CH_ACC_L, 65535U },    /* a burst across three windows                 */
    { 401, HAL_CH_ACC_L, 65535U }, { 402, HAL_CH_ACC_L, 65535U }, { 403, HAL_CH_ACC_L, 0U },
    { 404, HAL_CH_ACC_L, 0U }, { 405, HAL_CH_ACC_L, 0U }, { 406, HAL_CH_ACC_L, 65535U },
    { 407, HAL_CH_ACC_L, 65535U }, { 408, HAL_CH_ACC_L, 65535U }, { 409, HAL_CH_ACC_L, 65535U },
    { 410, HAL_CH_ACC_L, 65535U }, { 411, HAL_CH_ACC_L, 65535U },
    { 733, HAL_CH_LLV, 0U }, { 733, HAL_CH_RLV, 65535U }, { 733, HAL_CH_VREL_L, 0U },
    { 733, HAL_CH_VREL_R, 65535U }, { 733, HAL_CH_ACC_L, 0U }, { 733, HAL_CH_ACC_R, 100U },
};
#define N_FAULTS (sizeof faults / sizeof faults[0])

static bool is_accel(unsigned ch)
{
    return (ch == HAL_CH_ACC_L) || (ch == HAL_CH_ACC_R);
}

/* Short rail bursts: on the displacement and velocity channels a fault, held at the last
 * good value; on the accelerometers (every burst here is far shorter than
 * SIGCOND_OVERRANGE_MAX_SAMPLES) an over-range, used as read and not a fault. */
static void test_rail_fault_hold_last_good(void **state)
{
    (void)state;
    static sigcond_t with_faults, held_by_hand;
    ref_chain_t ref;
    uint16_t last_good[NCH];
    unsigned masks_seen = 0, ovr_seen = 0;
    unsigned window_bits = 0, window_ovr = 0;
    double worst_eu = 0.0, worst_v = 0.0;
    sigcond_init(&with_faults);
    sigcond_init(&held_by_hand);
    ref_init(&ref);
    for (unsigned ch = 0; ch < NCH; ch++) {
        last_good[ch] = 32768U;      /* mid-scale = 0 in every unit */
    }
    for (int n = 1; n <= 3000; n++) {
        uint16_t counts[NCH], held[NCH];
        unsigned expect_bits = 0, expect_ovr = 0;
        sigcond_out_t a, b;
        ref_out_t r;
        memset(&a, 0, sizeof a);
        memset(&b, 0, sizeof b);
        gen_counts(n, counts);
        for (size_t k = 0; k < N_FAULTS; k++) {
            if (faults[k].n == n) {
                counts[faults[k].ch] = faults[k].counts;
            }
        }
        for (unsigned ch = 0; ch < NCH; ch++) {
            held[ch] = counts[ch];
            if (!ref_is_rail(counts[ch])) {
                last_good[ch] = counts[ch];
            } else if (is_accel(ch)) {
                expect_ovr |= 1U << ch;          /* passed through, in both chains */
            } else {
                held[ch] = last_good[ch];
                expect_bits |= 1U << ch;
            }
        }
        window_bits |= expect_bits;
        window_ovr |= expect_ovr;
        bool da = sigcond_sample(&with_faults, counts, &a);
        bool db = sigcond_sample(&held_by_hand, held, &b);
        bool dr = ref_sample(&ref, counts, &r);
        assert_int_equal(da, db);
        assert_int_equal(da, dr);
        if (da) {
            /* A fault never reaches the filters: bit-identical to feeding the last good
             * counts by hand; only the fault mask differs. */
            assert_memory_equal(a.d_um, b.d_um, sizeof a.d_um);
            assert_memory_equal(a.vrel_umps, b.vrel_umps, sizeof a.vrel_umps);
            assert_memory_equal(a.vabs_umps, b.vabs_umps, sizeof a.vabs_umps);
            assert_int_equal(b.rail_fault_mask, 0U);
            assert_int_equal(b.overrange_mask, window_ovr);
            check_out(&a, &r, &worst_eu, &worst_v);   /* includes both masks */
            assert_int_equal(a.rail_fault_mask, window_bits);
            assert_int_equal(a.overrange_mask, window_ovr);
            masks_seen |= a.rail_fault_mask;
            ovr_seen |= a.overrange_mask;
            window_bits = 0;
            window_ovr = 0;
        }
        /* Spot checks of the expected masks (windows: samples 5k-4 .. 5k). */
        if (!da) {
            /* not an output sample */
        } else if (n == 5) {
            assert_int_equal(a.rail_fault_mask, 1U << HAL_CH_LLV);
            assert_int_equal(a.overrange_mask, 1U << HAL_CH_ACC_R);
        } else if (n == 10) {
            assert_int_equal(a.rail_fault_mask, 1U << HAL_CH_RLV);
        } else if (n == 15) {
            assert_int_equal(a.rail_fault_mask, 1U << HAL_CH_VREL_L);
        } else if (n == 20) {
            assert_int_equal(a.rail_fault_mask, 1U << HAL_CH_VREL_R);
        } else if (n == 25) {
            assert_int_equal(a.rail_fault_mask | a.overrange_mask, 0U);
        } else if ((n == 400) || (n == 405) || (n == 410) || (n == 415)) {
            assert_int_equal(a.rail_fault_mask, 0U);
            assert_int_equal(a.overrange_mask, 1U << HAL_CH_ACC_L);
        } else if (n == 420) {
            assert_int_equal(a.rail_fault_mask | a.overrange_mask, 0U);
        } else if (n == 735) {
            assert_int_equal(a.rail_fault_mask, 0x0FU);
            assert_int_equal(a.overrange_mask, 0x30U);
        } else if (n == 740) {
            assert_int_equal(a.rail_fault_mask | a.overrange_mask, 0U);
        }
    }
    assert_int_equal(masks_seen, 0x0FU);
    assert_int_equal(ovr_seen, 0x30U);
}

/* An accelerometer on its rail: an over-range for SIGCOND_OVERRANGE_MAX_SAMPLES samples
 * (used as read), a fault from the next one on (held at the last good value), and a good
 * sample ends the run, so the next burst is an over-range again. */
static void test_accel_overrange_then_fault(void **state)
{
    (void)state;
    static sigcond_t sc;
    ref_chain_t ref;
    double worst_eu = 0.0, worst_v = 0.0;
    const int start = 1001, fault_from = start + (int)SIGCOND_OVERRANGE_MAX_SAMPLES;
    const int end = start + 300;               /* 300 rail samples on ACC_L */
    int first_fault = 0, last_ovr = 0, second_ovr = 0;
    sigcond_init(&sc);
    ref_init(&ref);
    for (int n = 1; n <= 2000; n++) {
        uint16_t counts[NCH];
        sigcond_out_t o;
        ref_out_t r;
        gen_counts(n, counts);
        if ((n >= start) && (n < end)) {
            counts[HAL_CH_ACC_L] = (n % 2) ? 65535U : 65300U;   /* both inside the rail band */
        }
        if ((n >= 1600) && (n < 1610)) {
            counts[HAL_CH_ACC_L] = 0U;          /* a second, short burst after good samples */
        }
        bool due = sigcond_sample(&sc, counts, &o);
        assert_int_equal(due, ref_sample(&ref, counts, &r));
        if (due) {
            check_out(&o, &r, &worst_eu, &worst_v);
            if ((o.rail_fault_mask & (1U << HAL_CH_ACC_L)) && (first_fault == 0)) {
                first_fault = n;
            }
            if (o.overrange_mask & (1U << HAL_CH_ACC_L)) {
                if (n < 1600) {
                    last_ovr = n;
                } else if (second_ovr == 0) {
                    second_ovr = n;
                }
            }
            assert_false((o.rail_fault_mask | o.overrange_mask) & (1U << HAL_CH_ACC_R));
        }
    }
    /* Sample fault_from (the 51st rail sample) is in the window that ends at the next
     * multiple of 5; the last over-range sample, fault_from - 1, in the window before or
     * the same one. */
    assert_int_equal(first_fault, ((fault_from + 4) / 5) * 5);
    assert_int_equal(last_ovr, ((fault_from - 1 + 4) / 5) * 5);
    assert_int_equal(second_ovr, 1600);
}

static void test_rail_from_power_up_holds_zero(void **state)
{
    (void)state;
    static sigcond_t sc;
    ref_chain_t ref;
    ref_out_t r;
    double worst_eu = 0.0, worst_v = 0.0;
    uint16_t counts[NCH];
    sigcond_out_t o;
    sigcond_init(&sc);
    ref_init(&ref);
    /* Every channel on a rail from the first sample: the displacement and velocity
     * channels see 0 (their initial last good value), so those outputs are exactly 0 and
     * faults from the start; the accelerometers are over range for their first
     * SIGCOND_OVERRANGE_MAX_SAMPLES samples, then faults held at 0. */
    for (int n = 1; n <= 1000; n++) {
        for (unsigned ch = 0; ch < NCH; ch++) {
            counts[ch] = (((unsigned)n + ch) % 2U) ? 0U : 65535U;
        }
        bool due = sigcond_sample(&sc, counts, &o);
        assert_int_equal(due, ref_sample(&ref, counts, &r));
        if (due) {
            check_out(&o, &r, &worst_eu, &worst_v);
            for (unsigned s = 0; s < 2; s++) {
                assert_int_equal(o.d_um[s], 0);
                assert_int_equal(o.vrel_umps[s], 0);
            }
            if (n <= (int)SIGCOND_OVERRANGE_MAX_SAMPLES) {
                assert_int_equal(o.rail_fault_mask, 0x0FU);
                assert_int_equal(o.overrange_mask, 0x30U);
            } else if (n > (int)SIGCOND_OVERRANGE_MAX_SAMPLES + 5) {
                assert_int_equal(o.rail_fault_mask, 0x3FU);
                assert_int_equal(o.overrange_mask, 0U);
            } else {
                /* the window in which the run turns into a fault */
            }
        }
    }
    /* A constant good value then comes through with DC gain 1: about 4 V on the LVDT
     * (counts 45875 = 3.99963 V = 19998.2 um) reads that value within the 0.5 LSB of
     * its rounding; the other displacement and velocity channels stay at exactly 0, and
     * v_abs decays from what the over-range fed the integrators as the reference's does. */
    for (unsigned ch = 0; ch < NCH; ch++) {
        counts[ch] = 32768U;
    }
    counts[HAL_CH_LLV] = volts_to_counts(4.0);
    for (int n = 1; n <= 1000; n++) {
        bool due = sigcond_sample(&sc, counts, &o);
        assert_int_equal(due, ref_sample(&ref, counts, &r));
        if (due) {
            check_out(&o, &r, &worst_eu, &worst_v);
            assert_int_equal(o.rail_fault_mask, 0U);
        }
    }
    {
        double v_s = CS_CAL_BOX_DIVIDER * ((double)counts[HAL_CH_LLV] * CS_CAL_ADC_FULL_SCALE_MV * 1e-3 / 65536.0
                                           - CS_CAL_BOX_OFFSET_MV * 1e-3);
        assert_true(fabs((double)o.d_um[0] - v_s * CS_CAL_DISP_UM_PER_V) <= 0.5);
        assert_int_equal(o.d_um[1], 0);
        assert_int_equal(o.vrel_umps[0], 0);
    }
}

static void test_reset_equals_init_and_null(void **state)
{
    (void)state;
    static sigcond_t a, b;
    uint16_t counts[NCH];
    sigcond_out_t oa, ob, sentinel;
    sigcond_init(&a);
    for (int n = 0; n < 777; n++) {
        gen_counts(n, counts);
        (void)sigcond_sample(&a, counts, &oa);
    }
    sigcond_reset(&a);
    sigcond_init(&b);
    for (int n = 0; n < 2000; n++) {
        gen_counts(n + 5000, counts);
        bool da = sigcond_sample(&a, counts, &oa);
        bool db = sigcond_sample(&b, counts, &ob);
        assert_int_equal(da, db);
        if (da) {
            assert_out_equal(&oa, &ob);
        }
    }
    /* NULL arguments: false, nothing written, the period count does not advance. */
    memset(&sentinel, 0x5A, sizeof sentinel);
    memcpy(&oa, &sentinel, sizeof oa);
    sigcond_init(&a);
    for (int n = 1; n <= 4; n++) {
        assert_false(sigcond_sample(&a, counts, &oa));
    }
    assert_false(sigcond_sample(NULL, counts, &oa));
    assert_false(sigcond_sample(&a, NULL, &oa));
    assert_false(sigcond_sample(&a, counts, NULL));
    assert_memory_equal(&oa, &sentinel, sizeof oa);
    assert_true(sigcond_sample(&a, counts, &oa));     /* still the 5th sample */
    sigcond_init(NULL);
    sigcond_reset(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_chain_vs_reference),
        cmocka_unit_test(test_decimation_phase),
        cmocka_unit_test(test_rail_fault_hold_last_good),
        cmocka_unit_test(test_accel_overrange_then_fault),
        cmocka_unit_test(test_rail_from_power_up_holds_zero),
        cmocka_unit_test(test_reset_equals_init_and_null),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
