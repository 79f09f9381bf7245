/* SPDX-License-Identifier: Apache-2.0 */
/* codec_tool.c — test helper: the C side of the cross-checks in test_contract.py and
 * test_log2asc.sh.
 *
 *   hil_codec_tool encode OUT.log   stdin: one message per line, engineering integers
 *       SENSOR_A seq llv rlv vrel_l
 *       SENSOR_B seq vrel_r acc_l acc_r
 *       DAMPER_CMD seq current_l current_r mode endstop_l endstop_r failsafe_l failsafe_r
 *       ECU_STATUS m_mean_l_q16 m_mean_r_q16 m_peak_l_q16 m_peak_r_q16 diag_l diag_r
 *                  peaks_l peaks_r
 *       ECU_CONFIG req_id mode bsky_nspm vo_mmps on_current_ma fallback_ma
 *       ECU_CONFIG_ACK req_id result mode bsky_nspm vo_mmps on_current_ma fallback_ma
 *       RAW id flags len hexdata        (any frame, written as is)
 *     writes each frame with the candump writer (vcan0, 1700000000.000000 + 1 ms each).
 *   hil_codec_tool receive IN.log   runs every frame of a candump log through one cs_rx_t
 *     (all messages subscribed) and prints "<verdict> <MSG> <fields as above>" per frame.
 *   hil_codec_tool frames IN.log    reads a candump log with the C reader and prints each
 *     frame as "id flags len hexdata" (to compare logs written by different tools).
 * Exit status: 0 ok, 1 an encoder refused a line, 2 bad usage or a malformed input line.
 */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cs_candump.h"
#include "cs_frames.h"

static int parse_fields(const char *s, long long *v, int max)
{
    int n = 0;
    char *end;
    while (n < max) {
        long long x = strtoll(s, &end, 0);
        if (end == s) {
            break;
        }
        v[n++] = x;
        s = end;
    }
    return n;
}

static int encode_line(char *line, cs_tx_t *tx, cs_can_frame_t *f)
{
    char name[32];
    long long v[8];
    int n;
    int off = 0;
    cs_fr_status_t st = CS_FR_E_RANGE;
    if (sscanf(line, "%31s%n", name, &off) != 1) {
        return -2;
    }
    if (strcmp(name, "RAW") == 0) {
        char hex[40] = "";
        unsigned long id;
        unsigned flags;
        unsigned len;
        unsigned i;
        int k = sscanf(line + off, "%lx %u %u %39s", &id, &flags, &len, hex);
        if (k < 3 || len > 8U) {
            return -2;
        }
        memset(f, 0, sizeof(*f));
        f->id = (uint32_t)id;
        f->flags = (uint8_t)flags;
        f->len = (uint8_t)len;
        for (i = 0U; i < len && k == 4 && hex[2U * i] != '\0' && hex[2U * i + 1U] != '\0'; ++i) {
            char b[3] = {hex[2U * i], hex[2U * i + 1U], '\0'};
            f->data[i] = (uint8_t)strtoul(b, NULL, 16);
        }
        return 0;
    }
    n = parse_fields(line + off, v, 8);
    if (strcmp(name, "SENSOR_A") == 0 && n == 4) {
        cs_sensor_a_t a = {(uint8_t)v[0], (uint16_t)v[1], (uint16_t)v[2], (uint16_t)v[3]};
        st = cs_enc_sensor_a(&a, f);
    } else if (strcmp(name, "SENSOR_B") == 0 && n == 4) {
        cs_sensor_b_t b = {(uint8_t)v[0], (uint16_t)v[1], (uint16_t)v[2], (uint16_t)v[3]};
        st = cs_enc_sensor_b(&b, f);
    } else if (strcmp(name, "DAMPER_CMD") == 0 && n == 8) {
        cs_damper_cmd_t c;
        c.seq = (uint8_t)v[0];
        c.current_ma[0] = (uint16_t)v[1];
        c.current_ma[1] = (uint16_t)v[2];
        c.mode = (uint8_t)v[3];
        c.endstop[0] = v[4] != 0;
        c.endstop[1] = v[5] != 0;
        c.failsafe[0] = v[6] != 0;
        c.failsafe[1] = v[7] != 0;
        st = cs_enc_damper_cmd(tx, &c, f);
    } else if (strcmp(name, "ECU_STATUS") == 0 && n == 8) {
        cs_ecu_status_t s;
        s.m_mean_q16[0] = (int32_t)v[0];
        s.m_mean_q16[1] = (int32_t)v[1];
        s.m_peak_q16[0] = (int32_t)v[2];
        s.m_peak_q16[1] = (int32_t)v[3];
        s.diag[0] = (uint16_t)v[4];
        s.diag[1] = (uint16_t)v[5];
        s.peaks[0] = (uint8_t)v[6];
        s.peaks[1] = (uint8_t)v[7];
        st = cs_enc_ecu_status(tx, &s, f);
    } else if (strcmp(name, "ECU_CONFIG") == 0 && n == 6) {
        cs_ecu_config_t c = {(uint8_t)v[0], (uint8_t)v[1], (uint32_t)v[2], (uint16_t)v[3],
                             (uint16_t)v[4], (uint16_t)v[5]};
        st = cs_enc_ecu_config(tx, &c, f);
    } else if (strcmp(name, "ECU_CONFIG_ACK") == 0 && n == 7) {
        cs_ecu_config_ack_t a = {(uint8_t)v[0], (uint8_t)v[1], (uint8_t)v[2], (uint32_t)v[3],
                                 (uint16_t)v[4], (uint16_t)v[5], (uint16_t)v[6]};
        st = cs_enc_ecu_config_ack(tx, &a, f);
    } else {
        return -2;
    }
    return (st == CS_FR_OK) ? 0 : -1;
}

static int cmd_encode(const char *path)
{
    FILE *out = fopen(path, "w");
    char line[256];
    cs_tx_t tx;
    unsigned long n = 0UL;
    if (out == NULL) {
        perror(path);
        return 2;
    }
    cs_tx_init(&tx);
    while (fgets(line, (int)sizeof(line), stdin) != NULL) {
        cs_candump_rec_t rec;
        int r;
        if (line[0] == '\n' || line[0] == '#') {
            continue;
        }
        memset(&rec, 0, sizeof(rec));
        r = encode_line(line, &tx, &rec.frame);
        if (r != 0) {
            fprintf(stderr, "stdin: %s: %s", r == -1 ? "refused" : "bad line", line);
            fclose(out);
            return r == -1 ? 1 : 2;
        }
        rec.sec = 1700000000U + (uint64_t)(n / 1000UL);
        rec.usec = (uint32_t)((n % 1000UL) * 1000UL);
        strcpy(rec.ifname, "vcan0");
        if (cs_candump_write(out, &rec) != CS_CANDUMP_OK) {
            fprintf(stderr, "%s: write failed\n", path);
            fclose(out);
            return 1;
        }
        n++;
    }
    return (fclose(out) == 0) ? 0 : 1;
}

static void print_msg(const cs_rx_msg_t *m)
{
    printf(" %s", cs_msg_name(m->msg));
    switch (m->msg) {
    case CS_MSG_SENSOR_A:
        printf(" %u %u %u %u", m->u.sensor_a.seq, m->u.sensor_a.llv, m->u.sensor_a.rlv,
               m->u.sensor_a.vrel_l);
        break;
    case CS_MSG_SENSOR_B:
        printf(" %u %u %u %u", m->u.sensor_b.seq, m->u.sensor_b.vrel_r, m->u.sensor_b.acc_l,
               m->u.sensor_b.acc_r);
        break;
    case CS_MSG_DAMPER_CMD: {
        const cs_damper_cmd_t *c = &m->u.damper_cmd;
        printf(" %u %u %u %u %d %d %d %d", c->seq, c->current_ma[0], c->current_ma[1], c->mode,
               c->endstop[0], c->endstop[1], c->failsafe[0], c->failsafe[1]);
        break;
    }
    case CS_MSG_ECU_STATUS: {
        const cs_ecu_status_t *s = &m->u.ecu_status;
        printf(" %" PRId32 " %" PRId32 " %" PRId32 " %" PRId32 " %u %u %u %u", s->m_mean_q16[0],
               s->m_mean_q16[1], s->m_peak_q16[0], s->m_peak_q16[1], s->diag[0], s->diag[1],
               s->peaks[0], s->peaks[1]);
        break;
    }
    case CS_MSG_ECU_CONFIG: {
        const cs_ecu_config_t *c = &m->u.ecu_config;
        printf(" %u %u %" PRIu32 " %u %u %u", c->req_id, c->mode, c->bsky_nspm, c->vo_mmps,
               c->on_current_ma, c->fallback_ma);
        break;
    }
    case CS_MSG_ECU_CONFIG_ACK:
    default: {
        const cs_ecu_config_ack_t *a = &m->u.ecu_config_ack;
        printf(" %u %u %u %" PRIu32 " %u %u %u", a->req_id, a->result, a->mode, a->bsky_nspm,
               a->vo_mmps, a->on_current_ma, a->fallback_ma);
        break;
    }
    }
}

static int cmd_receive(const char *path)
{
    FILE *in = fopen(path, "r");
    cs_candump_reader_t rd;
    cs_candump_rec_t rec;
    cs_rx_t rx;
    char err[256];
    cs_candump_status_t r;
    if (in == NULL) {
        perror(path);
        return 2;
    }
    cs_candump_reader_init(&rd, in, path);
    cs_rx_init(&rx, CS_RX_SUB_ALL);
    while ((r = cs_candump_read(&rd, &rec, err, sizeof(err))) == CS_CANDUMP_OK) {
        cs_rx_msg_t m;
        cs_rx_verdict_t v = cs_rx_frame(&rx, &rec.frame, &m);
        printf("%s", cs_rx_verdict_name(v));
        if (v == CS_RX_OK || v == CS_RX_OK_GAP || v == CS_RX_E_RANGE) {
            print_msg(&m);
        }
        printf("\n");
    }
    fclose(in);
    if (r == CS_CANDUMP_E_LINE) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    return (r == CS_CANDUMP_END) ? 0 : 1;
}

static int cmd_frames(const char *path)
{
    FILE *in = fopen(path, "r");
    cs_candump_reader_t rd;
    cs_candump_rec_t rec;
    char err[256];
    cs_candump_status_t r;
    if (in == NULL) {
        perror(path);
        return 2;
    }
    cs_candump_reader_init(&rd, in, path);
    while ((r = cs_candump_read(&rd, &rec, err, sizeof(err))) == CS_CANDUMP_OK) {
        unsigned i;
        printf("%" PRIX32 " %u %u ", rec.frame.id, rec.frame.flags, rec.frame.len);
        for (i = 0U; i < rec.frame.len && (rec.frame.flags & CS_CAN_FLAG_RTR) == 0U; ++i) {
            printf("%02X", rec.frame.data[i]);
        }
        printf("\n");
    }
    fclose(in);
    if (r == CS_CANDUMP_E_LINE) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    return (r == CS_CANDUMP_END) ? 0 : 1;
}

int main(int argc, char **argv)
{
    if (argc == 3 && strcmp(argv[1], "frames") == 0) {
        return cmd_frames(argv[2]);
    }
    if (argc == 3 && strcmp(argv[1], "encode") == 0) {
        return cmd_encode(argv[2]);
    }
    if (argc == 3 && strcmp(argv[1], "receive") == 0) {
        return cmd_receive(argv[2]);
    }
    fprintf(stderr, "usage: %s encode OUT.log < table | receive IN.log | frames IN.log\n", argv[0]);
    return 2;
}
