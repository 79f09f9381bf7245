/* SPDX-License-Identifier: Apache-2.0 */
/* bump_event.h — hsac's detector of a road event larger than the rattle space, run at
 * 200 Hz, one instance per side (a departure from Marcu 2009 ch. 8; why, with the traces:
 * docs/CONTROLLER.md, change 9).
 *
 * The skyhook level isolates the cab from the frame: on a long, high bump it lets the frame
 * rise under a cab that stays level, the air spring takes the rise, and when the road falls
 * away the stroke it stored throws the cab onto a stop. Where the frame's own excursion is
 * larger than the rattle space can take, the cab has to follow the frame instead. The
 * controller sees the frame through its two velocities, v_f = v_abs - v_rel (the cab's
 * absolute velocity less the stroke's), and high-passes its integral over tau = 0.3 s:
 *     z_f <- z_f + v_f dt - z_f dt / tau        (dt = 5 ms, tau / dt = BUMP_EVENT_TAU_STEPS)
 * An event starts on a step where |z_f| >= BUMP_EVENT_Z_UM (20 mm of the 25 mm stops) while
 * the frame still moves fast, |v_f| >= BUMP_EVENT_VF_UMPS (0.15 m/s: the calibrated road's
 * long waves move the frame by as much, but slowly), and holds BUMP_EVENT_HOLD_STEPS (0.5 s)
 * from the last such step. While it holds, hsac damps the stroke at least at
 * 1.5 x the stock damper's force (bump_event_floor_ma), and at I_sat while |z_f| is beyond
 * the stops, |z_f| >= BUMP_EVENT_BEYOND_UM (bump_event_beyond_stops: the frame moves
 * further than the cab can move on it, so the cab follows the frame with the damper's
 * largest force, the current of the ideal bound; change 11); never on the stop, where
 * hsac's stop rule decides (changes 8 and 11).
 * After a fault the ECU restarts v_abs from rest and hsac_restart_velocity clears z_f; until
 * the estimate has caught up, v_f reads about -v_rel, so a large stroke then may start an
 * event: at worst 0.5 s of 1.5 x the stock damper's force, a passive ride, or of I_sat
 * while |z_f| reads beyond the stops (a stroke of 0.3 m/s from rest gets there in 23
 * steps), a firm one.
 *
 * Formats:
 *   v_f     um/s, int32: v_abs - v_rel in 64 bits, clipped to +-BUMP_EVENT_VF_MAX_UMPS.
 *   z_f     nm, int32: z_f + 5 v_f - z_f / 60, the quotient rounded half away from zero;
 *           |z_f| <= 300 * BUMP_EVENT_VF_MAX_UMPS < 1.26e9 (the recurrence's fixed point;
 *           the sum also saturates). Against the exact recurrence the rounding adds at
 *           most 0.5 nm a step, so z_f is within 30 nm of it (0.5 / (1/60)).
 *   hold    control steps, uint16, 0 = no event.
 * Cost: one 32-bit division, no 64-bit multiplication.
 */
#ifndef BUMP_EVENT_H
#define BUMP_EVENT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "cs_types.h"
#include "fx.h"

#define BUMP_EVENT_STEP_MS       5           /* the 200 Hz control period                   */
#define BUMP_EVENT_TAU_STEPS     60          /* tau = 0.3 s: the high-pass of z_f           */
#define BUMP_EVENT_Z_UM          20000       /* |z_f| that starts an event (20 mm)          */
#define BUMP_EVENT_VF_UMPS       150000      /* |v_f| needed with it (0.15 m/s)             */
#define BUMP_EVENT_HOLD_STEPS    100U        /* 0.5 s from the last step that starts one    */
#define BUMP_EVENT_VF_MAX_UMPS   4194304     /* |v_f| clip (2^22 um/s = 4.2 m/s)            */
#define BUMP_EVENT_BEYOND_UM     28000       /* |z_f| beyond the stops: the event at I_sat  */

typedef struct {
    int32_t zf_nm;         /* the frame's high-passed excursion, nm              */
    uint16_t hold_steps;   /* steps the event still holds, 0: none               */
} bump_event_t;

/**
 * @brief  No excursion and no event: z_f = 0, hold = 0.
 * @param[out] ev  state; NULL is ignored.
 */
void bump_event_init(bump_event_t *ev);

/**
 * @brief  One 200 Hz step of the frame's excursion and of the event.
 * @param[in,out] ev         state; NULL is ignored (returns false).
 * @param[in]     vabs_umps  absolute cab velocity at the corner, um/s (vabs_est.h).
 * @param[in]     vrel_umps  relative velocity, um/s, positive = extension.
 * @return true while the event holds: on the step that starts or re-arms it (|z_f| after
 *         this step >= BUMP_EVENT_Z_UM and |v_f| >= BUMP_EVENT_VF_UMPS) and on the
 *         BUMP_EVENT_HOLD_STEPS - 1 steps after the last such one.
 */
static inline bool bump_event_step(bump_event_t *ev, int32_t vabs_umps, int32_t vrel_umps)
{
    bool active = false;
    if (ev != NULL) {
        const int32_t vf_umps = (int32_t)fx_clamp_s64((int64_t)vabs_umps - (int64_t)vrel_umps,
                                                      -(int64_t)BUMP_EVENT_VF_MAX_UMPS,
                                                      (int64_t)BUMP_EVENT_VF_MAX_UMPS);
        /* z / 60 rounded half away from zero, on the magnitude: |z| + 30 <= 2^31 + 30. */
        const uint32_t leak_mag = (fx_abs_u32(ev->zf_nm) + ((uint32_t)BUMP_EVENT_TAU_STEPS / 2U))
                                  / (uint32_t)BUMP_EVENT_TAU_STEPS;
        const int32_t leak_nm = (ev->zf_nm < 0) ? -(int32_t)leak_mag : (int32_t)leak_mag;
        /* z - leak is exact: the leak has z's sign and |leak| <= |z| (|z| < 30 gives 0).
         * |v_f| * 5 <= 2^22 * 5: exact; the sum saturates (it cannot reach the bound from
         * a state inside it: the fixed point is 300 |v_f| < 1.26e9). */
        ev->zf_nm = fx_add_s32(ev->zf_nm - leak_nm, vf_umps * BUMP_EVENT_STEP_MS);
        if ((fx_abs_u32(ev->zf_nm) >= ((uint32_t)BUMP_EVENT_Z_UM * 1000U))
            && (fx_abs_u32(vf_umps) >= (uint32_t)BUMP_EVENT_VF_UMPS)) {
            ev->hold_steps = (uint16_t)BUMP_EVENT_HOLD_STEPS;
        } else if (ev->hold_steps > (uint16_t)BUMP_EVENT_HOLD_STEPS) {
            ev->hold_steps = (uint16_t)BUMP_EVENT_HOLD_STEPS;   /* a corrupted count */
        } else {
            /* the count as it is */
        }
        if (ev->hold_steps > 0U) {
            active = true;
            ev->hold_steps--;
        }
    }
    return active;
}

/**
 * @brief  Whether the frame's excursion is beyond the stops: |z_f| >= BUMP_EVENT_BEYOND_UM.
 *         hsac asks it only while an event holds (bump_event_step's result).
 * @param[in] ev  state; NULL gives false.
 * @return true where |z_f| (after this step's update) >= BUMP_EVENT_BEYOND_UM * 1000 nm
 *         (exact: |z_f| as uint32, INT32_MIN included).
 */
static inline bool bump_event_beyond_stops(const bump_event_t *ev)
{
    return (ev != NULL) && (fx_abs_u32(ev->zf_nm) >= ((uint32_t)BUMP_EVENT_BEYOND_UM * 1000U));
}

/**
 * @brief  The damper current of an event: 1.5 x a passive current, floor(3 p / 2), clipped
 *         to CS_I_MAX_MA.
 * @param[in] passive_ma  the stock damper's current at this stroke velocity, mA
 *                        (ceiling_passive_ma).
 * @return the current, mA, 0..CS_I_MAX_MA.
 */
static inline uint16_t bump_event_floor_ma(uint16_t passive_ma)
{
    /* 3 * 65535 < 2^18: exact; floor. */
    const uint32_t i_ma = ((uint32_t)passive_ma * 3U) / 2U;
    return (i_ma > (uint32_t)CS_I_MAX_MA) ? (uint16_t)CS_I_MAX_MA : (uint16_t)i_ma;
}

#endif /* BUMP_EVENT_H */
