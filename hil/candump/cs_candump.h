/* SPDX-License-Identifier: Apache-2.0 */
/* cs_candump.h — candump log format (can-utils `candump -l`), writer and reader.
 *
 * One frame per line:   (1700000000.123456) vcan0 123#DEADBEEF
 *   timestamp  "(" seconds "." exactly 6 digits of microseconds ")"; seconds at most
 *              CS_CANDUMP_SEC_MAX, so every time fits a signed 64-bit count of
 *              microseconds (cs_candump_time_us)
 *   interface  1..15 characters, no white space
 *   frame      3 hex digits: 11-bit ID;  8 hex digits: 29-bit ID, or, with bit 0x20000000
 *              set, an error frame (can-utils prints CAN_ERR_FLAG | error class);
 *              "#" then 0..8 data bytes as pairs of hex digits (upper or lower case; the
 *              writer uses upper case like candump), or "R" / "R<len>" for a remote frame;
 *              after 8 data bytes (or R8) "_<dlc>" (9..F) gives a raw DLC (len8_dlc);
 *   other      kinds, recognised and returned for the caller to skip and count (kind):
 *              CAN FD "ID##<flags><0..64 bytes>", CAN XL "VVPPP#FF:SS:AAAAAAAA#<bytes>" (or
 *              the older "ID###..."); their data is checked, not kept.
 *   direction  optional " R" (received) or " T" (transmitted) at the end, as can-utils'
 *              asc2log (and candump -x) write it.
 * Anything else is refused with what is wrong; a line that is no candump -l line at all
 * (a Vector ASC file, candump's screen output, a byte-order mark, 3 or 9 fractional
 * digits) is named as such, with the format expected and how to convert ASC/BLF logs.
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
#define CS_CANDUMP_LINE_MAX   128U   /* longest line the writer makes, newline included */
#define CS_CANDUMP_READ_MAX   6400U  /* longest line read, newline included (a CAN XL
                                      * frame of 2048 bytes with dots fits)             */
#define CS_CANDUMP_ERR_FLAG   0x20000000UL
#define CS_CANDUMP_SEC_MAX    9223372036853ULL  /* (sec + 1) * 10^6 - 1 <= INT64_MAX      */
#define CS_CANDUMP_FD_MAX_LEN 64U
#define CS_CANDUMP_XL_MAX_LEN 2048U

/* What a line holds. Only CS_CANDUMP_CC frames are classic CAN frames a transport can
 * send; the others are for the caller to skip and count. */
typedef enum {
    CS_CANDUMP_CC = 0,          /* classic frame, complete in frame                     */
    CS_CANDUMP_CC_RAW_DLC = 1,  /* classic frame of 8 bytes with a raw DLC 9..15 (len8_dlc):
                                 * frame holds the 8 bytes, raw_dlc the DLC             */
    CS_CANDUMP_FD = 2,          /* CAN FD: frame.id / EFF flag only, data_len bytes     */
    CS_CANDUMP_XL = 3           /* CAN XL: frame.id is the 11-bit priority, data_len
                                 * bytes (as far as checked)                            */
} cs_candump_kind_t;

typedef struct {
    uint64_t sec;                          /* timestamp, seconds, <= CS_CANDUMP_SEC_MAX */
    uint32_t usec;                         /* timestamp, microseconds 0..999999        */
    char ifname[CS_CANDUMP_IFNAME_MAX];    /* NUL-terminated                           */
    char dir;                              /* 'R', 'T', or 0 when the line has none    */
    uint8_t kind;                          /* cs_candump_kind_t                        */
    uint8_t raw_dlc;                       /* CS_CANDUMP_CC_RAW_DLC: 9..15, else 0      */
    uint16_t data_len;                     /* FD/XL: their data length; else frame.len */
    cs_can_frame_t frame;                  /* flags: CS_CAN_FLAG_EFF / _RTR / _ERR;
                                            * an error frame's id is its class bits,
                                            * without CS_CANDUMP_ERR_FLAG              */
} cs_candump_rec_t;

/* Result of the writer and the reader, the shape of the codec's cs_fr_status_t and
 * cs_rx_verdict_t: 0 is success, the outcomes that are no error follow, then one
 * CS_CANDUMP_E_<reason> per way of failing (hil/README.md "Status codes"). */
typedef enum {
    CS_CANDUMP_OK = 0,          /* format/write: the line is made; read: a frame in rec   */
    CS_CANDUMP_END = 1,         /* read: end of file, no frame                            */
    CS_CANDUMP_E_NULL = 2,      /* a required pointer was NULL; nothing done              */
    CS_CANDUMP_E_RECORD = 3,    /* format/write: rec cannot be a line; nothing written    */
    CS_CANDUMP_E_SPACE = 4,     /* format: the line does not fit in buf                   */
    CS_CANDUMP_E_LINE = 5,      /* read: a malformed line (err says which and why)        */
    CS_CANDUMP_E_IO = 6         /* write/read: an I/O error (errno says why)              */
} cs_candump_status_t;

/**
 * @brief  The timestamp of a record in microseconds.
 * @param[in] rec  record; NULL gives 0.
 * @return sec * 10^6 + usec, us; 0 when sec > CS_CANDUMP_SEC_MAX (so it never overflows
 *         int64: every parsed record has sec <= CS_CANDUMP_SEC_MAX). Exact, no rounding.
 */
int64_t cs_candump_time_us(const cs_candump_rec_t *rec);

/**
 * @brief  Name of a record kind.
 * @param[in] kind  a cs_candump_kind_t value, any uint8.
 * @return "classic", "raw-DLC", "FD", "XL"; "?" outside the enum (a static string).
 */
const char *cs_candump_kind_name(uint8_t kind);

/**
 * @brief  Format rec as one candump -l line with its '\n' into buf (NUL-terminated);
 *         " R" / " T" appended when rec->dir is 'R' / 'T'; "_<dlc>" for a raw-DLC frame.
 * @param[out] buf   line buffer; its contents are unspecified on failure.
 * @param[in]  size  size of buf, bytes (CS_CANDUMP_LINE_MAX always suffices).
 * @param[in]  rec   record to format.
 * @param[out] len   the line's length without the NUL, bytes, on CS_CANDUMP_OK; NULL
 *                   allowed; untouched on failure.
 * @return CS_CANDUMP_OK; CS_CANDUMP_E_NULL if buf or rec is NULL; CS_CANDUMP_E_RECORD if
 *         rec is invalid (sec > CS_CANDUMP_SEC_MAX, usec > 999999, interface empty, too
 *         long or with white space or '#', ID too big for its format, len > 8, dir not
 *         0/'R'/'T', a raw DLC not 9..15 on 8 bytes or on an error frame, an FD or XL
 *         record: their data is not kept); CS_CANDUMP_E_SPACE if the line does not fit.
 */
cs_candump_status_t cs_candump_format(char *buf, size_t size, const cs_candump_rec_t *rec,
                                      size_t *len);

/**
 * @brief  Write one line (cs_candump_format) with a single fwrite, then fflush it.
 * @param[in] fp   stream to write to.
 * @param[in] rec  record to write.
 * @return CS_CANDUMP_OK; CS_CANDUMP_E_NULL if fp or rec is NULL; CS_CANDUMP_E_RECORD
 *         (nothing written) if rec is invalid (see cs_candump_format); CS_CANDUMP_E_IO if
 *         fwrite or fflush failed.
 */
cs_candump_status_t cs_candump_write(FILE *fp, const cs_candump_rec_t *rec);

/**
 * @brief  Parse one line (with or without its '\n').
 * @param[in]  line  NUL-terminated text.
 * @param[out] rec   the record on success (check rec->kind); untouched on failure.
 * @return NULL on success, else a static description of what is wrong: the timestamp
 *         (with the format expected, or what the line looks like instead: an ASC log,
 *         candump's screen output, a byte-order mark, not 6 fractional digits, out of
 *         range), "missing interface", "bad interface name", "bad id", "odd number of hex
 *         digits", "more than 8 data bytes", "more than 64 data bytes (CAN FD)", "bad CAN
 *         FD flags", "bad CAN XL header", "bad remote frame length", "bad raw DLC ...",
 *         "trailing junk"; "no line" for a NULL line or rec.
 */
const char *cs_candump_parse(const char *line, cs_candump_rec_t *rec);

typedef struct {
    FILE *fp;
    const char *name;            /* file name for messages                            */
    unsigned long line;          /* number of the last line read                      */
    char buf[CS_CANDUMP_READ_MAX + 1U];
} cs_candump_reader_t;

/**
 * @brief  Start reading a log at the stream's position (line count 0).
 * @param[out] r     reader to set up; NULL: nothing.
 * @param[in]  fp    stream to read (the caller opens and closes it).
 * @param[in]  name  file name for messages, kept (not copied); NULL prints "-".
 */
void cs_candump_reader_init(cs_candump_reader_t *r, FILE *fp, const char *name);

/**
 * @brief  Read the next frame, skipping empty lines.
 * @param[in,out] r         reader (cs_candump_reader_init); r->line counts the lines read.
 * @param[out]    rec       the record on CS_CANDUMP_OK (check rec->kind).
 * @param[out]    err       on CS_CANDUMP_E_LINE, "FILE:LINE: what" (truncated to
 *                          err_size); NULL allowed.
 * @param[in]     err_size  size of err, bytes.
 * @return CS_CANDUMP_OK with rec filled; CS_CANDUMP_END at end of file;
 *         CS_CANDUMP_E_LINE for a malformed line (a line longer than CS_CANDUMP_READ_MAX
 *         or with a NUL byte is one; the next call goes on with the following line);
 *         CS_CANDUMP_E_IO on a read error (errno says why: EISDIR for a directory);
 *         CS_CANDUMP_E_NULL if r, r->fp or rec is NULL.
 */
cs_candump_status_t cs_candump_read(cs_candump_reader_t *r, cs_candump_rec_t *rec, char *err,
                                    size_t err_size);

#ifdef __cplusplus
}
#endif

#endif /* CS_CANDUMP_H */
