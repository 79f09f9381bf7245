/* SPDX-License-Identifier: Apache-2.0 */
/* hsac.h — one side's controller: the modes off / on / sa / nj and the Hierarchical
 * SemiActive Controller of Marcu (2009) ch. 8, composed from skyhook, endstop, schedule,
 * freq_gain. Why each level departs from Marcu where it does: docs/CONTROLLER.md.
 *
 * hsac mode, three levels:
 *   1. endstop (top): I_es = max(min(Eq. 8.2, I_pass), the rattle-space current):
 *      Eq. 8.2 in Zone 2 toward the stop on the predicted travel d_pred = d + v_rel *
 *      25 ms (endstop_predict_um), capped at the stock damper's current I_pass
 *      (ceiling_passive_ma; not capped with c_ref 0; docs/CONTROLLER.md, change 10);
 *      the rattle-space current
 *      brakes the stroke from the measured d within the space left to the stop, on the
 *      stroke's velocity predicted 50 ms ahead, v_pred = v + 10 (v[k] - v[k-1]), where
 *      the stroke keeps its direction and speeds up (it is braked before the coil's lag
 *      lets it run: docs/CONTROLLER.md);
 *   2. schedule (mid): Marcu's Tables 8.3 and 8.4 give m = m_mean * m_peak, slewed
 *      (schedule_slew_q16: up within ~0.6 s, down over ~5 s), and applied in proportion
 *      to how near the stop the cab is predicted to be, scaled by the build's schedule
 *      scale s (HSAC_SCHED_SCALE_Q16_DEFAULT, 1.0): m_app = 1 + s (m - 1) w,
 *      w = 0 for |d_pred| <= HSAC_NEAR_UM rising linearly to 1 at the endstop zone
 *      (15 mm); b_sky = b_sky,nominal * m_app * f, with f the frequency factor
 *      (freq_gain.h, 0.2..1, 1 at the cab's 3.5 Hz resonance);
 *   3. no-jerk (base): I_nj with that b_sky and V_o / max(f, 1/4);
 *   the passive-force ceiling (ceiling.h) caps I_nj, and the rattle-space current while
 *   |d_pred| < CEILING_RATTLE_INNER_UM, at the current of a passive damper c_ref |v_rel|
 *   (lifted at the cab's resonance; on I_nj also lifted by the schedule's weight w near
 *   the stops: cap + (I_max - cap) * w, truncated); Eq. 8.2 only by I_pass above;
 *   two exceptions at the ends of the travel (docs/CONTROLLER.md, changes 8 and 11): on
 *   the stop and still moving into it (endstop_on_stop, on the measured d) I_es is the
 *   stop's need (endstop_stop_need_ma: what the damper may add without a harder strike
 *   than the elastomer's alone) on d_pred and on the velocity predicted
 *   HSAC_STOP_VPRED_STEPS steps ahead (0 where that prediction has reversed), and I_nj
 *   is capped by it, so the need is the whole command there;
 *   while d_pred >= HSAC_EXT_FLOOR_UM and v_rel > 0 (a
 *   free-running extension, off the stop) I_es is at least ceiling_passive_ma, the
 *   stock damper's current (none with c_ref 0); and while a bump event holds
 *   (bump_event.h: the frame's excursion beyond the rattle space; docs/CONTROLLER.md,
 *   change 9), off the stop, I_es is at least bump_event_floor_ma of that current
 *   (1.5 x, rounded down; none with c_ref 0), and I_sat while the excursion is beyond
 *   the stops (bump_event_beyond_stops; change 11; with c_ref 0 too);
 *   I = max(I_nj, I_es): off the stop the endstop level never lowers the current; on
 *   the stop the need, which caps I_nj there, is the whole command.
 * The schedule, the slew, the frequency factor, the ceiling's slowed factor and the bump
 * event's excursion run in every mode, so they are warm
 * when the mode changes to hsac. In the other modes the b_sky in use is the nominal one.
 */
#ifndef HSAC_H
#define HSAC_H

#include <stdbool.h>
#include <stdint.h>
#include "cs_types.h"
#include "config.h"
#include "bump_event.h"
#include "ceiling.h"
#include "endstop.h"
#include "freq_gain.h"
#include "schedule.h"

/* The rattle term's velocity prediction: HSAC_VPRED_STEPS control steps (50 ms). */
#define HSAC_VPRED_STEPS  10

/* The stop rule's velocity prediction: HSAC_STOP_VPRED_STEPS control steps (25 ms, the
 * endstop's default lookahead, ENDSTOP_LOOKAHEAD_MS_DEFAULT: filter, period and coil lag),
 * decelerating or not: on the stop the stroke ends within a few steps. A build-time
 * constant: a lookahead_ms configured otherwise moves d_pred, not this. */
#define HSAC_STOP_VPRED_STEPS  5

/* The schedule starts to act at this |d_pred| and acts fully at the endstop zone (a
 * ramp of at most HSAC_RAMP_MAX_UM: a zone beyond near + 65 mm is taken as there). */
#define HSAC_NEAR_UM      12000
#define HSAC_RAMP_MAX_UM  65535

/* The extension floor: while the predicted travel is at least this far into extension
 * and the cab still extends, the endstop level commands at least the reference passive
 * damper's current (ceiling_passive_ma): docs/CONTROLLER.md, change 8. */
#define HSAC_EXT_FLOOR_UM 10000

/* Scale of the schedule's excess over 1.0, Q16: m_app = 1 + s * (m - 1) * w. 1.0 applies
 * Marcu's Tables 8.3/8.4 as they are, 0 switches the schedule off, 2.0 doubles its
 * excess. A build-time setting (sched_scale_q16 of hsac_side_t, set by hsac_init);
 * values above HSAC_SCHED_SCALE_MAX_Q16 are taken as that. */
#define HSAC_SCHED_SCALE_Q16_DEFAULT  65536U   /* 1.0 */
#define HSAC_SCHED_SCALE_MAX_Q16      262144U  /* 4.0 */

typedef struct {
    schedule_state_t sched;      /* gain schedule: 5 s window and 1 s peak memory */
    endstop_cfg_t endstop;    /* endstop zone, saturation, lookahead, rattle   */
    freq_gain_t fgain;        /* frequency factor of the skyhook gain          */
    uint32_t sched_scale_q16; /* scale of the schedule's excess, Q16, 0 .. 4.0 */
    int32_t m_q16;            /* slewed schedule multiplier, Q16, 1.0 .. 60.0  */
    int32_t vrel_prev_umps;   /* v_rel of the previous step, um/s               */
    uint8_t vrel_prev_valid;  /* 0 until one step after init/reset, then 1 (not a
                                 bool: a corrupted byte must read as defined) */
    ceiling_t ceiling;        /* passive-force ceiling (c_ref kept by reset)    */
    bump_event_t bump;        /* the frame's excursion beyond the rattle space  */
} hsac_side_t;

typedef struct {
    uint16_t current_ma;      /* commanded current, mA, 0..CS_I_MAX_MA          */
    uint32_t bsky_nspm;       /* b_sky in use, N*s/m (hsac: scheduled, scaled)  */
    int32_t m_mean_q16;       /* moving-mean multiplier, Q16 (Table 8.3)        */
    int32_t m_peak_q16;       /* peak-counter multiplier, Q16 (Table 8.4)       */
    int32_t m_q16;            /* slewed product of both, Q16                    */
    int32_t f_q16;            /* frequency factor, Q16                          */
    uint8_t peak_count;       /* peaks remembered in the last second            */
    bool endstop_active;      /* hsac: the endstop level raised the current     */
} hsac_out_t;

/**
 * @brief  Zero the schedule's window and peak memory, the frequency factor's means, the bump
 *         event and the velocity history, the slewed multiplier to 1.0, the ceiling's f_slow
 *         to 1.0; load the endstop defaults, the schedule scale HSAC_SCHED_SCALE_Q16_DEFAULT
 *         and the ceiling's CEILING_C_REF_NSPM_DEFAULT.
 * @param[out] side  one side's controller state; NULL: nothing.
 */
void hsac_init(hsac_side_t *side);

/**
 * @brief  Same as init: forget the history (the ECU calls it when a side's inputs come back
 *         after a fault), but keep side->endstop, side->sched_scale_q16 and
 *         side->ceiling.c_ref_nspm (configuration: a value set after init stays set). O(1):
 *         the schedule's window is marked empty, not cleared (schedule_reset).
 * @param[in,out] side  one side's controller state; NULL: nothing.
 */
void hsac_reset(hsac_side_t *side);

/**
 * @brief  Forget the frequency factor's means (f = 1 again) and the bump event's excursion
 *         (and any event), e.g. when the side's absolute velocity restarts from rest after a
 *         fault: both were built from held samples. The ceiling then has no evidence (f_e =
 *         F_MIN) and holds until the means refill.
 * @param[in,out] side  one side's controller state; NULL: nothing.
 */
void hsac_restart_velocity(hsac_side_t *side);

/**
 * @brief  One 200 Hz step of one side's controller. hsac arithmetic: v_pred = v +
 *         HSAC_VPRED_STEPS * (v - v_prev) in 64 bits, used only if v and v_prev have the
 *         same sign and v_pred is further from 0 than v (and not on the first step after
 *         init/reset), then clipped to +-ENDSTOP_VREL_MAX_UMPS (the rattle term clips |v| at
 *         1.4 m/s anyway); w in Q16 (|d_pred| - HSAC_NEAR_UM) * 2^16 / (zone -
 *         HSAC_NEAR_UM), truncated (a 32-bit division); m_app = 1 + ((m - 1) * w * s >> 32),
 *         s = min(sched_scale_q16, HSAC_SCHED_SCALE_MAX_Q16), truncated (exact 64-bit
 *         product < 2^56); b_sky = round(nominal * m_app * f / 2^32) half up, saturated to
 *         uint32; V_o = round(V_o * 2^16 / max(f, 1/4)) half up, at most CFG_VO_MAX_MMPS
 *         (32-bit division).
 * @param[in,out] side       one side's controller state.
 * @param[in]     cfg        configuration; must be valid (config_validate() == CS_OK); an
 *                           invalid mode gives 0 mA.
 * @param[in]     d_um       relative displacement, um, any int32.
 * @param[in]     vrel_umps  relative velocity, um/s (positive = extension), any int32.
 * @param[in]     vabs_umps  absolute cab velocity above the damper, um/s, any int32.
 * @param[in]     acc_umps2  measured cab acceleration there, um/s^2 (for the frequency
 *                           factor), any int32.
 * @param[out]    out        the step's result; current saturated to [0, CS_I_MAX_MA].
 *                           NULL side, cfg or out: nothing is written.
 */
void hsac_step(hsac_side_t *side, const cs_config_t *cfg, int32_t d_um,
               int32_t vrel_umps, int32_t vabs_umps, int32_t acc_umps2, hsac_out_t *out);

#endif /* HSAC_H */
