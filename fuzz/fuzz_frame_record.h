/* fuzz_frame_record.h — the 12-byte frame record of the two frame targets
 * (fuzz/README.md, "Input layout"):
 *   [id lo][id hi: bits 0..4 id bits 8..12, bit 5 EFF, bit 6 RTR, bit 7 ERR][len][ctl][8 data]
 * ctl bit 0 seals the frame (CRC into byte 7) so the fuzzer gets past the CRC check; the
 * other ctl bits are each target's own. */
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

#endif /* CABSUSP_FUZZ_FRAME_RECORD_H */
