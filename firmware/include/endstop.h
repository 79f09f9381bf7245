/* SPDX-License-Identifier: Apache-2.0 */
/* endstop.h — endstop controller (Marcu 2009 §8.3, Eq. 8.2), one instance per rear
 * damper, the two additions that make it act in time (docs/CONTROLLER.md) and the stop's
 * need, the most the damper may add on the stop:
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
 *
 * The stop's need: on the stop (|d| >= ENDSTOP_STOP_UM, moving into it) the damper force
 * that keeps the strike no worse than the elastomer alone would make it. With e the
 * penetration, m the apparent mass (as above) and v the stroke velocity, the elastomer
 * F_stop(e) = k1 e + k3 e^3 (stored energy W(e) = k1 e^2 / 2 + k3 e^4 / 4) alone would stop
 * the cab at e_f, W(e_f) = W(e) + m v^2 / 2, and strike with F_free = F_stop(e_f). A damper
 * force up to F = F_free - F_stop(e) >= 0 does not raise that peak:
 *     y = e_f^2 = (sqrt(k1^2 + 4 k3 T) - k1) / k3,  T = W(e) + m v^2 / 2,
 *     F = sqrt(y) (k1 + k3 y) - F_stop(e),   I = F / K_F, clipped to [0, I_sat].
 * In Y = k1 + k3 e^2 (the secant stiffness F_stop(e) / e) the energy balance is linear,
 * Y_f^2 = Y_e^2 + 4 k3 m v^2 / 2, and F = e_f Y_f - e Y_e; the firmware evaluates it so,
 * in integers exact up to two square roots and the final roundings (endstop_stop_need_ma).
 * The caller (hsac, on the predicted travel and velocity) applies it only on the stop and
 * moving into it. Cost: constant, no
 * loops, eight 32-bit divisions (fx_isqrt_u32's two per root, three correction terms, the
 * current) and a few 32 x 32 -> 64-bit products; no 64-bit division.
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
/* The stops' elastomer, F_stop(e) = k1 e + k3 e^3 with e the penetration beyond the gap
 * (plant/params/table-3.2.toml [bump_stop]: k_linear 2e5 N/m, k_cubic 2e9 N/m^3). A
 * build-time fact of the cab, like the gap: endstop_stop_need_ma's formats and bounds are
 * derived for these two values (checked below). */
#define ENDSTOP_STOP_K1_N_PER_MM  200
#define ENDSTOP_STOP_K3_N_PER_MM3 2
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
#define ENDSTOP_STOP_E_MAX_UM           50000  /* stop penetration clipped to 50 mm     */

/* zone_um: start of Zone 2, um, compared with |d| (zone_um <= 0: always Zone 2).
 * i_sat_ma: I_sat of Eq. 8.2, mA; the output never exceeds min(i_sat_ma, CS_I_MAX_MA).
 * lookahead_ms (0..ENDSTOP_LOOKAHEAD_MS_MAX, larger is clipped), rattle_mass_kg
 * (0..ENDSTOP_RATTLE_MASS_KG_MAX; 0 switches the rattle term and the stop's need off: 0 mA
 * on the stop), rattle_k_n_per_mm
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
 * @brief  The configuration's apparent mass clipped: min(rattle_mass_kg,
 *         ENDSTOP_RATTLE_MASS_KG_MAX), the m of the rattle term and of the stop's need.
 * @param[in] cfg  configuration, not NULL (not checked).
 * @return kg, 0..ENDSTOP_RATTLE_MASS_KG_MAX.
 */
static inline uint32_t endstop_mass_kg(const endstop_cfg_t *cfg)
{
    return (cfg->rattle_mass_kg > (uint16_t)ENDSTOP_RATTLE_MASS_KG_MAX)
           ? ENDSTOP_RATTLE_MASS_KG_MAX : (uint32_t)cfg->rattle_mass_kg;
}

/**
 * @brief  A stroke's speed clipped: min(|v|, ENDSTOP_RATTLE_V_MAX_UMPS), the v of the
 *         rattle term and of the stop's need (their products' bounds assume it).
 * @param[in] vrel_umps  um/s, any int32 (INT32_MIN included).
 * @return um/s, 0..ENDSTOP_RATTLE_V_MAX_UMPS, widened for the caller's square.
 */
static inline uint64_t endstop_speed_umps(int32_t vrel_umps)
{
    const uint32_t v_umps = fx_abs_u32(vrel_umps);
    return (v_umps > (uint32_t)ENDSTOP_RATTLE_V_MAX_UMPS)
           ? (uint64_t)ENDSTOP_RATTLE_V_MAX_UMPS : (uint64_t)v_umps;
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
            const uint32_t m_kg = endstop_mass_kg(cfg);
            const uint32_t k = (cfg->rattle_k_n_per_mm > (uint16_t)ENDSTOP_RATTLE_K_N_PER_MM_MAX)
                               ? ENDSTOP_RATTLE_K_N_PER_MM_MAX : (uint32_t)cfg->rattle_k_n_per_mm;
            const uint64_t v = endstop_speed_umps(vrel_umps);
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

/* The stop's need (endstop_stop_need_ma) works in Z = Y / k3 = k1 / k3 + e^2, um^2, so that
 * every input enters exactly: Z_e = ENDSTOP_STOP_Z1_UM2 + e_um^2, Z_f^2 = Z_e^2 + P with
 * P = 4 KE / k3 = ENDSTOP_STOP_P_UM4 * m_kg * v_umps^2 um^4, e_f^2 = Z_f - k1 / k3 um^2, and
 * F = k3 (e_f Z_f - e Z_e), k3 = 2 N/mm^3 = 2e-9 N/um^3. */
#define ENDSTOP_STOP_Z1_UM2   100000000U   /* k1 / k3 = 100 mm^2, in um^2 */
#define ENDSTOP_STOP_P_UM4    1000U        /* 4 KE / k3 per kg (um/s)^2: 2000 / k3, um^4 */
/* F_q4 (1/16 N) = k3 * 16 * N / (2^16 * 10^9) = N / (2^20 * 5^9) for N = e_f Z_f - e Z_e
 * in 2^-16 um^3: N >> 30 times round(2^52 / 5^9) = 2^10 / 5^9 in Q42. */
#define ENDSTOP_STOP_N_Q52    2305843009U  /* floor(2^52 / 5^9), also the nearest */
#define ENDSTOP_STOP_N_ODD    1953125U     /* 5^9 */
/* N clipped to 5^9 * 2^41, F = 2^17 N = 131072 N: at or above it I >= 2000 * 65535 / K_F
 * mA >= CS_I_MAX_MA for every K_F (saturated anyway); F_q4 <= 2^21, F_q4 * 1000 < 2^31. */
#define ENDSTOP_STOP_N_CAP    ((uint64_t)ENDSTOP_STOP_N_ODD << 41U)
#if (ENDSTOP_STOP_K1_N_PER_MM != 200) || (ENDSTOP_STOP_K3_N_PER_MM3 != 2)
#error "endstop_stop_need_ma's formats and bounds are derived for k1 = 200 N/mm, k3 = 2 N/mm^3"
#endif
#if ((ENDSTOP_STOP_Z1_UM2 * ENDSTOP_STOP_K3_N_PER_MM3) != (ENDSTOP_STOP_K1_N_PER_MM * 1000000)) || \
    ((ENDSTOP_STOP_P_UM4 * ENDSTOP_STOP_K3_N_PER_MM3) != 2000)
#error "ENDSTOP_STOP_Z1_UM2 and ENDSTOP_STOP_P_UM4 must be k1 / k3 (um^2) and 2000 / k3 (um^4)"
#endif
#if ((ENDSTOP_STOP_N_Q52 * ENDSTOP_STOP_N_ODD) > 4503599627370496) || \
    (((ENDSTOP_STOP_N_Q52 + 1U) * ENDSTOP_STOP_N_ODD) <= 4503599627370496)
#error "ENDSTOP_STOP_N_Q52 must be floor(2^52 / 5^9)"
#endif

/**
 * @brief  The stop need's outer square root: sqrt(x) for x in [10^16, 1.1e19] (Z_f^2),
 *         from fx_isqrt_u32 of the top word and two correction terms. With s = isqrt(x >>
 *         32) (>= 1525 there) and S = s * 2^16: sqrt(x) = S + g, g in [0, 2^16), and r =
 *         x - S^2 = 2 S g + g^2 in [0, (2s + 1) 2^32). g = r / (2S) - g^2 / (2S): c =
 *         floor(floor(r / 2^17) / s) is r / (2S) less at most 1 + 1/s, and r / (2S) - g
 *         <= 2^32 / (2S) = 2^15 / s <= 21.5; the second term c2 = floor(floor(c^2 / 2^17) /
 *         s) is c^2 / (2S) less at most 1 + 1/s, and |c^2 - g^2| / (2S) <= 21.5 (2^17 + 21)
 *         / (2^17 s) <= 0.015. Two 32-bit divisions besides fx_isqrt_u32's; no loop.
 * @param[in] x  10^16 .. 1.1e19 for the bound (r >> 17 < 2^32 and c^2 < 2^64 for every
 *               uint64 x; the sum wraps only for x > 1.8e19; s == 0 divides by 1).
 * @return S + c - c2, within 1.02 of sqrt(x) (|error| < 1 + 1/s + 0.015), 10^8 .. 3.32e9.
 */
static inline uint32_t endstop_stop_sqrt_u64(uint64_t x)
{
    const uint32_t s = fx_isqrt_u32((uint32_t)(x >> 32U));
    const uint64_t s_hi = (uint64_t)s << 16U;
    /* s^2 <= x >> 32, so S^2 <= x; x < (s + 1)^2 2^32, so r < (2s + 1) 2^32 < 2^49. */
    const uint64_t rem = x - (s_hi * s_hi);
    const uint32_t den = (s == 0U) ? 1U : s;
    /* r >> 17 < (2s + 1) 2^15 <= 131071 * 2^15 < 2^32; c <= 2^16 + 2^15 / s. */
    const uint32_t c = (uint32_t)(rem >> 17U) / den;
    /* c^2 <= (2^16 + 2^15)^2 < 2^34, >> 17: < 2^17; c2 <= c^2 / (2^17 s) <= c (c <= 2^17 s),
     * and c2 <= 21 for s >= 1525: the difference below neither wraps nor goes below S. */
    const uint32_t c2 = (uint32_t)(((uint64_t)c * (uint64_t)c) >> 17U) / den;
    /* S + c <= 51000 * 2^16 + 2^16 < 2^32 for x <= 1.1e19. */
    return ((s << 16U) + c) - c2;
}

/**
 * @brief  The stop need's inner square root, sqrt(q) in Q16 (2^-16 of q's root unit): s =
 *         isqrt(q), r = q - s^2 in [0, 2s], sqrt(q) = s + r / (s + sqrt(q)); s + r / (2s)
 *         is above it by (sqrt(q) - s)^2 / (2s) <= (sqrt(s^2 + 2s) - s)^2 / (2s), below
 *         both 1 / (2s) and 0.27 (its value at s = 1), and the floor of r * 2^15 / s takes
 *         off less than 2^-16. One 32-bit division.
 * @param[in] q  below 65535^2 = 4.29e9 (s <= 65534: the Q16 sum stays below 2^32);
 *               r * 2^15 <= 2s * 2^15 < 2^32 for every q.
 * @return sqrt(q) * 2^16, in [sqrt(q) - 2^-16, sqrt(q) + min(0.27, 1 / (2s))] times 2^16
 *         (0 at q == 0).
 */
static inline uint32_t endstop_stop_sqrt_q16(uint32_t q)
{
    const uint32_t s = fx_isqrt_u32(q);
    const uint32_t rem = q - (s * s);              /* s^2 <= q: 0 .. 2s < 2^17 */
    const uint32_t den = (s == 0U) ? 1U : s;       /* q == 0: rem == 0 */
    return (s << 16U) + ((rem << 15U) / den);      /* r 2^15 / s <= 2^16 */
}

/**
 * @brief  The stop's need: the damper current that keeps the strike on the bump stop no
 *         worse than the elastomer alone would make it, I = (F_free - F_stop(e)) / K_F
 *         (file comment). It does not check the direction or the gap itself: the caller
 *         applies it only on the stop and moving into it (endstop_on_stop); below the gap
 *         e = 0, the strike from the gap's edge.
 * @param[in] cfg          configuration; NULL or rattle_mass_kg == 0 gives 0 (m is the
 *                         rattle term's apparent mass, clipped to
 *                         ENDSTOP_RATTLE_MASS_KG_MAX).
 * @param[in] dpred_um     displacement, um, any int32 (hsac: the predicted travel d_pred);
 *                         e = |d| - ENDSTOP_STOP_UM clipped to [0, ENDSTOP_STOP_E_MAX_UM]
 *                         (|INT32_MIN| taken as 2^31).
 * @param[in] vpred_umps   stroke velocity, um/s, any int32 (hsac: a predicted one); 0 gives
 *                         0; |v| clipped to ENDSTOP_RATTLE_V_MAX_UMPS; the sign is not used.
 * @param[in] k_f_n_per_a  damper force per ampere, N/A; 0 gives I_sat.
 * @return mA, 0..min(i_sat_ma, CS_I_MAX_MA). Arithmetic (um, um^2, um^4; no float, no
 *         64-bit division): Z_e = 10^8 + e^2 (< 2^32) and Z_f^2 = Z_e^2 + 1000 m v^2 (<
 *         1.07e19 < 2^64) exact; Z_f by endstop_stop_sqrt_u64 (within 1.02 um^2), not below
 *         Z_e; e_f = sqrt(Z_f - 10^8) in Q16 um by endstop_stop_sqrt_q16; N = e_f Z_f - e Z_e
 *         2^16 exact in 64 bits (< 1.21e19, >= 0 since e_f >= e, Z_f >= Z_e), clipped to
 *         131072 N, converted to F in 1/16 N (N >> 30 times round(2^52 / 5^9), >> 42,
 *         rounded half up); I = F * 1000 / K_F rounded half up. Error vs the real-valued
 *         formula on the clipped inputs: Z_f's 1.02 um^2 moves F by at most 0.21 N (the most
 *         at e_f -> 0, where F ~ 200 N/mm * sqrt(1.02) um; 2e-4 N at e_f = 50 mm), e_f's
 *         root by at most 0.06 N (Y_f min(0.27, 1 / (2s)) um, s the floor of e_f in um), the
 *         conversion by 0.032 N: within 0.5 N of force plus the final 0.5 mA, i.e.
 *         |I - I_exact| <= 500 / K_F + 0.5 mA (0.92 mA at K_F = 1200 N/A).
 */
static inline uint16_t endstop_stop_need_ma(const endstop_cfg_t *cfg, int32_t dpred_um,
                                            int32_t vpred_umps, uint16_t k_f_n_per_a)
{
    uint16_t r = 0U;
    if ((cfg != NULL) && (cfg->rattle_mass_kg != 0U) && (vpred_umps != 0)) {
        const uint16_t i_sat = endstop_i_sat(cfg);
        if (k_f_n_per_a == 0U) {
            r = i_sat;
        } else {
            const uint32_t a_um = fx_abs_u32(dpred_um);
            const uint32_t pen_um = (a_um > (uint32_t)ENDSTOP_STOP_UM)
                                    ? (a_um - (uint32_t)ENDSTOP_STOP_UM) : 0U;
            const uint32_t e_um = (pen_um > (uint32_t)ENDSTOP_STOP_E_MAX_UM)
                                  ? (uint32_t)ENDSTOP_STOP_E_MAX_UM : pen_um;
            const uint32_t m_kg = endstop_mass_kg(cfg);
            const uint64_t v = endstop_speed_umps(vpred_umps);
            /* Z_e = k1 / k3 + e^2, um^2: e^2 <= 2.5e9, Z_e <= 2.6e9 < 2^32. */
            const uint32_t z_e = ENDSTOP_STOP_Z1_UM2 + (e_um * e_um);
            /* 4 KE / k3 = 1000 m v^2, um^4: v^2 <= 1.96e12, m v^2 <= 3.92e15, P <= 3.92e18. */
            const uint64_t p = ((uint64_t)ENDSTOP_STOP_P_UM4 * (uint64_t)m_kg) * (v * v);
            /* Z_f^2 = Z_e^2 + P <= 6.76e18 + 3.92e18 = 1.068e19 < 2^64; >= 10^16. */
            const uint64_t z_f2 = ((uint64_t)z_e * (uint64_t)z_e) + p;
            const uint32_t z_f_root = endstop_stop_sqrt_u64(z_f2);     /* <= 3.27e9 */
            const uint32_t z_f = (z_f_root < z_e) ? z_e : z_f_root;   /* Z_f >= Z_e */
            /* e_f^2 = Z_f - k1 / k3 in [e^2, 3.17e9], um^2; e_f in Q16 um <= 3.69e9. */
            const uint32_t e_f_q16 = endstop_stop_sqrt_q16(z_f - ENDSTOP_STOP_Z1_UM2);
            /* e_f Z_f <= 3.69e9 * 3.27e9 = 1.21e19 < 2^64; e Z_e 2^16 <= 8.6e18 and no
             * larger (e_f >= e 2^16 in Q16, Z_f >= Z_e): the difference is >= 0. */
            const uint64_t n_raw = ((uint64_t)e_f_q16 * (uint64_t)z_f)
                                   - (((uint64_t)e_um * (uint64_t)z_e) << 16U);
            const uint64_t n = (n_raw > ENDSTOP_STOP_N_CAP) ? ENDSTOP_STOP_N_CAP : n_raw;
            /* n >> 30 <= 2^11 5^9 = 4e9 < 2^32; times 2305843009 < 9.23e18, + 2^41 < 2^64. */
            const uint32_t n_hi = (uint32_t)(n >> 30U);
            const uint32_t f_q4 = (uint32_t)((((uint64_t)n_hi * (uint64_t)ENDSTOP_STOP_N_Q52)
                                              + ((uint64_t)1U << 41U)) >> 42U);
            /* f_q4 <= 2^21: * 1000 <= 2.1e9, + 8 K_F < 2^32; 16 K_F <= 1048560. */
            const uint32_t i_ma = fx_div_round_u32(f_q4 * 1000U, 16U * (uint32_t)k_f_n_per_a);
            r = (i_ma > (uint32_t)i_sat) ? i_sat : (uint16_t)i_ma;
        }
    }
    return r;
}

#endif /* ENDSTOP_H */
