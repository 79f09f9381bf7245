/* SPDX-License-Identifier: Apache-2.0 */
/* hsac.c — one side's controller (see hsac.h). */
#include <stddef.h>
#include "hsac.h"
#include "skyhook.h"
#include "fx.h"

#define HSAC_Q16_ONE  65536

/* Everything but the schedule and the configuration (endstop, schedule scale): means,
 * multiplier 1.0, no history. */
static void hsac_clear(hsac_side_t *side)
{
    freq_gain_init(&side->fgain);
    side->m_q16 = HSAC_Q16_ONE;
    side->vrel_prev_umps = 0;
    side->vrel_prev_valid = 0U;
    ceiling_restart(&side->ceiling);
    bump_event_init(&side->bump);
}

void hsac_init(hsac_side_t *side)
{
    if (side != NULL) {
        schedule_init(&side->sched);
        endstop_init(&side->endstop);
        ceiling_init(&side->ceiling);
        side->sched_scale_q16 = HSAC_SCHED_SCALE_Q16_DEFAULT;
        hsac_clear(side);
    }
}

void hsac_reset(hsac_side_t *side)
{
    if (side != NULL) {
        /* The same state as hsac_init, with the window emptied in O(1) (schedule_reset);
         * the endstop configuration, the schedule scale and the ceiling's c_ref are the
         * caller's settings, not history: kept. */
        schedule_reset(&side->sched);
        hsac_clear(side);
    }
}

void hsac_restart_velocity(hsac_side_t *side)
{
    if (side != NULL) {
        freq_gain_init(&side->fgain);
        bump_event_init(&side->bump);   /* z_f integrated the held velocity too */
    }
}

/* Weight of the schedule, Q16: 0 up to HSAC_NEAR_UM, 1.0 from the endstop zone on (a
 * zone at or below HSAC_NEAR_UM: a step at the zone). The ramp's end is clipped to
 * HSAC_NEAR_UM + HSAC_RAMP_MAX_UM so that (a - near) << 16 fits 32 bits. */
static int32_t hsac_near_weight_q16(int32_t dpred_um, int32_t zone_um)
{
    const uint32_t a = fx_abs_u32(dpred_um);
    const int32_t end_um = fx_min_s32(zone_um, HSAC_NEAR_UM + HSAC_RAMP_MAX_UM);
    int32_t w = 0;
    if (end_um <= HSAC_NEAR_UM) {
        w = ((int64_t)a >= (int64_t)zone_um) ? HSAC_Q16_ONE : 0;
    } else if (a >= (uint32_t)end_um) {
        w = HSAC_Q16_ONE;
    } else if (a > (uint32_t)HSAC_NEAR_UM) {
        /* a - near < span <= HSAC_RAMP_MAX_UM < 2^16: the shift stays below 2^32. */
        const uint32_t span = (uint32_t)end_um - (uint32_t)HSAC_NEAR_UM;
        const uint32_t w_u = ((a - (uint32_t)HSAC_NEAR_UM) << 16U) / span;
        w = (int32_t)w_u;
    } else {
        w = 0;
    }
    return w;
}

/* The stroke's velocity HSAC_VPRED_STEPS steps ahead, where that is faster in the
 * direction of motion; else v itself (see hsac.h). */
static int32_t hsac_vrel_pred_umps(const hsac_side_t *side, int32_t vrel_umps)
{
    int32_t r = vrel_umps;
    if (side->vrel_prev_valid != 0U) {
        const int32_t prev = side->vrel_prev_umps;
        /* Only a stroke that keeps its direction and speeds up: a reversal (at a stop,
         * or a sensor step) is not extrapolated. v_pred = v + 10 (v - v_prev) is further
         * from 0 than v exactly when v - v_prev has v's sign, so the test needs no
         * product. */
        const bool faster = ((vrel_umps > 0) && (prev > 0) && (vrel_umps > prev))
                            || ((vrel_umps < 0) && (prev < 0) && (vrel_umps < prev));
        if (faster) {
            /* v and v_prev on one side of 0: the difference is exact in 32 bits; times 10
             * < 2^35: exact in 64 bits. */
            const int32_t dv = vrel_umps - prev;
            const int64_t vp = (int64_t)vrel_umps + ((int64_t)dv * (int64_t)HSAC_VPRED_STEPS);
            r = (int32_t)fx_clamp_s64(vp, -(int64_t)ENDSTOP_VREL_MAX_UMPS,
                                      (int64_t)ENDSTOP_VREL_MAX_UMPS);
        }
    }
    return r;
}

/* The stroke's velocity HSAC_STOP_VPRED_STEPS steps ahead, v + 5 (v - v_prev), for the
 * stop rule: 0 where the prediction is 0 or has v's opposite sign (the stroke will have
 * ended by then), else clipped to +-ENDSTOP_VREL_MAX_UMPS (see hsac.h). */
static int32_t hsac_vrel_stop_pred_umps(const hsac_side_t *side, int32_t vrel_umps)
{
    int64_t vp = (int64_t)vrel_umps;
    if (side->vrel_prev_valid != 0U) {
        /* |v - v_prev| < 2^32, times 5 < 2^35, plus v: exact in 64 bits. */
        const int64_t dv = (int64_t)vrel_umps - (int64_t)side->vrel_prev_umps;
        vp += dv * (int64_t)HSAC_STOP_VPRED_STEPS;
    }
    const bool same_sign = ((vrel_umps > 0) && (vp > 0)) || ((vrel_umps < 0) && (vp < 0));
    return same_sign ? (int32_t)fx_clamp_s64(vp, -(int64_t)ENDSTOP_VREL_MAX_UMPS,
                                             (int64_t)ENDSTOP_VREL_MAX_UMPS)
                     : 0;
}

/* round(V_o * 2^16 / max(f, 1/4)), half up, at most CFG_VO_MAX_MMPS. */
static uint16_t hsac_vo(uint16_t vo_mmps, int32_t f_q16)
{
    const uint32_t f = (uint32_t)fx_max_s32(f_q16, FREQ_GAIN_VO_F_MIN_Q16);
    /* vo * 2^16 <= 10000 * 2^16 < 2^30; f >= 2^14. */
    const uint32_t vo = fx_div_round_u32(((uint32_t)vo_mmps) << 16U, f);
    return (vo > CFG_VO_MAX_MMPS) ? (uint16_t)CFG_VO_MAX_MMPS : (uint16_t)vo;
}

void hsac_step(hsac_side_t *side, const cs_config_t *cfg, int32_t d_um,
               int32_t vrel_umps, int32_t vabs_umps, int32_t acc_umps2, hsac_out_t *out)
{
    if ((side != NULL) && (cfg != NULL) && (out != NULL)) {
        schedule_mult_t sched;
        uint16_t i_ma = 0U;
        uint32_t bsky_nspm = cfg->bsky_nspm;
        bool endstop_active = false;
        int32_t m_q16;
        int32_t f_q16;
        bool bump;

        schedule_step_mult(&side->sched, d_um, &sched);
        {
            /* schedule_step_mult's multipliers are table look-ups bounded for any state
             * (Table 8.3 is flat beyond its ends for every |sum|, Table 8.4's index is
             * clipped for every count; test_schedule.c checks random states): m_mean in
             * [1.0, 20.0], m_peak in [1.0, 3.0] (schedule.h), so their Q16 product >> 16
             * lies in [1.0, 60.0] = [SCHED_Q16_ONE, SCHED_M_MAX_Q16], as the slew requires
             * (< 2^38 before the shift: 32 x 32 -> 64 bits, one multiply). */
            const uint32_t mm = (uint32_t)sched.m_mean_q16;
            const uint32_t mp = (uint32_t)sched.m_peak_q16;
            const uint64_t target = ((uint64_t)mm * (uint64_t)mp) >> 16U;
            m_q16 = schedule_slew_q16(&side->m_q16, (int32_t)target);
        }
        f_q16 = freq_gain_step(&side->fgain, vabs_umps, acc_umps2);
        ceiling_update(&side->ceiling, f_q16, freq_gain_evident(&side->fgain));
        bump = bump_event_step(&side->bump, vabs_umps, vrel_umps);

        switch (cfg->mode) {
        case CS_MODE_OFF:
            i_ma = 0U;
            break;
        case CS_MODE_ON:
            i_ma = cfg->on_current_ma;
            break;
        case CS_MODE_SA:
            i_ma = skyhook_sa_current_ma(bsky_nspm, cfg->k_f_n_per_a, vabs_umps, vrel_umps);
            break;
        case CS_MODE_NJ:
            i_ma = skyhook_nj_current_ma(bsky_nspm, cfg->vo_mmps, cfg->k_f_n_per_a,
                                         vabs_umps, vrel_umps);
            break;
        case CS_MODE_HSAC:
        {
            const int32_t dpred_um = endstop_predict_um(&side->endstop, d_um, vrel_umps);
            const int32_t vpred_umps = hsac_vrel_pred_umps(side, vrel_umps);
            const int32_t w_q16 = hsac_near_weight_q16(dpred_um, side->endstop.zone_um);
            int32_t m_app_q16 = HSAC_Q16_ONE;   /* w = 0 (most steps): 1.0, no products */
            /* The reference passive damper's current: the ceiling's base, Eq. 8.2's cap,
             * the extension floor and the bump event's floor. */
            const uint16_t passive_ma = ceiling_passive_ma(&side->ceiling, vrel_umps,
                                                           cfg->k_f_n_per_a);
            const uint16_t i_cap_ma = ceiling_cap_ma(&side->ceiling, passive_ma,
                                                     cfg->k_f_n_per_a);
            uint16_t i_nj_ma;
            uint16_t i_es_ma;
            if (w_q16 != 0) {
                /* 0 <= m - 1 < 2^22 (the slew keeps m >= 1.0), 0 <= w <= 2^16, s <= 2^18:
                 * the product < 2^56, the result < 2^24. */
                const int32_t excess_q16 = m_q16 - HSAC_Q16_ONE;
                const uint32_t excess = (uint32_t)excess_q16;
                const uint32_t scale = (side->sched_scale_q16 > HSAC_SCHED_SCALE_MAX_Q16)
                                       ? HSAC_SCHED_SCALE_MAX_Q16 : side->sched_scale_q16;
                /* (m - 1) * w < 2^38 by one 32 x 32 multiply, times s by a 64 x 32 one. */
                const uint64_t excess_w = (uint64_t)excess * (uint64_t)(uint32_t)w_q16;
                const uint64_t scaled = (excess_w * (uint64_t)scale) >> 32U;
                m_app_q16 = HSAC_Q16_ONE + (int32_t)scaled;
            }
            bsky_nspm = fx_mul2_q16_sat_u32(cfg->bsky_nspm, m_app_q16, f_q16);
            i_nj_ma = skyhook_nj_current_ma(bsky_nspm, hsac_vo(cfg->vo_mmps, f_q16),
                                            cfg->k_f_n_per_a, vabs_umps, vrel_umps);
            /* Near the stops the schedule's weight lifts the ceiling on the skyhook level
             * too: there the travel, not the ride, is what the current is for. */
            i_nj_ma = fx_min_u16(i_nj_ma, ceiling_lift_ma(i_cap_ma, (uint32_t)w_q16));
            if (endstop_on_stop(d_um, vrel_umps)) {
                /* On the stop the damper adds only what keeps the strike at or below the
                 * elastomer's own, on the state predicted over the loop's lag: all of it
                 * while the cab carries more than the elastomer takes without a harder
                 * strike, nothing as it comes to rest there, where the MR damper's yield
                 * force, which does not fade with the velocity, would only add to the
                 * stop's peak force. The need caps the skyhook level too: the whole
                 * command is the need (docs/CONTROLLER.md, changes 8 and 11). */
                i_es_ma = endstop_stop_need_ma(&side->endstop, dpred_um,
                                               hsac_vrel_stop_pred_umps(side, vrel_umps),
                                               cfg->k_f_n_per_a);
                i_nj_ma = fx_min_u16(i_nj_ma, i_es_ma);
            } else {
                /* The stroke's kinetic need, from where the cab is to the stop itself. */
                uint16_t i_rattle_ma = endstop_rattle_current_ma(&side->endstop, d_um,
                                                                 vpred_umps,
                                                                 cfg->k_f_n_per_a);
                if (fx_abs_u32(dpred_um) < (uint32_t)CEILING_RATTLE_INNER_UM) {
                    i_rattle_ma = fx_min_u16(i_rattle_ma, i_cap_ma);
                }
                /* Eq. 8.2 saturates on displacement alone: up to the stock damper's
                 * current; above it the kinetic need decides (docs/CONTROLLER.md,
                 * change 10). With no reference damper (c_ref 0) it is not capped. */
                const uint16_t i_eq82_cap_ma = (side->ceiling.c_ref_nspm != 0U)
                                               ? passive_ma : (uint16_t)CS_I_MAX_MA;
                i_es_ma = fx_max_u16(fx_min_u16(endstop_current_ma(&side->endstop, dpred_um,
                                                                   vrel_umps), i_eq82_cap_ma),
                                     i_rattle_ma);
                /* A free-running extension beyond HSAC_EXT_FLOOR_UM is damped at least as
                 * the stock damper would: the skyhook level may ask for nothing there. */
                if ((dpred_um >= HSAC_EXT_FLOOR_UM) && (vrel_umps > 0)) {
                    i_es_ma = fx_max_u16(i_es_ma, passive_ma);
                }
                /* An excursion of the frame beyond the rattle space: the cab follows it
                 * (bump_event.h; docs/CONTROLLER.md, change 9). */
                if (bump) {
                    /* Beyond the stops the cab follows the frame with the damper's largest
                     * force (docs/CONTROLLER.md, change 11). */
                    const uint16_t event_ma = bump_event_beyond_stops(&side->bump)
                                              ? endstop_i_sat(&side->endstop)
                                              : bump_event_floor_ma(passive_ma);
                    i_es_ma = fx_max_u16(i_es_ma, event_ma);
                }
            }
            endstop_active = (i_es_ma > i_nj_ma);
            i_ma = fx_max_u16(i_nj_ma, i_es_ma);
            break;
        }
        default:
            i_ma = 0U;
            break;
        }

        side->vrel_prev_umps = vrel_umps;
        side->vrel_prev_valid = 1U;
        out->current_ma = (i_ma > (uint16_t)CS_I_MAX_MA) ? (uint16_t)CS_I_MAX_MA : i_ma;
        out->bsky_nspm = bsky_nspm;
        out->m_mean_q16 = sched.m_mean_q16;
        out->m_peak_q16 = sched.m_peak_q16;
        out->m_q16 = m_q16;
        out->f_q16 = f_q16;
        out->peak_count = sched.peak_count;
        out->endstop_active = endstop_active;
    }
}
