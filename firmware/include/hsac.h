/* hsac.h — one side's controller: the modes off / on / sa / nj and the Hierarchical
 * SemiActive Controller (DESIGN.md §4), composed from skyhook, endstop and schedule.
 *
 * hsac mode, three levels:
 *   1. endstop (top):  I_es from seed Eq. 8.2 in Zone 2 when moving toward the stop;
 *   2. schedule (mid): b_sky = b_sky,nominal * m_mean * m_peak;
 *   3. no-jerk (base): I_nj with that b_sky and the configured V_o;
 *   I = max(I_nj, I_es), so entering Zone 2 never lowers the current.
 * The schedule runs in every mode, so its 5 s window is warm when the mode changes
 * to hsac. In the other modes the b_sky in use is the configured nominal value.
 */
#ifndef HSAC_H
#define HSAC_H

#include <stdbool.h>
#include <stdint.h>
#include "cs_types.h"
#include "config.h"
#include "endstop.h"
#include "schedule.h"

typedef struct {
    sched_state_t sched;      /* gain schedule: 5 s window and 1 s peak memory */
    endstop_cfg_t endstop;    /* endstop zone and saturation current           */
} hsac_side_t;

typedef struct {
    uint16_t current_ma;      /* commanded current, mA, 0..CS_I_MAX_MA          */
    uint32_t bsky_nspm;       /* b_sky in use, N*s/m (scheduled in hsac mode)   */
    int32_t m_mean_q16;       /* moving-mean multiplier, Q16                    */
    int32_t m_peak_q16;       /* peak-counter multiplier, Q16                   */
    uint8_t peak_count;       /* peaks remembered in the last second            */
    bool endstop_active;      /* hsac: the endstop level set the current        */
} hsac_out_t;

/* Zero the schedule's window and peak memory, load the endstop defaults. */
void hsac_init(hsac_side_t *side);

/* Same as init: forget the history (the ECU calls it when a side's inputs come back
 * after a fault). */
void hsac_reset(hsac_side_t *side);

/* One 200 Hz step. Inputs: d_um relative displacement (um), vrel_umps relative
 * velocity (um/s, positive = extension), vabs_umps absolute cab velocity above the
 * damper (um/s), any int32 each. cfg must be valid (cfg_validate() == CS_OK); an
 * invalid mode gives 0 mA. Output current saturated to [0, CS_I_MAX_MA].
 * NULL side, cfg or out: nothing is written. */
void hsac_step(hsac_side_t *side, const cs_config_t *cfg, int32_t d_um,
               int32_t vrel_umps, int32_t vabs_umps, hsac_out_t *out);

#endif /* HSAC_H */
