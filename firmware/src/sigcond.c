/* SPDX-License-Identifier: Apache-2.0 */
/* sigcond.c — the six-channel signal-conditioning chain (see sigcond.h). */
#include <stddef.h>
#include "sigcond.h"
#include "adc_cal.h"
#include "cs_sensor_cal.h"
#include "biquad_coeffs.h"

/* Design consistency, checked at build time: the low-pass and the integrator are
 * designed for the same sample rate (the rate sigcond_sample is called at), and the
 * integrator's corner lies at least a decade below the low-pass corner, so that the
 * pass band of the acceleration path sees an integrator, not a low-pass. */
#if (BIQUAD_LP15_FS_HZ != LEAKY_INT_FS_HZ) || (BIQUAD_LP40_FS_HZ != LEAKY_INT_FS_HZ)
#error "biquad_coeffs.h and leaky_int.h are designed for different sample rates"
#endif
#if ((LEAKY_INT_FC_MHZ * 10U) > (BIQUAD_LP40_FC_HZ * 1000U))
#error "leaky_int corner is not a decade below the acceleration low-pass corner"
#endif

/* Filters and integrators at rest, last good values 0, phase 0, no faults. */
static void sigcond_clear(sigcond_t *s)
{
    uint32_t ch;
    uint32_t side;
    for (ch = 0U; ch < HAL_ADC_CHANNELS; ch++) {
        biquad_reset(&s->lp[ch]);
        s->last_good[ch] = 0;
    }
    for (side = 0U; side < CS_NUM_SIDES; side++) {
        vabs_est_init(&s->vabs[side]);
        s->rail_run[side] = 0U;
    }
    s->fault_mask = 0U;
    s->overrange_mask = 0U;
    s->phase = 0U;
}

void sigcond_reset(sigcond_t *s)
{
    if (s != NULL) {
        sigcond_clear(s);
    }
}

void sigcond_init(sigcond_t *s)
{
    if (s != NULL) {
        biquad_coeffs_t lp15;
        biquad_coeffs_t lp40;
        uint32_t ch;
        biquad_coeffs_lp15(&lp15);
        biquad_coeffs_lp40(&lp40);
        for (ch = 0U; ch < HAL_ADC_CHANNELS; ch++) {
            const bool displacement = (ch == HAL_CH_LLV) || (ch == HAL_CH_RLV);
            biquad_init(&s->lp[ch], displacement ? &lp15 : &lp40);
        }
        sigcond_clear(s);
    }
}

void sigcond_reset_side_velocity(sigcond_t *s, uint32_t side)
{
    if ((s != NULL) && (side < CS_NUM_SIDES)) {
        vabs_est_reset(&s->vabs[side]);
    }
}

/* One displacement or relative-velocity channel: a rail sample is a fault and is
 * replaced by the last good value; returns the filtered value. Inline with a constant
 * channel and sensitivity at each call (sigcond_sample), so the conversion's saturation
 * of the sensitivity folds away. */
static inline int32_t sigcond_channel(sigcond_t *s, uint32_t ch, uint16_t counts, int32_t eu_per_v)
{
    const uint8_t bit = (uint8_t)(1U << ch);
    int32_t x = s->last_good[ch];
    if (adc_cal_is_rail(counts)) {
        s->fault_mask = (uint8_t)(s->fault_mask | bit);
    } else {
        x = adc_cal_counts_to_eu(counts, eu_per_v);
        s->last_good[ch] = x;
    }
    return biquad_process(&s->lp[ch], x);
}

/* One accelerometer channel (side 0 left, 1 right): a rail sample is an over-range, used
 * as read, until the run is longer than SIGCOND_OVERRANGE_MAX_SAMPLES (rail_run counts it,
 * saturating at 255); then a fault, and the last non-rail value is held. Returns the
 * filtered value. */
static inline int32_t sigcond_accel(sigcond_t *s, uint32_t ch, uint16_t counts, int32_t eu_per_v)
{
    const uint32_t side = ch - HAL_CH_ACC_L;
    const uint8_t bit = (uint8_t)(1U << ch);
    int32_t x = adc_cal_counts_to_eu(counts, eu_per_v);
    if (!adc_cal_is_rail(counts)) {
        s->last_good[ch] = x;
        s->rail_run[side] = 0U;
    } else {
        if (s->rail_run[side] < UINT8_MAX) {
            s->rail_run[side]++;
        }
        if ((uint32_t)s->rail_run[side] <= SIGCOND_OVERRANGE_MAX_SAMPLES) {
            s->overrange_mask = (uint8_t)(s->overrange_mask | bit);
        } else {
            s->fault_mask = (uint8_t)(s->fault_mask | bit);
            x = s->last_good[ch];
        }
    }
    return biquad_process(&s->lp[ch], x);
}

bool sigcond_sample(sigcond_t *s, const uint16_t counts[HAL_ADC_CHANNELS], sigcond_out_t *out)
{
    bool due = false;
    if ((s != NULL) && (counts != NULL) && (out != NULL)) {
        /* One call per channel, index HAL_CH_x, each with its sensitivity (units per volt). */
        int32_t filt[HAL_ADC_CHANNELS];
        int32_t vabs_l;
        int32_t vabs_r;
        filt[HAL_CH_LLV] = sigcond_channel(s, HAL_CH_LLV, counts[HAL_CH_LLV],
                                           (int32_t)CS_CAL_DISP_UM_PER_V);
        filt[HAL_CH_RLV] = sigcond_channel(s, HAL_CH_RLV, counts[HAL_CH_RLV],
                                           (int32_t)CS_CAL_DISP_UM_PER_V);
        filt[HAL_CH_VREL_L] = sigcond_channel(s, HAL_CH_VREL_L, counts[HAL_CH_VREL_L],
                                              (int32_t)CS_CAL_VREL_UMPS_PER_V);
        filt[HAL_CH_VREL_R] = sigcond_channel(s, HAL_CH_VREL_R, counts[HAL_CH_VREL_R],
                                              (int32_t)CS_CAL_VREL_UMPS_PER_V);
        filt[HAL_CH_ACC_L] = sigcond_accel(s, HAL_CH_ACC_L, counts[HAL_CH_ACC_L],
                                           (int32_t)CS_CAL_ACC_UMPS2_PER_V);
        filt[HAL_CH_ACC_R] = sigcond_accel(s, HAL_CH_ACC_R, counts[HAL_CH_ACC_R],
                                           (int32_t)CS_CAL_ACC_UMPS2_PER_V);
        vabs_l = vabs_est_process(&s->vabs[CS_SIDE_L], filt[HAL_CH_ACC_L]);
        vabs_r = vabs_est_process(&s->vabs[CS_SIDE_R], filt[HAL_CH_ACC_R]);

        /* phase counts the samples since the last output; a value out of 0..4 (a
         * corrupted state) publishes at once and restarts the count. */
        if ((uint32_t)s->phase >= (SIGCOND_DECIMATION - 1U)) {
            out->d_um[CS_SIDE_L] = filt[HAL_CH_LLV];
            out->d_um[CS_SIDE_R] = filt[HAL_CH_RLV];
            out->vrel_umps[CS_SIDE_L] = filt[HAL_CH_VREL_L];
            out->vrel_umps[CS_SIDE_R] = filt[HAL_CH_VREL_R];
            out->vabs_umps[CS_SIDE_L] = vabs_l;
            out->vabs_umps[CS_SIDE_R] = vabs_r;
            out->acc_umps2[CS_SIDE_L] = filt[HAL_CH_ACC_L];
            out->acc_umps2[CS_SIDE_R] = filt[HAL_CH_ACC_R];
            out->rail_fault_mask = s->fault_mask;
            out->overrange_mask = s->overrange_mask;
            s->fault_mask = 0U;
            s->overrange_mask = 0U;
            s->phase = 0U;
            due = true;
        } else {
            s->phase = (uint8_t)((uint32_t)s->phase + 1U);
        }
    }
    return due;
}
