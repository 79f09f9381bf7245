/* adc_cal.h — ADC counts to sensor volts and engineering units (DESIGN.md §3).
 *
 * Input of every function: one left-justified 16-bit ADC word, counts 0..65535 for
 * 0..5 V (V_adc = counts * 5 V / 65536). The conditioning box maps the bipolar sensor
 * output V_s into that range as V_adc = V_s / 4 + 2.5 V; these functions invert it,
 * V_s = 4 * (V_adc - 2.5 V), and scale V_s by the calibration in cs_sensor_cal.h (the
 * single source of the numbers; nothing is typed here).
 *
 * Exactness: every result is the exact rational value rounded half away from zero to
 * the nearest integer of the output unit (integer arithmetic only, 64-bit intermediates,
 * no overflow for any input). One count is 305.17578125 uV of sensor voltage, i.e.
 * 1.526 um, 30.52 um/s, 299.3 um/s^2 with the calibration of cs_sensor_cal.h.
 * Arithmetic: V_s * 2^16 in volts is the integer counts * 20 - 655360 (the conversion
 * requires the full scale and the offset, times the divider, to be whole volts; the build
 * fails otherwise), so each result is that integer times the per-volt factor, rounded by
 * one shift of 16: the same rational as counts -> mV -> unit, without its division by
 * 65 536 000. tests/firmware/test_adc_cal.c checks all 65536 counts against the exact
 * rational for the three sensitivities and the extreme ones.
 * Cost: constant, one 32x32 -> 64-bit multiply and one rounding shift, no division.
 */
#ifndef ADC_CAL_H
#define ADC_CAL_H

#include <stdbool.h>
#include <stdint.h>

/* Sensor voltage V_s, microvolts: counts * 20e6 / 65536 - 10e6, rounded half away from
 * zero. Range: -10000000 (counts 0) .. +9999695 (counts 65535); 0 at counts 32768. */
int32_t adc_cal_counts_to_sensor_uv(uint16_t counts);

/* V_s (volts, exact) * eu_per_v, rounded half away from zero, saturated to int32.
 * eu_per_v: any int32, the sensitivity of the channel in output units per volt.
 * Exact for every input: |V_s * 2^16 in V| <= 655360 < 2^20, so the product fits 64 bits. */
int32_t adc_cal_counts_to_eu(uint16_t counts, int32_t eu_per_v);

/* Relative displacement (LVDT), um: V_s * CS_CAL_DISP_UM_PER_V. Range -50000..+49998. */
int32_t adc_cal_counts_to_um(uint16_t counts);

/* Relative velocity (VP510), um/s: V_s * CS_CAL_VREL_UMPS_PER_V. Range -1000000..+999969. */
int32_t adc_cal_counts_to_umps(uint16_t counts);

/* Vertical acceleration, um/s^2: V_s * CS_CAL_ACC_UMPS2_PER_V. Range -9806650..+9806351. */
int32_t adc_cal_counts_to_umps2(uint16_t counts);

/* Rail fault: true when counts <= CS_CAL_RAIL_LOW_COUNTS or counts >= CS_CAL_RAIL_HIGH_COUNTS
 * (within 0.5 % of either rail: sensor clipped, open or shorted). */
bool adc_cal_is_rail(uint16_t counts);

#endif /* ADC_CAL_H */
