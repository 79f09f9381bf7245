/* SPDX-License-Identifier: Apache-2.0 */
/* cs_sensor_cal.h — the sensor chain's calibration, the one place it is written.
 *
 * Included by the firmware (to turn ADC counts into engineering units) and by the
 * plant model (to turn physical values into the counts the ECU reads), so no number
 * is typed twice. Integers only: the firmware has no floating point.
 *
 * Chain (docs/design.md §4): sensor output V_s in [-10, +10] V -> conditioning box
 * V_adc = V_s / 4 + 2.5 V -> 16-bit left-justified ADC, 0..65535 counts = 0..5 V.
 * Calibrations are assumed values (Marcu 2009 gives none); change them here only.
 */
#ifndef CS_SENSOR_CAL_H
#define CS_SENSOR_CAL_H

/* ADC: full scale in millivolts over 2^16 counts (left-justified 16-bit word). */
#define CS_CAL_ADC_FULL_SCALE_MV      5000
#define CS_CAL_ADC_COUNTS_LOG2        16
#define CS_CAL_ADC_MAX_COUNTS         65535

/* Conditioning box: V_adc = V_s / CS_CAL_BOX_DIVIDER + CS_CAL_BOX_OFFSET_MV. */
#define CS_CAL_BOX_DIVIDER            4
#define CS_CAL_BOX_OFFSET_MV          2500

/* Sensor output swing, volts (sensors are bipolar +-10 V). */
/* MISRA Ref 2.5.1 [design constant] */
#define CS_CAL_SENSOR_LIMIT_MV        10000

/* Per-volt sensitivities of the sensor output, in the firmware's units. */
#define CS_CAL_DISP_UM_PER_V          5000      /* LVDT: 5 mm/V, +-50 mm            */
#define CS_CAL_VREL_UMPS_PER_V        100000    /* VP510: 0.1 (m/s)/V, +-1 m/s      */
#define CS_CAL_ACC_UMPS2_PER_V        980665    /* 10 V/g: 0.1 g/V, g = 9.80665 m/s2 */

/* Rail fault: counts within 0.5 % of either rail (0.005 * 65535 = 327.7). */
#define CS_CAL_RAIL_MARGIN_COUNTS     327
#define CS_CAL_RAIL_LOW_COUNTS        CS_CAL_RAIL_MARGIN_COUNTS
#define CS_CAL_RAIL_HIGH_COUNTS       (CS_CAL_ADC_MAX_COUNTS - CS_CAL_RAIL_MARGIN_COUNTS)

/* Accelerometer AC coupling (modelled by the plant; vabs_est.h compensates its pole). */
/* MISRA Ref 2.5.1 [design constant] */
#define CS_CAL_ACC_HIGHPASS_MHZ       500       /* 0.5 Hz lower limit */

#endif /* CS_SENSOR_CAL_H */
