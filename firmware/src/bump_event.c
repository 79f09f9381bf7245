/* SPDX-License-Identifier: Apache-2.0 */
/* bump_event.c — the frame-excursion event of hsac (see bump_event.h). */
#include <stddef.h>
#include "bump_event.h"
#include "cs_types.h"
#include "fx.h"

void bump_event_init(bump_event_t *ev)
{
    if (ev != NULL) {
        ev->zf_nm = 0;
        ev->hold_steps = 0U;
    }
}

bool bump_event_step(bump_event_t *ev, int32_t vabs_umps, int32_t vrel_umps)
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
        /* |v_f| * 5 <= 2^22 * 5: exact; the sum saturates (it cannot reach the bound from
         * a state inside it: the fixed point is 300 |v_f| < 1.26e9). */
        ev->zf_nm = fx_add_s32(fx_sub_s32(ev->zf_nm, leak_nm), vf_umps * BUMP_EVENT_STEP_MS);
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

uint16_t bump_event_floor_ma(uint16_t passive_ma)
{
    /* 3 * 65535 < 2^18: exact; floor. */
    const uint32_t i_ma = ((uint32_t)passive_ma * 3U) / 2U;
    return (i_ma > (uint32_t)CS_I_MAX_MA) ? (uint16_t)CS_I_MAX_MA : (uint16_t)i_ma;
}
