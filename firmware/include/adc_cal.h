/* SPDX-License-Identifier: Apache-2.0 */
/* adc_cal.h — ADC counts to sensor volts and engineering units (docs/design.md §4).
 *
 * Input of every function: one left-justified 16-bit ADC word, counts 0..65535 for
 * 0..5 V (V_adc = counts * 5 V / 65536). The conditioning box maps the bipolar sensor
 * output V_s into that range as V_adc = V_s / 4 + 2.5 V; these functions invert it,
 * V_s = 4 * (V_adc - 2.5 V), and scale V_s by the calibration in cs_sensor_cal.h (the
 * single source of the numbers; nothing is typed here).
 *
 * Exactness: every result is the exact rational value rounded half away from zero to
 * the nearest integer of the output unit (integer arithmetic only, 64-bit intermediates,
 * no overflow for any input) for a sensitivity in [ADC_CAL_EU_PER_V_MIN,
 * ADC_CAL_EU_PER_V_MAX]; outside, the sensitivity is clamped to that range (the build
 * checks that every sensitivity of cs_sensor_cal.h lies in it). One count is
 * 305.17578125 uV of sensor voltage, i.e.
 * 1.526 um, 30.52 um/s, 299.3 um/s^2 with the calibration of cs_sensor_cal.h.
 * Arithmetic: V_s * 2^16 in volts is the integer counts * 20 - 655360 (the conversion
 * requires the full scale and the offset, times the divider, to be whole volts; the build
 * fails otherwise), so each result is that integer times the per-volt factor, rounded by
 * one shift of 16: the same rational as counts -> mV -> unit, without its division by
 * 65 536 000. tests/firmware/test_adc_cal.c checks all 65536 counts against the exact
 * rational for the three sensitivities and the extreme ones.
 * Cost: constant, one 32x32 -> 64-bit multiply-accumulate, no division, no branch.
 * adc_cal_counts_to_eu and adc_cal_is_rail, called per channel on every 1 kHz sample,
 * are static inline here (a call would cost as much as the conversion).
 */
#ifndef ADC_CAL_H
#define ADC_CAL_H

#include <stdbool.h>
#include <stdint.h>
#include "cs_sensor_cal.h"
#include "fx.h"

/* V_s * 2^16 in volts = (counts * full_scale_mv * divider - offset_mv * divider * 2^16)
 * / 1000, an integer when both products are whole volts (20 V and 10 V with
 * cs_sensor_cal.h): the 1000 cancels, and every conversion is one multiply and one
 * rounding shift by 16 of the same numerator over the same denominator. */
#if (((CS_CAL_ADC_FULL_SCALE_MV * CS_CAL_BOX_DIVIDER) % 1000) != 0) || \
    (((CS_CAL_BOX_OFFSET_MV * CS_CAL_BOX_DIVIDER) % 1000) != 0)
#error "cs_sensor_cal.h: ADC full scale * divider and offset * divider must be whole volts"
#endif
#define ADC_CAL_SPAN_V     ((CS_CAL_ADC_FULL_SCALE_MV * CS_CAL_BOX_DIVIDER) / 1000)
#define ADC_CAL_OFFSET_V   ((CS_CAL_BOX_OFFSET_MV * CS_CAL_BOX_DIVIDER) / 1000)

/**
 * @brief  Sensor voltage V_s in volts times 2^16, exact: counts * 20 - 10 * 2^16 with
 *         cs_sensor_cal.h (span * counts - offset * 2^16).
 * @param[in] counts  ADC word, 0..65535.
 * @return V_s * 2^16 (Q16.16 volts), exact, no rounding; |result| <= 655360 < 2^20.
 */
static inline int32_t adc_cal_sensor_v_x65536(uint16_t counts)
{
    const int32_t span_v = ADC_CAL_SPAN_V;
    const int32_t offset_v = ADC_CAL_OFFSET_V;
    const uint32_t counts_span = (uint32_t)1U << (uint32_t)CS_CAL_ADC_COUNTS_LOG2;
    return ((int32_t)counts * span_v) - (offset_v * (int32_t)counts_span);
}

/**
 * @brief  Sensor voltage V_s in microvolts: counts * 20e6 / 65536 - 10e6.
 * @param[in] counts  ADC word, 0..65535.
 * @return uV, rounded half away from zero: -10000000 (counts 0) .. +9999695 (counts 65535);
 *         0 at counts 32768. No saturation needed (the range is that of the formula).
 */
int32_t adc_cal_counts_to_sensor_uv(uint16_t counts);

/* Sensitivity range adc_cal_counts_to_eu takes, output units per volt: [-2^26, 2^26 - 1]
 * (the sensors of cs_sensor_cal.h are below 2^20). */
#define ADC_CAL_EU_PER_V_MIN  (-67108864)
#define ADC_CAL_EU_PER_V_MAX  67108863
#if (CS_CAL_DISP_UM_PER_V < ADC_CAL_EU_PER_V_MIN) || (CS_CAL_DISP_UM_PER_V > ADC_CAL_EU_PER_V_MAX)
#error "cs_sensor_cal.h: CS_CAL_DISP_UM_PER_V outside [ADC_CAL_EU_PER_V_MIN, _MAX]"
#endif
#if (CS_CAL_VREL_UMPS_PER_V < ADC_CAL_EU_PER_V_MIN) || \
    (CS_CAL_VREL_UMPS_PER_V > ADC_CAL_EU_PER_V_MAX)
#error "cs_sensor_cal.h: CS_CAL_VREL_UMPS_PER_V outside [ADC_CAL_EU_PER_V_MIN, _MAX]"
#endif
#if (CS_CAL_ACC_UMPS2_PER_V < ADC_CAL_EU_PER_V_MIN) || \
    (CS_CAL_ACC_UMPS2_PER_V > ADC_CAL_EU_PER_V_MAX)
#error "cs_sensor_cal.h: CS_CAL_ACC_UMPS2_PER_V outside [ADC_CAL_EU_PER_V_MIN, _MAX]"
#endif

/* The conversion below shifts V_s * 2^16 (in V) left by 11: it needs |V_s| < 16 V. */
#if (ADC_CAL_OFFSET_V > 15) || ((ADC_CAL_SPAN_V - ADC_CAL_OFFSET_V) > 15)
#error "cs_sensor_cal.h: the sensor voltage range exceeds +-15 V"
#endif
#if (CS_CAL_ADC_COUNTS_LOG2 != 16)
#error "adc_cal_counts_to_eu is written for a 16-bit ADC word"
#endif

/**
 * @brief  V_s (volts, exact) * eu_per_v in the channel's engineering unit. Arithmetic:
 *         P = (V_s 2^16 * 2^11) * (eu_per_v * 2^5) = V_s * eu_per_v * 2^32, one
 *         32 x 32 -> 64-bit multiply (|V_s 2^27| < 2^31, |eu_per_v 2^5| < 2^31); the result
 *         is the high word of P + 2^31 (floor), or of P + 2^31 - 1 when P < 0, which moves
 *         only an exact negative tie (P is a multiple of 2^16) away from zero. One
 *         saturation (folded away for a constant sensitivity), one SMLAL, no branch.
 * @param[in] counts    ADC word, 0..65535.
 * @param[in] eu_per_v  sensitivity of the channel, output units per volt (integer);
 *                      saturated to [ADC_CAL_EU_PER_V_MIN, ADC_CAL_EU_PER_V_MAX].
 * @return V_s * eu_per_v rounded half away from zero; exact for eu_per_v in range and every
 *         count (error 0 against the rational value; tests/firmware/test_adc_cal.c checks
 *         every count); |result| <= 15 V * 2^26 < 2^30, no output saturation.
 */
static inline int32_t adc_cal_counts_to_eu(uint16_t counts, int32_t eu_per_v)
{
    const int32_t k = fx_clamp_s32(eu_per_v, ADC_CAL_EU_PER_V_MIN, ADC_CAL_EU_PER_V_MAX);
    const int32_t v_x2p27 = adc_cal_sensor_v_x65536(counts) * 2048;
    const int32_t k_x32 = k * 32;
    /* The product's sign is the sign bit of v XOR k (when either is 0 there is no tie). */
    const uint32_t negative = ((uint32_t)v_x2p27 ^ (uint32_t)k_x32) >> 31U;
    const uint64_t bias_u = ((uint64_t)1U << 31U) - (uint64_t)negative;
    const int64_t bias = (int64_t)bias_u;
    return (int32_t)fx_floor_shift_s64(((int64_t)v_x2p27 * (int64_t)k_x32) + bias, 32U);
}

/**
 * @brief  Relative displacement (LVDT): V_s * CS_CAL_DISP_UM_PER_V (adc_cal_counts_to_eu).
 * @param[in] counts  ADC word, 0..65535.
 * @return um, rounded half away from zero, -50000..+49998.
 */
int32_t adc_cal_counts_to_um(uint16_t counts);

/**
 * @brief  Relative velocity (VP510): V_s * CS_CAL_VREL_UMPS_PER_V (adc_cal_counts_to_eu).
 * @param[in] counts  ADC word, 0..65535.
 * @return um/s, rounded half away from zero, -1000000..+999969.
 */
int32_t adc_cal_counts_to_umps(uint16_t counts);

/**
 * @brief  Vertical acceleration: V_s * CS_CAL_ACC_UMPS2_PER_V (adc_cal_counts_to_eu).
 * @param[in] counts  ADC word, 0..65535.
 * @return um/s^2, rounded half away from zero, -9806650..+9806351.
 */
int32_t adc_cal_counts_to_umps2(uint16_t counts);

/**
 * @brief  Rail fault: within 0.5 % of either rail (sensor clipped, open or shorted).
 * @param[in] counts  ADC word, 0..65535.
 * @return true when counts <= CS_CAL_RAIL_LOW_COUNTS or counts >= CS_CAL_RAIL_HIGH_COUNTS.
 */
static inline bool adc_cal_is_rail(uint16_t counts)
{
    /* Compared as signed int32: the calibration limits are signed constants. */
    const int32_t c = (int32_t)counts;
    return (c <= CS_CAL_RAIL_LOW_COUNTS) || (c >= CS_CAL_RAIL_HIGH_COUNTS);
}

#endif /* ADC_CAL_H */
