/* SPDX-License-Identifier: Apache-2.0 */
/* config.h — the run-time configuration of the controller and its validation.
 *
 * A request is checked as a whole; if any field is out of range the request is refused
 * with the reason of the first bad field (in the order of the struct) and the running
 * set is left unchanged. Nothing is clamped silently.
 */
#ifndef CONFIG_H
#define CONFIG_H

#include <stdint.h>
#include "cs_types.h"

/* Accepted ranges (assumed; Marcu 2009 §7.4 uses b_sky 50 000, 90 000, V_o 10/100/1000). */
#define CFG_BSKY_MIN_NSPM     1000U      /* N*s/m */
#define CFG_BSKY_MAX_NSPM     1000000U   /* N*s/m */
#define CFG_VO_MIN_MMPS       1U         /* mm/s  */
#define CFG_VO_MAX_MMPS       10000U     /* mm/s  */
#define CFG_KF_MIN_N_PER_A    100U       /* N/A   */
#define CFG_KF_MAX_N_PER_A    20000U     /* N/A   */

/* Defaults (docs/design.md §5.6). */
#define CFG_DEFAULT_MODE          CS_MODE_HSAC
#define CFG_DEFAULT_BSKY_NSPM     50000U
#define CFG_DEFAULT_VO_MMPS       100U
#define CFG_DEFAULT_ON_MA         1000U
#define CFG_DEFAULT_FALLBACK_MA   1000U
#define CFG_DEFAULT_KF_N_PER_A    1200U

typedef struct {
    cs_mode_t mode;            /* controller mode, both sides                        */
    uint32_t bsky_nspm;        /* nominal skyhook gain, N*s/m                        */
    uint16_t vo_mmps;          /* no-jerk shaping velocity V_o, mm/s                 */
    uint16_t on_current_ma;    /* current of mode "on", mA, 0..CS_I_MAX_MA           */
    uint16_t fallback_ma;      /* fail-safe current, mA, 0..CS_I_MAX_MA              */
    uint16_t k_f_n_per_a;      /* damper force per ampere K_F, N/A                   */
} cs_config_t;

/**
 * @brief  Fill cfg with the defaults above (CFG_DEFAULT_*).
 * @param[out] cfg  configuration to fill; NULL: nothing happens.
 */
void config_defaults(cs_config_t *cfg);

/**
 * @brief  Check every field of a configuration against the accepted ranges above (no
 *         arithmetic, nothing clamped).
 * @param[in] cfg  configuration to check.
 * @return CS_OK if every field is in range, else the reason of the first field that is not,
 *         in struct order: CS_E_NULL (cfg NULL), CS_E_MODE (mode >= CS_NUM_MODES), CS_E_BSKY
 *         (bsky_nspm outside [CFG_BSKY_MIN_NSPM, CFG_BSKY_MAX_NSPM]), CS_E_VO (vo_mmps
 *         outside [CFG_VO_MIN_MMPS, CFG_VO_MAX_MMPS]), CS_E_CURRENT (on_current_ma or
 *         fallback_ma above CS_I_MAX_MA), CS_E_KF (k_f_n_per_a outside [CFG_KF_MIN_N_PER_A,
 *         CFG_KF_MAX_N_PER_A]).
 */
cs_status_t config_validate(const cs_config_t *cfg);

/**
 * @brief  Validate request; on CS_OK copy it into running, else leave running unchanged.
 * @param[in,out] running  the configuration in use.
 * @param[in]     request  the configuration asked for.
 * @return CS_E_NULL if running is NULL; else config_validate(request) (CS_E_NULL for a NULL
 *         request), running changed only on CS_OK.
 */
cs_status_t config_apply(cs_config_t *running, const cs_config_t *request);

#endif /* CONFIG_H */
