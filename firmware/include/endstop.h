/* SPDX-License-Identifier: Apache-2.0 */
/* endstop.h — endstop controller (Marcu 2009 §8.3, Eq. 8.2), one instance per rear
 * damper, and the two additions that make it act in time (docs/CONTROLLER.md):
 *
 * Predicted travel: hsac evaluates Eq. 8.2 on d_pred = d + v_rel * lookahead instead
 * of d. The 15 Hz displacement filter (about 15 ms of group delay at low frequency),
 * half the 5 ms control period (the mean age of a held command) and the 8 ms coil lag
 * add up to about 25 ms: at 0.45 m/s that is 11 mm of travel, as the 55 mph bump trace
 * lost (11-13 mm), so Eq. 8.2 on d alone commands 2 A when the cab is already on the
 * stop.
 *
 * Rattle space: a free-running stroke toward the stop (a rebound after a bump) is
 * braked by the force that stops the corner's apparent mass m within the space left,
 * s = x_lim - x (x = the displacement signed toward the motion; hsac passes the
 * measured d), net of the air spring's mean force over that space:
 *     F = m v^2 / (2 s) - k (x_lim + x) / 2,   I = F / K_F, clipped to [0, I_sat];
 * s below rattle_min_um commands I_sat. m = 926 kg is the apparent mass of the cab at
 * one rear corner for a vertical force there, 1/m = 1/M + l_r^2/J_y + w_r^2/J_x with
 * M 1702 kg, J_y 4600, J_x 4560 kg m^2 from Marcu's Table 3.2 and the plant's assumed
 * geometry l_r 1.4 m, w_r 0.55 m (plant/params/table-3.2.toml);
 * k = 33 N/mm the rear air spring; x_lim = 25 mm, the stops themselves (the lag is
 * covered by the velocity hsac passes, predicted 50 ms ahead: docs/CONTROLLER.md,
 * change 10).
 *
 * Zone 1 (|d| < zone): off. Zone 2 (|d| >= zone) while moving toward the stop
 * (d * vrel > 0, strictly): I = I_sat * (8750 * d^2 - 2), d in metres, clipped to
 * [0, I_sat] and never above CS_I_MAX_MA. Moving away from the stop, or vrel == 0: off.
 * Eq. 8.2 is Marcu's polynomial fit of the exponential Eq. 8.1; the polynomial is a
 * function of d alone (it does not move with zone_um): it is 0 up to |d| = 15.119 mm and
 * reaches I_sat at |d| = 18.516 mm.
 *
 * Cost: constant, no loops, the rounded quotient by 4e9 = 2^11 * 5^9 in 32-bit arithmetic
 * (two divisions by the constant 5^9 and a shift: no 64-bit division). No state; the
 * configuration is caller-owned and read only. Every per-step function is inline here
 * (hsac calls each once per side and control step, where a call cost a fair part of it).
 */
#ifndef ENDSTOP_H
#define ENDSTOP_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "cs_types.h"
#include "fx.h"

/* The bump stops' gap the ECU is built for: the cab's elastomer stops engage at +-25 mm
 * of travel (plant/params/table-3.2.toml, an assumption of docs/design.md). A build-time
 * fact of the cab, like the rattle term's defaults below: a cab with other stops needs
 * this and rattle_limit_um changed together. */
#define ENDSTOP_STOP_UM           25000
#define ENDSTOP_ZONE_UM_DEFAULT   15000    /* Zone 2 at |d| >= 15 mm (Marcu 2009 §8.3) */
#define ENDSTOP_I_SAT_MA_DEFAULT  2000U    /* I_sat = 2 A, the current driver limit    */
#define ENDSTOP_LOOKAHEAD_MS_DEFAULT       25U     /* filter + period + coil lag      */
#define ENDSTOP_RATTLE_MASS_KG_DEFAULT     926U    /* apparent mass, one rear corner  */
#define ENDSTOP_RATTLE_K_N_PER_MM_DEFAULT  33U     /* rear air spring                 */
#define ENDSTOP_RATTLE_LIMIT_UM_DEFAULT    ENDSTOP_STOP_UM /* the stops themselves */
#define ENDSTOP_RATTLE_MIN_UM_DEFAULT      1000    /* below: I_sat                    */
/* Input clips of the two additions (beyond them the result is saturated anyway). */
#define ENDSTOP_VREL_MAX_UMPS     4194304  /* 2^22 um/s: lookahead products < 2^31    */
#define ENDSTOP_RATTLE_V_MAX_UMPS 1400000  /* 1.4 m/s: m v^2 < 2^32 for m <= 2000 kg  */
#define ENDSTOP_RATTLE_X_MIN_UM   (-1000000) /* x clipped to [-1 m, x_lim]            */
#define ENDSTOP_RATTLE_MASS_KG_MAX      2000U
#define ENDSTOP_RATTLE_K_N_PER_MM_MAX   1000U
#define ENDSTOP_LOOKAHEAD_MS_MAX        100U
#define ENDSTOP_RATTLE_LIMIT_MAX_UM     100000
#define ENDSTOP_RATTLE_MIN_UM_MIN       1000   /* the error bound below needs s >= 1 mm */

/* zone_um: start of Zone 2, um, compared with |d| (zone_um <= 0: always Zone 2).
 * i_sat_ma: I_sat of Eq. 8.2, mA; the output never exceeds min(i_sat_ma, CS_I_MAX_MA).
 * lookahead_ms (0..ENDSTOP_LOOKAHEAD_MS_MAX, larger is clipped), rattle_mass_kg
 * (0..ENDSTOP_RATTLE_MASS_KG_MAX; 0 switches the rattle term off), rattle_k_n_per_mm
 * (0..ENDSTOP_RATTLE_K_N_PER_MM_MAX), rattle_limit_um (0..ENDSTOP_RATTLE_LIMIT_MAX_UM),
 * rattle_min_um (>= ENDSTOP_RATTLE_MIN_UM_MIN): see above; out-of-range values are
 * clipped to these ranges where they are used. */
typedef struct {
    int32_t zone_um;
    uint16_t i_sat_ma;
    uint16_t lookahead_ms;
    uint16_t rattle_mass_kg;
    uint16_t rattle_k_n_per_mm;
    int32_t rattle_limit_um;
    int32_t rattle_min_um;
} endstop_cfg_t;

/* The per-step functions below are inline (hsac calls each once per side and control
 * step); their constants and helpers: */
/* Marcu (2009) Eq. 8.2: I = I_sat * (ENDSTOP_EQ82_A * d^2 - ENDSTOP_EQ82_B), d in metres.
 * With d in um: I = I_sat * (ENDSTOP_EQ82_A * d_um^2 - ENDSTOP_EQ82_B * 10^12) / 10^12. */
#define ENDSTOP_EQ82_A        8750    /* 1/m^2, Marcu Eq. 8.2 */
#define ENDSTOP_EQ82_B        2       /* dimensionless, Marcu Eq. 8.2 */
/* Evaluated over 10^12 / 250 = 4e9 (fits 32 bits), where A / 250 and B stay exact. */
#define ENDSTOP_EQ82_R        250
#define ENDSTOP_EQ82_A_R      35            /* ENDSTOP_EQ82_A / ENDSTOP_EQ82_R */
#define ENDSTOP_EQ82_DEN      4000000000U   /* (10^6 um/m)^2 / ENDSTOP_EQ82_R */
#define ENDSTOP_EQ82_DEN_ODD  1953125U      /* ENDSTOP_EQ82_DEN / 2^11 (5^9) */
#define ENDSTOP_EQ82_DEN_SHIFT 11U
#if (ENDSTOP_EQ82_DEN_ODD * 2048U) != ENDSTOP_EQ82_DEN
#error "ENDSTOP_EQ82_DEN_ODD must be ENDSTOP_EQ82_DEN / 2^ENDSTOP_EQ82_DEN_SHIFT"
#endif
#if ((ENDSTOP_EQ82_A_R * ENDSTOP_EQ82_R) != ENDSTOP_EQ82_A) || \
    ((ENDSTOP_EQ82_DEN * ENDSTOP_EQ82_R) != (1000000 * 1000000))
#error "ENDSTOP_EQ82_A_R and ENDSTOP_EQ82_DEN must be Eq. 8.2's A and 10^12 over ENDSTOP_EQ82_R"
#endif
/* From this |d| on the polynomial is above 1 (it crosses 1 at 18516.4 um): saturated.
 * Below it, ENDSTOP_EQ82_A * d_um^2 < 3.5e12 and the products stay below 2^57. */
#define ENDSTOP_D_SAT_UM      20000U

/* round(2^40 / 10^6): (um/s)^2 -> (mm/s)^2 by a multiply and a shift. */
#define ENDSTOP_UM2_TO_MM2_Q40   1099512U
#define ENDSTOP_F_MAX_N          2000000U   /* force clip of the rattle term, N */

/**
 * @brief  round(i_sat * poly / 4e9), half up, in 32-bit arithmetic (Eq. 8.2's scaling):
 *         with 4e9 = 2^11 * D_odd and poly = a * D_odd + b (b < D_odd), i_sat * poly + 2e9
 *         = D_odd * (i_sat * a + 2^10) + i_sat * b, and with i_sat * b = B_q * D_odd + B_r
 *         (B_r < D_odd) the quotient by 2^11 * D_odd is floor((i_sat * a + 2^10 + B_q) /
 *         2^11): B_r / D_odd < 1 cannot carry past a multiple of 2^11. Two divisions by a
 *         constant.
 * @param[in] i_sat  I_sat, mA, 0..CS_I_MAX_MA (i_sat * b < 2000 * 1953125 < 2^32).
 * @param[in] poly   Eq. 8.2's polynomial times 4e9, 0..4e9 (a <= 2^11: i_sat * a < 2^22).
 * @return mA, 0..i_sat, exact to the rounding (0.5 mA).
 */
static inline uint16_t endstop_scale_poly_ma(uint16_t i_sat, uint32_t poly)
{
    const uint32_t a = poly / ENDSTOP_EQ82_DEN_ODD;
    const uint32_t b = poly - (a * ENDSTOP_EQ82_DEN_ODD);
    const uint32_t b_q = ((uint32_t)i_sat * b) / ENDSTOP_EQ82_DEN_ODD;
    const uint32_t half = (uint32_t)1U << (ENDSTOP_EQ82_DEN_SHIFT - 1U);
    return (uint16_t)((((uint32_t)i_sat * a) + half + b_q) >> ENDSTOP_EQ82_DEN_SHIFT);
}

/**
 * @brief  The configuration's I_sat clipped to the driver: min(i_sat_ma, CS_I_MAX_MA).
 * @param[in] cfg  configuration, not NULL (not checked).
 * @return mA, 0..CS_I_MAX_MA.
 */
static inline uint16_t endstop_i_sat(const endstop_cfg_t *cfg)
{
    return (cfg->i_sat_ma > (uint16_t)CS_I_MAX_MA) ? (uint16_t)CS_I_MAX_MA : cfg->i_sat_ma;
}

/**
 * @brief  Set the defaults: Marcu's zone 15000 um and I_sat 2000 mA, and the *_DEFAULT
 *         values of the two additions.
 * @param[out] cfg  configuration to fill; NULL is ignored.
 */
void endstop_init(endstop_cfg_t *cfg);

/**
 * @brief  Predicted travel d + v_rel * lookahead.
 * @param[in] cfg        configuration; NULL gives d_um unchanged.
 * @param[in] d_um       relative displacement, um, any int32.
 * @param[in] vrel_umps  relative velocity, um/s, any int32 (clipped to
 *                       +-ENDSTOP_VREL_MAX_UMPS).
 * @return d_um + round(vrel * lookahead_ms / 1000) (half away from zero, exact 32-bit
 *         arithmetic), saturated to the int32 range.
 */
static inline int32_t endstop_predict_um(const endstop_cfg_t *cfg, int32_t d_um,
                                         int32_t vrel_umps)
{
    int32_t r = d_um;
    if (cfg != NULL) {
        const int32_t v = fx_clamp_s32(vrel_umps, -ENDSTOP_VREL_MAX_UMPS, ENDSTOP_VREL_MAX_UMPS);
        const int32_t t_ms = (int32_t)((cfg->lookahead_ms > (uint16_t)ENDSTOP_LOOKAHEAD_MS_MAX)
                                       ? (uint16_t)ENDSTOP_LOOKAHEAD_MS_MAX : cfg->lookahead_ms);
        /* |v * t| <= 2^22 * 100 < 2^29: exact; the 500 rounds half away from zero. */
        const int32_t vt = v * t_ms;
        const int32_t travel_um = (vt >= 0) ? ((vt + 500) / 1000) : -((500 - vt) / 1000);
        r = fx_add_s32(d_um, travel_um);
    }
    return r;
}

/**
 * @brief  Whether the stroke moves toward the stop on its side: d * v_rel > 0, strictly,
 *         without the product.
 * @param[in] d_um       relative displacement (or predicted travel), um, any int32.
 * @param[in] vrel_umps  relative velocity, um/s, any int32.
 * @return true when d and v_rel are both positive or both negative (false when either is 0).
 */
static inline bool endstop_toward_stop(int32_t d_um, int32_t vrel_umps)
{
    return ((d_um > 0) && (vrel_umps > 0)) || ((d_um < 0) && (vrel_umps < 0));
}

/**
 * @brief  Whether the cab is on a bump stop and still moving into it: |d| >= ENDSTOP_STOP_UM
 *         and d * vrel > 0 (strictly; vrel == 0 is not moving).
 * @param[in] d_um       relative displacement, um, any int32 (measured, not predicted).
 * @param[in] vrel_umps  relative velocity, um/s, any int32.
 * @return true on the stop toward it. No arithmetic beyond an absolute value (|INT32_MIN|
 *         taken as 2^31).
 */
static inline bool endstop_on_stop(int32_t d_um, int32_t vrel_umps)
{
    return (fx_abs_u32(d_um) >= (uint32_t)ENDSTOP_STOP_UM)
           && endstop_toward_stop(d_um, vrel_umps);
}

/**
 * @brief  Endstop current, Eq. 8.2 with the zone and direction gates.
 * @param[in] cfg        configuration; NULL gives 0.
 * @param[in] d_um       relative displacement, um, any int32 (INT32_MIN included).
 * @param[in] vrel_umps  relative velocity, um/s, any int32; only its sign is used.
 * @return current in mA, 0..min(cfg->i_sat_ma, CS_I_MAX_MA): 0 in Zone 1, when moving
 *         away or when vrel == 0; else I_sat * clip(8750 * d^2 - 2, 0, 1) rounded half up
 *         to the nearest mA (exact integer arithmetic: the only error is that rounding,
 *         at most 0.5 mA). |d| >= 20000 um is evaluated as saturated (the polynomial is
 *         above 1 from 18517 um on), so no product can overflow.
 */
static inline uint16_t endstop_current_ma(const endstop_cfg_t *cfg, int32_t d_um, int32_t vrel_umps)
{
    uint16_t r = 0U;
    if (cfg != NULL) {
        uint32_t a_um = fx_abs_u32(d_um);
        const uint16_t i_sat = endstop_i_sat(cfg);
        if (((int64_t)a_um >= (int64_t)cfg->zone_um) && endstop_toward_stop(d_um, vrel_umps)) {
            if (a_um >= ENDSTOP_D_SAT_UM) {
                r = i_sat;
            } else {
                /* poly * 4e9 = 35 * d_um^2 - 8e9 (Eq. 8.2 times 10^12 / 250), in
                 * (-8e9, 6e9); the 32-bit denominator 4e9 needs no 64-bit division. */
                int64_t poly = ((int64_t)ENDSTOP_EQ82_A_R * (int64_t)a_um * (int64_t)a_um)
                               - ((int64_t)ENDSTOP_EQ82_B * (int64_t)ENDSTOP_EQ82_DEN);
                poly = fx_clamp_s64(poly, 0, (int64_t)ENDSTOP_EQ82_DEN);
                r = endstop_scale_poly_ma(i_sat, (uint32_t)poly);
            }
        }
    }
    return r;
}

/**
 * @brief  Rattle-space current: brake a stroke toward the stop within the space left.
 * @param[in] cfg          configuration; NULL or rattle_mass_kg == 0 gives 0.
 * @param[in] d_um         displacement the stroke starts from, um, any int32 (hsac:
 *                         the measured d).
 * @param[in] vrel_umps    relative velocity, um/s, any int32; 0 gives 0 (no motion);
 *                         |v| clipped to ENDSTOP_RATTLE_V_MAX_UMPS.
 * @param[in] k_f_n_per_a  damper force per ampere, N/A; 0 gives I_sat.
 * @return mA, 0..min(i_sat_ma, CS_I_MAX_MA). Arithmetic: x = sign(v) d clipped to
 *         [ENDSTOP_RATTLE_X_MIN_UM, x_lim]; v^2 in (mm/s)^2 from the exact um/s square
 *         times round(2^40 / 10^6) >> 40 (truncated, 4e-7 relative); m v^2 / (2 s) and
 *         k (x_lim + x) / 2000 in N, each rounded half away from zero (32-bit
 *         divisions); F clipped to [0, 2e6 N]; I = F * 1000 / K_F rounded half up. Error
 *         vs the real-valued formula on the clipped inputs: within 3 N of force plus the
 *         final 0.5 mA, i.e. 3000 / K_F + 0.5 mA (3 mA at K_F = 1200 N/A).
 */
static inline uint16_t endstop_rattle_current_ma(const endstop_cfg_t *cfg, int32_t d_um,
                                   int32_t vrel_umps, uint16_t k_f_n_per_a)
{
    uint16_t r = 0U;
    if ((cfg != NULL) && (cfg->rattle_mass_kg != 0U) && (vrel_umps != 0)) {
        const uint16_t i_sat = endstop_i_sat(cfg);
        const int32_t x_lim = fx_clamp_s32(cfg->rattle_limit_um, 0, ENDSTOP_RATTLE_LIMIT_MAX_UM);
        const int32_t s_min = fx_max_s32(cfg->rattle_min_um, ENDSTOP_RATTLE_MIN_UM_MIN);
        /* x: the travel measured toward the stop the cab moves to. */
        const int32_t x_raw = (vrel_umps > 0) ? d_um : fx_sub_s32(0, d_um);
        const int32_t x = fx_clamp_s32(x_raw, ENDSTOP_RATTLE_X_MIN_UM, x_lim);
        const int32_t s_um = x_lim - x;          /* 0 .. x_lim + 1 m */
        if ((s_um < s_min) || (k_f_n_per_a == 0U)) {
            r = i_sat;
        } else {
            const uint32_t m_kg = (cfg->rattle_mass_kg > (uint16_t)ENDSTOP_RATTLE_MASS_KG_MAX)
                                  ? ENDSTOP_RATTLE_MASS_KG_MAX : (uint32_t)cfg->rattle_mass_kg;
            const uint32_t k = (cfg->rattle_k_n_per_mm > (uint16_t)ENDSTOP_RATTLE_K_N_PER_MM_MAX)
                               ? ENDSTOP_RATTLE_K_N_PER_MM_MAX : (uint32_t)cfg->rattle_k_n_per_mm;
            const uint32_t v_umps = fx_abs_u32(vrel_umps);
            const uint64_t v = (v_umps > (uint32_t)ENDSTOP_RATTLE_V_MAX_UMPS)
                               ? (uint64_t)ENDSTOP_RATTLE_V_MAX_UMPS : (uint64_t)v_umps;
            /* v^2 < 2^41, times 2^20.1 < 2^62; v_mm2 <= 1.96e6. */
            const uint32_t v_mm2 = (uint32_t)(((v * v) * (uint64_t)ENDSTOP_UM2_TO_MM2_Q40) >> 40U);
            /* m v^2 <= 2000 * 1.96e6 = 3.92e9; 2 s <= 2.2e6: the rounded quotient's sum
             * stays below 2^32. */
            const uint32_t mv2 = m_kg * v_mm2;
            const uint32_t f_kin_n = fx_div_round_u32(mv2, 2U * (uint32_t)s_um);
            /* x_lim + x in [-1e6, 2e5] um, times k <= 1000: |ks| <= 1e9 < 2^31. */
            const int32_t spring_um = x_lim + x;
            const int32_t ks = (int32_t)k * spring_um;
            const int32_t f_spr_n = (ks >= 0) ? ((ks + 1000) / 2000) : -((1000 - ks) / 2000);
            const int64_t f_net = (int64_t)f_kin_n - (int64_t)f_spr_n;
            const uint32_t f_n = (uint32_t)fx_clamp_s64(f_net, 0, (int64_t)ENDSTOP_F_MAX_N);
            const uint32_t i_ma = fx_div_round_u32(f_n * 1000U, (uint32_t)k_f_n_per_a);
            r = (i_ma > (uint32_t)i_sat) ? i_sat : (uint16_t)i_ma;
        }
    }
    return r;
}

#endif /* ENDSTOP_H */
