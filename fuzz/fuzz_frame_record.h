/* SPDX-License-Identifier: Apache-2.0 */
/* fuzz_frame_record.h — the 12-byte frame record of the two frame targets
 * (fuzz/README.md, "Input layout"):
 *   [id lo][id hi: bits 0..4 id bits 8..12, bit 5 EFF, bit 6 RTR, bit 7 ERR][len][ctl][8 data]
 * ctl bit 0 seals the frame (CRC into byte 7) so the fuzzer gets past the CRC check;
 * ctl bits 4..7 give the frame's time (fuzz_record_time: 0 = no time, else a step from the
 * previous frame's, forward and back, short and beyond the 8-bit SEQ's window); the other
 * ctl bits are each target's own. */
#ifndef CABSUSP_FUZZ_FRAME_RECORD_H
#define CABSUSP_FUZZ_FRAME_RECORD_H

#include <stdint.h>
#include <string.h>

#include "cs_frames.h"

#define FUZZ_REC_BYTES 12U

/* The frame record r describes. */
static inline cs_can_frame_t fuzz_record_frame(const uint8_t *r)
{
    cs_can_frame_t f;
    f.id = (uint32_t)r[0] | ((uint32_t)(r[1] & 0x1FU) << 8);
    f.flags = (uint8_t)(r[1] >> 5);
    f.len = r[2];
    memcpy(f.data, r + 4, CS_CAN_MAX_LEN);
    if ((r[3] & 1U) != 0U) {
        cs_frame_seal(&f);
    }
    return f;
}

/* The time of record r: ctl bits 4..7 pick a step from *t (which it updates), 0 = the
 * frame has no time (CS_RX_NO_TIME, *t kept). Steps in us: the sample and control
 * periods, half and whole SEQ windows and more, backwards, and jumps to the far ends. */
static inline int64_t fuzz_record_time(const uint8_t *r, int64_t *t)
{
    static const int64_t step_us[16] = {0,      0,       500,      1000,     5000,
                                        64000,  127000,  128000,   256000,   1000000,
                                        3600000000LL,    -1000,    -1000000000LL,
                                        1000000000000LL, INT64_MAX / 2, INT64_MIN / 2};
    const unsigned code = (unsigned)(r[3] >> 4);
    if (code == 0U) {
        return CS_RX_NO_TIME;
    }
    if ((step_us[code] > 0 && *t > INT64_MAX - step_us[code]) ||
        (step_us[code] < 0 && *t < INT64_MIN + 1 - step_us[code])) {
        *t = 0;   /* stay clear of overflow (and of CS_RX_NO_TIME) */
    } else {
        *t += step_us[code];
    }
    return *t;
}

#endif /* CABSUSP_FUZZ_FRAME_RECORD_H */
