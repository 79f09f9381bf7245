/* SPDX-License-Identifier: Apache-2.0 */
/* test_candump.c — hil/candump/cs_candump.c: the writer's exact format, the reader's
 * acceptance of can-utils' formats and its FILE:LINE: what rejections, flush per line. */
#include <errno.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "cs_candump.h"

static cs_candump_rec_t rec_of(uint64_t sec, uint32_t usec, uint32_t id, uint8_t flags,
                               uint8_t len, const char *bytes)
{
    cs_candump_rec_t r;
    memset(&r, 0, sizeof(r));
    r.sec = sec;
    r.usec = usec;
    strcpy(r.ifname, "vcan0");
    r.frame.id = id;
    r.frame.flags = flags;
    r.frame.len = len;
    if (bytes != NULL) {
        memcpy(r.frame.data, bytes, len);
    }
    return r;
}

static void expect_format(const cs_candump_rec_t *r, const char *want)
{
    char buf[CS_CANDUMP_LINE_MAX];
    cs_candump_rec_t back;
    size_t n = 0U;
    assert_int_equal(cs_candump_format(buf, sizeof(buf), r, &n), CS_CANDUMP_OK);
    assert_int_equal(n, strlen(want));
    assert_string_equal(buf, want);
    /* and it parses back to the same record */
    assert_null(cs_candump_parse(buf, &back));
    assert_memory_equal(&back.frame, &r->frame, sizeof(back.frame));
    assert_int_equal(back.kind, r->kind);
    assert_int_equal(back.raw_dlc, r->raw_dlc);
    assert_true(back.sec == r->sec);
    assert_int_equal(back.usec, r->usec);
    assert_string_equal(back.ifname, r->ifname);
}

static void test_writer_format(void **state)
{
    cs_candump_rec_t r;
    char buf[CS_CANDUMP_LINE_MAX];
    (void)state;
    r = rec_of(1700000000U, 123456U, 0x123U, 0U, 4U, "\xDE\xAD\xBE\xEF");
    expect_format(&r, "(1700000000.123456) vcan0 123#DEADBEEF\n");
    r = rec_of(0U, 0U, 0x005U, 0U, 0U, NULL);
    expect_format(&r, "(0.000000) vcan0 005#\n");
    r = rec_of(CS_CANDUMP_SEC_MAX, 999999U, 0x7FFU, 0U, 8U,
               "\x00\x01\x02\x03\xFC\xFD\xFE\xFF");
    expect_format(&r, "(9223372036853.999999) vcan0 7FF#00010203FCFDFEFF\n");
    assert_true(cs_candump_time_us(&r) == INT64_MAX - 775808);  /* 9223372036853999999 */
    r.sec = CS_CANDUMP_SEC_MAX + 1U;   /* beyond 64-bit microseconds: refused both ways */
    assert_int_equal(cs_candump_format(buf, sizeof(buf), &r, NULL), CS_CANDUMP_E_RECORD);
    r.sec = 18446744073709551615ULL;
    assert_int_equal(cs_candump_format(buf, sizeof(buf), &r, NULL), CS_CANDUMP_E_RECORD);
    /* a raw DLC (len8_dlc) after 8 bytes, and after R8 */
    r = rec_of(1U, 7U, 0x123U, 0U, 8U, "\x11\x22\x33\x44\x55\x66\x77\x88");
    r.kind = (uint8_t)CS_CANDUMP_CC_RAW_DLC;
    r.raw_dlc = 0xFU;
    expect_format(&r, "(1.000007) vcan0 123#1122334455667788_F\n");
    r.raw_dlc = 8U;
    assert_int_equal(cs_candump_format(buf, sizeof(buf), &r, NULL), CS_CANDUMP_E_RECORD);
    r.kind = (uint8_t)CS_CANDUMP_FD;   /* FD and XL records have no data to write */
    assert_int_equal(cs_candump_format(buf, sizeof(buf), &r, NULL), CS_CANDUMP_E_RECORD);
    r.kind = (uint8_t)CS_CANDUMP_XL;
    assert_int_equal(cs_candump_format(buf, sizeof(buf), &r, NULL), CS_CANDUMP_E_RECORD);
    r = rec_of(1U, 1U, 0x1FFFFFFFU, CS_CAN_FLAG_EFF, 2U, "\xAB\xCD");
    expect_format(&r, "(1.000001) vcan0 1FFFFFFF#ABCD\n");
    r = rec_of(1U, 2U, 0x00000123U, CS_CAN_FLAG_EFF, 0U, NULL);
    expect_format(&r, "(1.000002) vcan0 00000123#\n");
    r = rec_of(1U, 3U, 0x123U, CS_CAN_FLAG_RTR, 0U, NULL);
    expect_format(&r, "(1.000003) vcan0 123#R\n");
    r = rec_of(1U, 4U, 0x12345678U, CS_CAN_FLAG_EFF | CS_CAN_FLAG_RTR, 5U, NULL);
    expect_format(&r, "(1.000004) vcan0 12345678#R5\n");
    r = rec_of(1U, 5U, 0x00000004U, CS_CAN_FLAG_ERR, 8U, "\x00\x00\x08\x00\x00\x00\x00\x00");
    expect_format(&r, "(1.000005) vcan0 20000004#0000080000000000\n");
    r = rec_of(1U, 6U, 0x123U, 0U, 1U, "\x42");
    r.dir = 'T';
    expect_format(&r, "(1.000006) vcan0 123#42 T\n");
    r.dir = 'X';
    assert_int_equal(cs_candump_format(buf, sizeof(buf), &r, NULL), CS_CANDUMP_E_RECORD);
    r.dir = 0;
    strcpy(r.ifname, "can0123456789ab");   /* 15 characters: the longest */
    assert_true(cs_candump_format(buf, sizeof(buf), &r, NULL) == CS_CANDUMP_OK);

    /* invalid records are refused */
    r = rec_of(1U, 1000000U, 0x123U, 0U, 0U, NULL);
    assert_int_equal(cs_candump_format(buf, sizeof(buf), &r, NULL), CS_CANDUMP_E_RECORD);
    r = rec_of(1U, 0U, 0x800U, 0U, 0U, NULL);
    assert_int_equal(cs_candump_format(buf, sizeof(buf), &r, NULL), CS_CANDUMP_E_RECORD);
    r = rec_of(1U, 0U, 0x20000000U, CS_CAN_FLAG_EFF, 0U, NULL);
    assert_int_equal(cs_candump_format(buf, sizeof(buf), &r, NULL), CS_CANDUMP_E_RECORD);
    r = rec_of(1U, 0U, 0x123U, 0U, 9U, NULL);
    assert_int_equal(cs_candump_format(buf, sizeof(buf), &r, NULL), CS_CANDUMP_E_RECORD);
    r = rec_of(1U, 0U, 0x123U, 0U, 0U, NULL);
    r.ifname[0] = '\0';
    assert_int_equal(cs_candump_format(buf, sizeof(buf), &r, NULL), CS_CANDUMP_E_RECORD);
    strcpy(r.ifname, "vc an");
    assert_int_equal(cs_candump_format(buf, sizeof(buf), &r, NULL), CS_CANDUMP_E_RECORD);
    memset(r.ifname, 'x', sizeof(r.ifname));   /* not terminated */
    assert_int_equal(cs_candump_format(buf, sizeof(buf), &r, NULL), CS_CANDUMP_E_RECORD);
    r = rec_of(1U, 0U, 0x123U, 0U, 0U, NULL);
    assert_int_equal(cs_candump_format(buf, 10U, &r, NULL), CS_CANDUMP_E_SPACE);
    assert_int_equal(cs_candump_format(buf, 22U, &r, NULL), CS_CANDUMP_E_SPACE); /* no NUL */
    assert_int_equal(cs_candump_format(buf, 23U, &r, NULL), CS_CANDUMP_OK);  /* 21 + NL + NUL */
    assert_int_equal(cs_candump_format(NULL, 10U, &r, NULL), CS_CANDUMP_E_NULL);
    assert_int_equal(cs_candump_format(buf, sizeof(buf), NULL, NULL), CS_CANDUMP_E_NULL);
    assert_int_equal(cs_candump_write(NULL, &r), CS_CANDUMP_E_NULL);
    assert_int_equal(cs_candump_write(stdout, NULL), CS_CANDUMP_E_NULL);
    {   /* a stream that refuses writes: the I/O error is reported, not the record */
        FILE *ro = fopen("/dev/null", "r");
        assert_non_null(ro);
        assert_int_equal(cs_candump_write(ro, &r), CS_CANDUMP_E_IO);
        fclose(ro);
    }
}

static void test_parse_accepts(void **state)
{
    cs_candump_rec_t r;
    (void)state;
    assert_null(cs_candump_parse("(1700000000.123456) vcan0 123#DEADBEEF", &r));
    assert_true(r.sec == 1700000000U);
    assert_int_equal(r.usec, 123456U);
    assert_string_equal(r.ifname, "vcan0");
    assert_int_equal(r.frame.id, 0x123U);
    assert_int_equal(r.frame.flags, 0U);
    assert_int_equal(r.frame.len, 4U);
    assert_memory_equal(r.frame.data, "\xDE\xAD\xBE\xEF", 4U);
    assert_null(cs_candump_parse("(1.000000) can0 1a2#deadbeef\n", &r));   /* lower case */
    assert_int_equal(r.frame.id, 0x1A2U);
    assert_null(cs_candump_parse("(1.000000)\tcan0\t123#11.22.33  \n", &r));   /* dots */
    assert_int_equal(r.frame.len, 3U);
    assert_int_equal(r.frame.data[2], 0x33U);
    assert_null(cs_candump_parse("(1.000000) can0 123#\r\n", &r));
    assert_int_equal(r.frame.len, 0U);
    assert_null(cs_candump_parse("(1.000000) can0 00000123#01", &r));
    assert_int_equal(r.frame.flags, CS_CAN_FLAG_EFF);
    assert_int_equal(r.frame.id, 0x123U);
    assert_null(cs_candump_parse("(1.000000) can0 123#R", &r));
    assert_int_equal(r.frame.flags, CS_CAN_FLAG_RTR);
    assert_int_equal(r.frame.len, 0U);
    assert_null(cs_candump_parse("(1.000000) can0 1ABCDEF0#r8", &r));
    assert_int_equal(r.frame.flags, CS_CAN_FLAG_RTR | CS_CAN_FLAG_EFF);
    assert_int_equal(r.frame.len, 8U);
    assert_null(cs_candump_parse("(1.000000) can0 20000080#0000000000000000", &r));
    assert_int_equal(r.frame.flags, CS_CAN_FLAG_ERR);
    assert_int_equal(r.frame.id, 0x80U);
    assert_int_equal(r.frame.len, 8U);
    assert_int_equal(r.dir, 0);
    /* direction flags as can-utils' asc2log writes them */
    assert_null(cs_candump_parse("(1797140931.181603) can0 110#00000080FFFF0047 R\n", &r));
    assert_int_equal(r.dir, 'R');
    assert_int_equal(r.frame.len, 8U);
    assert_null(cs_candump_parse("(1.000000) can0 123#R T", &r));
    assert_int_equal(r.dir, 'T');
    assert_int_equal(r.frame.flags, CS_CAN_FLAG_RTR);
    assert_int_equal(r.kind, CS_CANDUMP_CC);

    /* Other kinds: recognised, checked, returned for the caller to skip. */
    assert_null(cs_candump_parse("(1.000000) can0 123##0112233", &r));
    assert_int_equal(r.kind, CS_CANDUMP_FD);
    assert_int_equal(r.frame.id, 0x123U);
    assert_int_equal(r.data_len, 3U);
    assert_null(cs_candump_parse("(1.000000) can0 1ABCDEF0##3", &r));   /* ESI|BRS, no data */
    assert_int_equal(r.kind, CS_CANDUMP_FD);
    assert_int_equal(r.frame.flags, CS_CAN_FLAG_EFF);
    assert_int_equal(r.data_len, 0U);
    {
        char fd[400];
        int i;
        strcpy(fd, "(2.000000) can1 7FF##1");
        for (i = 0; i < 64; ++i) {
            strcat(fd, i ? ".A5" : "A5");
        }
        strcat(fd, " R\n");
        assert_null(cs_candump_parse(fd, &r));
        assert_int_equal(r.kind, CS_CANDUMP_FD);
        assert_int_equal(r.data_len, 64U);
        assert_int_equal(r.dir, 'R');
    }
    assert_null(cs_candump_parse("(1.000000) can0 45123#81:00:12345678#11223344.556677", &r));
    assert_int_equal(r.kind, CS_CANDUMP_XL);
    assert_int_equal(r.frame.id, 0x123U);
    assert_int_equal(r.data_len, 7U);
    assert_null(cs_candump_parse("(1.000000) can0 123###80.00.00000000.AA", &r));
    assert_int_equal(r.kind, CS_CANDUMP_XL);
    assert_null(cs_candump_parse("(1.000000) can0 123#1122334455667788_9", &r));
    assert_int_equal(r.kind, CS_CANDUMP_CC_RAW_DLC);
    assert_int_equal(r.raw_dlc, 9U);
    assert_int_equal(r.frame.len, 8U);
    assert_int_equal(r.frame.data[7], 0x88U);
    assert_null(cs_candump_parse("(1.000000) can0 123#R8_A T", &r));
    assert_int_equal(r.kind, CS_CANDUMP_CC_RAW_DLC);
    assert_int_equal(r.raw_dlc, 0xAU);
    assert_int_equal(r.frame.flags, CS_CAN_FLAG_RTR);
    assert_int_equal(r.dir, 'T');
    assert_string_equal(cs_candump_kind_name(CS_CANDUMP_FD), "FD");
    assert_string_equal(cs_candump_kind_name(CS_CANDUMP_XL), "XL");
    assert_string_equal(cs_candump_kind_name(CS_CANDUMP_CC_RAW_DLC), "raw-DLC");
    assert_string_equal(cs_candump_kind_name(9U), "?");
}

static void expect_bad(const char *line, const char *what)
{
    cs_candump_rec_t r;
    cs_candump_rec_t before;
    const char *got;
    memset(&r, 0x3C, sizeof(r));
    before = r;
    got = cs_candump_parse(line, &r);
    assert_non_null(got);
    assert_string_equal(got, what);
    assert_memory_equal(&r, &before, sizeof(r));
}

/* A rejection whose message starts with prefix and says every one of the words. */
static void expect_bad_says(const char *line, const char *prefix, const char *w1, const char *w2)
{
    cs_candump_rec_t r;
    cs_candump_rec_t before;
    const char *got;
    memset(&r, 0x3C, sizeof(r));
    before = r;
    got = cs_candump_parse(line, &r);
    assert_non_null(got);
    print_message("  %s -> %s\n", line, got);
    assert_true(strncmp(got, prefix, strlen(prefix)) == 0);
    assert_non_null(strstr(got, w1));
    assert_non_null(strstr(got, w2));
    assert_memory_equal(&r, &before, sizeof(r));
}

static void test_parse_rejects(void **state)
{
    (void)state;
    /* Not a candump -l line at all: say what it looks like, what is expected, how to
     * convert. */
    expect_bad_says("1700000000.123456 vcan0 123#00", "bad timestamp", "ASC", "can.logconvert");
    expect_bad_says("   0.010000 1  123             Rx   d 8 00 11 22 33 44 55 66 77", "bad timestamp",
                    "Vector ASC", "can.logconvert");
    expect_bad_says("date Wed Dec 17 10:00:00.000 am 2025", "bad timestamp", "ASC", "can.logconvert");
    expect_bad_says("base hex  timestamps absolute", "bad timestamp", "ASC", "can.logconvert");
    expect_bad_says("  vcan0  123   [8]  11 22 33 44 55 66 77 88", "bad timestamp", "screen output",
                    "candump -l");
    expect_bad_says("  can0  1ABCDEF0  [2]  01 02", "bad timestamp", "screen output", "(SECONDS.UUUUUU)");
    expect_bad_says("(1700000000.123456)  vcan0  123   [8]  11 22 33 44 55 66 77 88", "bad id",
                    "screen output", "candump -l");
    expect_bad_says("\xEF\xBB\xBF(1.000000) vcan0 123#00", "bad timestamp", "byte-order mark", "without");
    expect_bad_says("(1700000000.123) vcan0 123#00", "bad timestamp", "6 fractional digits", "microseconds");
    expect_bad_says("(1700000000.123456789) vcan0 123#00", "bad timestamp", "6 fractional digits", "UUUUUU");
    expect_bad_says("(1700000000.12345) vcan0 123#00", "bad timestamp", "6 fractional digits", "UUUUUU");
    expect_bad_says("(1700000000,123456) vcan0 123#00", "bad timestamp", "candump -l", "6 fractional");
    expect_bad_says("(.123456) vcan0 123#00", "bad timestamp", "candump -l", "can.logconvert");
    expect_bad_says("(1700000000.123456 vcan0 123#00", "bad timestamp", "candump -l", "IFACE ID#DATA");
    expect_bad_says("Timestamp: 1.0 ID: 0123", "bad timestamp", "candump -l", "can.logconvert");
    /* Overflow: no 64-bit count of microseconds holds it. */
    expect_bad_says("(99999999999999999999.000000) vcan0 123#00", "bad timestamp", "9223372036853", "64-bit");
    expect_bad_says("(18446744073709551615.000000) vcan0 123#00", "bad timestamp", "9223372036853", "64-bit");
    expect_bad_says("(10000000000000.000000) vcan0 123#00", "bad timestamp", "9223372036853", "64-bit");
    expect_bad_says("(9223372036854.000000) vcan0 123#00", "bad timestamp", "9223372036853", "64-bit");
    expect_bad_says("(1.000000)vcan0 123#00", "bad timestamp", "candump -l", "IFACE");
    expect_bad("(1.000000) 123#00", "missing interface");
    expect_bad("(1.000000)", "missing interface");
    expect_bad("(1.000000)   \n", "missing interface");
    expect_bad("(1.000000) averyveryverylongname 123#00", "bad interface name");
    expect_bad("(1.000000) vcan0", "bad id");
    expect_bad("(1.000000) vcan0 ", "bad id");
    expect_bad("(1.000000) vcan0 12#00", "bad id");
    expect_bad("(1.000000) vcan0 1234#00", "bad id");
    expect_bad("(1.000000) vcan0 800#00", "bad id");
    expect_bad("(1.000000) vcan0 123456789#00", "bad id");
    expect_bad("(1.000000) vcan0 40000000#", "bad id");
    expect_bad("(1.000000) vcan0 G23#00", "bad id");
    expect_bad("(1.000000) vcan0 123 00", "bad id");
    expect_bad("(1.000000) vcan0 123#0", "odd number of hex digits");
    expect_bad("(1.000000) vcan0 123#DEADBEE", "odd number of hex digits");
    expect_bad("(1.000000) vcan0 123#001122334455667788", "more than 8 data bytes");
    expect_bad("(1.000000) vcan0 123#R9", "bad remote frame length");
    expect_bad("(1.000000) vcan0 123#R12", "bad remote frame length");
    expect_bad("(1.000000) vcan0 123##", "bad CAN FD flags (one hex digit after ##)");
    expect_bad("(1.000000) vcan0 123##G11", "bad CAN FD flags (one hex digit after ##)");
    expect_bad("(1.000000) vcan0 20000001##0", "bad CAN FD flags (one hex digit after ##)");
    expect_bad("(1.000000) vcan0 123##011223", "odd number of hex digits");
    expect_bad("(1.000000) vcan0 123##0"
               "00112233445566778899AABBCCDDEEFF00112233445566778899AABBCCDDEEFF"
               "00112233445566778899AABBCCDDEEFF00112233445566778899AABBCCDDEEFF00",
               "more than 64 data bytes (CAN FD)");
    expect_bad("(1.000000) vcan0 45123#81:00:12345678#", "bad CAN XL header");
    expect_bad("(1.000000) vcan0 45123#81:00:1234567#11", "bad id");
    expect_bad("(1.000000) vcan0 123#11223344_9", "bad raw DLC (\"_9\"..\"_F\", only after 8 data bytes or R8)");
    expect_bad("(1.000000) vcan0 123#1122334455667788_8", "bad raw DLC (\"_9\"..\"_F\", only after 8 data bytes or R8)");
    expect_bad("(1.000000) vcan0 123#1122334455667788_", "bad raw DLC (\"_9\"..\"_F\", only after 8 data bytes or R8)");
    expect_bad("(1.000000) vcan0 123#1122334455667788_9A", "bad raw DLC (\"_9\"..\"_F\", only after 8 data bytes or R8)");
    expect_bad("(1.000000) vcan0 123#R_9", "bad raw DLC (\"_9\"..\"_F\", only after 8 data bytes or R8)");
    expect_bad("(1.000000) vcan0 20000001#0011223344556677_9", "bad raw DLC (not on an error frame)");
    expect_bad("(1.000000) vcan0 123#00 X", "trailing junk");
    expect_bad("(1.000000) vcan0 123#00 T R", "trailing junk");
    expect_bad("(1.000000) vcan0 123#00 TX", "trailing junk");
    expect_bad("(1.000000) vcan0 123#00T", "trailing junk");
    expect_bad("(1.000000) vcan0 123#00Z", "trailing junk");
    expect_bad("(1.000000) vcan0 123#00.", "trailing junk");
    expect_bad("(1.000000) vcan0 123#00\nxyz", "trailing junk");
    expect_bad("(1.000000) vcan0 123#RX", "trailing junk");
    {
        cs_candump_rec_t r;
        assert_string_equal(cs_candump_parse(NULL, &r), "no line");
        assert_string_equal(cs_candump_parse("(1.000000) vcan0 123#", NULL), "no line");
    }
}

static void test_reader_file_line(void **state)
{
    static const char text[] =
        "(1.000000) vcan0 123#00\n"
        "\n"
        "(1.000001) vcan0 123#0\n"                      /* line 3: odd hex */
        "(1.000002) vcan0 7FF#0102030405060708\n"
        "(1.000003) vcan0 123#00\0X\n"                  /* line 5: NUL */
        "(1.000004) vcan0 123#00 0123456789012345678901234567890123456789"
        "0123456789012345678901234567890123456789012345678901234567890123456789\n"
        "(1.000005) vcan0 124#FF";                      /* line 7, no newline */
    char *longer = malloc(CS_CANDUMP_READ_MAX + 64U);
    FILE *fp = tmpfile();
    cs_candump_reader_t rd;
    cs_candump_rec_t rec;
    char err[256];
    (void)state;
    assert_non_null(fp);
    assert_int_equal(fwrite(text, 1U, sizeof(text) - 1U, fp), sizeof(text) - 1U);
    rewind(fp);
    cs_candump_reader_init(&rd, fp, "bus.log");
    assert_int_equal(cs_candump_read(&rd, &rec, err, sizeof(err)), CS_CANDUMP_OK);
    assert_int_equal(rec.frame.id, 0x123U);
    assert_int_equal(cs_candump_read(&rd, &rec, err, sizeof(err)), CS_CANDUMP_E_LINE);
    assert_string_equal(err, "bus.log:3: odd number of hex digits");
    assert_int_equal(cs_candump_read(&rd, &rec, err, sizeof(err)), CS_CANDUMP_OK);
    assert_int_equal(rec.frame.id, 0x7FFU);
    assert_int_equal(cs_candump_read(&rd, &rec, err, sizeof(err)), CS_CANDUMP_E_LINE);
    assert_true(strncmp(err, "bus.log:5: NUL byte in line: not a text log", 43U) == 0);
    assert_non_null(strstr(err, "can.logconvert"));
    assert_int_equal(cs_candump_read(&rd, &rec, err, sizeof(err)), CS_CANDUMP_E_LINE);
    assert_string_equal(err, "bus.log:6: trailing junk");
    assert_int_equal(cs_candump_read(&rd, &rec, NULL, 0U), CS_CANDUMP_OK);
    assert_int_equal(rec.frame.id, 0x124U);
    assert_int_equal(rd.line, 7UL);
    assert_int_equal(cs_candump_read(&rd, &rec, err, sizeof(err)), CS_CANDUMP_END);
    assert_int_equal(cs_candump_read(&rd, &rec, err, sizeof(err)), CS_CANDUMP_END);
    fclose(fp);

    /* A CAN XL frame of 2048 bytes (a line of ~6 kB) reads whole; a longer line does not. */
    {
        size_t n = 0U;
        unsigned i;
        assert_non_null(longer);
        n += (size_t)sprintf(longer, "(3.000000) can0 45123#81:00:12345678#");
        for (i = 0U; i < 2048U; ++i) {
            n += (size_t)sprintf(longer + n, (i % 4U == 0U && i != 0U) ? ".%02X" : "%02X", i & 0xFFU);
        }
        longer[n++] = '\n';
        longer[n] = '\0';
        fp = tmpfile();
        assert_non_null(fp);
        assert_int_equal(fwrite(longer, 1U, n, fp), n);
        memset(longer, ' ', CS_CANDUMP_READ_MAX + 1U);
        memcpy(longer, "(4.000000) can0 123#00", 22U);
        assert_int_equal(fwrite(longer, 1U, CS_CANDUMP_READ_MAX + 1U, fp), CS_CANDUMP_READ_MAX + 1U);
        fputs("\n(5.000000) can0 125#01\n", fp);
        rewind(fp);
        cs_candump_reader_init(&rd, fp, "xl.log");
        assert_int_equal(cs_candump_read(&rd, &rec, err, sizeof(err)), CS_CANDUMP_OK);
        assert_int_equal(rec.kind, CS_CANDUMP_XL);
        assert_int_equal(rec.data_len, 2048U);
        assert_int_equal(cs_candump_read(&rd, &rec, err, sizeof(err)), CS_CANDUMP_E_LINE);
        assert_string_equal(err, "xl.log:2: line too long");
        assert_int_equal(cs_candump_read(&rd, &rec, err, sizeof(err)), CS_CANDUMP_OK);
        assert_int_equal(rec.frame.id, 0x125U);
        fclose(fp);
        free(longer);
    }
    assert_int_equal(cs_candump_read(NULL, &rec, err, sizeof(err)), CS_CANDUMP_E_NULL);
    fp = fopen("/tmp", "r");   /* a directory opens, but reading it is an I/O error */
    assert_non_null(fp);
    cs_candump_reader_init(&rd, fp, "/tmp");
    assert_int_equal(cs_candump_read(&rd, &rec, err, sizeof(err)), CS_CANDUMP_E_IO);
    assert_int_equal(errno, EISDIR);
    fclose(fp);
    cs_candump_reader_init(NULL, NULL, NULL);
}

/* Every line is on disk as soon as cs_candump_write returns (seen through another
 * stream on the same file, as a process reading a log of an interrupted run would). */
static void test_writer_flushes_each_line(void **state)
{
    char path[] = "/tmp/cs_candump_testXXXXXX";
    FILE *w;
    FILE *rdf;
    cs_candump_reader_t rd;
    cs_candump_rec_t rec;
    char err[128];
    unsigned i;
    int fd;
    (void)state;
    fd = mkstemp(path);
    assert_true(fd >= 0);
    w = fdopen(fd, "w");
    assert_non_null(w);
    rdf = fopen(path, "r");
    assert_non_null(rdf);
    cs_candump_reader_init(&rd, rdf, path);
    for (i = 0U; i < 200U; ++i) {
        cs_candump_rec_t r = rec_of(1700000000U + i, i * 7U, 0x100U + i, 0U, 8U,
                                    "\x01\x02\x03\x04\x05\x06\x07\x08");
        assert_int_equal(cs_candump_write(w, &r), CS_CANDUMP_OK);
        clearerr(rdf);
        assert_int_equal(cs_candump_read(&rd, &rec, err, sizeof(err)), CS_CANDUMP_OK);
        assert_int_equal(rec.frame.id, 0x100U + i);
        assert_int_equal(rec.usec, i * 7U);
        assert_int_equal(cs_candump_read(&rd, &rec, err, sizeof(err)), CS_CANDUMP_END);   /* no more yet */
    }
    {
        cs_candump_rec_t bad = rec_of(1U, 1000000U, 0x100U, 0U, 0U, NULL);
        assert_int_equal(cs_candump_write(w, &bad), CS_CANDUMP_E_RECORD);
    }
    fclose(w);
    fclose(rdf);
    remove(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_writer_format),
        cmocka_unit_test(test_parse_accepts),
        cmocka_unit_test(test_parse_rejects),
        cmocka_unit_test(test_reader_file_line),
        cmocka_unit_test(test_writer_flushes_each_line),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
