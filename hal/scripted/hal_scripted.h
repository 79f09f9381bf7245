/* SPDX-License-Identifier: Apache-2.0 */
/* hal_scripted.h — a HAL port driven by its caller: the caller sets the ADC counts and
 * which channels are fresh before each tick, the port records every driver write and
 * the last diagnostics. Used by the unit tests and by cabsusp-ctl; no hardware. */
#ifndef HAL_SCRIPTED_H
#define HAL_SCRIPTED_H

#include <stdint.h>
#include "hal.h"

typedef struct {
    uint16_t counts[HAL_ADC_CHANNELS];   /* what the next adc_read returns          */
    uint8_t fresh_mask;                  /* channels adc_read reports as new        */
    uint32_t tick_ms;                    /* what tick_ms returns                    */
    uint16_t current_ma[2];              /* last current written per side, mA       */
    uint32_t writes[2];                  /* driver writes per side                  */
    hal_diag_t diag;                     /* last diagnostics published              */
    uint32_t diag_count;                 /* diagnostics published                   */
} hal_scripted_t;

/**
 * @brief  Reset the recorder (counts at mid-scale, all channels fresh) and fill port with
 *         its functions, ctx = sp.
 * @param[out] sp    the recorder; NULL: nothing.
 * @param[out] port  the HAL port to fill; NULL: nothing.
 */
void hal_scripted_init(hal_scripted_t *sp, hal_port_t *port);

#endif /* HAL_SCRIPTED_H */
