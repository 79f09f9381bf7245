/* SPDX-License-Identifier: Apache-2.0 */
/* cs_types.h — types shared by every firmware module: status codes, sides, modes. */
#ifndef CS_TYPES_H
#define CS_TYPES_H

#include <stdint.h>

#include "cs_modes.h"

/* Result of a call that can fail. Never a silent clamp of a configuration value:
 * a refused request returns the reason and changes nothing. */
typedef enum {
    CS_OK = 0,
    CS_E_NULL = 1,        /* a required pointer was NULL                    */
    CS_E_MODE = 2,        /* unknown controller mode                        */
    CS_E_BSKY = 3,        /* b_sky outside [CFG_BSKY_MIN, CFG_BSKY_MAX]     */
    CS_E_VO = 4,          /* V_o outside [CFG_VO_MIN, CFG_VO_MAX]           */
    CS_E_CURRENT = 5,     /* a constant/fallback current above the driver   */
    CS_E_KF = 6,          /* force-to-current gain outside its range        */
    CS_E_SIDE = 7         /* side index not CS_SIDE_L or CS_SIDE_R          */
} cs_status_t;

/* The two rear corners, each with its own damper and controller. */
#define CS_SIDE_L      0U
#define CS_SIDE_R      1U
#define CS_NUM_SIDES   2U

/* Current driver limit (Marcu 2009 §8.3: "the limitation of the current generator"). */
#define CS_I_MAX_MA    2000U

/* Controller modes (docs/design.md §5.2): one CS_MODE_<NAME> per entry of cs_modes.h, the
 * list generated from the DBC's MODE table. The values are the wire values of ECU_CONFIG,
 * 0 .. CS_NUM_MODES - 1 without a gap (tables indexed by mode rely on it). */
#define CS_MODE_ENUMERATOR(value, enumerator, suffix, name) enumerator = (value),
typedef enum {
    CS_MODE_LIST(CS_MODE_ENUMERATOR)
} cs_mode_t;

#define CS_MODE_ONE(value, enumerator, suffix, name) + 1U
#define CS_NUM_MODES   (0U CS_MODE_LIST(CS_MODE_ONE))

#endif /* CS_TYPES_H */
