// SPDX-License-Identifier: Apache-2.0
// loop_log.cpp — hil_loop_log: writes candump logs for the replay and VM tests.
//
//   hil_loop_log OUT.log N [--iface NAME] [--sensors-only] [--config-at K] [--tamper I]
//
// Default: runs N samples of the synthetic test plant (hil_test_plant.hpp) against the
// lockstep EcuNode over an InprocBus, with a logger endpoint recording every frame both
// ways in bus order; sample k is stamped 1700000000 s + k ms (simulated time).
// --config-at K: an ECU_CONFIG (mode NJ, b_sky 90000, V_o 100) is sent before sample K.
// --tamper I: the I-th DAMPER_CMD (0-based) is logged with CURRENT_L changed by 1 mA, re-sealed
//             (a log the firmware does not reproduce).
// --sensors-only: only the SENSOR frames, no ECU (for canplayer), 1 ms apart.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "cabsusp/hil/ecu_node.hpp"
#include "cs_candump.h"
#include "hil_test_plant.hpp"

using namespace cabsusp::hil;
using namespace hil_test;
using namespace std::chrono_literals;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: hil_loop_log OUT.log N [--iface NAME] [--sensors-only] "
                         "[--config-at K] [--tamper I]\n");
    return 2;
  }
  const char* out = argv[1];
  const long n = std::atol(argv[2]);
  std::string iface = "vcan0";
  bool sensors_only = false;
  long config_at = -1, tamper = -1;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--iface" && i + 1 < argc) iface = argv[++i];
    else if (a == "--sensors-only") sensors_only = true;
    else if (a == "--config-at" && i + 1 < argc) config_at = std::atol(argv[++i]);
    else if (a == "--tamper" && i + 1 < argc) tamper = std::atol(argv[++i]);
    else {
      std::fprintf(stderr, "hil_loop_log: bad argument '%s'\n", a.c_str());
      return 2;
    }
  }
  std::FILE* fp = std::fopen(out, "w");
  if (fp == nullptr) {
    std::perror(out);
    return 1;
  }
  InprocBus bus;
  auto plant = bus.endpoint();
  auto ecu_end = bus.endpoint();
  auto logger = bus.endpoint();
  EcuNode node(*ecu_end);
  long cmd_index = 0;
  auto log_frame = [&](const cs_can_frame_t& f, long k) {
    cs_candump_rec_t r{};
    const long long us = static_cast<long long>(k) * 1000;
    r.sec = 1700000000ULL + static_cast<unsigned long long>(us / 1000000);
    r.usec = static_cast<std::uint32_t>(us % 1000000);
    std::snprintf(r.ifname, sizeof r.ifname, "%s", iface.c_str());
    r.frame = f;
    if (f.id == CS_CAN_ID_DAMPER_CMD && cmd_index++ == tamper) {
      const unsigned raw = f.data[0] | (f.data[1] << 8);
      const unsigned cur = raw > 0u ? raw - 1u : raw + 1u;
      r.frame.data[0] = static_cast<std::uint8_t>(cur);
      r.frame.data[1] = static_cast<std::uint8_t>(cur >> 8);
      cs_frame_seal(&r.frame);
    }
    if (cs_candump_write(fp, &r) != CS_CANDUMP_OK) {
      std::fprintf(stderr, "hil_loop_log: write failed\n");
      std::exit(1);
    }
  };
  cs_tx_t tool;
  cs_tx_init(&tool);
  for (long k = 0; k < n; ++k) {
    if (k == config_at) {
      cs_ecu_config_t req{};
      req.req_id = 1;
      req.mode = CS_MODE_NJ;
      req.bsky_nspm = 90000;
      req.vo_mmps = 100;
      req.on_current_ma = 1000;
      req.fallback_ma = 1000;
      cs_can_frame_t f;
      cs_enc_ecu_config(&tool, &req, &f);
      plant->send(f);
    }
    send_sample(*plant, static_cast<std::uint8_t>(k), counts_at(k));
    if (!sensors_only) {
      while (node.poll(0ns)) {
      }
    }
    while (auto f = logger->receive(0ns)) log_frame(*f, k);
    while (plant->receive(0ns)) {
    }
  }
  std::fclose(fp);
  return 0;
}
