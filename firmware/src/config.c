/* SPDX-License-Identifier: Apache-2.0 */
/* config.c — run-time configuration and its validation (see config.h). */
#include <stddef.h>
#include "config.h"

void config_defaults(cs_config_t *cfg)
{
    if (cfg != NULL) {
        cfg->mode = CFG_DEFAULT_MODE;
        cfg->bsky_nspm = CFG_DEFAULT_BSKY_NSPM;
        cfg->vo_mmps = CFG_DEFAULT_VO_MMPS;
        cfg->on_current_ma = CFG_DEFAULT_ON_MA;
        cfg->fallback_ma = CFG_DEFAULT_FALLBACK_MA;
        cfg->k_f_n_per_a = CFG_DEFAULT_KF_N_PER_A;
    }
}

/* MISRA Ref 8.7.1 [public API] */
cs_status_t config_validate(const cs_config_t *cfg)
{
    cs_status_t st = CS_OK;
    if (cfg == NULL) {
        st = CS_E_NULL;
    } else if ((uint32_t)cfg->mode >= CS_NUM_MODES) {
        st = CS_E_MODE;
    } else if ((cfg->bsky_nspm < CFG_BSKY_MIN_NSPM) || (cfg->bsky_nspm > CFG_BSKY_MAX_NSPM)) {
        st = CS_E_BSKY;
    } else if ((cfg->vo_mmps < CFG_VO_MIN_MMPS) || (cfg->vo_mmps > CFG_VO_MAX_MMPS)) {
        st = CS_E_VO;
    } else if ((cfg->on_current_ma > CS_I_MAX_MA) || (cfg->fallback_ma > CS_I_MAX_MA)) {
        st = CS_E_CURRENT;
    } else if ((cfg->k_f_n_per_a < CFG_KF_MIN_N_PER_A) || (cfg->k_f_n_per_a > CFG_KF_MAX_N_PER_A)) {
        st = CS_E_KF;
    } else {
        st = CS_OK;
    }
    return st;
}

cs_status_t config_apply(cs_config_t *running, const cs_config_t *request)
{
    cs_status_t st;
    if (running == NULL) {
        st = CS_E_NULL;
    } else {
        st = config_validate(request);
        if (st == CS_OK) {
            *running = *request;
        }
    }
    return st;
}
