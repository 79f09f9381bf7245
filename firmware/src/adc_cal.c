/* SPDX-License-Identifier: Apache-2.0 */
/* adc_cal.c — ADC counts to sensor volts and engineering units (see adc_cal.h; the
 * per-sample conversion and rail check are inline there). */
#include "adc_cal.h"

int32_t adc_cal_counts_to_sensor_uv(uint16_t counts)
{
    /* uV = (V * 2^16) * 10^6 / 2^16; |product| < 2^20 * 2^20 = 2^40. */
    const int64_t uv_x65536 = (int64_t)adc_cal_sensor_v_x65536(counts) * 1000000;
    return fx_sat_s32(fx_rshift_round_s64(uv_x65536, (uint32_t)CS_CAL_ADC_COUNTS_LOG2));
}

int32_t adc_cal_counts_to_um(uint16_t counts)
{
    return adc_cal_counts_to_eu(counts, (int32_t)CS_CAL_DISP_UM_PER_V);
}

int32_t adc_cal_counts_to_umps(uint16_t counts)
{
    return adc_cal_counts_to_eu(counts, (int32_t)CS_CAL_VREL_UMPS_PER_V);
}

int32_t adc_cal_counts_to_umps2(uint16_t counts)
{
    return adc_cal_counts_to_eu(counts, (int32_t)CS_CAL_ACC_UMPS2_PER_V);
}
