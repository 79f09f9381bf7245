// SPDX-License-Identifier: Apache-2.0
// plant_hil.cpp — `cabsusp-plant hil`: the plant node alone on a SocketCAN bus, the ECU being
// elsewhere (cabsusp-ecu, or a real ECU on can0). plant/app/cabsusp_plant.cpp owns the CLI and
// calls this when hil/ is part of the build (hil/CMakeLists.txt adds this file and the node
// library to the cabsusp-plant program); the plant library stays free of CAN.
// Exit status: 0 ok, 1 the run failed (or was interrupted), 2 bad usage or bad input.
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <memory>
#include <string>

#include "cabsusp/hil/plant_cli.hpp"
#include "cabsusp/hil/plant_node.hpp"
#include "cabsusp/hil/transport.hpp"
#include "cabsusp/plant/errors.hpp"
#include "cabsusp/plant/stop_signals.hpp"

int cabsusp_plant_hil_main(int argc, char** argv);

namespace {

namespace ch = cabsusp::hil;

const char* const kUsage =
    "usage: cabsusp-plant hil --bus vcan0 --scenario S [--params P] [--realtime]\n"
    "                         [--controller stock|off|on|sa|nj|hsac] [--bsky N --vo V]\n"
    "                         [--duration S] [--speed-mph V] [--sleeper-mass-kg M]\n"
    "                         [--trace-format csv|npy] [--integrator cvode|erk]\n"
    "                         [--rtol X] [--timeout-ms N] [--out DIR]\n"
    "       cabsusp-plant hil --check ...   (validate the options and files; no bus opened)\n"
    "\n"
    "The plant as a node on a SocketCAN bus: configures the ECU there (ECU_CONFIG/ACK), then\n"
    "sends SENSOR_A/B at 1 kHz and applies the DAMPER_CMDs, lockstep (waiting for each\n"
    "control step's answer) or --realtime. With --out, DIR/bus.log and DIR/trace.csv as\n"
    "cabsusp-hil run writes them (as .partial files, renamed when the run succeeds; a run\n"
    "that fails or is stopped by a signal leaves the files there before as they were). The\n"
    "ECU runs elsewhere (cabsusp-ecu --bus vcan0).\n"
    "Exit status: 0 ok; 1 the run failed or was stopped by a signal; 2 bad usage or bad\n"
    "input (the option, or FILE:KEY: what), nothing written.\n"
    "\n"
    "options:\n";

std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;
extern "C" void plant_hil_on_signal(int sig) {
  g_signal = sig;
  g_stop.store(true);
}

}  // namespace

int cabsusp_plant_hil_main(int argc, char** argv) {
  ch::HilCli cli;
  try {
    cli = ch::parse_hil_cli(argc, argv, 1);
    if (cli.help) {
      std::fputs(kUsage, stdout);
      std::fputs(ch::hil_cli_options(ch::HilProgram::plant_hil).c_str(), stdout);
      return 0;
    }
    if (cli.ecu.kf_n_per_a || cli.ecu.endstop_zone_um || cli.ecu.sched_scale_q16) {
      throw ch::HilUsage("options --kf, --endstop-zone-mm and --schedule-scale: settings of "
                         "the ECU node, which runs elsewhere: give them to cabsusp-ecu (or use "
                         "cabsusp-hil run, which has both nodes)");
    }
    if (cli.bus == "inproc") {
      throw ch::HilUsage("option --bus: inproc needs both nodes in one process (cabsusp-hil run); "
                         "give a SocketCAN interface");
    }
    if (cli.check) {
      // All but the bus: opening it would need the interface up and an ECU there.
      ch::check_plant_node_config(cli.node);
      std::printf("cabsusp-plant hil: check ok: scenario %s, params %s, controller %s, %.3f s, "
                  "bus %s not opened%s\n",
                  cli.node.scenario.name.c_str(), cli.node.params.name.c_str(),
                  ch::controller_name(cli.node.controller),
                  cli.node.duration_s >= 0.0 ? cli.node.duration_s : cli.node.scenario.duration_s,
                  cli.bus.c_str(), ch::scenario_overrides_field(cli.overrides).c_str());
      return 0;
    }
  } catch (const ch::HilUsage& e) {
    std::fprintf(stderr, "cabsusp-plant hil: %s\n%s%s", e.what(), kUsage,
                 ch::hil_cli_options(ch::HilProgram::plant_hil).c_str());
    return 2;
  } catch (const cabsusp::plant::InputError& e) {
    std::fprintf(stderr, "cabsusp-plant hil: %s\n", e.what());
    return 2;
  }
  try {
    cabsusp::plant::install_stop_handler(plant_hil_on_signal);
    std::unique_ptr<ch::Transport> bus = ch::open_socketcan(cli.bus);
    ch::PlantNode node(*bus, cli.node);
    const ch::PlantNodeResult r = node.run(g_stop);
    if (r.status == ch::PlantNodeResult::Status::ok) node.commit();
    const ch::PlantNodeStats& s = node.stats();
    std::printf("cabsusp-plant hil: %s bus=%s %s sim_s=%.3f wall_s=%.3f rtf=%.2f bump_stop_impacts=%ld %s "
                "rtt_median_us=%.1f rtt_p99_us=%.1f%s\n",
                r.status == ch::PlantNodeResult::Status::ok ? "ok" : "FAILED", cli.bus.c_str(),
                cli.node.realtime ? "realtime" : "lockstep", s.sim_s, s.wall_s,
                s.wall_s > 0 ? s.sim_s / s.wall_s : 0.0, s.bump_impacts, s.fault_report().c_str(),
                ch::percentile(s.rtt_us, 50.0), ch::percentile(s.rtt_us, 99.0),
                ch::scenario_overrides_field(cli.overrides).c_str());
    if (r.status != ch::PlantNodeResult::Status::ok) {
      const std::string by = g_signal ? " by " + cabsusp::plant::signal_text(g_signal) : "";
      const std::string kept = node.partial_files().empty()
                                   ? ""
                                   : "; " + node.partial_files() + " hold the run up to there (the files there "
                                                                   "before are left as they were)";
      std::fprintf(stderr, "cabsusp-plant hil: %s%s%s\n", r.message.c_str(), by.c_str(), kept.c_str());
      return 1;
    }
    const std::string lost = cabsusp::plant::stdout_error();
    if (!lost.empty()) {
      std::fprintf(stderr, "cabsusp-plant hil: stdout: %s (the summary is lost; the files are written)\n",
                   lost.c_str());
      return 1;
    }
    return 0;
  } catch (const cabsusp::plant::InputError& e) {
    std::fprintf(stderr, "cabsusp-plant hil: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cabsusp-plant hil: run failed: %s\n", e.what());
    return 1;
  }
}
