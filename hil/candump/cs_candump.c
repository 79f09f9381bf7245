/* SPDX-License-Identifier: Apache-2.0 */
/* cs_candump.c — see cs_candump.h. */
#include "cs_candump.h"

#include <string.h>

static const char k_hex[] = "0123456789ABCDEF";

static int hex_val(char c)
{
    if ((c >= '0') && (c <= '9')) {
        return c - '0';
    }
    if ((c >= 'A') && (c <= 'F')) {
        return c - 'A' + 10;
    }
    if ((c >= 'a') && (c <= 'f')) {
        return c - 'a' + 10;
    }
    return -1;
}

/* White space between fields; '\r' too, so CR-LF files read like LF files. */
static int is_space(char c)
{
    return (c == ' ') || (c == '\t') || (c == '\r');
}

static int is_eol(char c)
{
    return (c == '\0') || (c == '\n');
}

static size_t bounded_len(const char *s, size_t max)
{
    size_t n = 0U;
    while ((n < max) && (s[n] != '\0')) {
        ++n;
    }
    return n;
}

/* ---- Writer ------------------------------------------------------------------------- */

static int put_hex(char *p, uint32_t v, unsigned digits)
{
    unsigned i;
    for (i = 0U; i < digits; ++i) {
        p[digits - 1U - i] = k_hex[v & 0xFU];
        v >>= 4;
    }
    return (int)digits;
}

/* "(SEC.USEC) IFNAME FRAME\n" and a NUL, by hand: snprintf's format parsing cost more than
 * the rest of a closed-loop run's bus log. Too long for size: -1, nothing promised in buf. */
static int put_line(char *buf, size_t size, const cs_candump_rec_t *rec, const char *frame,
                    size_t frame_len, size_t ifl)
{
    char sec[20];
    size_t sec_len = 0U;
    size_t total;
    size_t k = 0U;
    size_t i;
    uint64_t v = rec->sec;
    uint32_t us = rec->usec;
    do {
        sec[sec_len++] = (char)('0' + (int)(v % 10U));
        v /= 10U;
    } while (v != 0U);
    total = 1U + sec_len + 1U + 6U + 2U + ifl + 1U + frame_len + 1U;  /* "(" s "." us ") " if " " f "\n" */
    if (total >= size) {
        return -1;
    }
    buf[k++] = '(';
    while (sec_len > 0U) {
        buf[k++] = sec[--sec_len];
    }
    buf[k++] = '.';
    for (i = 0U; i < 6U; ++i) {
        buf[k + 5U - i] = (char)('0' + (int)(us % 10U));
        us /= 10U;
    }
    k += 6U;
    buf[k++] = ')';
    buf[k++] = ' ';
    (void)memcpy(&buf[k], rec->ifname, ifl);
    k += ifl;
    buf[k++] = ' ';
    (void)memcpy(&buf[k], frame, frame_len);
    k += frame_len;
    buf[k++] = '\n';
    buf[k] = '\0';
    return (int)k;
}

cs_candump_status_t cs_candump_format(char *buf, size_t size, const cs_candump_rec_t *rec,
                                      size_t *len)
{
    char frame[40];
    size_t n = 0U;
    size_t ifl;
    unsigned i;
    const cs_can_frame_t *f;

    if ((buf == NULL) || (rec == NULL)) {
        return CS_CANDUMP_E_NULL;
    }
    if ((rec->usec > 999999U) || (rec->sec > CS_CANDUMP_SEC_MAX) ||
        ((rec->dir != '\0') && (rec->dir != 'R') && (rec->dir != 'T'))) {
        return CS_CANDUMP_E_RECORD;
    }
    if ((rec->kind != (uint8_t)CS_CANDUMP_CC) &&
        ((rec->kind != (uint8_t)CS_CANDUMP_CC_RAW_DLC) || (rec->frame.len != 8U) ||
         (rec->raw_dlc < 9U) || (rec->raw_dlc > 15U) || ((rec->frame.flags & CS_CAN_FLAG_ERR) != 0U))) {
        return CS_CANDUMP_E_RECORD;   /* FD and XL data is not kept: not formattable */
    }
    f = &rec->frame;
    ifl = bounded_len(rec->ifname, CS_CANDUMP_IFNAME_MAX);
    if ((ifl == 0U) || (ifl >= CS_CANDUMP_IFNAME_MAX) || (f->len > CS_CAN_MAX_LEN)) {
        return CS_CANDUMP_E_RECORD;
    }
    for (i = 0U; i < ifl; ++i) {
        if (is_space(rec->ifname[i]) || is_eol(rec->ifname[i]) || (rec->ifname[i] == '#')) {
            return CS_CANDUMP_E_RECORD;
        }
    }
    if ((f->flags & CS_CAN_FLAG_ERR) != 0U) {
        if (f->id > CS_CAN_EFF_MASK) {
            return CS_CANDUMP_E_RECORD;
        }
        n += (size_t)put_hex(frame, f->id | CS_CANDUMP_ERR_FLAG, 8U);
    } else if ((f->flags & CS_CAN_FLAG_EFF) != 0U) {
        if (f->id > CS_CAN_EFF_MASK) {
            return CS_CANDUMP_E_RECORD;
        }
        n += (size_t)put_hex(frame, f->id, 8U);
    } else {
        if (f->id > CS_CAN_SFF_MASK) {
            return CS_CANDUMP_E_RECORD;
        }
        n += (size_t)put_hex(frame, f->id, 3U);
    }
    frame[n++] = '#';
    if (((f->flags & CS_CAN_FLAG_RTR) != 0U) && ((f->flags & CS_CAN_FLAG_ERR) == 0U)) {
        frame[n++] = 'R';
        if (f->len != 0U) {
            frame[n++] = k_hex[f->len];
        }
    } else {
        for (i = 0U; i < f->len; ++i) {
            frame[n++] = k_hex[(f->data[i] >> 4) & 0xFU];
            frame[n++] = k_hex[f->data[i] & 0xFU];
        }
    }
    if (rec->kind == (uint8_t)CS_CANDUMP_CC_RAW_DLC) {
        frame[n++] = '_';
        frame[n++] = k_hex[rec->raw_dlc & 0xFU];
    }
    if (rec->dir != '\0') {
        frame[n++] = ' ';
        frame[n++] = rec->dir;
    }
    {
        const int n_line = put_line(buf, size, rec, frame, n, ifl);
        if (n_line < 0) {
            return CS_CANDUMP_E_SPACE;
        }
        if (len != NULL) {
            *len = (size_t)n_line;
        }
    }
    return CS_CANDUMP_OK;
}

cs_candump_status_t cs_candump_write(FILE *fp, const cs_candump_rec_t *rec)
{
    char line[CS_CANDUMP_LINE_MAX];
    size_t n = 0U;
    cs_candump_status_t st;
    if ((fp == NULL) || (rec == NULL)) {
        return CS_CANDUMP_E_NULL;
    }
    st = cs_candump_format(line, sizeof(line), rec, &n);
    if (st != CS_CANDUMP_OK) {
        return st;
    }
    /* One fwrite of the whole line, then flush: the stdio buffer never holds a partial
     * line across calls, so an interrupted run loses at most the line being written. */
    if ((fwrite(line, 1U, n, fp) != n) || (fflush(fp) != 0)) {
        return CS_CANDUMP_E_IO;
    }
    return CS_CANDUMP_OK;
}

/* ---- Reader ------------------------------------------------------------------------- */

int64_t cs_candump_time_us(const cs_candump_rec_t *rec)
{
    if ((rec == NULL) || (rec->sec > CS_CANDUMP_SEC_MAX)) {
        return 0;
    }
    return (int64_t)rec->sec * 1000000 + (int64_t)rec->usec;
}

const char *cs_candump_kind_name(uint8_t kind)
{
    static const char *const names[] = {"classic", "raw-DLC", "FD", "XL"};
    return (kind < (sizeof(names) / sizeof(names[0]))) ? names[kind] : "?";
}

/* The timestamp complaints: say what the line looks like and what is expected. */
static const char k_ts_expected[] =
    "bad timestamp: expected a candump -l line, '(SECONDS.UUUUUU) IFACE ID#DATA' with 6 "
    "fractional digits; an ASC or BLF log converts with python-can: "
    "python3 -m can.logconvert IN.asc OUT.log";
static const char k_ts_bom[] =
    "bad timestamp: a UTF-8 byte-order mark starts the line (candump -l writes none): "
    "save the file without it";
static const char k_ts_asc[] =
    "bad timestamp: this is a Vector ASC log, not a candump -l log: convert it with "
    "python-can: python3 -m can.logconvert IN.asc OUT.log";
static const char k_ts_screen[] =
    "bad timestamp: this is candump's screen output, not a log: record with candump -l "
    "(or candump -L), which writes '(SECONDS.UUUUUU) IFACE ID#DATA'";
static const char k_screen[] =
    "bad id: this is candump's screen output ('ID  [DLC]  bytes'), not a log: record with "
    "candump -l (or candump -L), which writes '(SECONDS.UUUUUU) IFACE ID#DATA'";

static const char k_ts_digits[] =
    "bad timestamp: not 6 fractional digits (candump -l writes microseconds: "
    "'(SECONDS.UUUUUU)')";
static const char k_ts_range[] =
    "bad timestamp: more than 9223372036853 seconds (beyond 64-bit microseconds)";

static int starts_with(const char *p, const char *word)
{
    size_t n = strlen(word);
    return strncmp(p, word, n) == 0;
}

static int is_hex_run(const char *p, size_t n)
{
    size_t i;
    for (i = 0U; i < n; ++i) {
        if (hex_val(p[i]) < 0) {
            return 0;
        }
    }
    return 1;
}

/* What a line without a "(" timestamp is, as far as it can be told. */
static const char *not_a_timestamp(const char *line)
{
    const char *p = line;
    const char *q;
    if (((unsigned char)p[0] == 0xEFU) && ((unsigned char)p[1] == 0xBBU) &&
        ((unsigned char)p[2] == 0xBFU)) {
        return k_ts_bom;
    }
    while (is_space(*p)) {
        ++p;
    }
    /* ASC: a header line, or "   0.012345 1  123  Rx   d 8 ..." (time, channel, id) */
    if (starts_with(p, "date ") || starts_with(p, "base hex") || starts_with(p, "base dec") ||
        starts_with(p, "internal events") || starts_with(p, "no internal events") ||
        starts_with(p, "Begin Triggerblock") || starts_with(p, "End TriggerBlock") ||
        starts_with(p, "// version")) {
        return k_ts_asc;
    }
    if ((*p >= '0') && (*p <= '9')) {
        q = p;
        while ((*q >= '0') && (*q <= '9')) {
            ++q;
        }
        if ((*q == '.') && (q[1] >= '0') && (q[1] <= '9')) {
            return k_ts_asc;
        }
    }
    /* candump's screen output: "  vcan0  123   [8]  11 22 ..." */
    if ((p != line) && (*p != '\0') && (*p != '#')) {
        q = p;
        while (!is_space(*q) && !is_eol(*q)) {
            ++q;
        }
        while (is_space(*q)) {
            ++q;
        }
        if (hex_val(*q) >= 0) {
            while (hex_val(*q) >= 0) {
                ++q;
            }
            while (is_space(*q)) {
                ++q;
            }
            if (*q == '[') {
                return k_ts_screen;
            }
        }
    }
    return k_ts_expected;
}

/* "(" sec "." usec ")" at *pp; advances past it. NULL or what is wrong. */
static const char *parse_timestamp(const char *line, const char **pp, uint64_t *sec,
                                   uint32_t *usec)
{
    const char *p = *pp;
    size_t n = 0U;
    uint64_t s = 0U;
    uint32_t u = 0U;
    int overflow = 0;
    unsigned i;
    if (*p != '(') {
        return not_a_timestamp(line);
    }
    ++p;
    while ((*p >= '0') && (*p <= '9')) {
        uint64_t d = (uint64_t)(*p - '0');
        if (s > (UINT64_MAX - d) / 10U) {
            overflow = 1;
        } else {
            s = s * 10U + d;
        }
        ++p;
        ++n;
    }
    if ((n == 0U) || (*p != '.')) {
        return k_ts_expected;
    }
    ++p;
    n = 0U;
    while ((p[n] >= '0') && (p[n] <= '9')) {
        ++n;
    }
    if ((n != 6U) && (p[n] == ')')) {
        return k_ts_digits;
    }
    if ((n != 6U) || (p[6] != ')')) {
        return k_ts_expected;
    }
    for (i = 0U; i < 6U; ++i) {
        u = u * 10U + (uint32_t)(p[i] - '0');
    }
    if ((overflow != 0) || (s > CS_CANDUMP_SEC_MAX)) {
        return k_ts_range;
    }
    *pp = p + 7;
    *sec = s;
    *usec = u;
    return NULL;
}

/* Hex byte pairs at *pp (dots allowed between bytes, as can-utils writes them), at most
 * max bytes, into data (NULL: only counted). Advances past them; *count gets the bytes. */
static const char *parse_bytes(const char **pp, uint8_t *data, size_t max, size_t *count,
                               const char *too_many)
{
    const char *p = *pp;
    size_t n = 0U;
    for (;;) {
        int hi = hex_val(*p);
        int lo;
        if (hi < 0) {
            if ((*p == '.') && (n > 0U) && (hex_val(p[1]) >= 0)) {
                ++p;   /* can-utils accepts '.' between bytes */
                continue;
            }
            break;
        }
        lo = hex_val(p[1]);
        if (lo < 0) {
            return "odd number of hex digits";
        }
        if (n >= max) {
            return too_many;
        }
        if (data != NULL) {
            data[n] = (uint8_t)((hi << 4) | lo);
        }
        ++n;
        p += 2;
    }
    *pp = p;
    *count = n;
    return NULL;
}

/* A raw DLC "_X" (X = 9..F) after 8 bytes; *pp advanced past it. 0 when there is none. */
static const char *parse_raw_dlc(const char **pp, size_t len, uint8_t *raw_dlc)
{
    const char *p = *pp;
    int d;
    *raw_dlc = 0U;
    if (*p != '_') {
        return NULL;
    }
    d = hex_val(p[1]);
    if ((len != 8U) || (d < 9) || (hex_val(p[2]) >= 0)) {
        return "bad raw DLC (\"_9\"..\"_F\", only after 8 data bytes or R8)";
    }
    *raw_dlc = (uint8_t)d;
    *pp = p + 2;
    return NULL;
}

const char *cs_candump_parse(const char *line, cs_candump_rec_t *rec)
{
    cs_candump_rec_t r;
    const char *p = line;
    const char *q;
    const char *what;
    uint32_t id = 0U;
    size_t n;
    size_t count = 0U;

    if ((line == NULL) || (rec == NULL)) {
        return "no line";
    }
    memset(&r, 0, sizeof(r));

    while (is_space(*p)) {
        ++p;
    }
    what = parse_timestamp(line, &p, &r.sec, &r.usec);
    if (what != NULL) {
        return what;
    }

    /* interface */
    if (!is_space(*p)) {
        return is_eol(*p) ? "missing interface" : k_ts_expected;
    }
    while (is_space(*p)) {
        ++p;
    }
    q = p;
    while (!is_space(*q) && !is_eol(*q)) {
        if (*q == '#') {
            return "missing interface";
        }
        ++q;
    }
    n = (size_t)(q - p);
    if (n == 0U) {
        return "missing interface";
    }
    if (n >= CS_CANDUMP_IFNAME_MAX) {
        return "bad interface name";
    }
    memcpy(r.ifname, p, n);
    r.ifname[n] = '\0';
    p = q;
    if (!is_space(*p)) {
        return "bad id";     /* nothing after the interface */
    }
    while (is_space(*p)) {
        ++p;
    }

    /* ID */
    n = 0U;
    while ((hex_val(p[n]) >= 0) && (n < 9U)) {
        id = (id << 4) | (uint32_t)hex_val(p[n]);
        ++n;
    }
    if ((n == 5U) && (p[5] == '#') && is_hex_run(p + 6, 2U) && (p[8] == ':') &&
        is_hex_run(p + 9, 2U) && (p[11] == ':') && is_hex_run(p + 12, 8U) && (p[20] == '#')) {
        /* CAN XL: VCID (2 digits) and priority (3), flags, SDU type, acceptance field */
        r.kind = (uint8_t)CS_CANDUMP_XL;
        r.frame.id = id & CS_CAN_SFF_MASK;
        p += 21;
        what = parse_bytes(&p, NULL, CS_CANDUMP_XL_MAX_LEN, &count,
                           "more than 2048 data bytes (CAN XL)");
        if ((what != NULL) || (count == 0U)) {
            return (what != NULL) ? what : "bad CAN XL header";
        }
        r.data_len = (uint16_t)count;
    } else {
        if ((n > 0U) && is_space(p[n])) {
            q = p + n;
            while (is_space(*q)) {
                ++q;
            }
            if (*q == '[') {
                return k_screen;   /* candump -t...: "(stamp)  can0  123   [8]  11 22" */
            }
        }
        if ((p[n] != '#') || ((n != 3U) && (n != 8U))) {
            return "bad id";
        }
        if (n == 3U) {
            if (id > CS_CAN_SFF_MASK) {
                return "bad id";
            }
            r.frame.id = id;
        } else if ((id & CS_CANDUMP_ERR_FLAG) != 0U) {
            if ((id & 0xC0000000UL) != 0U) {
                return "bad id";
            }
            r.frame.id = id & CS_CAN_EFF_MASK;
            r.frame.flags = CS_CAN_FLAG_ERR;
        } else {
            if (id > CS_CAN_EFF_MASK) {
                return "bad id";
            }
            r.frame.id = id;
            r.frame.flags = CS_CAN_FLAG_EFF;
        }
        p += n + 1U;
        if ((p[0] == '#') && (p[1] == '#')) {
            /* the older CAN XL form ID###...: recognised, its header not checked */
            if ((r.frame.flags & CS_CAN_FLAG_ERR) != 0U) {
                return "bad id";
            }
            r.kind = (uint8_t)CS_CANDUMP_XL;
            r.frame.flags = 0U;
            r.frame.id &= CS_CAN_SFF_MASK;
            p += 2;
            while ((hex_val(*p) >= 0) || (*p == '.') || (*p == ':') || (*p == '#')) {
                ++p;
            }
        } else if (*p == '#') {
            /* CAN FD: one hex digit of flags, then 0..64 bytes */
            if (((r.frame.flags & CS_CAN_FLAG_ERR) != 0U) || (hex_val(p[1]) < 0)) {
                return "bad CAN FD flags (one hex digit after ##)";
            }
            p += 2;
            what = parse_bytes(&p, NULL, CS_CANDUMP_FD_MAX_LEN, &count,
                               "more than 64 data bytes (CAN FD)");
            if (what != NULL) {
                return what;
            }
            r.kind = (uint8_t)CS_CANDUMP_FD;
            r.data_len = (uint16_t)count;
        } else if (((*p == 'R') || (*p == 'r')) && ((r.frame.flags & CS_CAN_FLAG_ERR) == 0U)) {
            ++p;
            r.frame.flags = (uint8_t)(r.frame.flags | CS_CAN_FLAG_RTR);
            if (hex_val(*p) >= 0) {
                int l = hex_val(*p);
                if ((l > 8) || (hex_val(p[1]) >= 0)) {
                    return "bad remote frame length";
                }
                r.frame.len = (uint8_t)l;
                ++p;
            }
            what = parse_raw_dlc(&p, r.frame.len, &r.raw_dlc);
            if (what != NULL) {
                return what;
            }
        } else {
            what = parse_bytes(&p, r.frame.data, CS_CAN_MAX_LEN, &count, "more than 8 data bytes");
            if (what != NULL) {
                return what;
            }
            r.frame.len = (uint8_t)count;
            what = parse_raw_dlc(&p, count, &r.raw_dlc);
            if (what != NULL) {
                return what;
            }
            if ((r.raw_dlc != 0U) && ((r.frame.flags & CS_CAN_FLAG_ERR) != 0U)) {
                return "bad raw DLC (not on an error frame)";
            }
        }
        if (r.raw_dlc != 0U) {
            r.kind = (uint8_t)CS_CANDUMP_CC_RAW_DLC;
        }
        if (r.kind != (uint8_t)CS_CANDUMP_FD) {
            r.data_len = r.frame.len;
        }
    }
    if (is_space(*p)) {
        while (is_space(*p)) {
            ++p;
        }
        /* optional direction flag, as can-utils' asc2log writes it */
        if (((*p == 'R') || (*p == 'T')) && (is_space(p[1]) || is_eol(p[1]))) {
            r.dir = *p;
            ++p;
            while (is_space(*p)) {
                ++p;
            }
        }
    }
    if (!is_eol(*p) || ((*p == '\n') && (p[1] != '\0'))) {
        return "trailing junk";
    }
    *rec = r;
    return NULL;
}

void cs_candump_reader_init(cs_candump_reader_t *r, FILE *fp, const char *name)
{
    if (r != NULL) {
        r->fp = fp;
        r->name = (name != NULL) ? name : "-";
        r->line = 0UL;
        r->buf[0] = '\0';
    }
}

static void set_err(char *err, size_t size, const cs_candump_reader_t *r, const char *what)
{
    if ((err != NULL) && (size > 0U)) {
        (void)snprintf(err, size, "%s:%lu: %s", r->name, r->line, what);
    }
}

cs_candump_status_t cs_candump_read(cs_candump_reader_t *r, cs_candump_rec_t *rec, char *err,
                                    size_t err_size)
{
    if ((r == NULL) || (r->fp == NULL) || (rec == NULL)) {
        return CS_CANDUMP_E_NULL;
    }
    for (;;) {
        size_t len = 0U;
        int too_long = 0;
        int has_nul = 0;
        int c;
        const char *what;
        const char *p;

        /* One line, byte by byte: a NUL byte or an over-long line is an error of that
         * line only, and the next call starts at the next line. */
        c = fgetc(r->fp);
        if (c == EOF) {
            return ferror(r->fp) ? CS_CANDUMP_E_IO : CS_CANDUMP_END;
        }
        while ((c != EOF) && (c != '\n')) {
            if (c == '\0') {
                has_nul = 1;
            } else if (len < CS_CANDUMP_READ_MAX) {
                r->buf[len++] = (char)c;
            } else {
                too_long = 1;
            }
            c = fgetc(r->fp);
        }
        r->buf[len] = '\0';
        r->line++;
        if ((c == EOF) && ferror(r->fp)) {
            return CS_CANDUMP_E_IO;
        }
        if (too_long) {
            set_err(err, err_size, r, "line too long");
            return CS_CANDUMP_E_LINE;
        }
        if (has_nul) {
            set_err(err, err_size, r,
                    "NUL byte in line: not a text log (a BLF or other binary log converts with "
                    "python-can: python3 -m can.logconvert IN.blf OUT.log)");
            return CS_CANDUMP_E_LINE;
        }
        p = r->buf;
        while (is_space(*p)) {
            ++p;
        }
        if (*p == '\0') {
            continue;   /* empty line */
        }
        what = cs_candump_parse(r->buf, rec);
        if (what != NULL) {
            set_err(err, err_size, r, what);
            return CS_CANDUMP_E_LINE;
        }
        return CS_CANDUMP_OK;
    }
}
