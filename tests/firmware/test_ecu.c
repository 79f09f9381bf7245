/* SPDX-License-Identifier: Apache-2.0 */
/* test_ecu.c — the ECU task through the scripted HAL port: timing (a control step on
 * every fifth sample), driver writes, the fail-safe per side for rail and stale
 * channels, run-time configuration (directly and through the port's configuration
 * channel, ecu_config_poll), and the whole chain from ADC counts to current
 * against a double-precision model of the sensor chain and the laws (docs/design.md §4-5). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include "ecu.h"
#include "hal_scripted.h"
#include "cs_sensor_cal.h"

static ecu_t ecu;
static hal_scripted_t sp;
static hal_port_t port;

/* Counts the ADC gives for a sensor output of v_s volts (conditioning box, 16 bit). */
static uint16_t counts_for_sensor_v(double v_s)
{
    double v_adc = v_s / CS_CAL_BOX_DIVIDER + CS_CAL_BOX_OFFSET_MV / 1000.0;
    long c = lround(v_adc / (CS_CAL_ADC_FULL_SCALE_MV / 1000.0) * 65536.0);
    return (uint16_t)(c < 0 ? 0 : (c > 65535 ? 65535 : c));
}

/* Sensor volts the firmware reads back from counts (exact inverse of the box). */
static double sensor_v_of_counts(uint16_t c)
{
    return CS_CAL_BOX_DIVIDER * (c * (CS_CAL_ADC_FULL_SCALE_MV / 1000.0) / 65536.0 -
                                 CS_CAL_BOX_OFFSET_MV / 1000.0);
}

static void set_physical(double d_m, double vrel_mps, double acc_mps2)
{
    uint16_t cd = counts_for_sensor_v(d_m * 1e6 / CS_CAL_DISP_UM_PER_V);
    uint16_t cv = counts_for_sensor_v(vrel_mps * 1e6 / CS_CAL_VREL_UMPS_PER_V);
    uint16_t ca = counts_for_sensor_v(acc_mps2 * 1e6 / CS_CAL_ACC_UMPS2_PER_V);
    sp.counts[HAL_CH_LLV] = cd;
    sp.counts[HAL_CH_RLV] = cd;
    sp.counts[HAL_CH_VREL_L] = cv;
    sp.counts[HAL_CH_VREL_R] = cv;
    sp.counts[HAL_CH_ACC_L] = ca;
    sp.counts[HAL_CH_ACC_R] = ca;
}

static void run_samples(long n)
{
    for (long k = 0; k < n; k++) {
        sp.tick_ms++;
        ecu_tick(&ecu);
    }
}

static int setup(void **state)
{
    (void)state;
    hal_scripted_init(&sp, &port);
    ecu_init(&ecu, &port);
    return 0;
}

static void configure_mode(cs_mode_t mode, uint32_t bsky)
{
    cs_config_t c = ecu.config;
    c.mode = mode;
    c.bsky_nspm = bsky;
    assert_int_equal(ecu_configure(&ecu, &c), CS_OK);
}

static void test_init_and_control_rate(void **state)
{
    (void)state;
    /* init commands 0 mA on both sides before any control step */
    assert_int_equal(sp.writes[0], 1);
    assert_int_equal(sp.writes[1], 1);
    assert_int_equal(sp.current_ma[0], 0);
    for (int k = 1; k <= 50; k++) {
        run_samples(1);
        assert_int_equal(sp.diag_count, (uint32_t)(k / 5));      /* every fifth sample */
        assert_int_equal(sp.writes[0], (uint32_t)(1 + k / 5));
    }
    assert_int_equal(sp.diag.control_step, 9);                   /* the tenth, 0 first */
    assert_int_equal(sp.diag.mode, CS_MODE_HSAC);
}

static void test_mode_on_is_constant(void **state)
{
    (void)state;
    configure_mode(CS_MODE_ON, 50000U);
    set_physical(0.004, 0.2, 1.0);
    run_samples(500);
    assert_int_equal(sp.current_ma[0], 1000);
    assert_int_equal(sp.current_ma[1], 1000);
    assert_int_equal(sp.diag.bsky_nspm[0], 50000);
}

static void test_rail_fault_one_side(void **state)
{
    (void)state;
    configure_mode(CS_MODE_OFF, 50000U);
    run_samples(50);
    assert_int_equal(sp.current_ma[0], 0);
    sp.counts[HAL_CH_LLV] = CS_CAL_RAIL_LOW_COUNTS;            /* at the low rail */
    run_samples(1);
    sp.counts[HAL_CH_LLV] = 32768U;
    run_samples(4);                                            /* completes the period */
    assert_int_equal(sp.current_ma[CS_SIDE_L], 1000);           /* fallback, 1 A */
    assert_int_equal(sp.current_ma[CS_SIDE_R], 0);              /* right unaffected */
    assert_true(sp.diag.failsafe_active[CS_SIDE_L]);
    assert_false(sp.diag.failsafe_active[CS_SIDE_R]);
    assert_true(sp.diag.diag_code[CS_SIDE_L] & FAILSAFE_DIAG_RAIL_DISP);
    assert_int_equal(sp.diag.diag_code[CS_SIDE_R], 0);
    /* 199 good control steps: still fallback; the 200th recovers */
    run_samples(199 * 5);
    assert_int_equal(sp.current_ma[CS_SIDE_L], 1000);
    run_samples(5);
    assert_int_equal(sp.current_ma[CS_SIDE_L], 0);
    assert_int_equal(sp.diag.diag_code[CS_SIDE_L], 0);
    /* one below the high rail is healthy, the high rail is not */
    sp.counts[HAL_CH_VREL_R] = CS_CAL_RAIL_HIGH_COUNTS - 1U;
    run_samples(5);
    assert_false(sp.diag.failsafe_active[CS_SIDE_R]);
    sp.counts[HAL_CH_VREL_R] = CS_CAL_RAIL_HIGH_COUNTS;
    run_samples(5);
    assert_true(sp.diag.failsafe_active[CS_SIDE_R]);
    assert_true(sp.diag.diag_code[CS_SIDE_R] & FAILSAFE_DIAG_RAIL_VREL);
    assert_false(sp.diag.failsafe_active[CS_SIDE_L]);
}

static void test_stale_channel(void **state)
{
    (void)state;
    configure_mode(CS_MODE_OFF, 50000U);
    run_samples(10);
    /* four samples without a new acc_r conversion: tolerated */
    sp.fresh_mask = (uint8_t)(HAL_ADC_ALL_FRESH & ~(1U << HAL_CH_ACC_R));
    run_samples(4);
    sp.fresh_mask = (uint8_t)HAL_ADC_ALL_FRESH;
    run_samples(6);
    assert_false(sp.diag.failsafe_active[CS_SIDE_R]);
    /* five in a row: stale, right side on the fallback */
    sp.fresh_mask = (uint8_t)(HAL_ADC_ALL_FRESH & ~(1U << HAL_CH_ACC_R));
    run_samples(5);
    assert_true(sp.diag.failsafe_active[CS_SIDE_R]);
    assert_true(sp.diag.diag_code[CS_SIDE_R] & FAILSAFE_DIAG_STALE_ACC);
    assert_int_equal(sp.current_ma[CS_SIDE_R], 1000);
    assert_false(sp.diag.failsafe_active[CS_SIDE_L]);
    /* all channels lost: both sides */
    sp.fresh_mask = 0U;
    run_samples(10);
    assert_true(sp.diag.failsafe_active[CS_SIDE_L]);
    assert_true(sp.diag.diag_code[CS_SIDE_L] & FAILSAFE_DIAG_STALE_DISP);
}

static void test_configuration(void **state)
{
    (void)state;
    cs_config_t before = ecu.config;
    cs_config_t bad = ecu.config;
    bad.on_current_ma = 2001U;
    assert_int_equal(ecu_configure(&ecu, &bad), CS_E_CURRENT);
    assert_memory_equal(&ecu.config, &before, sizeof before);
    assert_int_equal(ecu_configure(NULL, &bad), CS_E_NULL);
    cs_config_t good = before;
    good.mode = CS_MODE_ON;
    good.on_current_ma = 1500U;
    assert_int_equal(ecu_configure(&ecu, &good), CS_OK);
    run_samples(5);
    assert_int_equal(sp.current_ma[0], 1500);
    assert_int_equal(sp.diag.mode, CS_MODE_ON);
}

/* Skyhook from ADC counts: a steady acceleration (the scripted HAL has no AC coupling)
 * gives the velocity estimator's DC gain, v_abs = a w_a / w_c^2 (vabs_est.h: w_a = 2 pi
 * 0.5, w_c = 2 pi 0.2); with v_rel of the same sign I = b_sky * v_abs / K_F. Bound: 1 %
 * (the double pole at 0.8 s settles to 5e-5 after 10 s) + 2 mA. */
static void test_chain_skyhook(void **state)
{
    (void)state;
    const double wc = (2.0 * M_PI * 0.2) * (2.0 * M_PI * 0.2) / (2.0 * M_PI * 0.5);
    configure_mode(CS_MODE_SA, 2000U);
    set_physical(0.005, 0.1, 0.05 * 9.80665);
    run_samples(10000);
    double a = sensor_v_of_counts(sp.counts[HAL_CH_ACC_L]) * CS_CAL_ACC_UMPS2_PER_V * 1e-6;
    double want_ma = 2000.0 * (a / wc) / 1200.0 * 1000.0;
    assert_true(want_ma > 300.0);
    for (int side = 0; side < 2; side++) {
        assert_true(fabs(sp.current_ma[side] - want_ma) <= 0.01 * want_ma + 2.0);
    }
    /* relative velocity of the other sign: the damper cannot push, 0 A */
    set_physical(0.005, -0.1, 0.05 * 9.80665);
    run_samples(200);
    assert_int_equal(sp.current_ma[0], 0);
    assert_int_equal(sp.current_ma[1], 0);
}

/* Endstop from ADC counts: d = -12.95 mm compressing at 0.12 m/s, no cab motion: Eq. 8.2
 * on the predicted travel d + v_rel * 25 ms (-15.95 mm: 452 mA), below its cap, the stock
 * damper's 5800 * 0.12 / 1200 = 580 mA (hsac.h); the rattle term: 926 * 0.12^2 / (2 *
 * 0.01205) = 553 N, less than the spring's 626 N, gives nothing; v_abs - v_rel = 0.12 m/s
 * stays under the bump event's 0.15 m/s. */
static void test_chain_endstop(void **state)
{
    (void)state;
    configure_mode(CS_MODE_HSAC, 50000U);
    set_physical(-0.01295, -0.12, 0.0);
    run_samples(1000);
    double v = sensor_v_of_counts(sp.counts[HAL_CH_VREL_L]) * CS_CAL_VREL_UMPS_PER_V * 1e-6;
    double d = sensor_v_of_counts(sp.counts[HAL_CH_LLV]) * CS_CAL_DISP_UM_PER_V * 1e-6
               + v * 0.025;
    double want_ma = 2000.0 * (8750.0 * d * d - 2.0);
    assert_true(want_ma > 300.0 && want_ma < 5800.0 * fabs(v) / 1.2 - 50.0);
    assert_true(fabs(sp.current_ma[0] - want_ma) <= 3.0);
    assert_true(sp.diag.endstop_active[0]);
    /* moving back toward ride height: the endstop lets go */
    set_physical(-0.01295, 0.12, 0.0);
    run_samples(100);
    assert_int_equal(sp.current_ma[0], 0);
    assert_false(sp.diag.endstop_active[0]);
}

/* An accelerometer at its rail for at most 50 samples is a physical over-range (a
 * bump-stop impact), not a fault: the side stays on its controller, the step carries
 * FAILSAFE_DIAG_OVERRANGE_ACC and each burst counts once. A run one sample longer is a
 * fault: fail-safe at the control step that holds its 51st sample. */
static void test_accel_overrange_is_not_a_fault(void **state)
{
    (void)state;
    configure_mode(CS_MODE_ON, 50000U);
    set_physical(0.0, 0.0, 0.0);
    run_samples(500);
    for (int burst = 1; burst <= 2; burst++) {
        sp.counts[HAL_CH_ACC_R] = (burst == 1) ? 65535U : 0U;       /* +1 g, then -1 g */
        for (int k = 0; k < (int)SIGCOND_OVERRANGE_MAX_SAMPLES; k += 5) {
            run_samples(5);
            assert_false(sp.diag.failsafe_active[CS_SIDE_R]);
            assert_int_equal(sp.diag.diag_code[CS_SIDE_R], FAILSAFE_DIAG_OVERRANGE_ACC);
            assert_int_equal(sp.diag.diag_code[CS_SIDE_L], 0);
            assert_int_equal(sp.current_ma[CS_SIDE_R], 1000);
        }
        assert_int_equal(sp.diag.overrange_events[CS_SIDE_R], burst);
        set_physical(0.0, 0.0, 0.0);
        run_samples(5);
        assert_int_equal(sp.diag.diag_code[CS_SIDE_R], 0);
    }
    assert_int_equal(sp.diag.overrange_events[CS_SIDE_L], 0);
    /* 51 rail samples: the 51st is a fault. */
    sp.counts[HAL_CH_ACC_R] = 65535U;
    run_samples((long)SIGCOND_OVERRANGE_MAX_SAMPLES);
    assert_false(sp.diag.failsafe_active[CS_SIDE_R]);
    run_samples(5);
    assert_true(sp.diag.failsafe_active[CS_SIDE_R]);
    assert_true((sp.diag.diag_code[CS_SIDE_R] & FAILSAFE_DIAG_RAIL_ACC) != 0U);
    assert_int_equal(sp.diag.overrange_events[CS_SIDE_R], 3);
}

/* The over-range bookkeeping per side: a burst on the left alone, both sides in the same
 * steps, the left's run going on after the right's ended (one event, not two), then the
 * right alone; each side's diagnostic word and event count its own. */
static void test_accel_overrange_each_side(void **state)
{
    (void)state;
    configure_mode(CS_MODE_ON, 50000U);
    set_physical(0.0, 0.0, 0.0);
    run_samples(500);
    sp.counts[HAL_CH_ACC_L] = 65535U;
    run_samples(20);
    assert_int_equal(sp.diag.diag_code[CS_SIDE_L], FAILSAFE_DIAG_OVERRANGE_ACC);
    assert_int_equal(sp.diag.diag_code[CS_SIDE_R], 0);
    assert_int_equal(sp.diag.overrange_events[CS_SIDE_L], 1);
    assert_int_equal(sp.diag.overrange_events[CS_SIDE_R], 0);
    set_physical(0.0, 0.0, 0.0);
    run_samples(5);
    assert_int_equal(sp.diag.diag_code[CS_SIDE_L], 0);
    sp.counts[HAL_CH_ACC_L] = 65535U;
    sp.counts[HAL_CH_ACC_R] = 0U;
    run_samples(20);
    assert_int_equal(sp.diag.diag_code[CS_SIDE_L], FAILSAFE_DIAG_OVERRANGE_ACC);
    assert_int_equal(sp.diag.diag_code[CS_SIDE_R], FAILSAFE_DIAG_OVERRANGE_ACC);
    assert_int_equal(sp.diag.overrange_events[CS_SIDE_L], 2);
    assert_int_equal(sp.diag.overrange_events[CS_SIDE_R], 1);
    set_physical(0.0, 0.0, 0.0);
    sp.counts[HAL_CH_ACC_L] = 65535U;                           /* the left's run goes on */
    run_samples(10);
    assert_int_equal(sp.diag.diag_code[CS_SIDE_L], FAILSAFE_DIAG_OVERRANGE_ACC);
    assert_int_equal(sp.diag.diag_code[CS_SIDE_R], 0);
    assert_int_equal(sp.diag.overrange_events[CS_SIDE_L], 2);
    set_physical(0.0, 0.0, 0.0);
    run_samples(5);
    sp.counts[HAL_CH_ACC_R] = 65535U;
    run_samples(10);
    assert_int_equal(sp.diag.diag_code[CS_SIDE_L], 0);
    assert_int_equal(sp.diag.diag_code[CS_SIDE_R], FAILSAFE_DIAG_OVERRANGE_ACC);
    assert_int_equal(sp.diag.overrange_events[CS_SIDE_L], 2);
    assert_int_equal(sp.diag.overrange_events[CS_SIDE_R], 2);
    assert_false(sp.diag.failsafe_active[CS_SIDE_L] || sp.diag.failsafe_active[CS_SIDE_R]);
}

/* After a fault the side must not act on what it made of held samples. An acceleration
 * channel at its rail for 1 s while the cab was accelerating at 0.97 g: at the handover
 * the velocity estimate restarts from rest, so with the cab still the skyhook current is
 * 0 (without the restart the wound-up v_abs gave 2 A). */
static void test_recovery_restarts_velocity(void **state)
{
    (void)state;
    configure_mode(CS_MODE_SA, 50000U);
    set_physical(0.0, 0.1, 0.97 * 9.80665);
    run_samples(2000);
    assert_int_equal(sp.current_ma[CS_SIDE_L], 2000);          /* v_abs large, same sign */
    sp.counts[HAL_CH_ACC_L] = 65535U;                           /* rail for 1 s */
    run_samples(1000);
    assert_true(sp.diag.failsafe_active[CS_SIDE_L]);
    assert_int_equal(sp.current_ma[CS_SIDE_L], 1000);
    set_physical(0.0, 0.1, 0.0);                                /* the cab is still */
    run_samples(199 * 5);
    assert_true(sp.diag.failsafe_active[CS_SIDE_L]);
    run_samples(5);                                             /* the handover step */
    assert_false(sp.diag.failsafe_active[CS_SIDE_L]);
    assert_int_equal(sp.current_ma[CS_SIDE_L], 0);
    run_samples(200);
    assert_true(sp.current_ma[CS_SIDE_L] <= 2);                 /* still at rest */
}

/* The schedule restarts when the fault clears: a displacement held at 45 mm during a
 * 4 s fault must not drive b_sky to its 20x ceiling after the handover (the window is
 * refilled with the live d = 0 during the recovery run). */
static void test_recovery_restarts_schedule(void **state)
{
    (void)state;
    configure_mode(CS_MODE_HSAC, 50000U);
    set_physical(0.045, 0.0, 0.0);
    run_samples(5000);
    assert_true(sp.diag.bsky_nspm[CS_SIDE_L] > 900000U);        /* 45 mm mean: 20x */
    sp.counts[HAL_CH_LLV] = 0U;                                 /* rail for 4 s */
    run_samples(4000);
    assert_true(sp.diag.failsafe_active[CS_SIDE_L]);
    set_physical(0.0, 0.0, 0.0);
    run_samples(200 * 5);                                       /* recovery run */
    assert_false(sp.diag.failsafe_active[CS_SIDE_L]);
    /* At most the edge of the filtered step from the held 45 mm down to 0 (x1.5), which
     * is gone one step later: nothing of the held window is left. */
    assert_true(sp.diag.bsky_nspm[CS_SIDE_L] <= 75000U);
    run_samples(5);
    assert_int_equal(sp.diag.bsky_nspm[CS_SIDE_L], 50000U);
    assert_int_equal(sp.diag.m_mean_q16[CS_SIDE_L], 65536);
}

static void test_null_safety(void **state)
{
    (void)state;
    ecu_init(NULL, &port);
    ecu_init(&ecu, NULL);
    assert_false(ecu_sample_step(NULL));
    ecu_control_step(NULL);
    ecu_tick(NULL);
}

/* Post one request on the scripted port's configuration channel. */
static void post_request(uint8_t mode, uint32_t bsky, uint16_t vo, uint16_t on_ma,
                         uint16_t fb_ma, bool malformed)
{
    sp.cfg_req.set.mode = mode;
    sp.cfg_req.set.bsky_nspm = bsky;
    sp.cfg_req.set.vo_mmps = vo;
    sp.cfg_req.set.on_current_ma = on_ma;
    sp.cfg_req.set.fallback_ma = fb_ma;
    sp.cfg_req.malformed = malformed;
    sp.cfg_pending = true;
}

static void assert_running(uint8_t mode, uint32_t bsky, uint16_t vo, uint16_t on_ma,
                           uint16_t fb_ma)
{
    assert_int_equal(ecu.config.mode, mode);
    assert_int_equal(ecu.config.bsky_nspm, bsky);
    assert_int_equal(ecu.config.vo_mmps, vo);
    assert_int_equal(ecu.config.on_current_ma, on_ma);
    assert_int_equal(ecu.config.fallback_ma, fb_ma);
    assert_int_equal(ecu.config.k_f_n_per_a, 1500U);     /* K_F: never set over the HAL */
    /* the last answer carries the set running after it */
    assert_int_equal(sp.cfg_ack.running.mode, mode);
    assert_int_equal(sp.cfg_ack.running.bsky_nspm, bsky);
    assert_int_equal(sp.cfg_ack.running.vo_mmps, vo);
    assert_int_equal(sp.cfg_ack.running.on_current_ma, on_ma);
    assert_int_equal(sp.cfg_ack.running.fallback_ma, fb_ma);
}

/* The configuration channel of hal.h: each request taken once, answered once, right away,
 * with config.h's rules (the defaults HSAC, 50000 N*s/m, 100 mm/s, 1000 mA, 1000 mA;
 * the ranges b_sky 1000..1000000, V_o 1..10000, currents 0..2000). K_F is set to 1500 N/A
 * first, not the default 1200, so that a request keeping K_F is told from one resetting it. */
static void test_config_poll(void **state)
{
    cs_status_t r = CS_E_NULL;
    hal_port_t no_channel;
    cs_config_t kf;
    uint32_t k;
    (void)state;
    config_defaults(&kf);
    kf.k_f_n_per_a = 1500U;
    assert_int_equal(ecu_configure(&ecu, &kf), CS_OK);
    assert_false(ecu_config_poll(&ecu, &r));                   /* nothing posted */
    assert_int_equal(sp.cfg_acks, 0U);

    /* a good request: applied, answered CS_OK, K_F kept */
    post_request((uint8_t)CS_MODE_SA, 90000U, 1000U, 1500U, 500U, false);
    assert_true(ecu_config_poll(&ecu, &r));
    assert_int_equal(r, CS_OK);
    assert_int_equal(sp.cfg_requests, 1U);
    assert_int_equal(sp.cfg_acks, 1U);
    assert_int_equal(sp.cfg_ack.result, CS_OK);
    assert_running((uint8_t)CS_MODE_SA, 90000U, 1000U, 1500U, 500U);
    assert_false(ecu_config_poll(&ecu, NULL));                 /* taken once */
    assert_int_equal(sp.cfg_acks, 1U);
    /* in force from the next control step: its diagnostics say SA */
    for (k = 0U; k < 5U; k++) {
        ecu_tick(&ecu);
    }
    assert_int_equal(sp.diag.mode, CS_MODE_SA);

    /* b_sky 500 < 1000: CS_E_BSKY, nothing changes */
    post_request((uint8_t)CS_MODE_OFF, 500U, 1000U, 1500U, 500U, false);
    assert_true(ecu_config_poll(&ecu, &r));
    assert_int_equal(r, CS_E_BSKY);
    assert_int_equal(sp.cfg_ack.result, CS_E_BSKY);
    assert_running((uint8_t)CS_MODE_SA, 90000U, 1000U, 1500U, 500U);
    /* mode 7: no such cs_mode_t, CS_E_MODE before any other check */
    post_request(7U, 500U, 0U, 2500U, 500U, false);
    assert_true(ecu_config_poll(&ecu, &r));
    assert_int_equal(r, CS_E_MODE);
    /* fallback 2001 mA > 2000: CS_E_CURRENT */
    post_request((uint8_t)CS_MODE_NJ, 50000U, 100U, 1000U, 2001U, false);
    assert_true(ecu_config_poll(&ecu, &r));
    assert_int_equal(r, CS_E_CURRENT);
    /* malformed, values valid: never applied, CS_E_MODE */
    post_request((uint8_t)CS_MODE_NJ, 50000U, 100U, 1000U, 1000U, true);
    assert_true(ecu_config_poll(&ecu, &r));
    assert_int_equal(r, CS_E_MODE);
    /* malformed with V_o 0: the values' reason, CS_E_VO */
    post_request((uint8_t)CS_MODE_NJ, 50000U, 0U, 1000U, 1000U, true);
    assert_true(ecu_config_poll(&ecu, &r));
    assert_int_equal(r, CS_E_VO);
    assert_int_equal(sp.cfg_ack.result, CS_E_VO);
    assert_running((uint8_t)CS_MODE_SA, 90000U, 1000U, 1500U, 500U);
    assert_int_equal(sp.cfg_requests, 6U);
    assert_int_equal(sp.cfg_acks, 6U);

    /* a port without a configuration channel (NULL ops), a NULL ECU: nothing */
    no_channel = port;
    no_channel.config_request = NULL;
    no_channel.config_ack = NULL;
    ecu.port = &no_channel;
    post_request((uint8_t)CS_MODE_OFF, 50000U, 100U, 1000U, 1000U, false);
    r = CS_E_KF;
    assert_false(ecu_config_poll(&ecu, &r));
    assert_int_equal(r, CS_E_KF);                              /* untouched */
    assert_true(sp.cfg_pending);
    ecu.port = &port;
    assert_false(ecu_config_poll(NULL, &r));
    assert_true(sp.cfg_pending);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_init_and_control_rate, setup),
        cmocka_unit_test_setup(test_mode_on_is_constant, setup),
        cmocka_unit_test_setup(test_rail_fault_one_side, setup),
        cmocka_unit_test_setup(test_accel_overrange_is_not_a_fault, setup),
        cmocka_unit_test_setup(test_accel_overrange_each_side, setup),
        cmocka_unit_test_setup(test_stale_channel, setup),
        cmocka_unit_test_setup(test_configuration, setup),
        cmocka_unit_test_setup(test_config_poll, setup),
        cmocka_unit_test_setup(test_chain_skyhook, setup),
        cmocka_unit_test_setup(test_chain_endstop, setup),
        cmocka_unit_test_setup(test_recovery_restarts_velocity, setup),
        cmocka_unit_test_setup(test_recovery_restarts_schedule, setup),
        cmocka_unit_test_setup(test_null_safety, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
