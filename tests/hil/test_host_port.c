/* test_host_port.c — hal/host/hal_host.c: the host HAL port over CAN frames.
 * Sample assembly (a complete sample only when both frames of one SEQ arrived; a half
 * closed by a newer SEQ; SEQ gaps as ticks without fresh data; late halves), the fresh
 * masks in both clocks, DAMPER_CMD answering the SEQ of the sample that completed the
 * control step (and ECU_STATUS after it), ECU_CONFIG accepted / refused with the running
 * set unchanged, and receiver rejections counted under their reason. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>
#include "hal_host.h"
#include "config.h"

#define MAX_SENT 64U

static cs_can_frame_t sent[MAX_SENT];
static uint32_t n_sent;
static hal_host_t host;
static hal_port_t port;
static ecu_t ecu;

static void record(void *ctx, const cs_can_frame_t *f)
{
    (void)ctx;
    if (n_sent < MAX_SENT) {
        sent[n_sent] = *f;
    }
    n_sent++;
}

static int setup_lockstep(void **state)
{
    (void)state;
    n_sent = 0U;
    hal_host_init(&host, &port, HAL_HOST_LOCKSTEP, record, NULL);
    return 0;
}

static int setup_realtime(void **state)
{
    (void)state;
    n_sent = 0U;
    hal_host_init(&host, &port, HAL_HOST_REALTIME, record, NULL);
    return 0;
}

static void sample_counts(uint8_t seq, uint16_t c[HAL_ADC_CHANNELS])
{
    uint32_t ch;
    for (ch = 0U; ch < HAL_ADC_CHANNELS; ch++) {
        c[ch] = (uint16_t)(1000U + (uint32_t)seq * 16U + ch);
    }
}

static void frames(uint8_t seq, cs_can_frame_t *a, cs_can_frame_t *b)
{
    uint16_t c[HAL_ADC_CHANNELS];
    sample_counts(seq, c);
    assert_int_equal(cs_enc_sample(seq, c, a, b), CS_FR_OK);
}

static hal_host_event_t feed_a(uint8_t seq)
{
    cs_can_frame_t a;
    cs_can_frame_t b;
    frames(seq, &a, &b);
    return hal_host_on_frame(&host, &a);
}

static hal_host_event_t feed_b(uint8_t seq)
{
    cs_can_frame_t a;
    cs_can_frame_t b;
    frames(seq, &a, &b);
    return hal_host_on_frame(&host, &b);
}

static uint8_t read_adc(uint16_t c[HAL_ADC_CHANNELS])
{
    return port.adc_read(port.ctx, c);
}

static void test_complete_only_with_both_frames(void **state)
{
    uint16_t c[HAL_ADC_CHANNELS] = { 0U };
    uint16_t want[HAL_ADC_CHANNELS];
    (void)state;
    assert_int_equal(feed_a(7U), HAL_HOST_EV_HALF);
    assert_int_equal(hal_host_ticks_due(&host), 0U);
    assert_int_equal(feed_b(7U), HAL_HOST_EV_SAMPLE);
    assert_int_equal(hal_host_ticks_due(&host), 1U);
    assert_int_equal(read_adc(c), HAL_ADC_ALL_FRESH);
    sample_counts(7U, want);
    assert_memory_equal(c, want, sizeof want);
    assert_int_equal(hal_host_ticks_due(&host), 0U);
    assert_int_equal(host.tick_seq, 7U);
    /* B before A works the same */
    assert_int_equal(feed_b(8U), HAL_HOST_EV_HALF);
    assert_int_equal(feed_a(8U), HAL_HOST_EV_SAMPLE);
    assert_int_equal(read_adc(c), HAL_ADC_ALL_FRESH);
    assert_int_equal(host.samples_complete, 2U);
    assert_int_equal(host.incomplete, 0U);
    assert_int_equal(host.tick_ms, 2U);
}

static void test_half_closed_by_newer_seq(void **state)
{
    uint16_t c[HAL_ADC_CHANNELS] = { 0U };
    (void)state;
    assert_int_equal(feed_a(1U), HAL_HOST_EV_HALF);
    assert_int_equal(feed_b(1U), HAL_HOST_EV_SAMPLE);
    assert_int_equal(read_adc(c), HAL_ADC_ALL_FRESH);
    /* B of 2 lost: A of 3 closes 2 with A only */
    assert_int_equal(feed_a(2U), HAL_HOST_EV_HALF);
    assert_int_equal(feed_a(3U), HAL_HOST_EV_SAMPLE);
    assert_int_equal(hal_host_ticks_due(&host), 1U);
    memset(c, 0, sizeof c);
    assert_int_equal(read_adc(c), HAL_HOST_MASK_A);
    assert_int_equal(c[HAL_CH_LLV], 1000U + 2U * 16U);
    assert_int_equal(c[HAL_CH_VREL_R], 0U);              /* not fresh: left as it was */
    assert_int_equal(host.incomplete, 1U);
    /* the B of 2, late (the receiver takes it: B's own stream is in order) */
    assert_int_equal(feed_b(2U), HAL_HOST_EV_LATE_HALF);
    assert_int_equal(host.late_halves, 1U);
    assert_int_equal(feed_b(3U), HAL_HOST_EV_SAMPLE);
    assert_int_equal(read_adc(c), HAL_ADC_ALL_FRESH);
}

static void test_seq_gap_ticks_stale(void **state)
{
    uint16_t c[HAL_ADC_CHANNELS] = { 0U };
    (void)state;
    (void)feed_a(254U);
    assert_int_equal(feed_b(254U), HAL_HOST_EV_SAMPLE);
    assert_int_equal(read_adc(c), HAL_ADC_ALL_FRESH);
    /* 255, 0, 1 never arrive (wrapping SEQ); 2 does */
    (void)feed_a(2U);
    assert_int_equal(feed_b(2U), HAL_HOST_EV_SAMPLE);
    assert_int_equal(hal_host_ticks_due(&host), 4U);
    assert_int_equal(read_adc(c), 0U);
    assert_int_equal(host.tick_seq, 255U);
    assert_int_equal(read_adc(c), 0U);
    assert_int_equal(read_adc(c), 0U);
    assert_int_equal(host.tick_seq, 1U);
    assert_int_equal(hal_host_ticks_due(&host), 1U);
    assert_int_equal(read_adc(c), HAL_ADC_ALL_FRESH);
    assert_int_equal(host.tick_seq, 2U);
    assert_int_equal(host.missing_ticks, 3U);
    assert_int_equal(host.rx.counts[CS_MSG_SENSOR_A].lost, 3U);
}

static void test_rejections_counted(void **state)
{
    cs_can_frame_t a;
    cs_can_frame_t b;
    cs_can_frame_t bad;
    (void)state;
    frames(3U, &a, &b);
    bad = a;
    bad.data[0] = (uint8_t)(bad.data[0] ^ 1U);
    assert_int_equal(hal_host_on_frame(&host, &bad), HAL_HOST_EV_REJECTED);
    assert_int_equal(host.rx.counts[CS_MSG_SENSOR_A].bad_crc, 1U);
    assert_int_equal(hal_host_on_frame(&host, &a), HAL_HOST_EV_HALF);
    assert_int_equal(hal_host_on_frame(&host, &a), HAL_HOST_EV_REJECTED);  /* repeat */
    assert_int_equal(host.rx.counts[CS_MSG_SENSOR_A].repeated, 1U);
    bad = b;
    bad.len = 7U;
    assert_int_equal(hal_host_on_frame(&host, &bad), HAL_HOST_EV_REJECTED);
    assert_int_equal(host.rx.counts[CS_MSG_SENSOR_B].bad_dlc, 1U);
    bad = b;
    bad.id = 0x123U;
    assert_int_equal(hal_host_on_frame(&host, &bad), HAL_HOST_EV_REJECTED);
    assert_int_equal(host.rx.unknown_id, 1U);
    assert_int_equal(hal_host_on_frame(&host, NULL), HAL_HOST_EV_REJECTED);
    assert_int_equal(hal_host_on_frame(&host, &b), HAL_HOST_EV_SAMPLE);
    /* a DAMPER_CMD on the bus is not for the ECU */
    {
        cs_tx_t tx;
        cs_damper_cmd_t cmd;
        cs_can_frame_t f;
        memset(&cmd, 0, sizeof cmd);
        cs_tx_init(&tx);
        assert_int_equal(cs_enc_damper_cmd(&tx, &cmd, &f), CS_FR_OK);
        assert_int_equal(hal_host_on_frame(&host, &f), HAL_HOST_EV_IGNORED);
        assert_int_equal(host.rx.ignored, 1U);
    }
}

static void test_realtime_fresh_masks(void **state)
{
    uint16_t c[HAL_ADC_CHANNELS] = { 0U };
    (void)state;
    assert_int_equal(read_adc(c), 0U);
    assert_int_equal(feed_a(5U), HAL_HOST_EV_HALF);
    assert_int_equal(read_adc(c), HAL_HOST_MASK_A);
    assert_int_equal(c[HAL_CH_RLV], 1000U + 5U * 16U + 1U);
    assert_int_equal(read_adc(c), 0U);                    /* cleared by the read */
    assert_int_equal(feed_b(5U), HAL_HOST_EV_HALF);
    assert_int_equal(read_adc(c), HAL_HOST_MASK_B);
    assert_int_equal(feed_a(6U), HAL_HOST_EV_HALF);
    assert_int_equal(feed_b(6U), HAL_HOST_EV_HALF);
    assert_int_equal(read_adc(c), HAL_ADC_ALL_FRESH);
    assert_int_equal(host.tick_seq, 6U);
    assert_int_equal(hal_host_ticks_due(&host), 0U);
}

static bool decode(const cs_can_frame_t *f, cs_rx_msg_t *m)
{
    cs_rx_t rx;
    cs_rx_verdict_t v;
    cs_rx_init(&rx, (uint32_t)CS_RX_SUB_ALL);
    v = cs_rx_frame(&rx, f, m);
    return (v == CS_RX_OK) || (v == CS_RX_OK_GAP);
}

static void test_damper_cmd_answers_seq(void **state)
{
    uint32_t k;
    cs_rx_msg_t m;
    (void)state;
    ecu_init(&ecu, &port);
    for (k = 0U; k < 10U; k++) {
        uint8_t seq = (uint8_t)(100U + k);
        (void)feed_a(seq);
        assert_int_equal(feed_b(seq), HAL_HOST_EV_SAMPLE);
        while (hal_host_ticks_due(&host) > 0U) {
            ecu_tick(&ecu);
        }
        if (k == 4U) {
            assert_int_equal(n_sent, 2U);                 /* after the fifth sample */
        }
    }
    assert_int_equal(n_sent, 4U);
    assert_true(decode(&sent[0], &m));
    assert_int_equal(m.msg, CS_MSG_DAMPER_CMD);
    assert_int_equal(m.u.damper_cmd.seq, 104U);
    assert_true(decode(&sent[1], &m));
    assert_int_equal(m.msg, CS_MSG_ECU_STATUS);
    assert_true(decode(&sent[2], &m));
    assert_int_equal(m.msg, CS_MSG_DAMPER_CMD);
    assert_int_equal(m.u.damper_cmd.seq, 109U);
    assert_int_equal(m.u.damper_cmd.mode, CS_MODE_HSAC);
    assert_int_equal(m.u.damper_cmd.current_ma[0], host.diag.current_ma[0]);
    assert_int_equal(m.u.damper_cmd.current_ma[1], host.current_ma[1]);
    assert_int_equal(cs_frame_counter(&sent[2]), 1U);     /* second DAMPER_CMD */
    assert_int_equal(host.writes[0], 3U);                  /* init + 2 control steps */
    assert_int_equal(host.diag_count, 2U);
}

/* Set len bits at start (little-endian bit numbering of the DBC) and re-seal. */
static void set_bits(cs_can_frame_t *f, uint32_t start, uint32_t len, uint32_t value)
{
    uint32_t i;
    for (i = 0U; i < len; i++) {
        uint32_t bit = start + i;
        uint8_t mask = (uint8_t)(1U << (bit % 8U));
        if (((value >> i) & 1U) != 0U) {
            f->data[bit / 8U] = (uint8_t)(f->data[bit / 8U] | mask);
        } else {
            f->data[bit / 8U] = (uint8_t)(f->data[bit / 8U] & (uint8_t)~mask);
        }
    }
    cs_frame_seal(f);
}

static void config_frame(cs_tx_t *tx, uint8_t req_id, cs_can_frame_t *f)
{
    cs_ecu_config_t c;
    c.req_id = req_id;
    c.mode = (uint8_t)CS_MODE_SA;
    c.bsky_nspm = 90000U;
    c.vo_mmps = 1000U;
    c.on_current_ma = 1500U;
    c.fallback_ma = 500U;
    assert_int_equal(cs_enc_ecu_config(tx, &c, f), CS_FR_OK);
}

static void test_config_accepted_and_refused(void **state)
{
    cs_tx_t tx;
    cs_can_frame_t f;
    cs_rx_msg_t m;
    cs_config_t custom;
    cs_config_t before;
    (void)state;
    ecu_init(&ecu, &port);
    custom = ecu.config;
    custom.k_f_n_per_a = 1500U;                 /* a K_F that must survive the request */
    assert_int_equal(ecu_configure(&ecu, &custom), CS_OK);
    cs_tx_init(&tx);
    assert_int_equal(hal_host_configure(&host, &ecu), CS_E_NULL);   /* nothing pending */
    assert_int_equal(n_sent, 0U);

    config_frame(&tx, 5U, &f);
    assert_int_equal(hal_host_on_frame(&host, &f), HAL_HOST_EV_CONFIG);
    assert_int_equal(hal_host_configure(&host, &ecu), CS_OK);
    assert_int_equal(ecu.config.mode, CS_MODE_SA);
    assert_int_equal(ecu.config.bsky_nspm, 90000U);
    assert_int_equal(ecu.config.vo_mmps, 1000U);
    assert_int_equal(ecu.config.on_current_ma, 1500U);
    assert_int_equal(ecu.config.fallback_ma, 500U);
    assert_int_equal(ecu.config.k_f_n_per_a, 1500U);
    assert_int_equal(n_sent, 1U);
    assert_true(decode(&sent[0], &m));
    assert_int_equal(m.msg, CS_MSG_ECU_CONFIG_ACK);
    assert_int_equal(m.u.ecu_config_ack.req_id, 5U);
    assert_int_equal(m.u.ecu_config_ack.result, CS_OK);
    assert_int_equal(m.u.ecu_config_ack.bsky_nspm, 90000U);
    assert_int_equal(m.u.ecu_config_ack.fallback_ma, 500U);
    assert_int_equal(hal_host_configure(&host, &ecu), CS_E_NULL);   /* answered once */

    /* b_sky raw 2 = 500 N*s/m, below the range: refused, nothing changes */
    before = ecu.config;
    config_frame(&tx, 6U, &f);
    set_bits(&f, 6U, 12U, 2U);
    set_bits(&f, 0U, 3U, (uint32_t)CS_MODE_OFF);
    assert_int_equal(hal_host_on_frame(&host, &f), HAL_HOST_EV_CONFIG_BAD);
    assert_int_equal(host.rx.counts[CS_MSG_ECU_CONFIG].out_of_range, 1U);
    assert_int_equal(hal_host_configure(&host, &ecu), CS_E_BSKY);
    assert_memory_equal(&ecu.config, &before, sizeof before);
    assert_true(decode(&sent[1], &m));
    assert_int_equal(m.u.ecu_config_ack.req_id, 6U);
    assert_int_equal(m.u.ecu_config_ack.result, CS_E_BSKY);
    assert_int_equal(m.u.ecu_config_ack.mode, CS_MODE_SA);      /* the old set */
    assert_int_equal(m.u.ecu_config_ack.bsky_nspm, 90000U);

    /* mode 6: CS_E_MODE */
    config_frame(&tx, 7U, &f);
    set_bits(&f, 0U, 3U, 6U);
    assert_int_equal(hal_host_on_frame(&host, &f), HAL_HOST_EV_CONFIG_BAD);
    assert_int_equal(hal_host_configure(&host, &ecu), CS_E_MODE);
    /* fallback 2500 mA: CS_E_CURRENT */
    config_frame(&tx, 8U, &f);
    set_bits(&f, 40U, 8U, 250U);
    assert_int_equal(hal_host_on_frame(&host, &f), HAL_HOST_EV_CONFIG_BAD);
    assert_int_equal(hal_host_configure(&host, &ecu), CS_E_CURRENT);
    /* V_o 0: CS_E_VO */
    config_frame(&tx, 9U, &f);
    set_bits(&f, 18U, 14U, 0U);
    assert_int_equal(hal_host_on_frame(&host, &f), HAL_HOST_EV_CONFIG_BAD);
    assert_int_equal(hal_host_configure(&host, &ecu), CS_E_VO);
    /* only a reserved bit: refused with CS_E_MODE */
    config_frame(&tx, 10U, &f);
    set_bits(&f, 4U, 1U, 1U);
    assert_int_equal(hal_host_on_frame(&host, &f), HAL_HOST_EV_CONFIG_BAD);
    assert_int_equal(hal_host_configure(&host, &ecu), CS_E_MODE);
    assert_memory_equal(&ecu.config, &before, sizeof before);
    assert_int_equal(n_sent, 6U);
    /* a bad CRC is not answered */
    config_frame(&tx, 11U, &f);
    f.data[7] = (uint8_t)(f.data[7] ^ 0xFFU);
    assert_int_equal(hal_host_on_frame(&host, &f), HAL_HOST_EV_REJECTED);
    assert_int_equal(hal_host_configure(&host, &ecu), CS_E_NULL);
    assert_int_equal(n_sent, 6U);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_complete_only_with_both_frames, setup_lockstep),
        cmocka_unit_test_setup(test_half_closed_by_newer_seq, setup_lockstep),
        cmocka_unit_test_setup(test_seq_gap_ticks_stale, setup_lockstep),
        cmocka_unit_test_setup(test_rejections_counted, setup_lockstep),
        cmocka_unit_test_setup(test_realtime_fresh_masks, setup_realtime),
        cmocka_unit_test_setup(test_damper_cmd_answers_seq, setup_lockstep),
        cmocka_unit_test_setup(test_config_accepted_and_refused, setup_lockstep),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
