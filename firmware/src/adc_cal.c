/* adc_cal.c — ADC counts to sensor volts and engineering units (see adc_cal.h). */
#include "adc_cal.h"
#include "cs_sensor_cal.h"
#include "fx.h"

/* V_s = divider * (counts * full_scale / 2^16 - offset). With full scale and offset in
 * millivolts, V_s * 2^16 in volts is
 *     (counts * full_scale_mv * divider - offset_mv * divider * 2^16) / 1000,
 * an integer when both products are whole volts (20 V and 10 V with cs_sensor_cal.h):
 * then every conversion below is one multiply and one rounding shift by 16, with no
 * division, and the rounded value is that of the exact rational (same numerator and
 * denominator 2^16 after cancelling the 1000). */
#if (((CS_CAL_ADC_FULL_SCALE_MV * CS_CAL_BOX_DIVIDER) % 1000) != 0) || \
    (((CS_CAL_BOX_OFFSET_MV * CS_CAL_BOX_DIVIDER) % 1000) != 0)
#error "cs_sensor_cal.h: ADC full scale * divider and offset * divider must be whole volts"
#endif
#define ADC_CAL_SPAN_V     ((CS_CAL_ADC_FULL_SCALE_MV * CS_CAL_BOX_DIVIDER) / 1000)
#define ADC_CAL_OFFSET_V   ((CS_CAL_BOX_OFFSET_MV * CS_CAL_BOX_DIVIDER) / 1000)

/* Sensor voltage V_s in volts times 2^16, exact: counts * 20 - 10 * 2^16 with
 * cs_sensor_cal.h; |result| <= 655360 < 2^20. */
static int32_t adc_cal_sensor_v_x65536(uint16_t counts)
{
    const int32_t span_v = ADC_CAL_SPAN_V;
    const int32_t offset_v = ADC_CAL_OFFSET_V;
    const uint32_t counts_span = (uint32_t)1U << (uint32_t)CS_CAL_ADC_COUNTS_LOG2;
    return ((int32_t)counts * span_v) - (offset_v * (int32_t)counts_span);
}

int32_t adc_cal_counts_to_sensor_uv(uint16_t counts)
{
    /* uV = (V * 2^16) * 10^6 / 2^16; |product| < 2^20 * 2^20 = 2^40. */
    const int64_t uv_x65536 = (int64_t)adc_cal_sensor_v_x65536(counts) * 1000000;
    return fx_sat_s32(fx_rshift_round_s64(uv_x65536, (uint32_t)CS_CAL_ADC_COUNTS_LOG2));
}

int32_t adc_cal_counts_to_eu(uint16_t counts, int32_t eu_per_v)
{
    /* eu = (V * 2^16) * eu_per_v / 2^16; |product| < 2^20 * 2^31 = 2^51. */
    const int64_t eu_x65536 = (int64_t)adc_cal_sensor_v_x65536(counts) * (int64_t)eu_per_v;
    return fx_sat_s32(fx_rshift_round_s64(eu_x65536, (uint32_t)CS_CAL_ADC_COUNTS_LOG2));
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
