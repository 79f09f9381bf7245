/* SPDX-License-Identifier: Apache-2.0 */
/* test_failsafe.c — the per-side fail-safe supervisor against its specification:
 * immediate fallback on any fault, accumulated diagnostics, recovery after exactly
 * 200 fault-free control steps (1 s at 200 Hz), and any fault restarting the count. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <string.h>
#include "failsafe.h"

enum { CTRL_MA = 1700, FALLBACK_MA = 1000, RECOVERY = 200 };

static void test_healthy_passes_controller(void **state)
{
    (void)state;
    failsafe_t fs;
    failsafe_init(&fs);
    for (int k = 0; k < 1000; k++) {
        assert_int_equal(failsafe_step(&fs, 0U, (uint16_t)(k % 2001), FALLBACK_MA), k % 2001);
    }
    assert_false(fs.active);
    assert_int_equal(fs.diag, 0);
}

static void test_fault_falls_back_at_once_and_recovers_after_1s(void **state)
{
    (void)state;
    failsafe_t fs;
    failsafe_init(&fs);
    assert_int_equal(failsafe_step(&fs, FAILSAFE_DIAG_RAIL_DISP, CTRL_MA, FALLBACK_MA), FALLBACK_MA);
    assert_true(fs.active);
    assert_int_equal(fs.diag, FAILSAFE_DIAG_RAIL_DISP);
    /* a second kind of fault accumulates */
    assert_int_equal(failsafe_step(&fs, FAILSAFE_DIAG_STALE_ACC, CTRL_MA, FALLBACK_MA), FALLBACK_MA);
    assert_int_equal(fs.diag, FAILSAFE_DIAG_RAIL_DISP | FAILSAFE_DIAG_STALE_ACC);
    /* 199 good steps: still on the fallback, recovering */
    for (int k = 1; k < RECOVERY; k++) {
        assert_int_equal(failsafe_step(&fs, 0U, CTRL_MA, FALLBACK_MA), FALLBACK_MA);
        assert_true(fs.diag & FAILSAFE_DIAG_RECOVERING);
    }
    /* the 200th good step hands back to the controller and clears the diagnostics */
    assert_int_equal(failsafe_step(&fs, 0U, CTRL_MA, FALLBACK_MA), CTRL_MA);
    assert_false(fs.active);
    assert_int_equal(fs.diag, 0);
}

static void test_fault_during_recovery_restarts_count(void **state)
{
    (void)state;
    failsafe_t fs;
    failsafe_init(&fs);
    (void)failsafe_step(&fs, FAILSAFE_DIAG_STALE_VREL, CTRL_MA, FALLBACK_MA);
    for (int k = 0; k < 150; k++) {
        (void)failsafe_step(&fs, 0U, CTRL_MA, FALLBACK_MA);
    }
    assert_int_equal(failsafe_step(&fs, FAILSAFE_DIAG_RAIL_ACC, CTRL_MA, FALLBACK_MA), FALLBACK_MA);
    assert_false(fs.diag & FAILSAFE_DIAG_RECOVERING);
    for (int k = 1; k < RECOVERY; k++) {
        assert_int_equal(failsafe_step(&fs, 0U, CTRL_MA, FALLBACK_MA), FALLBACK_MA);
    }
    assert_int_equal(failsafe_step(&fs, 0U, CTRL_MA, FALLBACK_MA), CTRL_MA);
}

/* failsafe_peek announces the first clean step and the handover, and nothing else. */
static void test_peek_events(void **state)
{
    (void)state;
    failsafe_t fs;
    failsafe_init(&fs);
    assert_int_equal(failsafe_peek(&fs, 0U), 0);                    /* healthy */
    assert_int_equal(failsafe_peek(&fs, FAILSAFE_DIAG_RAIL_ACC), 0);
    (void)failsafe_step(&fs, FAILSAFE_DIAG_RAIL_ACC, CTRL_MA, FALLBACK_MA);
    assert_int_equal(failsafe_peek(&fs, FAILSAFE_DIAG_RAIL_ACC), 0); /* still faulty */
    assert_int_equal(failsafe_peek(&fs, 0U), FAILSAFE_EVT_CLEARED);
    for (int k = 1; k < RECOVERY; k++) {
        (void)failsafe_step(&fs, 0U, CTRL_MA, FALLBACK_MA);
        assert_int_equal(failsafe_peek(&fs, 0U), (k == RECOVERY - 1) ? FAILSAFE_EVT_HANDOVER : 0);
    }
    assert_int_equal(failsafe_step(&fs, 0U, CTRL_MA, FALLBACK_MA), CTRL_MA);  /* handed over */
    assert_int_equal(failsafe_peek(&fs, 0U), 0);
    assert_int_equal(failsafe_peek(NULL, 0U), 0);
}

static void test_null_gives_fallback(void **state)
{
    (void)state;
    assert_int_equal(failsafe_step(NULL, 0U, CTRL_MA, FALLBACK_MA), FALLBACK_MA);
    failsafe_init(NULL);
}

static void test_constants_match_design(void **state)
{
    (void)state;
    assert_int_equal(FAILSAFE_RECOVERY_STEPS, 200);   /* 1 s at 200 Hz */
    assert_int_equal(FAILSAFE_STALE_SAMPLES, 5);      /* one control period at 1 kHz */
}

/* A corrupted flag (a byte of 2, a bit flip away from 0) reads as "active", defined (the
 * flag is a uint8_t; as a bool the load would be undefined, which the sanitizer build
 * catches): the fallback current, and recovery after 200 good steps as from a fault.
 * A corrupted count hands over when failsafe_peek says it will. */
static void test_corrupted_flag_is_active(void **state)
{
    (void)state;
    failsafe_t fs;
    const unsigned char two = 2U;
    failsafe_init(&fs);
    memcpy(&fs.active, &two, 1U);
    assert_int_equal(failsafe_peek(&fs, 0U), FAILSAFE_EVT_CLEARED);
    for (int k = 1; k < RECOVERY; k++) {
        assert_int_equal(failsafe_step(&fs, 0U, CTRL_MA, FALLBACK_MA), FALLBACK_MA);
    }
    assert_int_equal(failsafe_step(&fs, 0U, CTRL_MA, FALLBACK_MA), CTRL_MA);
    assert_int_equal(fs.active, 0);
    /* A corrupted count at its maximum: the step hands over, as failsafe_peek says. */
    fs.active = 1U;
    fs.good_steps = UINT16_MAX;
    assert_int_equal(failsafe_peek(&fs, 0U), FAILSAFE_EVT_HANDOVER);
    assert_int_equal(failsafe_step(&fs, 0U, CTRL_MA, FALLBACK_MA), CTRL_MA);
    assert_int_equal(fs.active, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_healthy_passes_controller),
        cmocka_unit_test(test_fault_falls_back_at_once_and_recovers_after_1s),
        cmocka_unit_test(test_fault_during_recovery_restarts_count),
        cmocka_unit_test(test_corrupted_flag_is_active),
        cmocka_unit_test(test_peek_events),
        cmocka_unit_test(test_null_gives_fallback),
        cmocka_unit_test(test_constants_match_design),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
