/* SPDX-License-Identifier: Apache-2.0 */
/* failsafe.c — per-side fail-safe supervisor (see failsafe.h). */
#include <stddef.h>
#include "failsafe.h"

void failsafe_init(failsafe_t *fs)
{
    if (fs != NULL) {
        fs->active = 0U;
        fs->good_steps = 0U;
        fs->diag = 0U;
    }
}
