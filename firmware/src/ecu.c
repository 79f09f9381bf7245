/* SPDX-License-Identifier: Apache-2.0 */
/* ecu.c — the ECU task (see ecu.h). */
#include <stddef.h>
#include "ecu.h"

/* Fail-safe fault bits of one side from the channel masks of this control period. */
static uint16_t ecu_side_fault_bits(uint32_t side, uint8_t rail_mask, uint8_t stale_mask)
{
    static const uint16_t rail_bits[3] = {
        FAILSAFE_DIAG_RAIL_DISP, FAILSAFE_DIAG_RAIL_VREL, FAILSAFE_DIAG_RAIL_ACC
    };
    /* The three channels of each side, in the order displacement, velocity, acceleration. */
    static const uint8_t side_channels[CS_NUM_SIDES][3] = {
        { (uint8_t)HAL_CH_LLV, (uint8_t)HAL_CH_VREL_L, (uint8_t)HAL_CH_ACC_L },
        { (uint8_t)HAL_CH_RLV, (uint8_t)HAL_CH_VREL_R, (uint8_t)HAL_CH_ACC_R }
    };
    static const uint16_t stale_bits[3] = {
        FAILSAFE_DIAG_STALE_DISP, FAILSAFE_DIAG_STALE_VREL, FAILSAFE_DIAG_STALE_ACC
    };
    uint16_t bits = 0U;
    uint32_t k;
    /* No fault on any channel (the usual period): no bits, no walk. */
    if (((uint32_t)rail_mask | (uint32_t)stale_mask) != 0U) {
        for (k = 0U; k < 3U; k++) {
            uint32_t ch_bit = 1UL << side_channels[side][k];
            if (((uint32_t)rail_mask & ch_bit) != 0U) {
                bits = (uint16_t)(bits | rail_bits[k]);
            }
            if (((uint32_t)stale_mask & ch_bit) != 0U) {
                bits = (uint16_t)(bits | stale_bits[k]);
            }
        }
    }
    return bits;
}

/* The accelerometers sit on adjacent channels, left then right: their over-range bits,
 * shifted down by HAL_CH_ACC_L, are a bit per side. */
#if (HAL_CH_ACC_R != (HAL_CH_ACC_L + 1U)) || (CS_SIDE_L != 0) || (CS_SIDE_R != 1) \
    || (CS_NUM_SIDES != 2U)
#error "ecu.c: the over-range bits per side need HAL_CH_ACC_R = HAL_CH_ACC_L + 1, two sides 0 and 1"
#endif

/* Flag an accelerometer over-range of this control step in each side's diagnostic word
 * and count each run of over-range steps as one event. Both sides at once: the usual step
 * has no over-range, one test. */
static void ecu_note_overrange(ecu_t *ecu)
{
    const uint32_t over_sides = ((uint32_t)ecu->sig_out.overrange_mask >> HAL_CH_ACC_L) & 3U;
    if (over_sides != 0U) {
        uint32_t side;
        for (side = 0U; side < CS_NUM_SIDES; side++) {
            const uint32_t side_bit = (uint32_t)1U << side;
            if ((over_sides & side_bit) != 0U) {
                ecu->diag.diag_code[side] = (uint16_t)(ecu->diag.diag_code[side] |
                                                       FAILSAFE_DIAG_OVERRANGE_ACC);
                if ((((uint32_t)ecu->overrange_sides & side_bit) == 0U) &&
                    (ecu->diag.overrange_events[side] < UINT16_MAX)) {
                    ecu->diag.overrange_events[side]++;
                }
            }
        }
    }
    ecu->overrange_sides = (uint8_t)over_sides;
}

void ecu_init(ecu_t *ecu, const hal_port_t *port)
{
    if ((ecu != NULL) && (port != NULL)) {
        static const hal_diag_t no_diag = { 0U };
        static const sigcond_out_t no_signal = { { 0, 0 }, { 0, 0 }, { 0, 0 }, { 0, 0 }, 0U, 0U };
        uint32_t ch;
        uint32_t side;
        ecu->port = port;
        config_defaults(&ecu->config);
        sigcond_init(&ecu->sig);
        ecu->sig_out = no_signal;
        for (side = 0U; side < CS_NUM_SIDES; side++) {
            hsac_init(&ecu->ctrl[side]);
            failsafe_init(&ecu->failsafe[side]);
        }
        for (ch = 0U; ch < HAL_ADC_CHANNELS; ch++) {
            ecu->counts[ch] = 32768U;   /* mid-scale: 0 V from every sensor */
            ecu->stale_ms[ch] = 0U;
        }
        ecu->rail_mask = 0U;
        ecu->stale_mask = 0U;
        ecu->overrange_sides = 0U;
        ecu->diag = no_diag;
        for (side = 0U; side < CS_NUM_SIDES; side++) {
            hal_driver_write_ma(port, side, 0U);
        }
    }
}

/* MISRA Ref 8.7.1 [public API] */
bool ecu_sample_step(ecu_t *ecu)
{
    bool control_due = false;
    if ((ecu != NULL) && (ecu->port != NULL)) {
        const uint32_t all_fresh = (1UL << HAL_ADC_CHANNELS) - 1UL;
        uint8_t fresh = hal_adc_read(ecu->port, ecu->counts);
        uint32_t ch;
        if (((uint32_t)fresh & all_fresh) == all_fresh) {
            /* The usual sample: every counter restarts, so none can be stale. */
            for (ch = 0U; ch < HAL_ADC_CHANNELS; ch++) {
                ecu->stale_ms[ch] = 0U;
            }
        } else {
            for (ch = 0U; ch < HAL_ADC_CHANNELS; ch++) {
                if (((uint32_t)fresh & (1UL << ch)) != 0U) {
                    ecu->stale_ms[ch] = 0U;
                } else if (ecu->stale_ms[ch] < UINT16_MAX) {
                    ecu->stale_ms[ch]++;
                } else {
                    /* saturated: stays stale */
                }
                if (ecu->stale_ms[ch] >= FAILSAFE_STALE_SAMPLES) {
                    ecu->stale_mask = (uint8_t)(ecu->stale_mask | (1U << ch));
                }
            }
        }
        control_due = sigcond_sample(&ecu->sig, ecu->counts, &ecu->sig_out);
        if (control_due) {
            ecu->rail_mask = (uint8_t)(ecu->rail_mask | ecu->sig_out.rail_fault_mask);
        }
    }
    return control_due;
}

/* MISRA Ref 8.7.1 [public API] */
void ecu_control_step(ecu_t *ecu)
{
    if ((ecu != NULL) && (ecu->port != NULL)) {
        uint32_t side;
        for (side = 0U; side < CS_NUM_SIDES; side++) {
            hsac_out_t out;
            uint16_t fault_bits = ecu_side_fault_bits(side, ecu->rail_mask, ecu->stale_mask);
            uint16_t current_ma;
            uint8_t evt = failsafe_peek(&ecu->failsafe[side], fault_bits);
            int32_t vabs_umps = ecu->sig_out.vabs_umps[side];
            if ((evt & FAILSAFE_EVT_CLEARED) != 0U) {
                /* First clean step after a fault: the 5 s window and the peak memory hold
                 * samples that were held, not measured. Restart them now, so the
                 * recovery run refills them with good data before the handover. */
                hsac_reset(&ecu->ctrl[side]);
            }
            if ((evt & FAILSAFE_EVT_HANDOVER) != 0U) {
                /* Handover: what the integrator made of held samples (and of the filter's
                 * step from held to live values) is not a velocity. Restart it from rest;
                 * the skyhook level gives 0 until it has seen real motion, the endstop
                 * level works from d at once. */
                sigcond_reset_side_velocity(&ecu->sig, side);
                hsac_restart_velocity(&ecu->ctrl[side]);
                vabs_umps = 0;
            }
            hsac_step(&ecu->ctrl[side], &ecu->config, ecu->sig_out.d_um[side],
                      ecu->sig_out.vrel_umps[side], vabs_umps, ecu->sig_out.acc_umps2[side],
                      &out);
            current_ma = failsafe_step(&ecu->failsafe[side], fault_bits, out.current_ma,
                                       ecu->config.fallback_ma);
            hal_driver_write_ma(ecu->port, side, current_ma);
            ecu->diag.current_ma[side] = current_ma;
            ecu->diag.bsky_nspm[side] = out.bsky_nspm;
            ecu->diag.m_mean_q16[side] = out.m_mean_q16;
            ecu->diag.m_peak_q16[side] = out.m_peak_q16;
            ecu->diag.peak_count[side] = out.peak_count;
            ecu->diag.endstop_active[side] = out.endstop_active
                                             && (ecu->failsafe[side].active == 0U);
            ecu->diag.failsafe_active[side] = (ecu->failsafe[side].active != 0U);
            ecu->diag.diag_code[side] = ecu->failsafe[side].diag;
        }
        ecu_note_overrange(ecu);
        ecu->diag.mode = (uint8_t)ecu->config.mode;
        ecu->rail_mask = 0U;
        ecu->stale_mask = 0U;
        hal_diag_publish(ecu->port, &ecu->diag);
        ecu->diag.control_step++;
    }
}

void ecu_tick(ecu_t *ecu)
{
    if (ecu_sample_step(ecu)) {
        ecu_control_step(ecu);
    }
}

cs_status_t ecu_configure(ecu_t *ecu, const cs_config_t *request)
{
    cs_status_t st = CS_E_NULL;
    if (ecu != NULL) {
        st = config_apply(&ecu->config, request);
    }
    return st;
}

/* The cs_mode_t of a mode value from the HAL; false for a value outside the enum. */
static bool ecu_mode_of(uint8_t value, cs_mode_t *mode)
{
    bool ok = true;
    switch (value) {
#define ECU_MODE_CASE(v, enumerator, suffix, name) \
    case (v):                                     \
        *mode = (enumerator);                     \
        break;
    CS_MODE_LIST(ECU_MODE_CASE)
    default:
        ok = false;
        break;
    }
    return ok;
}

/* The request's verdict and, when it is good, the new set in force. */
static cs_status_t ecu_config_answer(ecu_t *ecu, const hal_config_req_t *req)
{
    cs_config_t want = ecu->config;          /* K_F: the running value */
    cs_status_t st = CS_E_MODE;
    if (ecu_mode_of(req->set.mode, &want.mode)) {
        want.bsky_nspm = req->set.bsky_nspm;
        want.vo_mmps = req->set.vo_mmps;
        want.on_current_ma = req->set.on_current_ma;
        want.fallback_ma = req->set.fallback_ma;
        if (req->malformed) {
            st = config_validate(&want);
            if (st == CS_OK) {
                st = CS_E_MODE;              /* the values are good: the form is not */
            }
        } else {
            st = config_apply(&ecu->config, &want);
        }
    }
    return st;
}

/* MISRA Ref 8.7.1 [public API] */
bool ecu_config_poll(ecu_t *ecu, cs_status_t *result)
{
    bool answered = false;
    hal_config_req_t req;
    if ((ecu != NULL) && (ecu->port != NULL) && hal_config_request(ecu->port, &req)) {
        hal_config_ack_t ack;
        const cs_status_t st = ecu_config_answer(ecu, &req);
        ack.result = (uint8_t)st;
        ack.running.mode = (uint8_t)ecu->config.mode;
        ack.running.bsky_nspm = ecu->config.bsky_nspm;
        ack.running.vo_mmps = ecu->config.vo_mmps;
        ack.running.on_current_ma = ecu->config.on_current_ma;
        ack.running.fallback_ma = ecu->config.fallback_ma;
        hal_config_ack(ecu->port, &ack);
        if (result != NULL) {
            *result = st;
        }
        answered = true;
    }
    return answered;
}
