/* endstop.h — endstop controller (seed §8.3, Eq. 8.2), one instance per rear damper.
 *
 * Zone 1 (|d| < zone): off. Zone 2 (|d| >= zone) while moving toward the stop
 * (d * vrel > 0, strictly): I = I_sat * (8750 * d^2 - 2), d in metres, clipped to
 * [0, I_sat] and never above CS_I_MAX_MA. Moving away from the stop, or vrel == 0: off.
 * Eq. 8.2 is the seed's polynomial fit of the exponential Eq. 8.1; the polynomial is a
 * function of d alone (it does not move with zone_um): it is 0 up to |d| = 15.119 mm and
 * reaches I_sat at |d| = 18.516 mm.
 *
 * Cost: constant, no loops, one 64-bit division by a constant. No state; the
 * configuration is caller-owned and read only.
 */
#ifndef ENDSTOP_H
#define ENDSTOP_H

#include <stdint.h>

#define ENDSTOP_ZONE_UM_DEFAULT   15000    /* Zone 2 starts at |d| = 15 mm (seed §8.3) */
#define ENDSTOP_I_SAT_MA_DEFAULT  2000U    /* I_sat = 2 A, the current driver limit    */

/* zone_um: start of Zone 2, um, compared with |d| (zone_um <= 0: always Zone 2).
 * i_sat_ma: I_sat of Eq. 8.2, mA; the output never exceeds min(i_sat_ma, CS_I_MAX_MA). */
typedef struct {
    int32_t zone_um;
    uint16_t i_sat_ma;
} endstop_cfg_t;

/**
 * @brief  Set the seed's configuration: zone 15000 um, I_sat 2000 mA.
 * @param[out] cfg  configuration to fill; NULL is ignored.
 */
void endstop_init(endstop_cfg_t *cfg);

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
uint16_t endstop_current_ma(const endstop_cfg_t *cfg, int32_t d_um, int32_t vrel_umps);

#endif /* ENDSTOP_H */
