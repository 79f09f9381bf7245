// SPDX-License-Identifier: Apache-2.0
// plant_cli.cpp — the plant node's command line: options, --help text, checks (plant_cli.hpp).
#include "cabsusp/hil/plant_cli.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "cabsusp/plant/errors.hpp"
#include "cabsusp/plant/output_file.hpp"
#include "cabsusp/plant/params.hpp"
#include "cabsusp/plant/simulation.hpp"
#include "cabsusp/plant/trace.hpp"
#include "config.h"
#include "cs_candump.h"
#include "cs_frames.h"

namespace cabsusp::hil {

namespace cp = cabsusp::plant;

namespace {
// The options both programs take, in --help order: the scenario and the controller, the
// ECU's build (cabsusp-hil run only: its ECU node), then the run and its files.
const char* const kPlantOptions =
    "  --scenario NAME|FILE   scenario (plant/scenarios/NAME.toml or a path), required\n"
    "  --params NAME|FILE     plant parameters (default table-3.2)\n"
    "  --controller C         stock|off|on|sa|nj|hsac (default hsac); stock: passive plant,\n"
    "                         ECU in mode off, its commands logged but not applied\n"
    "  --bsky N               nominal b_sky, N*s/m, 1000..1000000 in steps of 250 (50000);\n"
    "                         sa, nj and hsac only\n"
    "  --vo V                 no-jerk V_o, mm/s, 1..10000 (100); nj and hsac only\n";
const char* const kEcuNodeOptions =
    "  --kf N                 the ECU's K_F, damper force per ampere, N/A, 100..20000\n"
    "                         (1200); sa, nj and hsac only. A build-time setting of the\n"
    "                         firmware (CFG_DEFAULT_KF_N_PER_A): not on CAN, the ECU node\n"
    "                         in this process runs as a firmware built with it\n"
    "  --endstop-zone-mm Z    the ECU's endstop zone (Zone 2 from |d| >= Z), mm, 1..24 in\n"
    "                         steps of 0.001 (15); hsac only. Build time as --kf\n"
    "                         (ENDSTOP_ZONE_UM_DEFAULT)\n"
    "  --schedule-scale X     the ECU's scale of the b_sky schedule's excess over 1.0\n"
    "                         (Tables 8.3/8.4: 1 + X (m - 1)), 0..4, taken to the nearest\n"
    "                         1/65536 (1); hsac only. Build time as --kf\n"
    "                         (HSAC_SCHED_SCALE_Q16_DEFAULT, Q16)\n";
const char* const kRunOptions =
    "  --speed-mph V          the road speed at t = 0 instead of the scenario's [input]\n"
    "                         speed_mph, 0..90 mph (its speed changes keep their to_mph);\n"
    "                         road scenarios only\n"
    "  --sleeper-mass-kg M    the sleeper load instead of the scenario's [sleeper] mass_kg\n"
    "                         (the mass beyond the params' design load, at the scenario's\n"
    "                         x_m, y_m, z_m), -500..2000 kg; scenarios with a [sleeper]\n"
    "                         table only. Either is checked as the file's key would be and\n"
    "                         named in the summary line (scenario_overrides=)\n"
    "%s"
    "  --realtime             pace to the wall clock (default: lockstep)\n"
    "  --duration S           simulated seconds, 0.005 (one control period) up to the\n"
    "                         scenario's duration_s (default: all of it)\n"
    "  --road-seed N          another realisation of the same road: every ISO 8608\n"
    "                         component reseeded from its file seed and N (0 = the\n"
    "                         file's); an error for a scenario without one\n"
    "  --out DIR              write DIR/bus.log (candump) and DIR/trace.csv: as .partial\n"
    "                         files, renamed when the run succeeds (a failed or stopped run\n"
    "                         leaves the files there before as they were); DIR is created\n"
    "                         if missing, its parent must exist%s\n"
    "  --trace-format F       csv (default: DIR/trace.csv) or npy (DIR/trace.npy: NumPy\n"
    "                         .npy, one float64 field per column, the same names)\n"
    "  --integrator I         cvode (default; CVODE BDF, the reference) or erk (the fast\n"
    "                         path: explicit adaptive Runge-Kutta; plant/MODEL.md)\n"
    "  --rtol X               the integrator's relative tolerance (1e-8 cvode; erk 3e-6\n"
    "                         with the stock damper, 3e-7 with the MR damper)\n"
    "  --timeout-ms N         lockstep wait for the ECU's answer (default 2000)\n"
    "%s"
    "  Numbers: integers are digits only; the other values are plain decimals (digits, an\n"
    "  optional fraction; a minus for --sleeper-mass-kg), except --rtol, which may have an\n"
    "  exponent (1e-8); no blank, plus sign, hex, inf or nan\n";
}  // namespace

std::string hil_cli_options(HilProgram program) {
  const bool run = program == HilProgram::hil_run;
  const char* const bus = run ? "  --bus B                inproc (default) or a SocketCAN interface (vcan0, can0)\n"
                              : "  --bus IFACE            the SocketCAN interface the ECU is on (vcan0, can0)\n";
  char tail[4096];
  const char* const check =
      run ? "  --check                check the options and files (the model built, --duration\n"
            "                         against the scenario, --out given and its parent), run\n"
            "                         nothing, write nothing: exit 0 if a run would start, else 2\n"
          : "  --check                check the options and files (the model built, --duration\n"
            "                         against the scenario, --out's parent; the bus is not\n"
            "                         opened), run nothing, write nothing: exit 0 if a run\n"
            "                         would start, else 2\n";
  std::snprintf(tail, sizeof tail, kRunOptions, bus, run ? "; required" : "", check);
  return std::string(kPlantOptions) + (run ? kEcuNodeOptions : "") + tail;
}

namespace {
std::string fmt_s(double s) {
  std::ostringstream os;
  os << s;
  return os.str();
}

// Digits only, as --kf and --road-seed: strtoll alone would also take a blank or a sign.
long long integer_value(const std::string& opt, const std::string& v, long long lo, long long hi) {
  char* end = nullptr;
  errno = 0;
  const long long x = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || v.find_first_not_of("0123456789") != std::string::npos || *end != '\0' || errno != 0) {
    throw HilUsage("option " + opt + ": not an integer: '" + v + "'");
  }
  if (x < lo || x > hi) {
    throw HilUsage("option " + opt + ": " + v + " is outside [" + std::to_string(lo) + ", " +
                   std::to_string(hi) + "]");
  }
  return x;
}
}  // namespace

std::string scenario_overrides_field(const cp::ScenarioOverrides& ov) {
  std::string out;
  char buf[64];
  for (const auto& [name, v] : {std::pair{"speed_mph", ov.speed_mph},
                                std::pair{"sleeper_mass_kg", ov.sleeper_mass_kg}}) {
    if (!v) continue;
    std::snprintf(buf, sizeof buf, "%s%s:%.10g", out.empty() ? "" : ",", name, *v);
    out += buf;
  }
  return out.empty() ? out : " scenario_overrides=" + out;
}

HilCli parse_hil_cli(int argc, char** argv, int first) {
  HilCli cli;
  std::string scenario, params = "table-3.2";
  bool have_scenario = false;
  double rtol = -1.0;  // --rtol: applied to the chosen integrator once all options are read
  double duration = -1.0;
  std::optional<std::uint64_t> road_seed;
  std::vector<std::string> seen;
  for (int i = first; i < argc; ++i) {
    const std::string o = argv[i];
    if (o == "--help" || o == "-h") {
      cli.help = true;
      return cli;
    }
    if (std::find(seen.begin(), seen.end(), o) != seen.end()) throw HilUsage("option " + o + " given twice");
    seen.push_back(o);
    if (o == "--realtime") {
      cli.node.realtime = true;
      continue;
    }
    if (o == "--check") {
      cli.check = true;
      continue;
    }
    static const char* const with_value[] = {"--scenario", "--params", "--controller", "--bsky", "--vo",
                                             "--kf", "--endstop-zone-mm", "--schedule-scale", "--bus",
                                             "--duration", "--road-seed", "--out", "--timeout-ms",
                                             "--trace-format", "--integrator", "--rtol",
                                             "--speed-mph", "--sleeper-mass-kg"};
    if (std::find(std::begin(with_value), std::end(with_value), o) == std::end(with_value)) {
      throw HilUsage("unknown option '" + o + "'");
    }
    if (i + 1 >= argc) throw HilUsage("option " + o + " needs a value");
    const std::string v = argv[++i];
    if (o == "--scenario") {
      scenario = v;
      have_scenario = true;
    } else if (o == "--params") {
      params = v;
    } else if (o == "--controller") {
      const auto c = controller_from_name(v);
      if (!c) throw HilUsage("option --controller: must be stock, off, on, sa, nj or hsac, got '" + v + "'");
      cli.node.controller = *c;
    } else if (o == "--bsky") {
      const long long b = integer_value(o, v, CFG_BSKY_MIN_NSPM, CFG_BSKY_MAX_NSPM);
      if (b % CS_FR_BSKY_LSB_NSPM != 0) throw HilUsage("option --bsky: " + v + " is not a multiple of 250 N*s/m");
      cli.node.bsky_nspm = static_cast<std::uint32_t>(b);
    } else if (o == "--vo") {
      cli.node.vo_mmps = static_cast<std::uint16_t>(integer_value(o, v, CFG_VO_MIN_MMPS, CFG_VO_MAX_MMPS));
    } else if (is_ecu_build_option(o)) {
      try {
        parse_ecu_build_option(o, v, cli.ecu);
      } catch (const std::invalid_argument& e) {
        throw HilUsage(e.what());
      }
    } else if (o == "--bus") {
      if (v.empty() || v.size() >= CS_CANDUMP_IFNAME_MAX || v.find_first_of(" \t/") != std::string::npos) {
        throw HilUsage("option --bus: bad interface name '" + v + "' (1..15 characters, no blanks)");
      }
      cli.bus = v;
    } else if (o == "--duration") {
      if (!plain_decimal(v, duration)) {
        throw HilUsage("option --duration: not a plain decimal number of seconds: '" + v + "'");
      }
      if (!(duration >= kMinRunDuration_s)) {
        throw HilUsage("option --duration: " + v + " s is shorter than one control period (" +
                       fmt_s(kMinRunDuration_s) + " s): nothing would be exchanged with the ECU");
      }
    } else if (o == "--road-seed") {
      road_seed = cp::parse_road_seed(v);
      if (!road_seed) throw HilUsage("option --road-seed: not an integer 0..2^63-1: '" + v + "'");
    } else if (o == "--speed-mph" || o == "--sleeper-mass-kg") {
      // As --endstop-zone-mm: a plain decimal, a minus allowed (a lighter sleeper load; a
      // negative speed gets the key's own sign check).
      double x = 0.0;
      if (!plain_decimal(v, x, true)) {
        throw HilUsage("option " + o + ": not a plain decimal number: '" + v + "'");
      }
      (o == "--speed-mph" ? cli.overrides.speed_mph : cli.overrides.sleeper_mass_kg) = x;
    } else if (o == "--out") {
      if (v.empty()) throw HilUsage("option --out: empty directory name");
      cli.out_dir = v;
    } else if (o == "--timeout-ms") {
      cli.node.answer_timeout = std::chrono::milliseconds(integer_value(o, v, 1, 3600000));
    } else if (o == "--trace-format") {
      if (v != "csv" && v != "npy") {
        throw HilUsage("option --trace-format: must be csv or npy, got '" + v + "'");
      }
      cli.node.trace_format = v == "npy" ? cp::TraceFormat::npy : cp::TraceFormat::csv;
    } else if (o == "--integrator") {
      const auto integ = cp::integrator_from_name(v);
      if (!integ) throw HilUsage("option --integrator: must be erk or cvode, got '" + v + "'");
      cli.node.simulation.integrator = *integ;
    } else if (o == "--rtol") {
      double r = 0.0;
      if (!plain_decimal(v, r, false, true) || !(r >= 1e-13 && r <= 1e-3)) {
        throw HilUsage("option --rtol: not a number in [1e-13, 1e-3]: '" + v + "'");
      }
      rtol = r;
    }
  }
  if (rtol > 0.0) {
    (cli.node.simulation.integrator == cp::Integrator::erk ? cli.node.simulation.erk_rtol
                                                           : cli.node.simulation.rtol) = rtol;
  }
  if (!have_scenario) throw HilUsage("--scenario is required");
  // Values the chosen controller never uses would be silently ignored: refused instead.
  const Controller c = cli.node.controller;
  const bool uses_bsky = c == Controller::sa || c == Controller::nj || c == Controller::hsac;
  const bool uses_vo = c == Controller::nj || c == Controller::hsac;
  const bool have_bsky = std::find(seen.begin(), seen.end(), "--bsky") != seen.end();
  const bool have_vo = std::find(seen.begin(), seen.end(), "--vo") != seen.end();
  if (have_bsky && !uses_bsky) {
    throw HilUsage(std::string("option --bsky: --controller ") + controller_name(c) +
                   " has no skyhook gain (only sa, nj and hsac)");
  }
  if (have_vo && !uses_vo) {
    throw HilUsage(std::string("option --vo: --controller ") + controller_name(c) +
                   " has no no-jerk V_o (only nj and hsac)");
  }
  if (cli.ecu.kf_n_per_a && !uses_bsky) {
    throw HilUsage(std::string("option --kf: --controller ") + controller_name(c) +
                   " does not use K_F (only sa, nj and hsac)");
  }
  if (cli.ecu.sched_scale_q16 && c != Controller::hsac) {
    throw HilUsage(std::string("option --schedule-scale: --controller ") + controller_name(c) +
                   " has no b_sky schedule (only hsac)");
  }
  if (cli.ecu.endstop_zone_um && c != Controller::hsac) {
    throw HilUsage(std::string("option --endstop-zone-mm: --controller ") + controller_name(c) +
                   " has no endstop level (only hsac)");
  }
  cli.node.params = cp::load_params(cp::resolve_data_file(params, "params"));
  cli.node.scenario = cp::load_scenario(cp::resolve_data_file(scenario, "scenarios"), cli.overrides);
  if (road_seed) cp::reseed_road(cli.node.scenario, *road_seed);
  if (duration > cli.node.scenario.duration_s) {
    throw HilUsage("option --duration: " + fmt_s(duration) + " s is past the end of scenario " +
                   cli.node.scenario.name + " (" + cli.node.scenario.source + ", duration_s = " +
                   fmt_s(cli.node.scenario.duration_s) + " s): its inputs end there");
  }
  cli.node.duration_s = duration;
  if (!cli.out_dir.empty()) {
    try {
      cp::check_output_dir(cli.out_dir);  // before any bus is opened; created by the node
    } catch (const cp::InputError& e) {
      throw HilUsage(std::string("option --out: ") + e.what());
    }
    cli.node.out_dir = cli.out_dir;
    cli.node.bus_log_path = cli.out_dir + "/bus.log";
    cli.node.trace_path =
        cli.out_dir + (cli.node.trace_format == cp::TraceFormat::npy ? "/trace.npy" : "/trace.csv");
  }
  return cli;
}

}  // namespace cabsusp::hil
