/* adc_cal.c — ADC counts to sensor volts and engineering units (see adc_cal.h). */
#include "adc_cal.h"
#include "cs_sensor_cal.h"
#include "fx.h"

/* Sensor voltage in millivolts times 2^16, exact:
 *   V_s * 2^16 [mV] = 4 * (counts * 5000 - 2500 * 2^16)
 * |result| <= 10000 * 2^16 < 2^30. */
static int64_t adc_cal_sensor_mv_x65536(uint16_t counts)
{
    const uint32_t counts_span = (uint32_t)1U << (uint32_t)CS_CAL_ADC_COUNTS_LOG2;
    const int64_t full_scale_x_div =
        (int64_t)CS_CAL_ADC_FULL_SCALE_MV * (int64_t)CS_CAL_BOX_DIVIDER;
    const int64_t offset_x_div_x65536 =
        ((int64_t)CS_CAL_BOX_OFFSET_MV * (int64_t)CS_CAL_BOX_DIVIDER) * (int64_t)counts_span;
    return ((int64_t)counts * full_scale_x_div) - offset_x_div_x65536;
}

int32_t adc_cal_counts_to_sensor_uv(uint16_t counts)
{
    /* uV = (mV * 2^16) * 1000 / 2^16; |product| < 2^40. */
    const int64_t uv_x65536 = adc_cal_sensor_mv_x65536(counts) * 1000;
    return fx_sat_s32(fx_rshift_round_s64(uv_x65536, (uint32_t)CS_CAL_ADC_COUNTS_LOG2));
}

int32_t adc_cal_counts_to_eu(uint16_t counts, int32_t eu_per_v)
{
    /* eu = (mV * 2^16) * eu_per_v / (1000 * 2^16); |numerator| < 2^30 * 2^31 = 2^61. */
    const uint32_t counts_span = (uint32_t)1U << (uint32_t)CS_CAL_ADC_COUNTS_LOG2;
    const int64_t den = (int64_t)1000 * (int64_t)counts_span;
    const int64_t num = adc_cal_sensor_mv_x65536(counts) * (int64_t)eu_per_v;
    return fx_sat_s32(fx_div_round_s64(num, den));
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

bool adc_cal_is_rail(uint16_t counts)
{
    /* Compared as signed int32: the calibration limits are signed constants. */
    const int32_t c = (int32_t)counts;
    return (c <= CS_CAL_RAIL_LOW_COUNTS) || (c >= CS_CAL_RAIL_HIGH_COUNTS);
}
