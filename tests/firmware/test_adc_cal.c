/* SPDX-License-Identifier: Apache-2.0 */
/* test_adc_cal.c — adc_cal.c against references built from cs_sensor_cal.h in the test:
 * an exact rational reference (numerator and denominator as 128-bit integers, rounded
 * half away from zero) and a double-precision reference of the same formula
 * V_s = 4 (counts * 5 V / 65536 - 2.5 V), eu = V_s * sensitivity. Every one of the
 * 65536 counts is checked; the bound is exact (0 LSB) for the rounding and 0.5 LSB
 * between the result and the double value. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include "adc_cal.h"
#include "cs_sensor_cal.h"

typedef __int128 i128;

/* n / d (d > 0) rounded half away from zero, exact. */
static i128 ref_div_round(i128 n, i128 d)
{
    i128 an = (n < 0) ? -n : n;
    i128 q = (2 * an + d) / (2 * d);
    return (n < 0) ? -q : q;
}

static i128 ref_sat32(i128 x)
{
    return (x > INT32_MAX) ? INT32_MAX : ((x < INT32_MIN) ? INT32_MIN : x);
}

/* Sensor volts, double: V_s = divider * (counts * full_scale / 2^bits - offset). */
static double ref_sensor_v(unsigned counts)
{
    double v_adc = ldexp((double)counts * CS_CAL_ADC_FULL_SCALE_MV * 1e-3, -CS_CAL_ADC_COUNTS_LOG2);
    return CS_CAL_BOX_DIVIDER * (v_adc - CS_CAL_BOX_OFFSET_MV * 1e-3);
}

/* Exact: V_s in volts = num / den with these integers (den = 1000 * 2^16, mV -> V). */
static i128 ref_sensor_num(unsigned counts)
{
    return (i128)CS_CAL_BOX_DIVIDER
           * ((i128)counts * CS_CAL_ADC_FULL_SCALE_MV
              - ((i128)CS_CAL_BOX_OFFSET_MV << CS_CAL_ADC_COUNTS_LOG2));
}
static const i128 ref_sensor_den = (i128)1000 << CS_CAL_ADC_COUNTS_LOG2;

static void test_sensor_uv_all_counts(void **state)
{
    (void)state;
    for (unsigned c = 0; c <= 65535U; c++) {
        int32_t got = adc_cal_counts_to_sensor_uv((uint16_t)c);
        i128 exact = ref_div_round(ref_sensor_num(c) * 1000000, ref_sensor_den);
        double dv = ref_sensor_v(c) * 1e6;
        assert_int_equal(got, (int32_t)exact);
        assert_true(fabs((double)got - dv) <= 0.5);
    }
}

static void test_sensor_uv_anchors(void **state)
{
    (void)state;
    /* The conditioning box of docs/design.md §4: mid-scale is 0 V, 0 counts is -10 V, one
     * count is 20 V / 65536 = 305.17578125 uV. */
    assert_int_equal(adc_cal_counts_to_sensor_uv(32768U), 0);
    assert_int_equal(adc_cal_counts_to_sensor_uv(0U), -10000000);
    assert_int_equal(adc_cal_counts_to_sensor_uv(1U), -9999695);       /* -9999694.82 */
    assert_int_equal(adc_cal_counts_to_sensor_uv(32769U), 305);        /* 305.18      */
    assert_int_equal(adc_cal_counts_to_sensor_uv(32767U), -305);
    assert_int_equal(adc_cal_counts_to_sensor_uv(65535U), 9999695);    /* 9999694.82  */
    /* Exact tie: 2 counts = 610.3515625 uV; 128 counts = 39062.5 uV -> away from zero. */
    assert_int_equal(adc_cal_counts_to_sensor_uv(32768U + 128U), 39063);
    assert_int_equal(adc_cal_counts_to_sensor_uv(32768U - 128U), -39063);
}

/* One engineering-unit conversion against both references for every count. */
static void check_eu_all_counts(int32_t (*fn)(uint16_t), int32_t per_v)
{
    unsigned ties = 0;
    for (unsigned c = 0; c <= 65535U; c++) {
        int32_t got = fn((uint16_t)c);
        i128 num = ref_sensor_num(c) * per_v;
        i128 exact = ref_div_round(num, ref_sensor_den);
        double dv = ref_sensor_v(c) * per_v;
        i128 rem = num % ref_sensor_den;
        if ((rem == ref_sensor_den / 2) || (rem == -(ref_sensor_den / 2))) {
            ties++;
        }
        assert_int_equal(got, (int32_t)exact);
        assert_int_equal(adc_cal_counts_to_eu((uint16_t)c, per_v), got);
        assert_true(fabs((double)got - dv) <= 0.5 + 1e-6);
    }
    print_message("  sensitivity %d/V: %u exact ties, all rounded away from zero\n",
                  (int)per_v, ties);
}

static void test_um_all_counts(void **state)
{
    (void)state;
    check_eu_all_counts(adc_cal_counts_to_um, CS_CAL_DISP_UM_PER_V);
    /* docs/design.md §4: 5 mm/V over +-10 V is +-50 mm. */
    assert_int_equal(adc_cal_counts_to_um(0U), -50000);
    assert_int_equal(adc_cal_counts_to_um(32768U), 0);
    assert_int_equal(adc_cal_counts_to_um(65535U), 49998);   /* 49998.47 */
}

static void test_umps_all_counts(void **state)
{
    (void)state;
    check_eu_all_counts(adc_cal_counts_to_umps, CS_CAL_VREL_UMPS_PER_V);
    /* 0.1 (m/s)/V: +-1 m/s. */
    assert_int_equal(adc_cal_counts_to_umps(0U), -1000000);
    assert_int_equal(adc_cal_counts_to_umps(65535U), 999969);  /* 999969.48 */
}

static void test_umps2_all_counts(void **state)
{
    (void)state;
    check_eu_all_counts(adc_cal_counts_to_umps2, CS_CAL_ACC_UMPS2_PER_V);
    /* 10 V/g: -10 V is -1 g = -9.80665 m/s^2. */
    assert_int_equal(adc_cal_counts_to_umps2(0U), -9806650);
    assert_int_equal(adc_cal_counts_to_umps2(32768U), 0);
}

/* Any sensitivity: every count against the exact rational (the divisor 1000 * 2^16 of
 * the reference is not a power of two, so this checks the shift arithmetic's rounding of
 * every tie), for the extremes and for random sensitivities; a sensitivity beyond
 * [ADC_CAL_EU_PER_V_MIN, ADC_CAL_EU_PER_V_MAX] counts as the nearer limit. */
static void test_eu_extreme_sensitivities(void **state)
{
    (void)state;
    static const int32_t ks[] = { INT32_MAX, INT32_MIN, INT32_MIN + 1, 0, 1, -1, 999999, -7,
                                  ADC_CAL_EU_PER_V_MAX, ADC_CAL_EU_PER_V_MIN, -ADC_CAL_EU_PER_V_MAX,
                                  3, 5, 1000, 65536, -980665, 3276800, 214748364, -214748365 };
    uint32_t lcg = 12345U;
    for (size_t i = 0; i < sizeof ks / sizeof ks[0] + 16U; i++) {
        int32_t k;
        if (i < sizeof ks / sizeof ks[0]) {
            k = ks[i];
        } else {
            lcg = lcg * 1664525U + 1013904223U;   /* Numerical Recipes LCG */
            k = (int32_t)lcg;
        }
        for (unsigned c = 0; c <= 65535U; c++) {
            const i128 k_sat = (k > ADC_CAL_EU_PER_V_MAX) ? ADC_CAL_EU_PER_V_MAX
                               : ((k < ADC_CAL_EU_PER_V_MIN) ? ADC_CAL_EU_PER_V_MIN : k);
            i128 exact = ref_sat32(ref_div_round(ref_sensor_num(c) * k_sat, ref_sensor_den));
            assert_int_equal(adc_cal_counts_to_eu((uint16_t)c, k), (int32_t)exact);
        }
    }
    /* Saturation of the sensitivity, not wrap: -10 V * INT32_MAX/V and -10 V * INT32_MIN/V
     * are -10 V * (2^26 - 1)/V and -10 V * -2^26/V. */
    assert_int_equal(adc_cal_counts_to_eu(0U, INT32_MAX), -671088630);
    assert_int_equal(adc_cal_counts_to_eu(0U, INT32_MIN), 671088640);
    assert_int_equal(adc_cal_counts_to_eu(0U, ADC_CAL_EU_PER_V_MIN - 1), 671088640);
    assert_int_equal(adc_cal_counts_to_eu(0U, ADC_CAL_EU_PER_V_MAX + 1), -671088630);
    assert_int_equal(adc_cal_counts_to_eu(65535U, INT32_MAX), 671068150);   /* 671068150.0003 */
}

static void test_rail_all_counts(void **state)
{
    (void)state;
    unsigned n_rail = 0;
    for (unsigned c = 0; c <= 65535U; c++) {
        bool expect = (c <= (unsigned)CS_CAL_RAIL_LOW_COUNTS) || (c >= (unsigned)CS_CAL_RAIL_HIGH_COUNTS);
        assert_int_equal(adc_cal_is_rail((uint16_t)c), expect);
        n_rail += expect ? 1U : 0U;
    }
    /* docs/design.md §4: within 0.5 % of either rail (0.005 * 65535 = 327.7 counts). */
    assert_int_equal(CS_CAL_RAIL_LOW_COUNTS, (int)floor(0.005 * 65535.0));
    assert_true(adc_cal_is_rail(0U));
    assert_true(adc_cal_is_rail(327U));
    assert_false(adc_cal_is_rail(328U));
    assert_false(adc_cal_is_rail(32768U));
    assert_false(adc_cal_is_rail(65207U));
    assert_true(adc_cal_is_rail(65208U));
    assert_true(adc_cal_is_rail(65535U));
    assert_int_equal(n_rail, 2U * 328U);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sensor_uv_all_counts),
        cmocka_unit_test(test_sensor_uv_anchors),
        cmocka_unit_test(test_um_all_counts),
        cmocka_unit_test(test_umps_all_counts),
        cmocka_unit_test(test_umps2_all_counts),
        cmocka_unit_test(test_eu_extreme_sensitivities),
        cmocka_unit_test(test_rail_all_counts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
