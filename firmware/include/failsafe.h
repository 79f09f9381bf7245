/* SPDX-License-Identifier: Apache-2.0 */
/* failsafe.h — per-side fail-safe supervisor (docs/design.md §5.7).
 *
 * A control step with any fault on the side's inputs (rail counts, stale or missing
 * conversions) puts the side on the fallback current at once and raises the matching
 * diagnostic bits; the bits stay raised, accumulated, for as long as the side is
 * in fail-safe. The side returns to its controller after FAILSAFE_RECOVERY_STEPS
 * consecutive fault-free control steps (1 s at 200 Hz), and the diagnostics clear.
 */
#ifndef FAILSAFE_H
#define FAILSAFE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* Diagnostic bits (ECU_STATUS wire values). */
#define FAILSAFE_DIAG_RAIL_DISP   0x0001U  /* displacement channel at a rail         */
#define FAILSAFE_DIAG_RAIL_VREL   0x0002U  /* relative velocity channel at a rail    */
#define FAILSAFE_DIAG_RAIL_ACC    0x0004U  /* acceleration channel at a rail (fault)  */
/* Not a fault: the accelerometer was over range (at a rail for at most
 * SIGCOND_OVERRANGE_MAX_SAMPLES) in this control step. It rides in the same diagnostic
 * word, but failsafe_step never receives it and the side stays on its controller. */
#define FAILSAFE_DIAG_OVERRANGE_ACC 0x0008U
#define FAILSAFE_DIAG_STALE_DISP  0x0010U  /* displacement channel without new data  */
#define FAILSAFE_DIAG_STALE_VREL  0x0020U  /* relative velocity without new data     */
#define FAILSAFE_DIAG_STALE_ACC   0x0040U  /* acceleration without new data          */
#define FAILSAFE_DIAG_RECOVERING  0x0100U  /* fault gone, counting good steps        */

/* A channel is stale after this many consecutive 1 kHz samples without new data
 * (one control period: the controller would otherwise act on a repeated sample). */
#define FAILSAFE_STALE_SAMPLES    5U
/* Fault-free control steps needed to leave fail-safe (1 s at 200 Hz). */
#define FAILSAFE_RECOVERY_STEPS   200U

/* The flag is a uint8_t, not a bool: a corrupted byte (2..255) read as _Bool is undefined
 * behaviour, read as uint8_t it is a defined "active" (tested != 0). */
typedef struct {
    uint8_t active;         /* 1: side on the fallback current; 0: on its controller */
    uint16_t good_steps;    /* consecutive fault-free steps while active   */
    uint16_t diag;          /* FAILSAFE_DIAG_* bits                        */
} failsafe_t;

/**
 * @brief  Start healthy: not active, no diagnostics.
 * @param[out] fs  state; NULL: nothing.
 */
void failsafe_init(failsafe_t *fs);

/* What failsafe_step(fs, fault_bits, ...) is about to do to a side in fail-safe, so the
 * caller can clean up around it (bits, 0 = nothing of note):
 *   FAILSAFE_EVT_CLEARED   this is the first fault-free step of a recovery run;
 *   FAILSAFE_EVT_HANDOVER  this step ends the run: the side returns to its controller.
 * Both bits can be set at once only if FAILSAFE_RECOVERY_STEPS were 1. NULL fs: 0. */
#define FAILSAFE_EVT_CLEARED   0x01U
#define FAILSAFE_EVT_HANDOVER  0x02U

/**
 * @brief  What failsafe_step(fs, fault_bits, ...) is about to do to a side in fail-safe (the
 *         FAILSAFE_EVT_* bits above), without changing anything.
 * @param[in] fs          state.
 * @param[in] fault_bits  the fault bits the next failsafe_step will get.
 * @return FAILSAFE_EVT_* bits, 0 = nothing of note (not active, or a fault this step); NULL
 *         fs: 0.
 */
static inline uint8_t failsafe_peek(const failsafe_t *fs, uint16_t fault_bits)
{
    uint8_t evt = 0U;
    if ((fs != NULL) && (fs->active != 0U) && (fault_bits == 0U)) {
        if (fs->good_steps == 0U) {
            evt = (uint8_t)(evt | FAILSAFE_EVT_CLEARED);
        }
        if (((uint32_t)fs->good_steps + 1U) >= FAILSAFE_RECOVERY_STEPS) {
            evt = (uint8_t)(evt | FAILSAFE_EVT_HANDOVER);
        }
    }
    return evt;
}

/**
 * @brief  One control step: a fault enters fail-safe (and restarts the recovery count);
 *         FAILSAFE_RECOVERY_STEPS fault-free steps in a row leave it.
 * @param[in,out] fs             state; NULL: returns fallback_ma.
 * @param[in]     fault_bits     this step's FAILSAFE_DIAG_RAIL_* / _STALE_* bits for the
 *                               side (0 = healthy).
 * @param[in]     controller_ma  the controller's current, mA.
 * @param[in]     fallback_ma    the fail-safe current, mA.
 * @return mA: fallback_ma while active (active != 0: a corrupted flag byte reads as
 *         active; this step included), else controller_ma (passed through unchanged: no
 *         arithmetic). The recovery count is taken in 32 bits, so a corrupted count at
 *         UINT16_MAX hands over, as failsafe_peek announces.
 */
static inline uint16_t failsafe_step(failsafe_t *fs, uint16_t fault_bits, uint16_t controller_ma,
                                     uint16_t fallback_ma)
{
    uint16_t current_ma = fallback_ma;
    if (fs != NULL) {
        if (fault_bits != 0U) {
            fs->active = 1U;
            fs->good_steps = 0U;
            fs->diag = (uint16_t)((fs->diag | fault_bits) & (uint16_t)~FAILSAFE_DIAG_RECOVERING);
        } else if (fs->active != 0U) {
            /* Counted in 32 bits, as failsafe_peek does: a corrupted count of 65535 hands
             * over as peek said, rather than wrap to 0 and stay. */
            const uint32_t good = (uint32_t)fs->good_steps + 1U;
            if (good >= FAILSAFE_RECOVERY_STEPS) {
                failsafe_init(fs);
            } else {
                fs->good_steps = (uint16_t)good;
                fs->diag = (uint16_t)(fs->diag | FAILSAFE_DIAG_RECOVERING);
            }
        } else {
            /* healthy and staying so */
        }
        current_ma = (fs->active != 0U) ? fallback_ma : controller_ma;
    }
    return current_ma;
}

#endif /* FAILSAFE_H */
