/* SPDX-License-Identifier: Apache-2.0 */
/* ceiling.c — the passive-force ceiling of hsac (see ceiling.h for formats). */
#include <stddef.h>
#include "ceiling.h"
#include "cs_types.h"
#include "freq_gain.h"
#include "fx.h"

#define CEILING_F_MIN_Q15  (FREQ_GAIN_F_MIN_Q16 / 2)

void ceiling_init(ceiling_t *c)
{
    if (c != NULL) {
        c->c_ref_nspm = (uint16_t)CEILING_C_REF_NSPM_DEFAULT;
        c->f_slow_q15 = (uint16_t)CEILING_ONE_Q15;
    }
}

void ceiling_restart(ceiling_t *c)
{
    if (c != NULL) {
        c->f_slow_q15 = (uint16_t)CEILING_ONE_Q15;
    }
}

void ceiling_update(ceiling_t *c, int32_t f_q16, bool evident)
{
    if (c != NULL) {
        const int32_t f_e = evident
                            ? (fx_clamp_s32(f_q16, FREQ_GAIN_F_MIN_Q16, FREQ_GAIN_ONE_Q16) / 2)
                            : CEILING_F_MIN_Q15;
        const int32_t f_slow = fx_clamp_s32((int32_t)c->f_slow_q15, CEILING_F_MIN_Q15,
                                            CEILING_ONE_Q15);
        /* |f_e - f_slow| < 2^15; the quotient moves f_slow toward f_e and never past it,
         * so the sum stays in [F_MIN, 1.0]. */
        const int32_t next = f_slow + ((f_e - f_slow) / CEILING_SLOW_DIV);
        c->f_slow_q15 = (uint16_t)next;
    }
}

uint16_t ceiling_current_ma(const ceiling_t *c, int32_t vrel_umps, uint16_t k_f_n_per_a)
{
    uint16_t r = (uint16_t)CS_I_MAX_MA;
    if ((c != NULL) && (c->c_ref_nspm != 0U) && (k_f_n_per_a != 0U)) {
        const uint32_t v_umps = fx_abs_u32(vrel_umps);
        const uint32_t v_clip = (v_umps > (uint32_t)CEILING_V_MAX_UMPS)
                                ? (uint32_t)CEILING_V_MAX_UMPS : v_umps;
        /* v_mm <= 4194, times c_ref <= 65535: < 2^29; plus K_F / 2 < 2^15. */
        const uint32_t v_mmps = fx_div_round_u32(v_clip, 1000U);
        const uint32_t i_cap = fx_div_round_u32((uint32_t)c->c_ref_nspm * v_mmps,
                                                (uint32_t)k_f_n_per_a);
        const int32_t f_slow = fx_clamp_s32((int32_t)c->f_slow_q15, CEILING_F_MIN_Q15,
                                            CEILING_ONE_Q15);
        const int32_t span = CEILING_F_HI_Q15 - CEILING_F_LO_Q15;
        const int32_t above = fx_clamp_s32(f_slow - CEILING_F_LO_Q15, 0, span);
        /* above <= span = 6553, times 2^16 < 2^29. */
        const uint32_t w_q16 = ((uint32_t)above << 16U) / (uint32_t)span;
        if (i_cap >= CS_I_MAX_MA) {
            r = (uint16_t)CS_I_MAX_MA;
        } else {
            /* (2000 - i_cap) * w <= 2000 * 2^16 < 2^27. */
            const uint32_t lift = (((uint32_t)CS_I_MAX_MA - i_cap) * w_q16) >> 16U;
            r = (uint16_t)(i_cap + lift);
        }
    }
    return r;
}
