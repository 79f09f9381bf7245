// SPDX-License-Identifier: Apache-2.0
// cabsusp-ecu — the firmware (ECU task) behind the host HAL port, on a CAN bus.
//
//   cabsusp-ecu --bus vcan0|can0|inproc [--realtime] [--quiet]
//               [--kf N] [--endstop-zone-mm Z] [--schedule-scale X]
//
// --kf, --endstop-zone-mm, --schedule-scale: the build-time settings (not on CAN) the
// firmware runs with, as cabsusp-hil run takes them (ecu_node.hpp parse_ecu_build_option).
// Lockstep (default): one ecu_tick() per sample received (SENSOR_A + SENSOR_B of one SEQ),
// DAMPER_CMD + ECU_STATUS on every fifth. --realtime: ticks on its own 1 kHz clock.
// SIGINT/SIGTERM stop it cleanly; on exit it prints its statistics on stdout.
// Exit status: 0 stopped by a signal after a clean run, 1 a bus failure, 2 bad usage.
#include <csignal>
#include <cstdio>
#include <cerrno>
#include <cstring>
#include <set>
#include <stdexcept>
#include <string>

#include "cabsusp/hil/ecu_node.hpp"
#include "cabsusp/hil/transport.hpp"
#include "cabsusp/plant/stop_signals.hpp"

namespace {

std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_signal(int sig) {
  g_signal = sig;
  g_stop.store(true);
}

void usage(std::FILE* out) {
  std::fprintf(out,
               "usage: cabsusp-ecu --bus IFACE|inproc [--realtime] [--quiet]\n"
               "                   [--kf N] [--endstop-zone-mm Z] [--schedule-scale X]\n"
               "  The cabsusp firmware behind the host HAL port, on a CAN bus.\n"
               "  --bus IFACE   SocketCAN interface (vcan0, can0, ...); 'inproc' is accepted\n"
               "                for symmetry with cabsusp-hil, but an in-process bus is only\n"
               "                reachable from inside one process: the node then waits for\n"
               "                a signal with nothing to talk to\n"
               "  --realtime    tick on the node's own 1 kHz clock (absolute-time sleeps)\n"
               "                instead of once per received sample (lockstep, default)\n"
               "  Either way a silence on the bus is measured by the frames' arrival times\n"
               "  as well as by the 8-bit SEQ, so samples lost in any number (256 as well as\n"
               "  5) make the inputs stale and the sides go to their fail-safe current.\n"
               "  --quiet       no statistics on exit\n"
               "%s"
               "  A signal that would end it (SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGQUIT, ...) stops\n"
               "  the node; it prints its statistics and exits 0.\n"
               "  Exit status: 0 stopped by a signal after a clean run; 1 a bus failure (or the\n"
               "  statistics could not be printed); 2 bad usage (an unknown option, one given\n"
               "  twice, a bad interface name or build value).\n",
               cabsusp::hil::kEcuBuildOptionsHelp);
}

void print_counts(const char* name, const cs_rx_counts_t& c) {
  std::printf("%-12s accepted %u gaps %u lost %u | rejected: dlc %u crc %u range %u "
              "repeat %u late %u\n",
              name, c.accepted, c.gaps, c.lost, c.bad_dlc, c.bad_crc, c.out_of_range,
              c.repeated, c.late);
}

}  // namespace

int main(int argc, char** argv) {
  std::string bus_name;
  bool realtime = false;
  bool quiet = false;
  cabsusp::hil::EcuBuild build;
  std::set<std::string> seen;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      usage(stdout);
      return 0;
    }
    const bool build_option = cabsusp::hil::is_ecu_build_option(a);
    if ((a == "--bus" || a == "--realtime" || a == "--quiet" || build_option) && !seen.insert(a).second) {
      std::fprintf(stderr, "cabsusp-ecu: option %s given twice\n", a.c_str());
      usage(stderr);
      return 2;
    }
    if ((a == "--bus" || build_option) && i + 1 >= argc) {
      std::fprintf(stderr, "cabsusp-ecu: option %s needs a value\n", a.c_str());
      usage(stderr);
      return 2;
    }
    if (a == "--bus") {
      bus_name = argv[++i];
      if (bus_name.empty() || bus_name.size() >= 16 || bus_name.find_first_of(" \t/") != std::string::npos) {
        std::fprintf(stderr, "cabsusp-ecu: --bus: bad interface name '%s' (1..15 characters, no blanks)\n",
                     bus_name.c_str());
        usage(stderr);
        return 2;
      }
    } else if (build_option) {
      try {
        cabsusp::hil::parse_ecu_build_option(a, argv[++i], build);
      } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "cabsusp-ecu: %s\n", e.what());
        usage(stderr);
        return 2;
      }
    } else if (a == "--realtime") {
      realtime = true;
    } else if (a == "--quiet") {
      quiet = true;
    } else {
      std::fprintf(stderr, "cabsusp-ecu: bad argument '%s'\n", a.c_str());
      usage(stderr);
      return 2;
    }
  }
  if (bus_name.empty()) {
    std::fprintf(stderr, "cabsusp-ecu: --bus is required\n");
    usage(stderr);
    return 2;
  }

  // Every signal that would end the program stops it cleanly (SIGINT, SIGTERM, SIGHUP,
  // SIGPIPE, ...: plant/stop_signals.hpp), with its statistics.
  cabsusp::plant::install_stop_handler(on_signal);

  using cabsusp::hil::EcuNode;
  std::unique_ptr<cabsusp::hil::InprocBus> inproc;
  std::unique_ptr<cabsusp::hil::Transport> bus;
  int status = 0;
  try {
    if (bus_name == "inproc") {
      std::fprintf(stderr,
                   "cabsusp-ecu: note: --bus inproc: an in-process bus has no other node in "
                   "this process; waiting for SIGINT/SIGTERM (use cabsusp-hil run --bus "
                   "inproc for a closed loop)\n");
      inproc = std::make_unique<cabsusp::hil::InprocBus>();
      bus = inproc->endpoint();
    } else {
      bus = cabsusp::hil::open_socketcan(bus_name);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cabsusp-ecu: %s\n", e.what());
    return 1;
  }

  // A live bus: the source may not wait for the answers, so the ECU measures silences by
  // the frames' arrival times as well as by the SEQ (ecu_node.hpp "Frame times").
  EcuNode node(*bus, realtime ? EcuNode::Clock::realtime : EcuNode::Clock::lockstep,
               EcuNode::FrameTime::arrival);
  node.apply_build(build);  // in range: checked by parse_ecu_build_option
  if (!quiet) {
    const std::string b = cabsusp::hil::ecu_build_options(build);
    std::fprintf(stderr, "cabsusp-ecu: on %s, %s%s%s\n", bus->name().c_str(),
                 realtime ? "real time (1 kHz)" : "lockstep", b.empty() ? "" : ", built with ",
                 b.c_str());
  }
  try {
    node.run(g_stop);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cabsusp-ecu: %s\n", e.what());
    status = 1;
  }
  if (!quiet) {
    const cabsusp::hil::EcuNodeStats& s = node.stats();
    std::printf("cabsusp-ecu: stopped (%s)%s\n", status == 0 ? "signal" : "bus failure",
                g_signal ? (": " + cabsusp::plant::signal_text(g_signal)).c_str() : "");
    std::printf("samples %llu control_steps %llu incomplete %llu late_halves %llu "
                "missing_ticks %llu configs_applied %llu configs_refused %llu "
                "deadline_misses %llu tx_frames %llu\n",
                static_cast<unsigned long long>(s.samples),
                static_cast<unsigned long long>(s.control_steps),
                static_cast<unsigned long long>(s.incomplete_samples),
                static_cast<unsigned long long>(s.late_halves),
                static_cast<unsigned long long>(s.missing_ticks),
                static_cast<unsigned long long>(s.configs_applied),
                static_cast<unsigned long long>(s.configs_refused),
                static_cast<unsigned long long>(s.deadline_misses),
                static_cast<unsigned long long>(s.tx_frames));
    print_counts("SENSOR_A", s.rx.counts[CS_MSG_SENSOR_A]);
    print_counts("SENSOR_B", s.rx.counts[CS_MSG_SENSOR_B]);
    print_counts("ECU_CONFIG", s.rx.counts[CS_MSG_ECU_CONFIG]);
    std::printf("other        unknown_id %u bad_kind %u ignored %u\n", s.rx.unknown_id,
                s.rx.bad_kind, s.rx.ignored);
    const std::string lost = cabsusp::plant::stdout_error();
    if (!lost.empty()) {
      std::fprintf(stderr, "cabsusp-ecu: stdout: %s (statistics lost)\n", lost.c_str());
      status = 1;
    }
  }
  return status;
}
