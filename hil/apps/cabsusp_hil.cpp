// SPDX-License-Identifier: Apache-2.0
// cabsusp-hil — the closed loop in one process: the firmware (EcuNode) and the plant
// (PlantNode) on one bus, in-process or SocketCAN, each node on its own endpoint; each on
// its own thread, except lockstep in-process, where the plant's thread runs the ECU
// whenever it waits for its answer.
// Exit status: 0 ok, 1 the run failed (or was interrupted), 2 bad usage or bad input.
#include <pthread.h>
#include <signal.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <thread>

#include "cabsusp/hil/ecu_node.hpp"
#include "cabsusp/hil/plant_cli.hpp"
#include "cabsusp/hil/plant_node.hpp"
#include "cabsusp/hil/transport.hpp"
#include "cabsusp/plant/errors.hpp"
#include "cabsusp/plant/stop_signals.hpp"

namespace ch = cabsusp::hil;
namespace cp = cabsusp::plant;

namespace {

const char* const kUsage =
    "usage: cabsusp-hil run --scenario S [--controller stock|off|on|sa|nj|hsac] [--bsky N --vo V]\n"
    "                       [--kf N] [--endstop-zone-mm Z] [--schedule-scale X]\n"
    "                       [--params P] [--bus inproc|vcan0] [--realtime] [--duration S]\n"
    "                       [--road-seed N] [--speed-mph V] [--sleeper-mass-kg M]\n"
    "                       [--trace-format csv|npy] [--integrator cvode|erk]\n"
    "                       [--rtol X] [--timeout-ms N] --out DIR\n"
    "       cabsusp-hil run --check ...   (validate the options and files only)\n"
    "       cabsusp-hil --help\n"
    "\n"
    "run  starts the ECU node (the firmware behind the host HAL port) and the plant node on one\n"
    "     bus (inproc: an in-process queue, two endpoints; vcan0/can0: two SocketCAN sockets),\n"
    "     writes DIR/bus.log (candump format, every frame both ways) and DIR/trace.csv (the\n"
    "     trace of `cabsusp-plant run` plus the commanded currents and the ECU_STATUS values)\n"
    "     and prints one summary line. Lockstep by default (deterministic: the same log over\n"
    "     every transport); --realtime paces the plant to the wall clock. Both files are\n"
    "     written as DIR/bus.log.partial and DIR/trace.csv.partial and renamed when the run\n"
    "     succeeds. A signal that would end the program (SIGINT, SIGTERM, SIGHUP, SIGPIPE,\n"
    "     SIGQUIT, ...) stops both nodes: the .partial files are whole, both up to the same\n"
    "     sample, and the bus.log and trace.csv there before are left as they were; so are\n"
    "     they when the run fails (a write that fails, e.g. a full disk, is cut back off its\n"
    "     file and the other file cut back to the same sample). A file there that is a\n"
    "     device or a FIFO is written as it is, a symbolic link followed (cabsusp-plant\n"
    "     --help, --out).\n"
    "exit status: 0 ok; 1 the run failed or was stopped by a signal (or the summary could\n"
    "     not be printed); 2 bad usage or bad input (the option, or FILE:KEY: what), nothing\n"
    "     written.\n"
    "\n"
    "options:\n";

// The summary's ecu_build=: "default", or the build options given, one token
// ("kf:1400,schedule-scale:1.5" for --kf 1400 --schedule-scale 1.5), which a replay of
// the bus.log through the firmware (cabsusp-replay --ecu) needs too.
std::string build_field(const ch::EcuBuild& build) {
  std::string opts = ch::ecu_build_options(build);
  if (opts.empty()) return "default";
  std::string out;
  std::size_t i = 0;
  bool name = true;
  while (i < opts.size()) {
    const std::size_t sp = std::min(opts.find(' ', i), opts.size());
    const std::string tok = opts.substr(i, sp - i);
    out += name ? (out.empty() ? "" : ",") + tok.substr(2) + ":" : tok;
    name = !name;
    i = sp + 1;
  }
  return out;
}

struct Usage : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the stop flag is set from a signal thread");

// The stop signals (plant/stop_signals.hpp) are blocked in every thread; this one waits
// for them and sets g_stop (the first one is reported). A write to a closed stdout then
// gets EPIPE instead of killing the process.
class SignalWatch {
 public:
  SignalWatch() : set_(cp::stop_signal_set()) {
    pthread_sigmask(SIG_BLOCK, &set_, nullptr);
    thread_ = std::thread([this] {
      const struct timespec slice = {0, 50000000};
      while (!done_.load()) {
        const int s = sigtimedwait(&set_, nullptr, &slice);
        if (s > 0) {
          int none = 0;
          signal_.compare_exchange_strong(none, s);
          g_stop.store(true);
        }
      }
    });
  }
  ~SignalWatch() {
    done_.store(true);
    thread_.join();
  }
  SignalWatch(const SignalWatch&) = delete;
  SignalWatch& operator=(const SignalWatch&) = delete;
  int signal() const { return signal_.load(); }

 private:
  sigset_t set_{};
  std::atomic<bool> done_{false};
  std::atomic<int> signal_{0};
  std::thread thread_;
};

int cmd_run(int argc, char** argv) {
  ch::HilCli cli;
  try {
    cli = ch::parse_hil_cli(argc, argv, 2);
  } catch (const ch::HilUsage& e) {
    throw Usage(e.what());
  }
  if (cli.help) {
    std::fputs(kUsage, stdout);
    std::fputs(ch::hil_cli_options(ch::HilProgram::hil_run).c_str(), stdout);
    return 0;
  }
  // Before --check: a check passes only for the options a run would start with.
  if (cli.out_dir.empty()) throw Usage("run: --out is required");
  if (cli.check) {
    ch::check_plant_node_config(cli.node);  // InputError: exit 2 (in main)
    std::printf("cabsusp-hil: check ok: scenario %s, params %s, controller %s, %.3f s%s\n",
                cli.node.scenario.name.c_str(), cli.node.params.name.c_str(),
                ch::controller_name(cli.node.controller),
                cli.node.duration_s >= 0.0 ? cli.node.duration_s : cli.node.scenario.duration_s,
                ch::scenario_overrides_field(cli.overrides).c_str());
    return 0;
  }

  SignalWatch signals;
  // Declared before the endpoints and nodes: destroyed after them.
  std::unique_ptr<ch::InprocBus> inproc;
  std::unique_ptr<ch::Transport> ecu_ep, plant_ep;
  try {
    if (cli.bus == "inproc") {
      inproc = std::make_unique<ch::InprocBus>();
      ecu_ep = inproc->endpoint();
      plant_ep = inproc->endpoint();
    } else {
      ecu_ep = ch::open_socketcan(cli.bus);
      plant_ep = ch::open_socketcan(cli.bus);
    }
  } catch (const ch::TransportError& e) {
    std::fprintf(stderr, "cabsusp-hil: --bus %s: %s\n", cli.bus.c_str(), e.what());
    return 1;
  }
  ch::EcuNode ecu(*ecu_ep, cli.node.realtime ? ch::EcuNode::Clock::realtime : ch::EcuNode::Clock::lockstep);
  ecu.apply_build(cli.ecu);  // in range: checked by parse_hil_cli
  ch::PlantNode plant(*plant_ep, cli.node);  // InputError (nothing written yet): exit 2 (in main)

  std::atomic<bool> ecu_stop{false};
  std::exception_ptr ecu_error;
  std::thread ecu_thread;
  if (inproc && !cli.node.realtime) {
    // Lockstep in-process: the ECU runs on the plant's thread whenever the plant waits
    // for it (the same frames in the same order, no handoff between threads per sample).
    plant.drive_peer([&] {
      if (ecu_error) return;
      try {
        ecu.poll(std::chrono::nanoseconds::zero());
      } catch (...) {
        ecu_error = std::current_exception();
        g_stop.store(true);  // the plant stops at once
      }
    });
  } else {
    ecu_thread = std::thread([&] {
      try {
        ecu.run(ecu_stop);
      } catch (...) {
        ecu_error = std::current_exception();
        g_stop.store(true);  // the plant stops too (and times out at worst)
      }
    });
  }
  ch::PlantNodeResult r;
  std::exception_ptr plant_error;
  try {
    r = plant.run(g_stop);
  } catch (...) {
    plant_error = std::current_exception();
  }
  ecu_stop.store(true);
  if (ecu_thread.joinable()) ecu_thread.join();
  const bool ok = r.status == ch::PlantNodeResult::Status::ok && !plant_error && !ecu_error;
  if (ok) {
    try {
      plant.commit();
    } catch (...) {
      plant_error = std::current_exception();
    }
  }

  const ch::PlantNodeStats& s = plant.stats();
  const ch::EcuNodeStats& es = ecu.stats();
  const double rtf = s.wall_s > 0.0 ? s.sim_s / s.wall_s : 0.0;
  std::printf("cabsusp-hil: %s controller=%s bus=%s %s sim_s=%.3f wall_s=%.3f rtf=%.2f "
              "bump_stop_impacts=%ld %s ecu_rejected=%u ecu_deadline_misses=%llu "
              "rtt_median_us=%.1f rtt_p99_us=%.1f ecu_build=%s%s\n",
              ok && !plant_error ? "ok" : "FAILED",
              ch::controller_name(cli.node.controller), cli.bus.c_str(),
              cli.node.realtime ? "realtime" : "lockstep", s.sim_s, s.wall_s, rtf, s.bump_impacts,
              s.fault_report().c_str(), cs_rx_rejected_total(&es.rx),
              static_cast<unsigned long long>(es.deadline_misses), ch::percentile(s.rtt_us, 50.0),
              ch::percentile(s.rtt_us, 99.0), build_field(cli.ecu).c_str(),
              ch::scenario_overrides_field(cli.overrides).c_str());
  const std::string stdout_lost = cp::stdout_error();
  const std::string kept = "; " + plant.partial_files() + " hold the run up to there (" +
                           cli.node.bus_log_path + " and " + cli.node.trace_path + " left as they were)";
  auto report = [](const char* who, const std::exception_ptr& e) {
    try {
      std::rethrow_exception(e);
    } catch (const std::exception& x) {
      std::fprintf(stderr, "cabsusp-hil: %s failed: %s\n", who, x.what());
    }
  };
  if (ecu_error) report("ECU node", ecu_error);
  if (plant_error) report("plant node", plant_error);
  if (ecu_error || plant_error) {
    std::fprintf(stderr, "cabsusp-hil: run failed%s\n", kept.c_str());
    return 1;
  }
  if (r.status == ch::PlantNodeResult::Status::interrupted) {
    const std::string by = signals.signal() ? " by " + cp::signal_text(signals.signal()) : "";
    std::fprintf(stderr, "cabsusp-hil: %s%s%s\n", r.message.c_str(), by.c_str(), kept.c_str());
    return 1;
  }
  if (r.status == ch::PlantNodeResult::Status::failed) {
    std::fprintf(stderr, "cabsusp-hil: run failed: %s%s\n", r.message.c_str(), kept.c_str());
    return 1;
  }
  if (!stdout_lost.empty()) {
    std::fprintf(stderr, "cabsusp-hil: stdout: %s (the summary is lost; %s and %s are written)\n",
                 stdout_lost.c_str(), cli.node.bus_log_path.c_str(), cli.node.trace_path.c_str());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 2) throw Usage("missing command (run)");
    const std::string c = argv[1];
    if (c == "--help" || c == "-h") {
      std::fputs(kUsage, stdout);
      std::fputs(ch::hil_cli_options(ch::HilProgram::hil_run).c_str(), stdout);
      return 0;
    }
    if (c != "run") throw Usage("unknown command '" + c + "'");
    return cmd_run(argc, argv);
  } catch (const Usage& e) {
    std::fprintf(stderr, "cabsusp-hil: %s\n%s%s", e.what(), kUsage,
                 ch::hil_cli_options(ch::HilProgram::hil_run).c_str());
    return 2;
  } catch (const cp::InputError& e) {
    std::fprintf(stderr, "cabsusp-hil: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cabsusp-hil: run failed: %s\n", e.what());
    return 1;
  }
}
