/* cs_candump.h — candump log format (can-utils `candump -l`), writer and reader.
 *
 * One frame per line:   (1700000000.123456) vcan0 123#DEADBEEF
 *   timestamp  "(" seconds "." exactly 6 digits of microseconds ")"
 *   interface  1..15 characters, no white space
 *   frame      3 hex digits: 11-bit ID;  8 hex digits: 29-bit ID, or, with bit 0x20000000
 *              set, an error frame (can-utils prints CAN_ERR_FLAG | error class);
 *              "#" then 0..8 data bytes as pairs of hex digits (upper or lower case; the
 *              writer uses upper case like candump), or "R" / "R<len>" for a remote frame;
 *              "##" (CAN FD) is reported as not supported.
 *   direction  optional " R" (received) or " T" (transmitted) at the end, as can-utils'
 *              asc2log (and candump -x) write it.
 * The writer puts out one complete line per call and flushes it, so a run stopped at any
 * point leaves a log that is complete and parseable up to the last frame written.
 * C99, no dynamic memory; the reader needs no state beyond its caller-owned struct.
 */
#ifndef CS_CANDUMP_H
#define CS_CANDUMP_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "cs_frames.h"

#ifdef __cplusplus
extern "C" {
#endif

#define CS_CANDUMP_IFNAME_MAX 16U    /* with the terminating NUL (IFNAMSIZ)            */
#define CS_CANDUMP_LINE_MAX   128U   /* longest accepted line, newline included        */
#define CS_CANDUMP_ERR_FLAG   0x20000000UL

typedef struct {
    uint64_t sec;                          /* timestamp, seconds                       */
    uint32_t usec;                         /* timestamp, microseconds 0..999999        */
    char ifname[CS_CANDUMP_IFNAME_MAX];    /* NUL-terminated                           */
    char dir;                              /* 'R', 'T', or 0 when the line has none    */
    cs_can_frame_t frame;                  /* flags: CS_CAN_FLAG_EFF / _RTR / _ERR;
                                            * an error frame's id is its class bits,
                                            * without CS_CANDUMP_ERR_FLAG              */
} cs_candump_rec_t;

/* Format rec as one line with its '\n' into buf (NUL-terminated); " R" / " T" appended
 * when rec->dir is 'R' / 'T'. Returns the length without the NUL, or -1 if rec is invalid
 * (usec > 999999, interface empty, too long or with white space, ID too big for its
 * format, len > 8, dir not 0/'R'/'T') or buf too small. */
int cs_candump_format(char *buf, size_t size, const cs_candump_rec_t *rec);

/* Write one line and fflush it. 0 on success, -1 (nothing written) on an invalid rec,
 * -2 on an I/O error. */
int cs_candump_write(FILE *fp, const cs_candump_rec_t *rec);

/* Parse one line (with or without its '\n'). NULL on success (rec filled), else a
 * static description of what is wrong: "bad timestamp", "missing interface",
 * "bad interface name", "bad id", "odd number of hex digits", "more than 8 data bytes",
 * "bad remote frame length", "CAN FD frame not supported", "trailing junk".
 * rec is untouched on failure. NULL line or rec: "no line". */
const char *cs_candump_parse(const char *line, cs_candump_rec_t *rec);

typedef struct {
    FILE *fp;
    const char *name;            /* file name for messages                            */
    unsigned long line;          /* number of the last line read                      */
    char buf[CS_CANDUMP_LINE_MAX + 1U];
} cs_candump_reader_t;

/* name is kept (not copied) for messages; NULL name prints "-". */
void cs_candump_reader_init(cs_candump_reader_t *r, FILE *fp, const char *name);

/* Read the next frame, skipping empty lines. Returns 1 with rec filled, 0 at end of
 * file, -1 for a malformed line (err gets "FILE:LINE: what"; the next call goes on with
 * the following line), -2 on a read error or NULL argument. err may be NULL. */
int cs_candump_read(cs_candump_reader_t *r, cs_candump_rec_t *rec, char *err,
                    size_t err_size);

#ifdef __cplusplus
}
#endif

#endif /* CS_CANDUMP_H */
