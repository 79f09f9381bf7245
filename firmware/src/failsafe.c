/* SPDX-License-Identifier: Apache-2.0 */
/* failsafe.c — per-side fail-safe supervisor (see failsafe.h). */
#include <stddef.h>
#include "failsafe.h"

void failsafe_init(failsafe_t *fs)
{
    if (fs != NULL) {
        fs->active = false;
        fs->good_steps = 0U;
        fs->diag = 0U;
    }
}

uint8_t failsafe_peek(const failsafe_t *fs, uint16_t fault_bits)
{
    uint8_t evt = 0U;
    if ((fs != NULL) && fs->active && (fault_bits == 0U)) {
        if (fs->good_steps == 0U) {
            evt = (uint8_t)(evt | FAILSAFE_EVT_CLEARED);
        }
        if (((uint32_t)fs->good_steps + 1U) >= FAILSAFE_RECOVERY_STEPS) {
            evt = (uint8_t)(evt | FAILSAFE_EVT_HANDOVER);
        }
    }
    return evt;
}

uint16_t failsafe_step(failsafe_t *fs, uint16_t fault_bits, uint16_t controller_ma,
                       uint16_t fallback_ma)
{
    uint16_t current_ma = fallback_ma;
    if (fs != NULL) {
        if (fault_bits != 0U) {
            fs->active = true;
            fs->good_steps = 0U;
            fs->diag = (uint16_t)((fs->diag | fault_bits) & (uint16_t)~FAILSAFE_DIAG_RECOVERING);
        } else if (fs->active) {
            fs->good_steps++;
            if (fs->good_steps >= FAILSAFE_RECOVERY_STEPS) {
                failsafe_init(fs);
            } else {
                fs->diag = (uint16_t)(fs->diag | FAILSAFE_DIAG_RECOVERING);
            }
        } else {
            /* healthy and staying so */
        }
        current_ma = fs->active ? fallback_ma : controller_ma;
    }
    return current_ma;
}
