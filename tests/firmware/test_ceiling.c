/* SPDX-License-Identifier: Apache-2.0 */
/* test_ceiling.c — the passive-force ceiling (ceiling.c) against a double-precision model
 * of ceiling.h written here:
 *   cap = min(c_ref |v| / K_F, 2 A) + (2 A - that) * clip((f_slow - 0.7) / 0.2, 0, 1),
 *   f_slow += (f_e - f_slow) / 64, f_e = f if evident else 0.2.
 * Bounds (ceiling.h): the cap within c_ref / (2 K_F) + 0.5 mA, plus 1 mA for the weight's
 * and the lift's truncations and 0.15 mA for the Q15 constants of 0.7 and 0.2; f_slow within 65 Q15 LSB (the truncated step's lag, 64 LSB,
 * and f's halving, 1 LSB, through the mean). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include "ceiling.h"
#include "cs_types.h"
#include "freq_gain.h"

static double ref_cap_ma(double c_ref, double v_umps, double k_f, double f_slow)
{
    const double v = fmin(fabs(v_umps), 4194304.0);
    const double cap = fmin(c_ref * v / (1000.0 * k_f), 2000.0);
    const double w = fmin(fmax((f_slow - 0.7) / 0.2, 0.0), 1.0);
    return cap + (2000.0 - cap) * w;
}

static void test_init_and_restart(void **state)
{
    (void)state;
    ceiling_t c;
    ceiling_init(&c);
    assert_int_equal(c.c_ref_nspm, CEILING_C_REF_NSPM_DEFAULT);
    assert_int_equal(c.f_slow_q15, 32768);
    c.c_ref_nspm = 1234U;
    c.f_slow_q15 = 7000U;
    ceiling_restart(&c);
    assert_int_equal(c.c_ref_nspm, 1234U);     /* configuration kept */
    assert_int_equal(c.f_slow_q15, 32768);     /* history forgotten: lifted */
    ceiling_init(NULL);
    ceiling_restart(NULL);
    ceiling_update(NULL, 65536, true);
    assert_int_equal(ceiling_current_ma(NULL, 100000, 1200U), CS_I_MAX_MA);
    assert_int_equal(ceiling_cap_ma(NULL, 500U, 1200U), CS_I_MAX_MA);
    c.c_ref_nspm = 0U;   /* no reference damper: no ceiling, whatever the passive current */
    assert_int_equal(ceiling_cap_ma(&c, 500U, 1200U), CS_I_MAX_MA);
    c.c_ref_nspm = 5800U;
    assert_int_equal(ceiling_cap_ma(&c, 500U, 0U), CS_I_MAX_MA);
}

/* Every velocity class (0, small, the mm/s rounding edge, large, the clip, INT32_MIN/MAX)
 * times K_F, c_ref and f_slow across the ramp and its clips. */
static void test_cap_against_model(void **state)
{
    (void)state;
    static const int32_t vs[] = { 0, 1, 499, 500, 501, -1500, 12345, -50000, 206897, 413793,
                                  -999999, 3000000, 4194304, 4194305, INT32_MAX, INT32_MIN };
    static const uint16_t kfs[] = { 100U, 1200U, 20000U };
    static const uint16_t crefs[] = { 1U, 5800U, 65535U };
    static const uint16_t fs[] = { 6553U, 20000U, 22938U, 22939U, 24000U, 26214U, 29490U,
                                   29491U, 32768U };
    for (size_t i = 0; i < sizeof vs / sizeof vs[0]; i++) {
        for (size_t k = 0; k < sizeof kfs / sizeof kfs[0]; k++) {
            for (size_t r = 0; r < sizeof crefs / sizeof crefs[0]; r++) {
                for (size_t j = 0; j < sizeof fs / sizeof fs[0]; j++) {
                    const ceiling_t c = { crefs[r], fs[j] };
                    const uint16_t got = ceiling_current_ma(&c, vs[i], kfs[k]);
                    /* hsac's form: the cap from the passive current it also uses itself */
                    const uint16_t got_cap = ceiling_cap_ma(&c, ceiling_passive_ma(&c, vs[i],
                                                                                   kfs[k]),
                                                            kfs[k]);
                    const double want = ref_cap_ma(crefs[r], (double)vs[i], kfs[k],
                                                   fs[j] / 32768.0);
                    /* + 0.15: the Q15 constants 22938 and 6553 against 0.7 and 0.2 */
                    const double tol = crefs[r] / (2.0 * kfs[k]) + 1.65;
                    assert_true(got <= CS_I_MAX_MA);
                    if ((fabs(got - want) > tol) || (fabs(got_cap - want) > tol)) {
                        fail_msg("v %d K_F %u c_ref %u f_slow %u: %u / %u mA, model %.2f",
                                 (int)vs[i], kfs[k], crefs[r], fs[j], got, got_cap, want);
                    }
                }
            }
        }
    }
}

/* The cap's formats exactly (ceiling.h): w = floor(clip(f_slow - 0.7, 0, 0.2) * 2^16 / 0.2)
 * in Q15/Q16, cap = p + ((2000 - p) * w >> 16) with p = min(passive, 2000), at every f_slow
 * (the corrupted values beyond [F_MIN, 1.0] included: clipped first) and passive currents
 * across the range: the fully held ceiling (w = 0) and the smallest lifts beside it. */
static void test_cap_formats_exact(void **state)
{
    (void)state;
    static const uint16_t passives[] = { 0U, 1U, 483U, 1000U, 1999U, 2000U, 2001U, 65535U };
    const int32_t span = CEILING_F_HI_Q15 - CEILING_F_LO_Q15;
    for (uint32_t f = 0U; f <= 65535U; f++) {
        const int32_t f_slow = (f < (uint32_t)CEILING_F_MIN_Q15) ? CEILING_F_MIN_Q15
                               : ((f > (uint32_t)CEILING_ONE_Q15) ? CEILING_ONE_Q15 : (int32_t)f);
        const int32_t above = (f_slow <= CEILING_F_LO_Q15) ? 0
                              : ((f_slow >= CEILING_F_HI_Q15) ? span : (f_slow - CEILING_F_LO_Q15));
        const uint32_t w = ((uint32_t)above * 65536U) / (uint32_t)span;
        const ceiling_t c = { 5800U, (uint16_t)f };
        for (size_t i = 0; i < sizeof passives / sizeof passives[0]; i++) {
            const uint32_t p = (passives[i] > 2000U) ? 2000U : passives[i];
            const uint32_t want = p + (((2000U - p) * w) >> 16U);
            const uint16_t got = ceiling_cap_ma(&c, passives[i], 1200U);
            if (got != want) {
                fail_msg("f_slow %u passive %u: %u mA, want %u", f, passives[i], got, want);
            }
        }
    }
}

/* The unlifted passive current (hsac's extension floor) against min(c_ref |v| / K_F, 2 A),
 * whatever f_slow: within c_ref / (2 K_F) + 0.5 mA (ceiling.h); 0 without a reference. */
static void test_passive_against_model(void **state)
{
    (void)state;
    static const int32_t vs[] = { 0, 1, 499, 500, 501, -1500, 12345, -50000, 100000, 413793,
                                  -999999, 4194304, 4194305, INT32_MAX, INT32_MIN };
    static const uint16_t kfs[] = { 100U, 1200U, 20000U };
    static const uint16_t crefs[] = { 1U, 5800U, 65535U };
    for (size_t i = 0; i < sizeof vs / sizeof vs[0]; i++) {
        for (size_t k = 0; k < sizeof kfs / sizeof kfs[0]; k++) {
            for (size_t r = 0; r < sizeof crefs / sizeof crefs[0]; r++) {
                const ceiling_t c = { crefs[r], 32768U };   /* f_slow 1.0: not used */
                const uint16_t got = ceiling_passive_ma(&c, vs[i], kfs[k]);
                const double want = ref_cap_ma(crefs[r], (double)vs[i], kfs[k], 0.0);
                if (fabs(got - want) > crefs[r] / (2.0 * kfs[k]) + 0.5) {
                    fail_msg("v %d K_F %u c_ref %u: %u mA, model %.2f", (int)vs[i], kfs[k],
                             crefs[r], got, want);
                }
            }
        }
    }
    {
        const ceiling_t none = { 0U, 32768U };
        ceiling_t c;
        ceiling_init(&c);
        assert_int_equal(ceiling_passive_ma(&c, 100000, 1200U), 483U);  /* 5800 * 0.1 / 1200 */
        assert_int_equal(ceiling_passive_ma(&c, -100000, 1200U), 483U);
        assert_int_equal(ceiling_passive_ma(NULL, 100000, 1200U), 0U);
        assert_int_equal(ceiling_passive_ma(&none, 100000, 1200U), 0U);
        assert_int_equal(ceiling_passive_ma(&c, 100000, 0U), 0U);
    }
}

/* The lift: cap + (2000 - cap) * w / 2^16, truncated, its inputs clipped. */
static void test_lift(void **state)
{
    (void)state;
    assert_int_equal(ceiling_lift_ma(483U, 0U), 483U);
    assert_int_equal(ceiling_lift_ma(483U, CEILING_W_ONE_Q16), 2000U);
    assert_int_equal(ceiling_lift_ma(483U, UINT32_MAX), 2000U);
    assert_int_equal(ceiling_lift_ma(1000U, 32768U), 1500U);
    assert_int_equal(ceiling_lift_ma(0U, 1U), 0U);          /* 2000 / 65536 truncated */
    assert_int_equal(ceiling_lift_ma(0U, 33U), 1U);         /* 2000 * 33 / 65536 = 1.007 */
    assert_int_equal(ceiling_lift_ma(3000U, 0U), 2000U);    /* cap above 2 A taken as 2 A */
    assert_int_equal(ceiling_lift_ma(UINT16_MAX, 12345U), 2000U);
}

/* The ceiling's defaults: 0.1 m/s is 5800 * 0.1 / 1200 = 483 mA while the cab reads the
 * road (f_slow <= 0.7), 2 A at resonance (f_slow >= 0.9), half way between at 0.8. */
static void test_defaults_road_and_resonance(void **state)
{
    (void)state;
    ceiling_t c;
    ceiling_init(&c);
    c.f_slow_q15 = 16384U;                                         /* 0.5 */
    assert_int_equal(ceiling_current_ma(&c, 100000, 1200U), 483U);
    assert_int_equal(ceiling_current_ma(&c, -100000, 1200U), 483U);
    c.f_slow_q15 = 32768U;
    assert_int_equal(ceiling_current_ma(&c, 100000, 1200U), 2000U);
    c.f_slow_q15 = 26214U;                                         /* 0.8 */
    assert_true(abs((int)ceiling_current_ma(&c, 100000, 1200U) - 1242) <= 1);
    /* The roundings by hand (w = 0): 1500 um/s is 2 mm/s (half up), times 1000 over 1200
     * is 1.667, 2 mA; 1499 um/s is 1 mm/s, 0.833, 1 mA. */
    c.c_ref_nspm = 1000U;
    c.f_slow_q15 = 16384U;
    assert_int_equal(ceiling_current_ma(&c, 1500, 1200U), 2U);
    assert_int_equal(ceiling_current_ma(&c, 1499, 1200U), 1U);
    assert_int_equal(ceiling_current_ma(&c, 1500, 2000U), 1U);   /* 2 * 1000 / 2000 = 1.0 */
    assert_int_equal(ceiling_current_ma(&c, 2500, 2000U), 2U);   /* 3 mm/s: 1.5, half up */
    c.c_ref_nspm = 0U;                                             /* switched off */
    c.f_slow_q15 = 16384U;
    assert_int_equal(ceiling_current_ma(&c, 100000, 1200U), CS_I_MAX_MA);
    c.c_ref_nspm = 5800U;
    assert_int_equal(ceiling_current_ma(&c, 100000, 0U), CS_I_MAX_MA);
}

/* f_slow follows f as a mean over 64 steps, and F_MIN when the means hold no motion;
 * a corrupted state is clipped first. A pseudo-random sequence of f and evidence. */
static void test_slow_mean_against_model(void **state)
{
    (void)state;
    ceiling_t c;
    double ref = 1.0;
    uint32_t x = 12345U;
    ceiling_init(&c);
    for (int k = 0; k < 20000; k++) {
        x = x * 1103515245U + 12345U;
        /* each f for three steps; the evidence off one stretch of 700 in three */
        const int32_t f_q16 = 13107 + (int32_t)((x >> 8) % 52430U);
        const bool evident = ((k / 700) % 3) != 2;
        for (int h = 0; h < 3; h++) {
            ceiling_update(&c, f_q16, evident);
            ref += ((evident ? f_q16 / 65536.0 : 0.2) - ref) / 64.0;
            if (fabs(c.f_slow_q15 / 32768.0 - ref) > 65.0 / 32768.0) {
                fail_msg("step %d: f_slow %.6f, model %.6f", k, c.f_slow_q15 / 32768.0, ref);
            }
            assert_true(c.f_slow_q15 >= 6553U && c.f_slow_q15 <= 32768U);
        }
    }
    /* f beyond its clips is taken at them */
    for (int k = 0; k < 2000; k++) {
        ceiling_update(&c, INT32_MAX, true);
    }
    assert_true(c.f_slow_q15 >= 32768U - 64U && c.f_slow_q15 <= 32768U);
    for (int k = 0; k < 2000; k++) {
        ceiling_update(&c, INT32_MIN, true);
    }
    assert_true(c.f_slow_q15 >= 6553U && c.f_slow_q15 <= 6553U + 64U);
    c.f_slow_q15 = 65535U;                         /* corrupted: clipped to 1.0 first */
    ceiling_update(&c, 65536, true);
    assert_int_equal(c.f_slow_q15, 32768U);
    c.f_slow_q15 = 0U;                             /* corrupted: clipped to F_MIN first */
    ceiling_update(&c, 13107, true);
    assert_int_equal(c.f_slow_q15, 6553U);
    c.f_slow_q15 = 0U;
    assert_int_equal(ceiling_current_ma(&c, 100000, 1200U), 483U);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_init_and_restart),
        cmocka_unit_test(test_cap_against_model),
        cmocka_unit_test(test_cap_formats_exact),
        cmocka_unit_test(test_passive_against_model),
        cmocka_unit_test(test_lift),
        cmocka_unit_test(test_defaults_road_and_resonance),
        cmocka_unit_test(test_slow_mean_against_model),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
