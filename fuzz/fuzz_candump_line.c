/* SPDX-License-Identifier: Apache-2.0 */
/* fuzz_candump_line.c — cs_candump_parse() on any bytes (hil/candump).
 *
 * The input, up to its first NUL, is copied into a heap buffer of exactly its length
 * plus the NUL, so AddressSanitizer catches any read past the line.
 * Contract (abort on violation):
 *  - parse never reads out of bounds and, on failure, leaves rec untouched and returns
 *    a non-empty message;
 *  - an accepted line has a known kind; its timestamp fits 64-bit microseconds;
 *  - a classic or raw-DLC line formats back (cs_candump_format) without error, and that
 *    line parses to the same record (timestamp, interface, direction, kind, raw DLC, id,
 *    flags, len, data); formatting that record again gives the same text (the writer is
 *    canonical);
 *  - an FD or XL line (kept without its data) has a length in range and is refused by the
 *    formatter.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "cs_candump.h"
#include "fuzz_common.h"

static void same_rec(const cs_candump_rec_t *a, const cs_candump_rec_t *b)
{
    check(a->sec == b->sec && a->usec == b->usec && a->dir == b->dir);
    check(a->kind == b->kind && a->raw_dlc == b->raw_dlc && a->data_len == b->data_len);
    check(strcmp(a->ifname, b->ifname) == 0);
    check(a->frame.id == b->frame.id && a->frame.flags == b->frame.flags);
    check(a->frame.len == b->frame.len && a->frame.len <= CS_CAN_MAX_LEN);
    if ((a->frame.flags & CS_CAN_FLAG_RTR) == 0U) {
        check(memcmp(a->frame.data, b->frame.data, a->frame.len) == 0);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *line;
    cs_candump_rec_t rec, rec2, untouched;
    char buf[CS_CANDUMP_LINE_MAX + 64U], buf2[CS_CANDUMP_LINE_MAX + 64U];
    const char *err;
    size_t len = 0U, len2 = 0U;
    line = fuzz_line_dup(data, size);
    memset(&rec, 0x5A, sizeof(rec));
    memcpy(&untouched, &rec, sizeof(rec));
    err = cs_candump_parse(line, &rec);
    if (err != NULL) {
        check(err[0] != '\0');
        check(memcmp(&rec, &untouched, sizeof(rec)) == 0);
        free(line);
        return 0;
    }
    check(rec.usec <= 999999U);
    check(rec.sec <= CS_CANDUMP_SEC_MAX && cs_candump_time_us(&rec) >= 0);
    check(rec.frame.len <= CS_CAN_MAX_LEN);
    check(memchr(rec.ifname, '\0', sizeof(rec.ifname)) != NULL && rec.ifname[0] != '\0');
    check(rec.kind <= (uint8_t)CS_CANDUMP_XL);
    if ((rec.kind == (uint8_t)CS_CANDUMP_FD) || (rec.kind == (uint8_t)CS_CANDUMP_XL)) {
        check(rec.data_len <= (rec.kind == (uint8_t)CS_CANDUMP_FD ? CS_CANDUMP_FD_MAX_LEN
                                                                    : CS_CANDUMP_XL_MAX_LEN));
        check(cs_candump_format(buf, sizeof(buf), &rec, NULL) == CS_CANDUMP_E_RECORD);
        free(line);
        return 0;
    }
    check(rec.kind == (uint8_t)CS_CANDUMP_CC ? rec.raw_dlc == 0U
                                             : (rec.raw_dlc >= 9U && rec.frame.len == 8U));
    check(cs_candump_format(buf, sizeof(buf), &rec, &len) == CS_CANDUMP_OK);
    check(len > 0U && len < sizeof(buf) && buf[len - 1U] == '\n');
    check(strlen(buf) == len);
    memset(&rec2, 0, sizeof(rec2));
    err = cs_candump_parse(buf, &rec2);
    check(err == NULL);
    same_rec(&rec, &rec2);
    check(cs_candump_format(buf2, sizeof(buf2), &rec2, &len2) == CS_CANDUMP_OK);
    check(len2 == len && memcmp(buf, buf2, len) == 0);
    free(line);
    return 0;
}
