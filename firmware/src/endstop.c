/* endstop.c — endstop controller, seed Eq. 8.2 (see endstop.h for formats). */
#include "endstop.h"

#include <stddef.h>
#include <stdbool.h>

#include "cs_types.h"
#include "fx.h"

/* Seed Eq. 8.2: I = I_sat * (ENDSTOP_EQ82_A * d^2 - ENDSTOP_EQ82_B), d in metres.
 * With d in um: I = I_sat * (ENDSTOP_EQ82_A * d_um^2 - ENDSTOP_EQ82_B * 10^12) / 10^12. */
#define ENDSTOP_EQ82_A        8750    /* 1/m^2, seed Eq. 8.2 */
#define ENDSTOP_EQ82_B        2       /* dimensionless, seed Eq. 8.2 */
#define ENDSTOP_UM2_PER_M2    ((int64_t)1000000 * (int64_t)1000000) /* (10^6 um/m)^2 */
/* From this |d| on the polynomial is above 1 (it crosses 1 at 18516.4 um): saturated.
 * Below it, ENDSTOP_EQ82_A * d_um^2 < 3.5e12 and the products stay below 2^57. */
#define ENDSTOP_D_SAT_UM      20000U

/* d * vrel > 0, strictly, without the product. */
static bool endstop_toward_stop(int32_t d_um, int32_t vrel_umps)
{
    return ((d_um > 0) && (vrel_umps > 0)) || ((d_um < 0) && (vrel_umps < 0));
}

void endstop_init(endstop_cfg_t *cfg)
{
    if (cfg != NULL) {
        cfg->zone_um = ENDSTOP_ZONE_UM_DEFAULT;
        cfg->i_sat_ma = (uint16_t)ENDSTOP_I_SAT_MA_DEFAULT;
    }
}

uint16_t endstop_current_ma(const endstop_cfg_t *cfg, int32_t d_um, int32_t vrel_umps)
{
    uint16_t r = 0U;
    if (cfg != NULL) {
        uint32_t a_um = fx_abs_u32(d_um);
        uint16_t i_sat = cfg->i_sat_ma;
        if (i_sat > (uint16_t)CS_I_MAX_MA) {
            i_sat = (uint16_t)CS_I_MAX_MA;
        }
        if (((int64_t)a_um >= (int64_t)cfg->zone_um) && endstop_toward_stop(d_um, vrel_umps)) {
            if (a_um >= ENDSTOP_D_SAT_UM) {
                r = i_sat;
            } else {
                /* poly * 10^12 = 8750 * d_um^2 - 2 * 10^12, in (-2e12, 1.5e12). */
                int64_t poly = ((int64_t)ENDSTOP_EQ82_A * (int64_t)a_um * (int64_t)a_um)
                               - ((int64_t)ENDSTOP_EQ82_B * (int64_t)ENDSTOP_UM2_PER_M2);
                poly = fx_clamp_s64(poly, 0, (int64_t)ENDSTOP_UM2_PER_M2);
                /* i_sat * poly <= 2000 * 10^12 < 2^61; result in 0..i_sat. */
                r = (uint16_t)fx_div_round_s64((int64_t)i_sat * poly,
                                               (int64_t)ENDSTOP_UM2_PER_M2);
            }
        }
    }
    return r;
}
