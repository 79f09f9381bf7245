/* SPDX-License-Identifier: Apache-2.0 */
/* test_hsac.c — one side's controller (hsac.c) against a double-precision model of
 * hsac.h written here: skyhook, no-jerk skyhook (tanh), Marcu's 5 s moving means, 1 s
 * peak counter and Tables 8.3/8.4, the slewed multiplier, the frequency factor, the
 * predicted travel, Eq. 8.2 capped at the passive current and the rattle-space current
 * from the measured d on the predicted stroke velocity, I = max(I_nj, I_es).
 * Bounds (the modules' own, carried through): current exact in off/on, within 0.5 mA in
 * sa, 1 mA in nj; in hsac 3 mA (the rattle term's 3000/K_F + 0.5) plus, relative,
 * 2.5e-3 of the current (b_sky's, below) and
 * 0.6 mm/s of V_o over V_o (its rounding); b_sky within 1 N*s/m + 2e-3 of its value
 * (the frequency factor's 7e-4 and the slewed multiplier's 1e-3). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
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

/* Returns m_mean * m_peak for the step with displacement d_m. */
static double ref_sched_step(ref_sched_t *r, double d_m)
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
    return m_mean * ref_t84(count);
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

/* Rattle space (endstop.h): m v^2 / (2 s) - k (x_lim + x) / 2 over K_F, SI units. */
static double ref_rattle_a(double dp, double vrel)
{
    const double m = 926.0, k = 33000.0, xlim = 0.025, smin = 0.001;
    double x, sp, v;
    if (vrel == 0.0) {
        return 0.0;
    }
    x = fmin(fmax((vrel > 0.0) ? dp : -dp, -1.0), xlim);
    sp = xlim - x;
    if (sp < smin) {
        return 2.0;
    }
    v = fmin(fabs(vrel), 1.4);
    return ref_clip_a((m * v * v / (2.0 * sp) - k * (xlim + x) / 2.0) / 1200.0);
}

/* The stop's need (endstop.h): on the stop, the damper force that keeps the strike at or
 * below the elastomer's alone, F_stop(e_f) - F_stop(e) with W(e_f) = W(e) + m v^2 / 2,
 * F_stop = k1 e + k3 e^3, W = k1 e^2 / 2 + k3 e^4 / 4, over K_F, SI units; e from d_pred. */
static double ref_stop_need_a(double dp, double v)
{
    const double m = 926.0, k1 = 2e5, k3 = 2e9;
    const double e = fmin(fmax(fabs(dp) - 0.025, 0.0), 0.05);
    const double vc = fmin(fabs(v), 1.4);
    const double t = k1 * e * e / 2.0 + k3 * e * e * e * e / 4.0 + m * vc * vc / 2.0;
    const double y = (sqrt(k1 * k1 + 4.0 * k3 * t) - k1) / k3;
    const double ef = sqrt(y);
    return ref_clip_a((ef * (k1 + k3 * y) - e * (k1 + k3 * e * e)) / 1200.0);
}

/* Frequency factor (freq_gain.h) and slewed multiplier (schedule.h), in double. */
typedef struct { double ms_v, ms_a, m, f_slow, zf; int hold; } ref_hsac_t;

static double ref_freq(ref_hsac_t *r, double vabs_umps, double acc_umps2)
{
    const double alpha = 1.0 / 1024.0, w_ref = 2.0 * M_PI * 3.5;
    /* The clips of freq_gain.h: |v| <= 2^22 um/s, |a| <= 2^24 um/s^2. */
    const double a = fmin(fmax(acc_umps2, -16777216.0), 16777216.0);
    vabs_umps = fmin(fmax(vabs_umps, -4194304.0), 4194304.0);
    r->ms_v += alpha * (vabs_umps * vabs_umps - r->ms_v);
    r->ms_a += alpha * (a * a - r->ms_a);
    return (r->ms_v > 0.0) ? fmin(fmax(sqrt(r->ms_a / r->ms_v) / w_ref, 0.2), 1.0) : 1.0;
}

/* The passive-force ceiling (ceiling.h): f_slow, a mean over 64 steps of f (of 0.2 while
 * the velocity mean is below (5 mm/s)^2), lifts the cap 5800 |v| / K_F from f_slow 0.7 to
 * 0.9. Returns the cap, A; *w the lift. */
static double ref_ceiling_a(ref_hsac_t *r, double f, double vrel_mps, double *w)
{
    const double f_e = (r->ms_v >= 25e6) ? f : 0.2;
    const double cap = fmin(5800.0 * fabs(vrel_mps) / 1200.0, 2.0);
    r->f_slow += (f_e - r->f_slow) / 64.0;
    *w = fmin(fmax((r->f_slow - 0.7) / 0.2, 0.0), 1.0);
    return cap + (2.0 - cap) * *w;
}

/* The bump event (bump_event.h): z_f += 5 ms v_f - z_f / 60, v_f = v_abs - v_rel clipped
 * to 2^22 um/s; an event where |z_f| >= 20 mm with |v_f| >= 0.15 m/s, held 100 steps.
 * Returns whether it holds this step; *edge where |z_f| is within the firmware's 30 nm of
 * the threshold on a step fast enough to start one (the firmware may then decide
 * either way). */
static bool ref_bump_event(ref_hsac_t *r, double vabs_umps, double vrel_umps, bool *edge)
{
    const double vf = fmin(fmax((vabs_umps - vrel_umps) * 1e-6, -4.194304), 4.194304);
    bool active = false;
    r->zf += 0.005 * vf - r->zf / 60.0;
    *edge = (fabs(fabs(r->zf) - 0.020) <= 30e-9) && (fabs(vf) >= 0.15);
    if ((fabs(r->zf) >= 0.020) && (fabs(vf) >= 0.15)) {
        r->hold = 100;
    }
    if (r->hold > 0) {
        active = true;
        r->hold--;
    }
    return active;
}

/* The slew's steps are floor(m / 128) and floor(m / 1024) in Q16 (schedule.h). */
static double ref_slew(ref_hsac_t *r, double target)
{
    const double rise = floor(r->m * 65536.0 / 128.0) / 65536.0;
    const double fall = floor(r->m * 65536.0 / 1024.0) / 65536.0;
    target = fmin(fmax(target, 1.0), 60.0);
    r->m = (target > r->m) ? r->m + fmin(target - r->m, rise) : r->m - fmin(r->m - target, fall);
    return r->m;
}

/* A road-like trajectory: two sines, a slow lean and bursts that reach the endstop
 * zone, some of them the stops (25 mm); velocities consistent with d and a cab velocity
 * out of phase with it, with a 1.2 Hz part (the cab on the road) so that the frequency
 * factor moves between its clips. */
static void trajectory(long k, double *d, double *vrel, double *vabs, double *acc)
{
    double t = k / 200.0;
    double lean = 0.006 * sin(2 * M_PI * 0.05 * t);
    double burst = (fmod(t, 7.0) < 1.5) ? 0.012 : ((fmod(t, 11.0) > 9.5) ? 0.026 : 0.004);
    /* the cab's velocity lags the stroke, but leads it in the bursts onto the stops, so
     * that the skyhook level asks for nothing on some of those steps */
    double ph = (burst > 0.02) ? -1.0 : 1.0;
    double w1 = 2 * M_PI * 3.7, w2 = 2 * M_PI * 1.3;
    *d = lean + burst * sin(w1 * t) + 0.003 * sin(w2 * t);
    *vrel = burst * w1 * cos(w1 * t) + 0.003 * w2 * cos(w2 * t);
    *vabs = 0.5 * burst * w1 * cos(w1 * t - ph) + 0.02 * sin(2 * M_PI * 0.4 * t)
            + 0.1 * sin(2 * M_PI * 1.2 * t);
    *acc = -0.5 * burst * w1 * w1 * sin(w1 * t - ph) + 0.02 * 2 * M_PI * 0.4 * cos(2 * M_PI * 0.4 * t)
           + 0.1 * 2 * M_PI * 1.2 * cos(2 * M_PI * 1.2 * t);
}

static void run_mode(cs_mode_t mode, uint32_t bsky, uint16_t vo)
{
    static hsac_side_t side;
    static ref_sched_t ref;
    ref_hsac_t rh = { 0.0, 0.0, 1.0, 1.0, 0.0, 0 };
    cs_config_t cfg;
    config_defaults(&cfg);
    cfg.mode = mode;
    cfg.bsky_nspm = bsky;
    cfg.vo_mmps = vo;
    hsac_init(&side);
    memset(&ref, 0, sizeof ref);
    int endstop_steps = 0, scheduled_steps = 0, scaled_steps = 0, predicted_steps = 0;
    int capped_steps = 0, lifted_steps = 0, ramp_steps = 0, released_steps = 0;
    int floored_steps = 0, event_steps = 0, undecided_steps = 0, undecided_left = 0;
    int eq82_capped_steps = 0, need_full_steps = 0, need_graded_steps = 0, beyond_steps = 0;
    int nj_cut_steps = 0;
    double v_prev = 0.0;
    for (long k = 0; k < 6000; k++) {
        double d, vrel, vabs, acc;
        trajectory(k, &d, &vrel, &vabs, &acc);
        int32_t d_um = (int32_t)lround(d * 1e6);
        int32_t vrel_umps = (int32_t)lround(vrel * 1e6);
        int32_t vabs_umps = (int32_t)lround(vabs * 1e6);
        int32_t acc_umps2 = (int32_t)lround(acc * 1e6);
        double dq = d_um * 1e-6, vq = vrel_umps * 1e-6, aq = vabs_umps * 1e-6;
        double m = ref_slew(&rh, ref_sched_step(&ref, dq));
        double f = ref_freq(&rh, (double)vabs_umps, (double)acc_umps2);
        double w_ceil = 0.0;
        const double cap_a = ref_ceiling_a(&rh, f, vq, &w_ceil);
        bool edge;
        const bool event = ref_bump_event(&rh, (double)vabs_umps, (double)vrel_umps, &edge);
        undecided_left = edge ? 101 : ((undecided_left > 0) ? undecided_left - 1 : 0);
        double want_a, want_bsky = bsky, tol_ma = 1.1, i_es = 0.0, i_nj = 0.0;
        switch (mode) {
        case CS_MODE_OFF: want_a = 0.0; tol_ma = 0.0; break;
        case CS_MODE_ON: want_a = cfg.on_current_ma / 1000.0; tol_ma = 0.0; break;
        case CS_MODE_SA: want_a = ref_sa_a(bsky, 1200.0, aq, vq); tol_ma = 0.5 + 1e-9; break;
        case CS_MODE_NJ: want_a = ref_nj_a(bsky, vo * 1e-3, 1200.0, aq, vq); tol_ma = 1.0; break;
        default:
        {
            const double dp = dq + vq * 0.025;
            const double w = fmin(fmax((fabs(dp) - 0.012) / 0.003, 0.0), 1.0);
            const double vo_eff = fmin(vo / fmax(f, 0.25), 10000.0);
            want_bsky = bsky * (1.0 + (m - 1.0) * w) * f;
            const double i_nj_free = ref_nj_a(want_bsky, vo_eff * 1e-3, 1200.0, aq, vq);
            const double cap_nj = cap_a + (2.0 - cap_a) * w;   /* lifted near the stops */
            i_nj = fmin(i_nj_free, cap_nj);
            const double i_nj_uncut = i_nj;
            /* the stroke 50 ms ahead where it speeds up (hsac.h), not on the first step */
            const double vp = vq + 10.0 * (vq - v_prev);
            const double vr = ((k > 0) && (((vq > 0.0) && (v_prev > 0.0) && (vp > vq))
                                           || ((vq < 0.0) && (v_prev < 0.0) && (vp < vq))))
                              ? fmin(fmax(vp, -4.194304), 4.194304) : vq;
            /* the rattle term from the measured d, capped inside 8 mm of d_pred */
            const double i_rattle = (fabs(dp) < 0.008) ? fmin(ref_rattle_a(dq, vr), cap_a)
                                                       : ref_rattle_a(dq, vr);
            /* On the stop and moving into it (measured d): the stop's need on d_pred and on
             * the stroke 25 ms ahead, v + 5 (v - v_prev), 0 where that has reversed (not
             * extrapolated on the first step); a free-running extension beyond 10 mm of
             * d_pred: at least the passive current. */
            const bool on_stop = (abs(d_um) >= 25000) && (dq * vq > 0.0);
            const double vs_raw = (k > 0) ? vq + 5.0 * (vq - v_prev) : vq;
            const double vs = (vs_raw * vq > 0.0) ? fmin(fmax(vs_raw, -4.194304), 4.194304) : 0.0;
            const double i_need = on_stop ? ref_stop_need_a(dp, vs) : 0.0;
            /* the boundaries in integer um, as the firmware has them (25000e-6 < 0.025) */
            const long dp_um = d_um + lround(vrel_umps * 0.025);
            const double i_pass = fmin(5800.0 * fabs(vq) / 1200.0, 2.0);
            const double i_floor = ((dp_um >= 10000L) && (vq > 0.0)) ? i_pass : 0.0;
            /* a bump event, off the stop: at least 1.5 x the passive current (rounded
             * down), 2 A while |z_f| >= 28 mm (the excursion beyond the stops) */
            const bool beyond = event && (fabs(rh.zf) >= 0.028);
            const double i_event = beyond ? 2.0
                                 : event ? fmin(floor(1.5 * fmin(5800.0 * fabs(vq) / 1.2,
                                                                 2000.0)) / 1000.0, 2.0)
                                         : 0.0;
            if (event && (fabs(fabs(rh.zf) - 0.028) <= 30e-9)) {
                undecided_left = (undecided_left > 1) ? undecided_left : 1;
            }
            /* Eq. 8.2 up to the passive current (hsac.h, change 10) */
            const double i_es_82 = fmax(fmin(ref_es_a(dp, vq), i_pass), i_rattle);
            i_es = on_stop ? i_need : fmax(fmax(i_es_82, i_floor), i_event);
            i_nj = on_stop ? fmin(i_nj, i_need) : i_nj;   /* the need is the whole command */
            released_steps += (on_stop && (i_es_82 > fmax(i_need, i_nj) + 0.01)) ? 1 : 0;
            need_full_steps += (on_stop && (i_need >= 1.999)) ? 1 : 0;
            need_graded_steps += (on_stop && (i_need > 0.01) && (i_need < 1.99)) ? 1 : 0;
            beyond_steps += (!on_stop && beyond && (i_nj < 1.99)) ? 1 : 0;
            nj_cut_steps += (on_stop && (i_nj_uncut > i_need + 0.01)) ? 1 : 0;
            floored_steps += (!on_stop && (i_floor > fmax(i_es_82, i_nj) + 0.01)) ? 1 : 0;
            event_steps += (!on_stop && (i_event > fmax(fmax(i_es_82, i_floor), i_nj) + 0.01))
                           ? 1 : 0;
            predicted_steps += (ref_rattle_a(dq, vr) > ref_rattle_a(dq, vq) + 0.01) ? 1 : 0;
            eq82_capped_steps += (!on_stop && (ref_es_a(dp, vq) > fmax(fmax(i_pass, i_rattle),
                                                                       i_nj) + 0.01)) ? 1 : 0;
            want_a = fmax(i_nj, i_es);
            tol_ma = 3.0 + want_a * 1000.0 * (2.5e-3 + 0.6 / vo_eff);
            /* The ceiling's own bounds (ceiling.h): the cap within 5800 / 2400 + 0.5 mA, and
             * near or inside the ramp its lift off by f_slow's 2e-3 (the truncated mean)
             * plus f's 7e-4 + 3 LSB, over the ramp's 0.2: 0.0135 of the lift's range. */
            tol_ma += 5800.0 / 2400.0 + 1.65;
            /* the event's 1.5 x the passive current's bound, and its floor */
            tol_ma += event ? 1.5 * (5800.0 / 2400.0 + 0.5) + 1.0 : 0.0;
            /* the stop's need: its bound (endstop.h, 500 / K_F + 0.5 mA), and d_pred's
             * rounding by at most 0.5 um, which moves the need by at most k1 * 0.5 um =
             * 0.1 N where it is below I_sat (its slope in e is at most k1, at e = 0) */
            tol_ma += on_stop ? 500.0 / 1200.0 + 0.5 + 0.1 / 1.2 : 0.0;
            if ((rh.f_slow > 0.7 - 2.7e-3) && (rh.f_slow < 0.9 + 2.7e-3)) {
                tol_ma += 0.0135 * (2000.0 - fmin(5800.0 * fabs(vq) / 1.2, 2000.0));
                ramp_steps++;
            }
            capped_steps += (i_nj_free > cap_nj + 0.01) ? 1 : 0;
            lifted_steps += (w_ceil >= 1.0) ? 1 : 0;   /* the first steps: f_slow from 1.0 */
            scheduled_steps += ((w > 0.0) && (m > 1.05)) ? 1 : 0;
            scaled_steps += ((f > 0.25) && (f < 0.95)) ? 1 : 0;
            break;
        }
        }
        hsac_out_t out;
        v_prev = vq;
        hsac_step(&side, &cfg, d_um, vrel_umps, vabs_umps, acc_umps2, &out);
        /* the excursion runs in every mode, within 30 nm of the model (bump_event.h) */
        if (fabs(side.bump.zf_nm * 1e-9 - rh.zf) > 30e-9) {
            fail_msg("mode %d step %ld: z_f %d nm, model %.3f nm", mode, k,
                     (int)side.bump.zf_nm, rh.zf * 1e9);
        }
        if ((mode == CS_MODE_HSAC) && (undecided_left > 0)) {
            undecided_steps++;           /* an event decided within the bound of 20 mm */
        } else if (fabs(out.current_ma - want_a * 1000.0) > tol_ma ||
            fabs(out.bsky_nspm - want_bsky) > 1.0 + want_bsky * 2e-3) {
            fail_msg("mode %d step %ld: got %u mA b_sky %u, want %.2f mA b_sky %.1f", mode, k,
                     out.current_ma, out.bsky_nspm, want_a * 1000.0, want_bsky);
        }
        if (fabs(out.f_q16 / 65536.0 - f) > 7e-4 * f + 3.0 / 65536.0) {
            fail_msg("step %ld: f %.6f, model %.6f", k, out.f_q16 / 65536.0, f);
        }
        assert_true(fabs(out.m_q16 / 65536.0 - m) <= 1e-3 * m);
        if (mode == CS_MODE_HSAC) {
            /* the flag follows the level that set the current, away from ties */
            if (fabs(i_es - i_nj) > 0.01) {
                assert_int_equal(out.endstop_active, i_es > i_nj);
            }
            endstop_steps += out.endstop_active ? 1 : 0;
        } else {
            assert_false(out.endstop_active);
        }
    }
    assert_true(undecided_steps < 300);
    if (mode == CS_MODE_HSAC) {
        /* the trajectory exercises every level */
        print_message("  hsac: endstop %d, scheduled %d, frequency-scaled %d, velocity-predicted"
                      " %d, skyhook capped %d, ceiling lifted %d, in its ramp %d, on the stop"
                      " below Eq. 8.2 %d (the stop's need 2 A %d, graded %d; skyhook cut to"
                      " it %d), extension floor %d, bump event %d (beyond the stops %d),"
                      " Eq. 8.2 capped %d (undecided %d) steps of 6000\n",
                      endstop_steps, scheduled_steps, scaled_steps, predicted_steps,
                      capped_steps, lifted_steps, ramp_steps, released_steps, need_full_steps,
                      need_graded_steps, nj_cut_steps, floored_steps, event_steps, beyond_steps,
                      eq82_capped_steps, undecided_steps);
        assert_true(eq82_capped_steps > 5);
        assert_true(event_steps > 20);
        assert_true(beyond_steps > 10);

        assert_true(released_steps > 20);
        assert_true(floored_steps > 20);
        assert_true(capped_steps > 20);
        assert_true(ramp_steps > 100);
        assert_true(predicted_steps > 50);
        assert_true(endstop_steps > 0);
        assert_true(scheduled_steps > 100);
        assert_true(scaled_steps > 1000);
    }
}

/* n steps at a standing offset d_um, no motion (the window fills, the means stay empty);
 * *out is the last step's output. */
static void hold(hsac_side_t *side, const cs_config_t *cfg, int32_t d_um, int n,
                 hsac_out_t *out)
{
    for (int k = 0; k < n; k++) {
        hsac_step(side, cfg, d_um, 0, 0, 0, out);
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

/* Eq. 8.2 acts on the predicted travel d + v_rel * 25 ms, up to the stock damper's
 * current (change 10): at d = -14 mm compressing at 0.1 m/s (d_pred = -16.5 mm) it gives
 * 2 * (8750 * 0.0165^2 - 2) = 764 mA, held to 5800 * 0.1 / 1200 = 483 mA (the rattle
 * term: 926 * 0.01 / 0.022 = 421 N < the spring's 33000 * 0.039 / 2 = 644 N, none); on d
 * alone it would give nothing. The rattle term brakes a fast stroke from the measured d
 * to the stop: at d = 9.5 mm moving out at 0.3 m/s (a reversal: not extrapolated),
 * 926 * 0.09 / (2 * 0.0155) - 33000 * 0.0345 / 2 = 2119 N, 1766 mA, where Eq. 8.2 on
 * d_pred = 17 mm gives 1058 mA (the passive current 1450). */
static void test_acts_on_predicted_travel(void **state)
{
    (void)state;
    static hsac_side_t side;
    cs_config_t cfg;
    hsac_out_t out;
    config_defaults(&cfg);
    hsac_init(&side);
    hsac_step(&side, &cfg, -14000, -100000, 0, 0, &out);
    assert_int_equal(out.current_ma, 483U);
    assert_true(out.endstop_active);
    hsac_step(&side, &cfg, 9500, 300000, 0, 0, &out);
    assert_true(abs((int)out.current_ma - 1766) <= 3);   /* the rattle term's 3 mA */
    assert_true(out.endstop_active);
    /* Moving back toward the centre at 0.1 m/s (34.5 mm from the other stop: 926 * 0.01
     * / 0.069 = 134 N < the spring's 256 N; Eq. 8.2 moving away): no endstop current. */
    hsac_step(&side, &cfg, 9500, -100000, 0, 0, &out);
    assert_int_equal(out.current_ma, 0U);
    assert_false(out.endstop_active);
}

/* Entering Zone 2 never drops the current: max() over the two levels. At d_pred = -17 mm
 * compressing slowly (0.04 m/s: d = -16 mm) Eq. 8.2 gives 2 * (8750 * 0.017^2 - 2) =
 * 1.0575 A, held to the passive 5800 * 0.04 / 1200 = 193 mA, and the rattle term nothing
 * (926 * 0.0016 / 0.018 = 82 N < the spring's 677 N): with a slow cab the endstop level
 * sets the current (no-jerk: 50000 * 0.01 * tanh(0.4) / 1200 = 158 mA), with a fast one
 * no-jerk does (2 A: 3.2 A clipped), and the other level never pulls it down. */
static void test_entering_zone2_never_drops_current(void **state)
{
    (void)state;
    static hsac_side_t side;
    cs_config_t cfg;
    config_defaults(&cfg);
    hsac_init(&side);
    hsac_out_t slow, fast;
    /* An acceleration of 0.5 g with these velocities reads as a fast motion: f = 1. */
    hsac_step(&side, &cfg, -16000, -40000, -10000, -5000000, &slow);
    hsac_step(&side, &cfg, -16000, -40000, -200000, -5000000, &fast);
    assert_true(slow.endstop_active);
    assert_int_equal(slow.current_ma, 193U);
    assert_false(fast.endstop_active);
    assert_int_equal(fast.current_ma, 2000U);
}

/* The schedule acts only near the stops: with a standing offset of 7 mm for 5 s
 * (Table 8.3: m_mean = 5 + 15 * 0.5 / 6.5) the slewed multiplier has risen, but b_sky
 * at |d_pred| <= 12 mm is the nominal one times f; at 15 mm and beyond it is m times
 * that; in between, linear. */
static void test_schedule_acts_near_the_stops(void **state)
{
    (void)state;
    static hsac_side_t side;
    cs_config_t cfg;
    hsac_out_t out;
    double m, f;
    config_defaults(&cfg);
    hsac_init(&side);
    hold(&side, &cfg, 7000, 1000, &out);
    m = out.m_q16 / 65536.0;
    assert_true(fabs(out.m_mean_q16 / 65536.0 - (5.0 + 15.0 * 0.5 / 6.5)) < 1e-4);
    assert_true(fabs(m - (5.0 + 15.0 * 0.5 / 6.5)) < 1e-3);   /* risen within 5 s */
    hsac_step(&side, &cfg, 7000, 0, 0, 0, &out);
    f = out.f_q16 / 65536.0;
    assert_true(fabs(out.bsky_nspm - 50000.0 * f) <= 1.0);
    hsac_step(&side, &cfg, 15000, 0, 0, 0, &out);
    m = out.m_q16 / 65536.0;
    f = out.f_q16 / 65536.0;
    assert_true(fabs(out.bsky_nspm - 50000.0 * m * f) <= 1.0 + 50000.0 * m * f * 1e-4);
    hsac_step(&side, &cfg, 13500, 0, 0, 0, &out);
    m = out.m_q16 / 65536.0;
    f = out.f_q16 / 65536.0;
    assert_true(fabs(out.bsky_nspm - 50000.0 * (1.0 + (m - 1.0) * 0.5) * f)
                <= 1.0 + 50000.0 * m * f * 1e-4);
}

/* The rattle term on the predicted stroke velocity: at d = 0 moving out at 0.1 m/s after
 * 0.05 m/s one step before, v_pred = 0.1 + 10 * 0.05 = 0.6 m/s: 926 * 0.36 / (2 * 0.025)
 * - 33000 * 0.025 / 2 = 6255 N, 2 A; on today's 0.1 m/s it would be 185 - 413 N, none.
 * A stroke slowing down or reversing is not extrapolated; the first step after init has
 * no history. */
static void test_rattle_on_predicted_velocity(void **state)
{
    (void)state;
    static hsac_side_t side;
    cs_config_t cfg;
    hsac_out_t out;
    config_defaults(&cfg);
    hsac_init(&side);
    hsac_step(&side, &cfg, 0, 100000, 0, 0, &out);      /* first step: v itself */
    assert_int_equal(out.current_ma, 0U);
    hsac_step(&side, &cfg, 0, 50000, 0, 0, &out);       /* slowing down: v itself */
    assert_int_equal(out.current_ma, 0U);
    hsac_step(&side, &cfg, 0, 100000, 0, 0, &out);      /* speeding up: 0.6 m/s */
    assert_int_equal(out.current_ma, 2000U);
    assert_true(out.endstop_active);
    hsac_step(&side, &cfg, 0, -50000, 0, 0, &out);      /* reversing: v itself */
    assert_int_equal(out.current_ma, 0U);
    hsac_reset(&side);
    hsac_step(&side, &cfg, 0, 100000, 0, 0, &out);      /* history forgotten */
    assert_int_equal(out.current_ma, 0U);
}

/* A corrupted history flag (a byte of 2, a bit flip away from 0) reads as "valid", defined
 * (the flag is a uint8_t; as a bool the load would be undefined, which the sanitizer build
 * catches): the same extrapolated 2 A as with the flag at 1. */
static void test_corrupted_history_flag_is_defined(void **state)
{
    (void)state;
    static hsac_side_t side;
    cs_config_t cfg;
    hsac_out_t out;
    const unsigned char two = 2U;
    static hsac_side_t valid;
    hsac_out_t out_valid;
    config_defaults(&cfg);
    hsac_init(&side);
    hsac_init(&valid);
    hsac_step(&side, &cfg, 0, 50000, 0, 0, &out);
    hsac_step(&valid, &cfg, 0, 50000, 0, 0, &out_valid);
    assert_int_equal(valid.vrel_prev_valid, 1);
    memcpy(&side.vrel_prev_valid, &two, 1U);
    hsac_step(&side, &cfg, 0, 100000, 0, 0, &out);      /* speeding up: 0.6 m/s */
    hsac_step(&valid, &cfg, 0, 100000, 0, 0, &out_valid);
    assert_int_equal(out.current_ma, 2000U);
    assert_int_equal(out.current_ma, out_valid.current_ma);
    assert_int_equal(out.bsky_nspm, out_valid.bsky_nspm);
    assert_int_equal(out.m_q16, out_valid.m_q16);
    assert_int_equal(out.f_q16, out_valid.f_q16);
    assert_int_equal(out.endstop_active, out_valid.endstop_active);
    assert_int_equal(side.vrel_prev_valid, 1);
}

/* The weight's clips: a zone far out (100 mm) ramps over at most 65.5 mm and is 1.0
 * beyond it; a zone at or below 12 mm is a step at the zone. With no motion f = 1 and
 * the slewed multiplier 1.0 + its first rise from the 7 mm offset of the window. */
static void test_schedule_weight_clips(void **state)
{
    (void)state;
    static hsac_side_t side;
    cs_config_t cfg;
    hsac_out_t out;
    config_defaults(&cfg);
    hsac_init(&side);
    hold(&side, &cfg, 7000, 1000, &out);
    side.endstop.zone_um = 100000;
    hsac_step(&side, &cfg, 90000, 0, 0, 0, &out);      /* beyond 12 + 65.5 mm: w = 1 */
    assert_true(fabs(out.bsky_nspm - 50000.0 * out.m_q16 / 65536.0) <= 1.0);
    hsac_step(&side, &cfg, 44768, 0, 0, 0, &out);      /* half way: (44768 - 12000) / 65535 */
    assert_true(fabs(out.bsky_nspm - 50000.0 * (1.0 + (out.m_q16 / 65536.0 - 1.0) * 0.5))
                <= 1.0 + 50000.0 * out.m_q16 / 65536.0 * 1e-4);
    side.endstop.zone_um = 5000;
    hsac_step(&side, &cfg, 6000, 0, 0, 0, &out);       /* past a low zone: w = 1 */
    assert_true(fabs(out.bsky_nspm - 50000.0 * out.m_q16 / 65536.0) <= 1.0);
    hsac_step(&side, &cfg, 4000, 0, 0, 0, &out);       /* before it: w = 0 */
    assert_int_equal(out.bsky_nspm, 50000U);
}

/* Extreme inputs: every int32 velocity jump (the 64-bit prediction, its clip) keeps the
 * current in range. */
static void test_extreme_velocity_steps(void **state)
{
    (void)state;
    static hsac_side_t side;
    static const int32_t vs[] = { INT32_MIN, INT32_MIN + 1, -1, 0, 1, INT32_MAX - 1, INT32_MAX };
    cs_config_t cfg;
    hsac_out_t out;
    config_defaults(&cfg);
    hsac_init(&side);
    for (size_t i = 0U; i < sizeof vs / sizeof vs[0]; i++) {
        for (size_t j = 0U; j < sizeof vs / sizeof vs[0]; j++) {
            hsac_step(&side, &cfg, vs[i], vs[i], vs[j], vs[j], &out);
            assert_true(out.current_ma <= CS_I_MAX_MA);
            hsac_step(&side, &cfg, vs[j], vs[j], vs[i], vs[i], &out);
            assert_true(out.current_ma <= CS_I_MAX_MA);
        }
    }
}

static void test_null_and_bad_mode(void **state)
{
    (void)state;
    static hsac_side_t side;
    cs_config_t cfg;
    hsac_out_t out = { 0 };
    config_defaults(&cfg);
    hsac_init(&side);
    hsac_step(NULL, &cfg, 0, 0, 0, 0, &out);
    hsac_step(&side, NULL, 0, 0, 0, 0, &out);
    hsac_step(&side, &cfg, 0, 0, 0, 0, NULL);
    cfg.mode = (cs_mode_t)9;
    out.current_ma = 77U;
    hsac_step(&side, &cfg, 16000, 100000, 100000, 0, &out);
    assert_int_equal(out.current_ma, 0);
    hsac_init(NULL);
    hsac_reset(NULL);
}

/* hsac_reset (O(1): the schedule's window is marked empty, not cleared) leaves a side
 * that behaves exactly like a freshly initialised one, also after more than a window of
 * history: every output field equal for longer than the 5 s window and the 1 s peak
 * memory, so every slot written before the reset comes round. */
static void test_reset_equals_init_after_history(void **state)
{
    (void)state;
    static hsac_side_t used;
    static hsac_side_t fresh;
    cs_config_t cfg;
    hsac_out_t o1;
    hsac_out_t o2;
    int k;
    config_defaults(&cfg);
    hsac_init(&used);
    for (k = 0; k < 1500; k++) {
        /* a stroke into the endstop zone every 50 steps, a lean of 8 mm otherwise */
        const int32_t d = ((k % 50) < 10) ? 17000 : 8000;
        const int32_t v = ((k % 50) < 5) ? 400000 : -100000;
        hsac_step(&used, &cfg, d, v, v / 2, ((k % 2) == 0) ? 3000000 : -3000000, &o1);
    }
    hsac_reset(&used);
    hsac_init(&fresh);
    for (k = 0; k < 1300; k++) {
        const int32_t d = ((k % 37) < 4) ? -16000 : 3000;
        const int32_t v = ((k % 37) < 2) ? -300000 : 50000;
        memset(&o1, 0, sizeof o1);
        memset(&o2, 0, sizeof o2);
        hsac_step(&used, &cfg, d, v, v / 3, -2 * v, &o1);
        hsac_step(&fresh, &cfg, d, v, v / 3, -2 * v, &o2);
        assert_memory_equal(&o1, &o2, sizeof o1);
    }
}

/* hsac_reset forgets the history but keeps the endstop configuration set after init
 * (the caller's setting: a zone of 17 mm stays 17 mm after a fault recovery); hsac_init
 * sets the defaults again. */
static void test_reset_keeps_endstop_config(void **state)
{
    (void)state;
    static hsac_side_t side;
    hsac_init(&side);
    side.endstop.zone_um = 17000;
    side.endstop.lookahead_ms = 0U;
    side.endstop.rattle_mass_kg = 0U;
    hsac_reset(&side);
    assert_int_equal(side.endstop.zone_um, 17000);
    assert_int_equal(side.endstop.lookahead_ms, 0U);
    assert_int_equal(side.endstop.rattle_mass_kg, 0U);
    hsac_init(&side);
    assert_int_equal(side.endstop.zone_um, ENDSTOP_ZONE_UM_DEFAULT);
    assert_int_equal(side.endstop.lookahead_ms, ENDSTOP_LOOKAHEAD_MS_DEFAULT);
    assert_int_equal(side.endstop.rattle_mass_kg, ENDSTOP_RATTLE_MASS_KG_DEFAULT);
}

/* The schedule scale: four sides on the same inputs, scale 0, 1.0, 2.5 and above the
 * maximum; past the zone (w = 1) and inside the ramp (w = 0.5) b_sky is nominal *
 * (1 + s (m - 1) w) * f against a double-precision model of the same m and f (the scale
 * does not change m or f: the same in all); m near 60 with s = 4.0 (the product's 2^56
 * bound) as well; a scale above the maximum is taken as 4.0; hsac_reset keeps the
 * scale, hsac_init restores 1.0. */
static void test_schedule_scale(void **state)
{
    (void)state;
    static hsac_side_t sides[4];
    static const uint32_t scale_q16[4] = { 0U, 65536U, 163840U, 0xFFFFFFFFU };
    static const double scale[4] = { 0.0, 1.0, 2.5, 4.0 };
    cs_config_t cfg;
    hsac_out_t out[4];
    int k;
    size_t i;
    config_defaults(&cfg);
    for (i = 0U; i < 4U; i++) {
        hsac_init(&sides[i]);
        sides[i].sched_scale_q16 = scale_q16[i];
    }
    for (k = 0; k < 1000; k++) {                       /* MA+ of 7 mm: m_mean > 1 */
        for (i = 0U; i < 4U; i++) {
            hsac_step(&sides[i], &cfg, 7000, 0, 0, 0, &out[i]);
        }
    }
    for (i = 0U; i < 4U; i++) {
        hsac_step(&sides[i], &cfg, 16000, 0, 0, 0, &out[i]);   /* past the zone: w = 1 */
    }
    assert_true(out[0].m_q16 > 65536 + 6554);           /* a schedule to scale: m > 1.1 */
    for (i = 0U; i < 4U; i++) {
        const double m = out[i].m_q16 / 65536.0;
        const double f = out[i].f_q16 / 65536.0;
        const double ref = 50000.0 * (1.0 + scale[i] * (m - 1.0)) * f;
        assert_int_equal(out[i].m_q16, out[0].m_q16);
        assert_int_equal(out[i].f_q16, out[0].f_q16);
        assert_true(fabs((double)out[i].bsky_nspm - ref) <= 2.0 + ref * 2e-5);
    }
    assert_int_equal(out[0].bsky_nspm, (uint32_t)(50000.0 * out[0].f_q16 / 65536.0 + 0.5));
    /* inside the ramp: d = 13.5 mm, half way from HSAC_NEAR_UM (12 mm) to the 15 mm zone,
     * w = 0.5 exactly; the model 50000 (1 + s (m - 1) w) f with the side's m and f */
    for (i = 0U; i < 4U; i++) {
        hsac_step(&sides[i], &cfg, 13500, 0, 0, 0, &out[i]);
    }
    assert_true(out[0].m_q16 > 65536 + 6554);
    for (i = 0U; i < 4U; i++) {
        const double m = out[i].m_q16 / 65536.0;
        const double f = out[i].f_q16 / 65536.0;
        const double ref = 50000.0 * (1.0 + scale[i] * (m - 1.0) * 0.5) * f;
        assert_int_equal(out[i].m_q16, out[0].m_q16);
        assert_true(fabs((double)out[i].bsky_nspm - ref) <= 2.0 + ref * 2e-5);
    }
    /* the largest product: m at the tables' 60 (the slewed state set there, one step
     * down-slewed from it), w = 1, s = 4.0 (and above it, taken as 4.0): (m - 1) w s
     * near 59 * 2^16 * 2^16 * 2^18 < 2^56, b_sky = 50000 (1 + 4 (m - 1)) f, no wrap */
    for (i = 2U; i < 4U; i++) {
        sides[i].sched_scale_q16 = (i == 2U) ? HSAC_SCHED_SCALE_MAX_Q16 : 0xFFFFFFFFU;
        sides[i].m_q16 = SCHED_M_MAX_Q16;
        hsac_step(&sides[i], &cfg, 16000, 0, 0, 0, &out[i]);
        {
            const double m = out[i].m_q16 / 65536.0;
            const double f = out[i].f_q16 / 65536.0;
            const double ref = 50000.0 * (1.0 + 4.0 * (m - 1.0)) * f;
            assert_true(m > 59.5);
            assert_true(fabs((double)out[i].bsky_nspm - ref) <= 2.0 + ref * 2e-5);
        }
    }
    assert_int_equal(out[2].bsky_nspm, out[3].bsky_nspm);
    sides[2].sched_scale_q16 = 163840U;
    hsac_reset(&sides[2]);
    assert_int_equal(sides[2].sched_scale_q16, 163840U);
    hsac_init(&sides[2]);
    assert_int_equal(sides[2].sched_scale_q16, HSAC_SCHED_SCALE_Q16_DEFAULT);
}

/* Drive a side with the cab's motion at freq_hz (vabs 0.1 m/s amplitude, its derivative as
 * the acceleration) for n steps at d = 0 and no stroke, so only the means move. */
static void drive(hsac_side_t *side, const cs_config_t *cfg, double freq_hz, int n)
{
    hsac_out_t out;
    for (int k = 0; k < n; k++) {
        const double w = 2.0 * M_PI * freq_hz, t = k / 200.0;
        hsac_step(side, cfg, 0, 0, (int32_t)lround(1e5 * sin(w * t)),
                  (int32_t)lround(1e5 * w * cos(w * t)), &out);
    }
}

/* The ceiling on the road: after 5 s of a 1.2 Hz cab (f = 1.2 / 3.5, f_slow below 0.7) a
 * stroke at 0.05 m/s with the cab moving the same way at 0.3 m/s: the no-jerk level asks
 * 50000 * f * 0.3 * tanh(0.05 / (0.1 / f)) / 1200 = 0.73 A, the ceiling allows
 * 5800 * 0.05 / 1200 = 242 mA. At the 3.5 Hz resonance (f = 1, f_slow above 0.9) the
 * same stroke gets the whole no-jerk current: 50000 * 0.3 * tanh(0.5) / 1200 = 5.8 A, 2 A. */
static void test_ceiling_road_and_resonance(void **state)
{
    (void)state;
    static hsac_side_t side;
    cs_config_t cfg;
    hsac_out_t out;
    config_defaults(&cfg);
    hsac_init(&side);
    drive(&side, &cfg, 1.2, 1000);
    assert_true(side.ceiling.f_slow_q15 < CEILING_F_LO_Q15);
    hsac_step(&side, &cfg, 0, 50000, 300000, 0, &out);
    assert_int_equal(out.current_ma, 242U);
    hsac_init(&side);
    drive(&side, &cfg, 3.5, 1000);
    assert_true(side.ceiling.f_slow_q15 > CEILING_F_HI_Q15);
    hsac_step(&side, &cfg, 0, 50000, 300000, 0, &out);
    assert_int_equal(out.current_ma, 2000U);
}

/* Under the ceiling (a cab at rest: no evidence, f_slow falls to 0.2) the rattle term is
 * capped inside 8 mm of predicted travel and free beyond. The strokes of
 * test_rattle_on_predicted_velocity and test_acts_on_predicted_travel: at d = 0, 0.1 m/s
 * speeding up (d_pred 2.5 mm) 5800 * 0.1 / 1200 = 483 mA instead of 2 A; at d = 9.5 mm,
 * 0.3 m/s speeding up (v_pred 2.3 m/s, d_pred 17 mm) still 2 A. In Zone 2 moving slowly
 * (d = 18 mm, 0.01 m/s) Eq. 8.2's 2 * (8750 * 0.01825^2 - 2) = 1.8286 A is held to the
 * stock damper's 48 mA by its own cap (change 10), not by the ceiling: the same 48 mA
 * with the ceiling lifted (after a reset). */
static void test_ceiling_spares_the_endstop(void **state)
{
    (void)state;
    static hsac_side_t side;
    cs_config_t cfg;
    hsac_out_t out;
    config_defaults(&cfg);
    hsac_init(&side);
    hold(&side, &cfg, 0, 1000, &out);
    assert_true(side.ceiling.f_slow_q15 < 6553U + 64U);   /* F_MIN within the lag */
    hsac_step(&side, &cfg, 0, 50000, 0, 0, &out);
    hsac_step(&side, &cfg, 0, 100000, 0, 0, &out);
    assert_int_equal(out.current_ma, 483U);
    assert_true(out.endstop_active);
    hsac_step(&side, &cfg, 9500, 300000, 0, 0, &out);
    assert_int_equal(out.current_ma, 2000U);
    hsac_step(&side, &cfg, 18000, 10000, 0, 0, &out);
    assert_int_equal(out.current_ma, 48U);
    /* a reset forgets f_slow: lifted again, the first stroke gets the full rattle term */
    hsac_reset(&side);
    hsac_step(&side, &cfg, 0, 50000, 0, 0, &out);
    hsac_step(&side, &cfg, 0, 100000, 0, 0, &out);
    assert_int_equal(out.current_ma, 2000U);
    hsac_step(&side, &cfg, 18000, 10000, 0, 0, &out);
    assert_int_equal(out.current_ma, 48U);
    /* with no reference damper (c_ref 0) Eq. 8.2 is not capped */
    side.ceiling.c_ref_nspm = 0U;
    hsac_step(&side, &cfg, 18000, 10000, 0, 0, &out);
    assert_true(fabs(out.current_ma - 1828.6) <= 1.0);
}

/* The bump event (hsac.h, bump_event.h), by hand with the skyhook level at 0. The frame
 * rises at 0.3 m/s under a cab that does not move relative to it (v_abs 0.3, v_rel 0):
 * 1.5 mm a step, less z_f / 60; the event starts once z_f reaches 20 mm. Then a slow
 * compression, d = 5 mm, v_rel = -0.1 m/s (v_abs * v_rel < 0: no skyhook current; d_pred
 * 2.5 mm: no Eq. 8.2, no rattle term, no extension floor) gets 1.5 x 483 mA = 724 mA, where
 * without the event it gets 0; on the compression stop moving into it (d = -26 mm) the
 * stop's need decides, event or not (d_pred -28.5 mm, e 3.5 mm, 0.1 m/s: e_f 6.92 mm,
 * 1259.8 N: 1050 mA, in double); once z_f is beyond the stops (28 mm, two more steps of
 * v_f 0.4 m/s) the same compression gets I_sat; hsac_restart_velocity forgets the event. */
static void test_bump_event_floor(void **state)
{
    (void)state;
    static hsac_side_t side;
    cs_config_t cfg;
    hsac_out_t out;
    int k = 0;
    config_defaults(&cfg);
    cfg.mode = CS_MODE_HSAC;
    hsac_init(&side);
    hsac_step(&side, &cfg, 5000, -100000, 300000, 0, &out);
    assert_int_equal(out.current_ma, 0U);                 /* no event yet */
    hsac_init(&side);
    while (side.bump.hold_steps == 0U) {
        hsac_step(&side, &cfg, 0, 0, 300000, 0, &out);
        assert_int_equal(out.current_ma, 0U);
        k++;
        assert_true(k < 40);
    }
    /* 1.5 mm a step less the leak, z_n = 90 mm (1 - (59/60)^n): 20 mm after 15 steps */
    assert_int_equal(k, 15);
    hsac_step(&side, &cfg, 5000, -100000, 300000, 0, &out);
    assert_int_equal(out.current_ma, 724U);
    assert_true(out.endstop_active);
    hsac_step(&side, &cfg, -26000, -100000, 300000, 0, &out);
    assert_true(abs((int)out.current_ma - 1050) <= 5);    /* the stop's need */
    hsac_step(&side, &cfg, 5000, -100000, 300000, 0, &out);
    assert_int_equal(out.current_ma, 724U);
    assert_true(side.bump.zf_nm < 28000000);
    hsac_step(&side, &cfg, 5000, -100000, 300000, 0, &out);
    assert_int_equal(out.current_ma, 724U);
    assert_true(side.bump.zf_nm < 28000000);
    hsac_step(&side, &cfg, 5000, -100000, 300000, 0, &out);
    assert_true(side.bump.zf_nm >= 28000000);
    assert_int_equal(out.current_ma, 2000U);              /* beyond the stops: I_sat */
    assert_true(out.endstop_active);
    hsac_restart_velocity(&side);
    assert_int_equal(side.bump.hold_steps, 0U);
    assert_int_equal(side.bump.zf_nm, 0);
    hsac_step(&side, &cfg, 5000, -100000, 300000, 0, &out);
    assert_int_equal(out.current_ma, 0U);
}

/* The last of 3 hsac steps at constant inputs (v_pred = v: the stroke does not speed up),
 * with the ceiling's c_ref set to c_ref_nspm. */
static uint16_t steady_cref_ma(int32_t d_um, int32_t vrel_umps, int32_t vabs_umps,
                               uint16_t c_ref_nspm)
{
    static hsac_side_t side;
    cs_config_t cfg;
    hsac_out_t out = { 0 };
    config_defaults(&cfg);
    cfg.mode = CS_MODE_HSAC;
    hsac_init(&side);
    side.ceiling.c_ref_nspm = c_ref_nspm;
    for (int k = 0; k < 3; k++) {
        hsac_step(&side, &cfg, d_um, vrel_umps, vabs_umps, 0, &out);
    }
    return out.current_ma;
}

static uint16_t steady_ma(int32_t d_um, int32_t vrel_umps, int32_t vabs_umps)
{
    return steady_cref_ma(d_um, vrel_umps, vabs_umps, (uint16_t)CEILING_C_REF_NSPM_DEFAULT);
}

/* Two hsac steps at d_um after init, the stroke at v0 then v1 (the cab against it: no
 * skyhook current); the second step's current. */
static uint16_t two_steps_ma(int32_t d_um, int32_t v0_umps, int32_t v1_umps)
{
    static hsac_side_t side;
    cs_config_t cfg;
    hsac_out_t out = { 0 };
    config_defaults(&cfg);
    cfg.mode = CS_MODE_HSAC;
    hsac_init(&side);
    hsac_step(&side, &cfg, d_um, v0_umps, (v0_umps > 0) ? -100000 : 100000, 0, &out);
    hsac_step(&side, &cfg, d_um, v1_umps, (v1_umps > 0) ? -100000 : 100000, 0, &out);
    return out.current_ma;
}

/* The two ends of the travel (hsac.h), worked by hand with the skyhook level at 0 (the cab
 * moves against the stroke). On the stop and moving into it the endstop level is the
 * stop's need on d_pred and on v + 5 (v - v_prev) (endstop.h; in double): at 0.3 m/s
 * from 26 mm (d_pred 33.5 mm, e 8.5 mm) the elastomer alone would strike at e_f 15.4 mm,
 * 7.4 kN more than it makes now: I_sat; from 25.000 mm too. A slow stroke, 0.05 m/s at
 * 33 mm (d_pred 34.25 mm, e 9.25 mm, F_stop 3433 N): e_f 9.58 mm, 238.5 N: 199 mA; the
 * same stroke slowing from 0.055 m/s (v_pred 0.025 m/s): e_f 9.33 mm, 60.0 N: 50 mA; from
 * 0.1 m/s (v_pred -0.2 m/s: it will have ended) nothing. 1 um short of the stop it is the
 * rattle term (1 um from the stop, under rattle_min, I_sat). Leaving the stop, the rattle
 * term brakes the stroke toward the other one from the measured d: x = -26 mm, s = 51 mm,
 * 926 * 0.3^2 / 0.102 = 817 N, and the spring's mean over the stroke (-0.5 mm: 33 * -1 / 2
 * = -16.5 N) helps it: 834 N / 1200 N/A = 695 mA. The extension floor: d_pred = 10 + 2.5 =
 * 12.5 mm, 5800 * 0.1 / 1200 = 483 mA where the rattle term gives nothing (309 N < 578 N of
 * spring); from d_pred = 10.000 mm exactly (d 7.5 mm: the floor reads the predicted
 * travel, not the measured one), not at 9.9995 mm (rounded: 7499 + 2500 um), not in
 * compression; with c_ref 2900 N*s/m half of it, 2900 * 0.1 / 1200 = 242 mA. */
static void test_stop_release_and_extension_floor(void **state)
{
    endstop_cfg_t es;
    (void)state;
    endstop_init(&es);
    assert_int_equal(endstop_current_ma(&es, 33500, 300000), 2000U);
    assert_int_equal(steady_ma(26000, 300000, -100000), 2000U);
    assert_int_equal(steady_ma(-26000, -300000, 100000), 2000U);
    assert_int_equal(steady_ma(25000, 300000, -100000), 2000U);
    assert_true(abs((int)steady_ma(33000, 50000, -100000) - 199) <= 5);
    assert_true(abs((int)steady_ma(-33000, -50000, 100000) - 199) <= 5);
    assert_true(abs((int)two_steps_ma(33000, 55000, 50000) - 50) <= 5);
    assert_true(abs((int)two_steps_ma(-33000, -55000, -50000) - 50) <= 5);
    assert_int_equal(two_steps_ma(33000, 100000, 50000), 0U);
    assert_int_equal(two_steps_ma(-33000, -100000, -50000), 0U);
    assert_int_equal(steady_ma(24999, 300000, -100000), 2000U);
    assert_int_equal(steady_ma(-24999, -300000, 100000), 2000U);
    assert_int_equal(steady_ma(26000, -300000, 100000), 695U);
    assert_int_equal(steady_ma(10000, 100000, -100000), 483U);
    assert_int_equal(steady_ma(7400, 100000, -100000), 0U);
    assert_int_equal(steady_ma(7500, 100000, -100000), 483U);
    assert_int_equal(steady_ma(7499, 100000, -100000), 0U);
    assert_int_equal(steady_cref_ma(10000, 100000, -100000, 2900U), 242U);
    assert_int_equal(steady_ma(-10000, -100000, 100000), 0U);
    assert_int_equal(steady_ma(-7400, -100000, 100000), 0U);
}

/* On the stop and moving into it the whole command is the stop's need (hsac.h), whatever
 * the skyhook level asks: random strokes onto either stop (d 25-60 mm, 1 mm/s to 1.5 m/s
 * into it, the previous step's velocity within 0.3 m/s of it, either sign; the cab's
 * velocity of either sign, so that the skyhook level asks for up to 2 A on half of them),
 * two steps from init, against the double model of the need on d_pred and on
 * v + 5 (v - v_prev) (0 where that reverses), within its bound (500 / K_F + 0.5 mA) and
 * d_pred's rounding (0.1 N). By hand: the first step after init has no history (v itself);
 * a schedule at 10 and a cab moving with the stroke ask the skyhook level for 2 A, and the
 * need, 199 mA, is what is commanded. */
static void test_stop_need_is_the_command(void **state)
{
    static hsac_side_t side;
    cs_config_t cfg;
    hsac_out_t out;
    (void)state;
    config_defaults(&cfg);
    cfg.mode = CS_MODE_HSAC;
    srand(11U);
    int asked = 0, graded = 0, zero = 0;
    for (int k = 0; k < 20000; k++) {
        const double sgn = (rand() & 1) ? 1.0 : -1.0;
        const double d = sgn * (0.025 + 0.035 * rand() / (double)RAND_MAX);
        const double v = sgn * (0.001 + 1.499 * rand() / (double)RAND_MAX);
        const double v0 = v + 0.6 * (rand() / (double)RAND_MAX - 0.5);
        const double vabs = 2.0 * (rand() / (double)RAND_MAX - 0.5);
        const int32_t d_um = (int32_t)lround(d * 1e6);
        const int32_t v_umps = (int32_t)lround(v * 1e6);
        const int32_t v0_umps = (int32_t)lround(v0 * 1e6);
        const int32_t vabs_umps = (int32_t)lround(vabs * 1e6);
        if (abs(d_um) < 25000) {
            continue;
        }
        hsac_init(&side);
        hsac_step(&side, &cfg, d_um, v0_umps, vabs_umps, 0, &out);
        hsac_step(&side, &cfg, d_um, v_umps, vabs_umps, 0, &out);
        const double vq = v_umps * 1e-6, v0q = v0_umps * 1e-6;
        const double dp = (d_um + lround(v_umps * 0.025)) * 1e-6;
        const double vs = vq + 5.0 * (vq - v0q);
        const double want_ma = 1000.0 * ((vs * vq > 0.0) ? ref_stop_need_a(dp, vs) : 0.0);
        if (fabs(out.current_ma - want_ma) > 500.0 / 1200.0 + 0.5 + 0.1 / 1.2) {
            fail_msg("case %d: d %d um, v %d um/s (before %d), v_abs %d: got %u mA, want %.2f",
                     k, (int)d_um, (int)v_umps, (int)v0_umps, (int)vabs_umps,
                     out.current_ma, want_ma);
        }
        asked += (vabs * vq > 0.0) ? 1 : 0;
        graded += ((want_ma > 1.0) && (want_ma < 1999.0)) ? 1 : 0;
        zero += (want_ma == 0.0) ? 1 : 0;
    }
    assert_true(asked > 5000);
    assert_true(graded > 1000);
    assert_true(zero > 1000);
    /* the first step after init: v_pred = v, 0.05 m/s at d_pred 34.25 mm: 199 mA */
    hsac_init(&side);
    hsac_step(&side, &cfg, 33000, 50000, -100000, 0, &out);
    assert_true(abs((int)out.current_ma - 199) <= 1);
    /* the skyhook level asks for 2 A (schedule 10, the cab moving with the stroke) */
    hsac_init(&side);
    hsac_step(&side, &cfg, 33000, 50000, 200000, 0, &out);
    side.m_q16 = 10 * 65536;
    hsac_step(&side, &cfg, 33000, 50000, 200000, 0, &out);
    assert_true(abs((int)out.current_ma - 199) <= 1);
    assert_int_equal(out.endstop_active, 0);
}

/* c_ref is configuration: kept by hsac_reset, reloaded by hsac_init. The ceiling runs in
 * every mode, so after 5 s of no-jerk on a 1.2 Hz cab the first hsac step is capped
 * (242 mA, as in test_ceiling_road_and_resonance). The 8 mm bound of the rattle cap, both
 * ways: under the ceiling a stroke at 0.2 m/s with d_pred 7.999 mm is capped at 967 mA,
 * at 8.000 mm it gets the rattle term (2 A). */
static void test_ceiling_config_modes_and_bound(void **state)
{
    (void)state;
    static hsac_side_t side;
    cs_config_t cfg;
    hsac_out_t out;
    config_defaults(&cfg);
    hsac_init(&side);
    side.ceiling.c_ref_nspm = 1234U;
    hsac_reset(&side);
    assert_int_equal(side.ceiling.c_ref_nspm, 1234U);
    hsac_init(&side);
    assert_int_equal(side.ceiling.c_ref_nspm, CEILING_C_REF_NSPM_DEFAULT);
    cfg.mode = CS_MODE_NJ;
    drive(&side, &cfg, 1.2, 1000);
    cfg.mode = CS_MODE_HSAC;
    hsac_step(&side, &cfg, 0, 50000, 300000, 0, &out);
    assert_int_equal(out.current_ma, 242U);
    for (int sign = 1; sign >= -1; sign -= 2) {
        /* d_pred = d + 0.2 m/s * 25 ms = d + 5 mm; the stroke keeps speeding up */
        hsac_init(&side);
        hold(&side, &cfg, 0, 1000, &out);
        hsac_step(&side, &cfg, sign * 2999, sign * 150000, 0, 0, &out);
        hsac_step(&side, &cfg, sign * 2999, sign * 200000, 0, 0, &out);
        assert_int_equal(out.current_ma, 967U);
        hsac_step(&side, &cfg, sign * 3000, sign * 150000, 0, 0, &out);
        hsac_step(&side, &cfg, sign * 3000, sign * 200000, 0, 0, &out);
        assert_int_equal(out.current_ma, 2000U);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_off),
        cmocka_unit_test(test_reset_keeps_endstop_config),
        cmocka_unit_test(test_schedule_scale),
        cmocka_unit_test(test_on),
        cmocka_unit_test(test_sa),
        cmocka_unit_test(test_sa_90k),
        cmocka_unit_test(test_nj_vo10),
        cmocka_unit_test(test_nj_vo100),
        cmocka_unit_test(test_nj_vo1000),
        cmocka_unit_test(test_hsac),
        cmocka_unit_test(test_hsac_low_gain),
        cmocka_unit_test(test_acts_on_predicted_travel),
        cmocka_unit_test(test_schedule_acts_near_the_stops),
        cmocka_unit_test(test_entering_zone2_never_drops_current),
        cmocka_unit_test(test_rattle_on_predicted_velocity),
        cmocka_unit_test(test_corrupted_history_flag_is_defined),
        cmocka_unit_test(test_ceiling_road_and_resonance),
        cmocka_unit_test(test_ceiling_spares_the_endstop),
        cmocka_unit_test(test_bump_event_floor),
        cmocka_unit_test(test_ceiling_config_modes_and_bound),
        cmocka_unit_test(test_stop_release_and_extension_floor),
        cmocka_unit_test(test_stop_need_is_the_command),
        cmocka_unit_test(test_schedule_weight_clips),
        cmocka_unit_test(test_extreme_velocity_steps),
        cmocka_unit_test(test_null_and_bad_mode),
        cmocka_unit_test(test_reset_equals_init_after_history),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
