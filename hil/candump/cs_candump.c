/* cs_candump.c — see cs_candump.h. */
#include "cs_candump.h"

#include <inttypes.h>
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

int cs_candump_format(char *buf, size_t size, const cs_candump_rec_t *rec)
{
    char frame[40];
    size_t n = 0U;
    size_t ifl;
    unsigned i;
    const cs_can_frame_t *f;
    int len;

    if ((buf == NULL) || (rec == NULL) || (rec->usec > 999999U) ||
        ((rec->dir != '\0') && (rec->dir != 'R') && (rec->dir != 'T'))) {
        return -1;
    }
    f = &rec->frame;
    ifl = bounded_len(rec->ifname, CS_CANDUMP_IFNAME_MAX);
    if ((ifl == 0U) || (ifl >= CS_CANDUMP_IFNAME_MAX) || (f->len > CS_CAN_MAX_LEN)) {
        return -1;
    }
    for (i = 0U; i < ifl; ++i) {
        if (is_space(rec->ifname[i]) || is_eol(rec->ifname[i]) || (rec->ifname[i] == '#')) {
            return -1;
        }
    }
    if ((f->flags & CS_CAN_FLAG_ERR) != 0U) {
        if (f->id > CS_CAN_EFF_MASK) {
            return -1;
        }
        n += (size_t)put_hex(frame, f->id | CS_CANDUMP_ERR_FLAG, 8U);
    } else if ((f->flags & CS_CAN_FLAG_EFF) != 0U) {
        if (f->id > CS_CAN_EFF_MASK) {
            return -1;
        }
        n += (size_t)put_hex(frame, f->id, 8U);
    } else {
        if (f->id > CS_CAN_SFF_MASK) {
            return -1;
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
    if (rec->dir != '\0') {
        frame[n++] = ' ';
        frame[n++] = rec->dir;
    }
    frame[n] = '\0';
    len = snprintf(buf, size, "(%" PRIu64 ".%06" PRIu32 ") %s %s\n", rec->sec, rec->usec,
                   rec->ifname, frame);
    if ((len < 0) || ((size_t)len >= size)) {
        return -1;
    }
    return len;
}

int cs_candump_write(FILE *fp, const cs_candump_rec_t *rec)
{
    char line[CS_CANDUMP_LINE_MAX];
    int n;
    if (fp == NULL) {
        return -2;
    }
    n = cs_candump_format(line, sizeof(line), rec);
    if (n < 0) {
        return -1;
    }
    /* One fwrite of the whole line, then flush: the stdio buffer never holds a partial
     * line across calls, so an interrupted run loses at most the line being written. */
    if ((fwrite(line, 1U, (size_t)n, fp) != (size_t)n) || (fflush(fp) != 0)) {
        return -2;
    }
    return 0;
}

/* ---- Reader ------------------------------------------------------------------------- */

const char *cs_candump_parse(const char *line, cs_candump_rec_t *rec)
{
    cs_candump_rec_t r;
    const char *p = line;
    const char *q;
    uint64_t sec = 0U;
    uint32_t usec = 0U;
    uint32_t id = 0U;
    size_t n;
    unsigned i;

    if ((line == NULL) || (rec == NULL)) {
        return "no line";
    }
    memset(&r, 0, sizeof(r));

    /* "(" sec "." usec ")" */
    while (is_space(*p)) {
        ++p;
    }
    if (*p != '(') {
        return "bad timestamp";
    }
    ++p;
    n = 0U;
    while ((*p >= '0') && (*p <= '9')) {
        uint64_t d = (uint64_t)(*p - '0');
        if (sec > (UINT64_MAX - d) / 10U) {
            return "bad timestamp";
        }
        sec = sec * 10U + d;
        ++p;
        ++n;
    }
    if ((n == 0U) || (*p != '.')) {
        return "bad timestamp";
    }
    ++p;
    for (i = 0U; i < 6U; ++i) {
        if ((p[i] < '0') || (p[i] > '9')) {
            return "bad timestamp";
        }
        usec = usec * 10U + (uint32_t)(p[i] - '0');
    }
    p += 6;
    if (*p != ')') {
        return "bad timestamp";
    }
    ++p;
    r.sec = sec;
    r.usec = usec;

    /* interface */
    if (!is_space(*p)) {
        return is_eol(*p) ? "missing interface" : "bad timestamp";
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

    /* data */
    if (*p == '#') {
        return "CAN FD frame not supported";
    }
    if (((*p == 'R') || (*p == 'r')) && ((r.frame.flags & CS_CAN_FLAG_ERR) == 0U)) {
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
    } else {
        n = 0U;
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
            if (n >= CS_CAN_MAX_LEN) {
                return "more than 8 data bytes";
            }
            r.frame.data[n++] = (uint8_t)((hi << 4) | lo);
            p += 2;
        }
        r.frame.len = (uint8_t)n;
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

int cs_candump_read(cs_candump_reader_t *r, cs_candump_rec_t *rec, char *err,
                    size_t err_size)
{
    if ((r == NULL) || (r->fp == NULL) || (rec == NULL)) {
        return -2;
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
            return ferror(r->fp) ? -2 : 0;
        }
        while ((c != EOF) && (c != '\n')) {
            if (c == '\0') {
                has_nul = 1;
            } else if (len < CS_CANDUMP_LINE_MAX) {
                r->buf[len++] = (char)c;
            } else {
                too_long = 1;
            }
            c = fgetc(r->fp);
        }
        r->buf[len] = '\0';
        r->line++;
        if ((c == EOF) && ferror(r->fp)) {
            return -2;
        }
        if (too_long) {
            set_err(err, err_size, r, "line too long");
            return -1;
        }
        if (has_nul) {
            set_err(err, err_size, r, "NUL byte in line");
            return -1;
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
            return -1;
        }
        return 1;
    }
}
