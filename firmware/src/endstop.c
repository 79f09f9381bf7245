/* SPDX-License-Identifier: Apache-2.0 */
/* endstop.c — endstop controller, Marcu (2009) Eq. 8.2 (see endstop.h for formats): the
 * defaults; the per-step functions are inline in endstop.h. */
#include "endstop.h"

#include <stddef.h>

void endstop_init(endstop_cfg_t *cfg)
{
    if (cfg != NULL) {
        cfg->zone_um = ENDSTOP_ZONE_UM_DEFAULT;
        cfg->i_sat_ma = (uint16_t)ENDSTOP_I_SAT_MA_DEFAULT;
        cfg->lookahead_ms = (uint16_t)ENDSTOP_LOOKAHEAD_MS_DEFAULT;
        cfg->rattle_mass_kg = (uint16_t)ENDSTOP_RATTLE_MASS_KG_DEFAULT;
        cfg->rattle_k_n_per_mm = (uint16_t)ENDSTOP_RATTLE_K_N_PER_MM_DEFAULT;
        cfg->rattle_limit_um = ENDSTOP_RATTLE_LIMIT_UM_DEFAULT;
        cfg->rattle_min_um = ENDSTOP_RATTLE_MIN_UM_DEFAULT;
    }
}
