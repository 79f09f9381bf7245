/* hsac.c — one side's controller (see hsac.h). */
#include <stddef.h>
#include "hsac.h"
#include "skyhook.h"
#include "fx.h"

void hsac_init(hsac_side_t *side)
{
    if (side != NULL) {
        sched_init(&side->sched);
        endstop_init(&side->endstop);
    }
}

void hsac_reset(hsac_side_t *side)
{
    hsac_init(side);
}

void hsac_step(hsac_side_t *side, const cs_config_t *cfg, int32_t d_um,
               int32_t vrel_umps, int32_t vabs_umps, hsac_out_t *out)
{
    if ((side != NULL) && (cfg != NULL) && (out != NULL)) {
        sched_out_t sched;
        uint16_t i_ma = 0U;
        uint32_t bsky_nspm = cfg->bsky_nspm;
        bool endstop_active = false;

        sched_step(&side->sched, d_um, cfg->bsky_nspm, &sched);

        switch (cfg->mode) {
        case CS_MODE_OFF:
            i_ma = 0U;
            break;
        case CS_MODE_ON:
            i_ma = cfg->on_current_ma;
            break;
        case CS_MODE_SA:
            i_ma = skyhook_sa_current_ma(bsky_nspm, cfg->k_f_n_per_a, vabs_umps, vrel_umps);
            break;
        case CS_MODE_NJ:
            i_ma = skyhook_nj_current_ma(bsky_nspm, cfg->vo_mmps, cfg->k_f_n_per_a,
                                         vabs_umps, vrel_umps);
            break;
        case CS_MODE_HSAC:
        {
            uint16_t i_nj_ma;
            uint16_t i_es_ma;
            bsky_nspm = sched.bsky_nspm;
            i_nj_ma = skyhook_nj_current_ma(bsky_nspm, cfg->vo_mmps, cfg->k_f_n_per_a,
                                            vabs_umps, vrel_umps);
            i_es_ma = endstop_current_ma(&side->endstop, d_um, vrel_umps);
            endstop_active = (i_es_ma > i_nj_ma);
            i_ma = fx_max_u16(i_nj_ma, i_es_ma);
            break;
        }
        default:
            i_ma = 0U;
            break;
        }

        out->current_ma = (i_ma > (uint16_t)CS_I_MAX_MA) ? (uint16_t)CS_I_MAX_MA : i_ma;
        out->bsky_nspm = bsky_nspm;
        out->m_mean_q16 = sched.m_mean_q16;
        out->m_peak_q16 = sched.m_peak_q16;
        out->peak_count = sched.peak_count;
        out->endstop_active = endstop_active;
    }
}
