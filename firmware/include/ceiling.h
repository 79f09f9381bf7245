/* SPDX-License-Identifier: Apache-2.0 */
/* ceiling.h — the passive-force ceiling of hsac, run at 200 Hz, one instance per side (a
 * departure from Marcu 2009 ch. 8; why, with the traces: docs/CONTROLLER.md, change 7).
 *
 * On the road the skyhook level and the rattle term ask the MR damper for forces the stock
 * damper never makes at the same stroke velocity: the MR damper's yield force (about 1.5 kN
 * at 2 A, from the first mm/s) is pushed into the cab at low v_rel, and the frame's 7-8 Hz
 * beaming comes through it. The ceiling caps those two currents at the current whose force
 * matches a reference passive damper, F = c_ref |v_rel|:
 *     I_cap = c_ref |v_rel| / K_F          (c_ref = 5800 N*s/m, the stock rear damper)
 * except where the cab sits at its resonance, which only a full-authority skyhook damps
 * (Marcu's lab case, ch. 6): there the ceiling is lifted. The evidence is the frequency
 * factor f (freq_gain.h), slowed so that the short burst of high frequencies a bump
 * brings does not lift it:
 *     f_e    = f if the means hold motion (freq_gain_evident), else F_MIN (a cab at rest,
 *              e.g. on a smooth road before a bump, is no evidence of resonance);
 *     f_slow = f_slow + (f_e - f_slow) / 64      (a mean over 0.32 s)
 *     w      = clip((f_slow - 0.7) / 0.2, 0, 1)  (road: f 0.4-0.55; lab resonance: 1)
 *     cap    = I_cap + (I_max - I_cap) * w.
 * f_slow starts at 1.0 after init and reset (lifted); without evidence it falls toward
 * F_MIN: below 0.9 after 9 steps (45 ms), the ceiling fully held after 30 (150 ms). After
 * hsac_restart_velocity the means are empty, so the ceiling holds until they show motion
 * again. The ceiling never caps Eq. 8.2 (hsac holds it to ceiling_passive_ma, the unlifted
 * stock current: hsac.h) nor the rattle term beyond CEILING_RATTLE_INNER_UM.
 * The cap on the rattle term is a step at that bound (a stroke at 0.2 m/s: the cap's
 * 967 mA inside, the rattle term's 2 A outside); hsac lifts the skyhook cap with the
 * schedule's weight (12 to 15 mm of predicted travel).
 *
 * Formats:
 *   c_ref_nspm  N*s/m, uint16 (0: no ceiling, the cap is CS_I_MAX_MA; and no passive
 *               reference: ceiling_passive_ma gives 0, so hsac's extension floor is off
 *               and its Eq. 8.2 is not capped).
 *   f_slow_q15  Q15 (32768 = 1.0), kept in [FREQ_GAIN_F_MIN, 1.0]: the step's quotient is
 *               a C division (truncated toward zero), so f_slow stops within 63 LSB
 *               (2e-3) of a constant f_e; f is taken in Q16 and halved (truncated).
 *   w           Q16, (f_slow - lo) * 2^16 / (hi - lo) truncated (a 32-bit division).
 *   I_cap       mA: |v| clipped to 2^22 um/s, rounded to mm/s (half up), times c_ref,
 *               over K_F rounded half up (32-bit divisions only). Error vs c_ref |v| /
 *               K_F: at most c_ref / (2 K_F) + 0.5 mA (2.9 mA at the defaults), before the
 *               clip to CS_I_MAX_MA. cap = I_cap + ((I_max - I_cap) * w >> 16), truncated.
 * Cost: two 32-bit divisions for the cap, one for the weight (none while the ceiling is
 * fully held, w = 0: the road); no 64-bit arithmetic. The per-step functions are inline
 * (hsac calls them once per side and control step).
 */
#ifndef CEILING_H
#define CEILING_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "cs_types.h"
#include "freq_gain.h"
#include "fx.h"

#define CEILING_C_REF_NSPM_DEFAULT  5800U   /* stock rear damper, Marcu (2009) Table 3.2 */
#define CEILING_SLOW_DIV            64      /* f_slow: a mean over 64 steps = 0.32 s          */
#define CEILING_F_LO_Q15            22938   /* 0.7: below, the ceiling holds fully            */
#define CEILING_F_HI_Q15            29491   /* 0.9: above, it is lifted                       */
#define CEILING_ONE_Q15             32768
#define CEILING_W_ONE_Q16           65536U  /* weight 1.0 of ceiling_lift_ma                */
#define CEILING_V_MAX_UMPS          4194304 /* |v| clip: c_ref * v_mm stays below 2^32        */
/* hsac caps the rattle term only while the predicted travel is inside this (beyond it the
 * stroke may need more than a passive damper to stay off the stop: docs/CONTROLLER.md). */
#define CEILING_RATTLE_INNER_UM     8000
/* f_slow's lower bound, Q15: the frequency factor's F_MIN. */
#define CEILING_F_MIN_Q15           (FREQ_GAIN_F_MIN_Q16 / 2)

typedef struct {
    uint16_t c_ref_nspm;   /* reference passive damping, N*s/m (configuration)  */
    uint16_t f_slow_q15;   /* slowed frequency factor, Q15 (state)             */
} ceiling_t;

/**
 * @brief  c_ref = CEILING_C_REF_NSPM_DEFAULT, f_slow = 1.0 (lifted).
 * @param[out] c  state; NULL is ignored.
 */
void ceiling_init(ceiling_t *c);

/**
 * @brief  Forget the history: f_slow = 1.0 (lifted); c_ref (configuration) is kept.
 * @param[in,out] c  state; NULL is ignored.
 */
void ceiling_restart(ceiling_t *c);

/**
 * @brief  One 200 Hz step of the slowed frequency factor.
 * @param[in,out] c        state; NULL is ignored. A corrupted f_slow is clipped first.
 * @param[in]     f_q16    frequency factor, Q16 (freq_gain_step), clipped to
 *                         [FREQ_GAIN_F_MIN_Q16, 65536].
 * @param[in]     evident  false: the means hold no motion, f_e = F_MIN.
 */
static inline void ceiling_update(ceiling_t *c, int32_t f_q16, bool evident)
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

/**
 * @brief  The reference passive damper's current for this stroke velocity, unlifted:
 *         I_cap = c_ref |v_rel| / K_F (formats above), clipped to CS_I_MAX_MA. hsac uses
 *         it as the ceiling's base and as the extension floor (hsac.h).
 * @param[in] c            configuration (c_ref_nspm); NULL gives 0 (no reference).
 * @param[in] vrel_umps    relative velocity, um/s, any int32 (|v| clipped to 2^22).
 * @param[in] k_f_n_per_a  damper force per ampere, N/A; 0 gives 0.
 * @return mA, 0..CS_I_MAX_MA; 0 when c_ref_nspm is 0.
 */
static inline uint16_t ceiling_passive_ma(const ceiling_t *c, int32_t vrel_umps,
                                          uint16_t k_f_n_per_a)
{
    uint16_t r = 0U;
    if ((c != NULL) && (c->c_ref_nspm != 0U) && (k_f_n_per_a != 0U)) {
        const uint32_t v_umps = fx_abs_u32(vrel_umps);
        const uint32_t v_clip = (v_umps > (uint32_t)CEILING_V_MAX_UMPS)
                                ? (uint32_t)CEILING_V_MAX_UMPS : v_umps;
        /* v_mm <= 4194, times c_ref <= 65535: < 2^29; plus K_F / 2 < 2^15. */
        const uint32_t v_mmps = fx_div_round_u32(v_clip, 1000U);
        const uint32_t i_ma = fx_div_round_u32((uint32_t)c->c_ref_nspm * v_mmps,
                                               (uint32_t)k_f_n_per_a);
        r = (i_ma >= (uint32_t)CS_I_MAX_MA) ? (uint16_t)CS_I_MAX_MA : (uint16_t)i_ma;
    }
    return r;
}

/**
 * @brief  A cap lifted toward CS_I_MAX_MA by a weight: cap + ((CS_I_MAX_MA - cap) * w >> 16),
 *         truncated; w = 0 keeps the cap, w = 1.0 gives CS_I_MAX_MA.
 * @param[in] cap_ma  the cap, mA (above CS_I_MAX_MA taken as CS_I_MAX_MA).
 * @param[in] w_q16   the weight, Q16 (above CEILING_W_ONE_Q16 taken as 1.0).
 * @return mA, min(cap_ma, CS_I_MAX_MA)..CS_I_MAX_MA. 32-bit arithmetic only.
 */
static inline uint16_t ceiling_lift_ma(uint16_t cap_ma, uint32_t w_q16)
{
    const uint32_t cap = (cap_ma > (uint16_t)CS_I_MAX_MA) ? (uint32_t)CS_I_MAX_MA
                                                          : (uint32_t)cap_ma;
    const uint32_t w = (w_q16 > CEILING_W_ONE_Q16) ? CEILING_W_ONE_Q16 : w_q16;
    /* (2000 - cap) * w <= 2000 * 2^16 < 2^27. */
    const uint32_t lift = (((uint32_t)CS_I_MAX_MA - cap) * w) >> 16U;
    return (uint16_t)(cap + lift);
}

/**
 * @brief  The ceiling's current from the reference passive damper's current: what
 *         ceiling_current_ma gives, for a caller that needs ceiling_passive_ma itself too
 *         (hsac: the ceiling's base, the extension floor and the bump event's floor, one
 *         evaluation for the three).
 * @param[in] c            state; NULL gives CS_I_MAX_MA (no ceiling).
 * @param[in] passive_ma   ceiling_passive_ma(c, v_rel, k_f_n_per_a), mA.
 * @param[in] k_f_n_per_a  damper force per ampere, N/A; 0 gives CS_I_MAX_MA.
 * @return mA, 0..CS_I_MAX_MA: ceiling_lift_ma(passive_ma, w) (formats above); CS_I_MAX_MA
 *         when c is NULL, c_ref_nspm is 0 or k_f_n_per_a is 0.
 */
static inline uint16_t ceiling_cap_ma(const ceiling_t *c, uint16_t passive_ma, uint16_t k_f_n_per_a)
{
    uint16_t r = (uint16_t)CS_I_MAX_MA;
    if ((c != NULL) && (c->c_ref_nspm != 0U) && (k_f_n_per_a != 0U)) {
        const int32_t f_slow = fx_clamp_s32((int32_t)c->f_slow_q15, CEILING_F_MIN_Q15,
                                            CEILING_ONE_Q15);
        const int32_t span = CEILING_F_HI_Q15 - CEILING_F_LO_Q15;
        const int32_t above = fx_clamp_s32(f_slow - CEILING_F_LO_Q15, 0, span);
        if (above == 0) {
            /* Fully held (the road: f_slow at or below 0.7): w = 0, the lift adds nothing. */
            r = (passive_ma > (uint16_t)CS_I_MAX_MA) ? (uint16_t)CS_I_MAX_MA : passive_ma;
        } else {
            /* above <= span = 6553, times 2^16 < 2^29. */
            const uint32_t w_q16 = ((uint32_t)above << 16U) / (uint32_t)span;
            r = ceiling_lift_ma(passive_ma, w_q16);
        }
    }
    return r;
}

/**
 * @brief  The ceiling's current for this stroke velocity.
 * @param[in] c            state; NULL gives CS_I_MAX_MA (no ceiling).
 * @param[in] vrel_umps    relative velocity, um/s, any int32 (|v| clipped to 2^22).
 * @param[in] k_f_n_per_a  damper force per ampere, N/A; 0 gives CS_I_MAX_MA.
 * @return mA, 0..CS_I_MAX_MA: ceiling_lift_ma(ceiling_passive_ma(...), w) (formats
 *         above); CS_I_MAX_MA when c is NULL, c_ref_nspm is 0 or k_f_n_per_a is 0.
 */
static inline uint16_t ceiling_current_ma(const ceiling_t *c, int32_t vrel_umps,
                                          uint16_t k_f_n_per_a)
{
    return ceiling_cap_ma(c, ceiling_passive_ma(c, vrel_umps, k_f_n_per_a), k_f_n_per_a);
}

#endif /* CEILING_H */
