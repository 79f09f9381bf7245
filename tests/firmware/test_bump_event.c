/* SPDX-License-Identifier: Apache-2.0 */
/* test_bump_event.c — the bump event (bump_event.c) against a double-precision model of
 * bump_event.h written here:
 *   v_f = clip(v_abs - v_rel, +-2^22 um/s),  z_f += 5 ms * v_f - z_f / 60,
 *   an event starts where |z_f| >= 20 mm and |v_f| >= 0.15 m/s, holds 100 steps from the
 *   last such step; the event's current floor(1.5 p), at most 2 A.
 * Bound (bump_event.h): z_f within 30 nm of the model (0.5 nm of rounding a step through
 * the leak's 1/60). The model's event is asserted except for the hold after a step fast
 * enough to start one whose |z_f| lies within 30 nm of the threshold (there the firmware may
 * decide either way, and either side's hold may then run on alone). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include "bump_event.h"
#include "cs_types.h"

typedef struct {
    double zf_m;
    int hold;
} ref_t;

/* One step of the model; *edge is set where |z_f| lies within the bound of 20 mm on a step
 * fast enough to start an event. */
static bool ref_step(ref_t *r, double vabs_mps, double vrel_mps, bool *edge)
{
    const double vf = fmin(fmax(vabs_mps - vrel_mps, -4.194304), 4.194304);
    bool active = false;
    r->zf_m += 0.005 * vf - r->zf_m / 60.0;
    *edge = (fabs(fabs(r->zf_m) - 0.020) <= 30e-9) && (fabs(vf) >= 0.15);
    if (fabs(r->zf_m) >= 0.020 && fabs(vf) >= 0.15) {
        r->hold = 100;
    }
    if (r->hold > 0) {
        active = true;
        r->hold--;
    }
    return active;
}

static void test_init_and_null(void **state)
{
    (void)state;
    bump_event_t ev = { 12345, 7U };
    bump_event_init(&ev);
    assert_int_equal(ev.zf_nm, 0);
    assert_int_equal(ev.hold_steps, 0U);
    bump_event_init(NULL);
    assert_false(bump_event_step(NULL, 1000000, -1000000));
    /* at rest nothing happens */
    for (int k = 0; k < 1000; k++) {
        assert_false(bump_event_step(&ev, 0, 0));
    }
    assert_int_equal(ev.zf_nm, 0);
}

/* Pseudo-random frame motion: bumps of random height and length on a rough road, the
 * stroke a fraction of the frame's velocity; z_f and the event against the model. */
static void test_against_model(void **state)
{
    (void)state;
    bump_event_t ev;
    ref_t ref = { 0.0, 0 };
    uint32_t x = 2024U;
    int events = 0;
    int decided = 0;
    int undecided_left = 0;
    double t_bump = 0.0;
    double h_m = 0.0;
    double len_s = 1.0;
    bump_event_init(&ev);
    for (int k = 0; k < 200000; k++) {
        const double t = k * 0.005;
        double vf;
        double vrel;
        bool edge;
        bool want;
        bool got;
        x = x * 1103515245U + 12345U;
        if (t >= t_bump + len_s + 1.5) {                  /* the next bump */
            t_bump = t;
            h_m = 0.005 + 0.10 * (double)((x >> 8) % 1000U) / 1000.0;
            len_s = 0.08 + 0.5 * (double)((x >> 18) % 1000U) / 1000.0;
        }
        /* a raised cosine of height h over len_s, plus a rough road of +-0.1 m/s */
        vf = 0.1 * ((double)((x >> 4) % 2001U) / 1000.0 - 1.0);
        if (t - t_bump < len_s) {
            vf += h_m * M_PI / len_s * sin(2.0 * M_PI * (t - t_bump) / len_s);
        }
        vrel = -0.6 * vf * cos(3.0 * t);
        {
            /* in um/s as the controller has them, and the model on the same integers */
            const int32_t vabs_umps = (int32_t)lround((vf + vrel) * 1e6);
            const int32_t vrel_umps = (int32_t)lround(vrel * 1e6);
            want = ref_step(&ref, vabs_umps * 1e-6, vrel_umps * 1e-6, &edge);
            got = bump_event_step(&ev, vabs_umps, vrel_umps);
        }
        if (fabs(ev.zf_nm * 1e-9 - ref.zf_m) > 30e-9) {
            fail_msg("step %d: z_f %d nm, model %.3f nm", k, (int)ev.zf_nm, ref.zf_m * 1e9);
        }
        /* after an edge either side's hold may run on alone: its 100 steps are undecided */
        undecided_left = edge ? (int)BUMP_EVENT_HOLD_STEPS
                              : ((undecided_left > 0) ? undecided_left - 1 : 0);
        if (undecided_left == 0) {
            if (got != want) {
                fail_msg("step %d: event %d, model %d (z_f %.6f m)", k, got, want, ref.zf_m);
            }
            decided++;
        }
        events += got ? 1 : 0;
    }
    /* the sequence exercises both outcomes */
    assert_true(events > 1000);
    assert_true(events < 150000);
    assert_true(decided > 190000);
}

/* The thresholds and the hold by hand: a frame rising at exactly 0.15 m/s (v_rel 0) adds
 * 750 nm a step; z_f reaches 20 mm and the event starts there; it holds 100 steps from the
 * last step that had both. */
static void test_thresholds_and_hold(void **state)
{
    (void)state;
    bump_event_t ev;
    int k = 0;
    bump_event_init(&ev);
    while (!bump_event_step(&ev, 150000, 0)) {
        assert_true(abs(ev.zf_nm) < 20000000);
        k++;
        assert_true(k < 1000);
    }
    assert_true(ev.zf_nm >= 20000000);
    assert_int_equal(ev.hold_steps, BUMP_EVENT_HOLD_STEPS - 1U);
    /* the frame slows just below the gate: no re-arm, the hold runs out in 99 more steps */
    for (int s = 0; s < 99; s++) {
        assert_true(bump_event_step(&ev, 149999, 0));
    }
    assert_false(bump_event_step(&ev, 149999, 0));
    /* z_f is still beyond 20 mm: 0.15 m/s again re-arms at once */
    assert_true(ev.zf_nm >= 20000000);
    assert_true(bump_event_step(&ev, 150000, 0));
    assert_int_equal(ev.hold_steps, BUMP_EVENT_HOLD_STEPS - 1U);
    /* downward, the frame falling: the same by symmetry */
    bump_event_init(&ev);
    k = 0;
    while (!bump_event_step(&ev, -150000, 0)) {
        k++;
        assert_true(k < 1000);
    }
    assert_true(ev.zf_nm <= -20000000);
    /* exactly at 20 mm (>=): 19 576 271 - round(326 271.18) + 750 000 = 20 000 000 nm */
    bump_event_init(&ev);
    ev.zf_nm = 19576271;
    assert_true(bump_event_step(&ev, 150000, 0));
    assert_int_equal(ev.zf_nm, 20000000);
    ev.zf_nm = 19576270;
    ev.hold_steps = 0U;
    assert_false(bump_event_step(&ev, 150000, 0));
    assert_int_equal(ev.zf_nm, 19999999);
    /* the frame's velocity is v_abs - v_rel: a stroke that carries all of the cab's
     * velocity is no frame motion */
    bump_event_init(&ev);
    for (int s = 0; s < 1000; s++) {
        assert_false(bump_event_step(&ev, 400000, 400000));
    }
    assert_int_equal(ev.zf_nm, 0);
    /* fast but short: 0.5 m/s for 35 ms is 17.5 mm, below 20 mm, no event */
    bump_event_init(&ev);
    for (int s = 0; s < 7; s++) {
        assert_false(bump_event_step(&ev, 500000, 0));
    }
}

/* Extremes: the clip of v_f, saturation of the sum, a corrupted hold count. */
static void test_extremes(void **state)
{
    (void)state;
    bump_event_t ev;
    bump_event_init(&ev);
    for (int s = 0; s < 20000; s++) {
        (void)bump_event_step(&ev, INT32_MAX, INT32_MIN);   /* v_f clipped to 2^22 */
    }
    /* the fixed point 300 * 2^22 = 1 258 291 200 nm, within the rounding's 30 nm */
    assert_true(ev.zf_nm > 1258291200 - 40 && ev.zf_nm <= 1258291200 + 40);
    for (int s = 0; s < 20000; s++) {
        (void)bump_event_step(&ev, INT32_MIN, INT32_MAX);
    }
    assert_true(ev.zf_nm < -1258291200 + 40 && ev.zf_nm >= -1258291200 - 40);
    ev.zf_nm = INT32_MIN;                                    /* corrupted state */
    (void)bump_event_step(&ev, INT32_MIN, INT32_MAX);
    assert_true(ev.zf_nm < 0);
    ev.zf_nm = INT32_MAX;
    (void)bump_event_step(&ev, INT32_MAX, INT32_MIN);
    assert_true(ev.zf_nm > 0);
    ev.zf_nm = 0;
    ev.hold_steps = 60000U;                                  /* corrupted count: clipped */
    assert_true(bump_event_step(&ev, 0, 0));
    assert_int_equal(ev.hold_steps, BUMP_EVENT_HOLD_STEPS - 1U);
}

static void test_floor(void **state)
{
    (void)state;
    assert_int_equal(bump_event_floor_ma(0U), 0U);
    assert_int_equal(bump_event_floor_ma(1U), 1U);       /* 1.5 rounded down */
    assert_int_equal(bump_event_floor_ma(483U), 724U);   /* 724.5 rounded down */
    assert_int_equal(bump_event_floor_ma(1333U), 1999U);
    assert_int_equal(bump_event_floor_ma(1334U), CS_I_MAX_MA);
    assert_int_equal(bump_event_floor_ma(UINT16_MAX), CS_I_MAX_MA);
    for (uint32_t p = 0U; p <= 2000U; p++) {
        const double want = fmin(floor(1.5 * p), 2000.0);
        assert_int_equal(bump_event_floor_ma((uint16_t)p), (uint16_t)want);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_init_and_null),
        cmocka_unit_test(test_against_model),
        cmocka_unit_test(test_thresholds_and_hold),
        cmocka_unit_test(test_extremes),
        cmocka_unit_test(test_floor),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
