// SPDX-License-Identifier: Apache-2.0
// cabsusp-plant — the plant, open loop: modal analysis, scenario runs and road profiles.
// Exit status: 0 ok, 1 the run failed, 2 bad usage or bad input (message names FILE:KEY or
// the option).
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cabsusp/plant/errors.hpp"
#include "cabsusp/plant/modal.hpp"
#include "cabsusp/plant/number_text.hpp"
#include "cabsusp/plant/params.hpp"
#include "cabsusp/plant/scenario.hpp"
#include "cabsusp/plant/scenario_inputs.hpp"
#include "cabsusp/plant/simulation.hpp"
#include "cabsusp/plant/stop_signals.hpp"
#include "cabsusp/plant/trace.hpp"

namespace cp = cabsusp::plant;

#ifdef CABSUSP_PLANT_WITH_HIL
// `cabsusp-plant hil ...`: the plant as a node on a CAN bus. Defined in hil/apps/plant_hil.cpp,
// which hil/CMakeLists.txt adds to this program; the plant library itself knows nothing of CAN.
int cabsusp_plant_hil_main(int argc, char** argv);
#endif

namespace {

volatile std::sig_atomic_t g_stop = 0;  // the stop signal received, 0 = none
extern "C" void on_signal(int sig) { g_stop = sig; }

// stdout is the product (a table, a summary): false, and said on stderr, if it is lost.
bool stdout_ok(const std::string& lost) {
  const std::string why = cp::stdout_error();
  if (!why.empty()) std::fprintf(stderr, "cabsusp-plant: stdout: %s (%s)\n", why.c_str(), lost.c_str());
  return why.empty();
}

// Where the output of a failed or stopped run is, for its message.
std::string kept_text(const std::string& what, const std::string& partial, const std::string& out) {
  if (partial == out) return what + " up to there went to " + out;  // a device or a FIFO
  return what + " up to there is in " + partial + " (" + out + " " +
         (std::filesystem::exists(out) ? "left as it was" : "not written") + ")";
}

const char* kUsage =
    "usage: cabsusp-plant modes [--params NAME|FILE] [--damper stock|mr] [--current-a X]\n"
    "       cabsusp-plant run [--params NAME|FILE] --scenario NAME|FILE [--damper stock|mr]\n"
    "                         [--current-a X] [--duration S] [--road-seed N]\n"
    "                         [--integrator cvode|erk] [--rtol X] --out TRACE.csv|TRACE.npy\n"
    "       cabsusp-plant road --scenario NAME|FILE [--road-seed N] --out ROAD.csv\n"
    "       cabsusp-plant hil --bus IFACE --scenario NAME|FILE [--params P] [--realtime] ...\n"
    "                         (the plant as a CAN node; see cabsusp-plant hil --help)\n"
    "       cabsusp-plant --help\n"
    "\n"
    "modes  the modes of the plant linearised about static equilibrium (stock dampers by\n"
    "       default; MR linearised at v = 0 and the given current), one line per mode:\n"
    "       mode=<name> f_hz=<|lambda|/2pi> zeta=<-Re lambda/|lambda|>\n"
    "       then the roll stiffness about the CG (frame still), springs and front\n"
    "       anti-roll bar:\n"
    "       stiffness=roll springs_n_m_per_rad=<sum k y^2> bar_n_m_per_rad=<k_bar>\n"
    "       total_n_m_per_rad=<sum>\n"
    "run    simulate a scenario from static equilibrium; write a 1 kHz trace (CSV, or\n"
    "       NumPy .npy when TRACE ends in .npy: one float64 field per column) with\n"
    "       t_s,d_L_m,d_R_m,vrel_L_mps,vrel_R_mps,a_L_mps2,a_R_mps2,i_L_A,i_R_A,\n"
    "       adc_llv,adc_rlv,adc_vrel_l,adc_vrel_r,adc_acc_l,adc_acc_r and extra columns;\n"
    "       print the bump-stop impact count, peak bump-stop force, run time and the\n"
    "       integrator's work (steps, right-hand-side and Jacobian evaluations, restarts).\n"
    "road   write a road scenario's wheel-track profiles (ISO 8608 components and bumps,\n"
    "       no crown) at the 25 mm nodes the run tabulates, from behind the last axle at\n"
    "       t = 0 to the farthest point the scenario reaches (CSV):\n"
    "       s_m,z_L_m,z_R_m,slope_L,slope_R (heights m, slopes dz/ds). The same file gives\n"
    "       the same profile in every run (and with any --duration of run).\n"
    "\n"
    "NAME is a file in the plant data directory: params/NAME.toml, scenarios/NAME.toml\n"
    "(parameter sets: table-3.2 (default), nominal, lab-3.5hz). --current-a is the constant\n"
    "MR current, 0..i_max A (default 0 A), only with --damper mr. --duration: simulated\n"
    "seconds, up to the scenario's (default: the scenario's). --road-seed N: another\n"
    "realisation of the same road, every ISO 8608 component reseeded from its file seed\n"
    "and N (0 = the file's seeds; an error for a scenario without one). --integrator:\n"
    "cvode (default: CVODE BDF, the reference) or erk (the fast path: ARKODE's explicit\n"
    "adaptive fourth-order Runge-Kutta; plant/MODEL.md \"Integration\" gives its accuracy\n"
    "against cvode). --rtol: the integrator's relative tolerance (default 1e-8 cvode; erk\n"
    "3e-6 with the stock damper, 3e-7 with the MR damper).\n"
    "--out: the trace is written to TRACE.csv.partial and renamed to TRACE.csv when the run\n"
    "succeeds; a run that fails or is stopped (SIGINT, SIGTERM, SIGHUP, SIGPIPE, ... : every\n"
    "signal that would end it) keeps its rows, whole, in TRACE.csv.partial and leaves an\n"
    "existing TRACE.csv as it was; a write that fails (a full disk, the file size limit)\n"
    "is cut back to the last whole row. The directory must exist. A symbolic link is\n"
    "followed (the file it names is replaced, the link kept); a character device or a FIFO\n"
    "is written as it is, no .partial (--out /dev/null discards the trace; a .npy needs a\n"
    "file it can seek in, not a FIFO); a socket or block device is refused. road writes\n"
    "ROAD.csv the same way (CSV only: a ROAD ending in .npy is refused).\n"
    "Exit status: 0 ok; 1 the run failed or was stopped by a signal (or the summary could\n"
    "not be printed); 2 bad usage or bad input (FILE:KEY: what, or the option), nothing\n"
    "written.\n";

struct Usage : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Args {
  std::string command;
  std::map<std::string, std::string> opt;
};

Args parse(int argc, char** argv) {
  Args a;
  if (argc < 2) throw Usage("missing command (modes, run or road)");
  a.command = argv[1];
  if (a.command == "--help" || a.command == "-h") return a;
  if (a.command != "modes" && a.command != "run" && a.command != "road") {
    throw Usage("unknown command '" + a.command + "'");
  }
  const std::vector<std::string> allowed =
      a.command == "modes"  ? std::vector<std::string>{"--params", "--damper", "--current-a"}
      : a.command == "road" ? std::vector<std::string>{"--scenario", "--road-seed", "--out"}
                            : std::vector<std::string>{"--params", "--scenario", "--damper",
                                                       "--current-a", "--duration", "--road-seed",
                                                       "--out", "--integrator", "--rtol"};
  for (int i = 2; i < argc; ++i) {
    const std::string o = argv[i];
    if (o == "--help" || o == "-h") {
      a.command = "--help";
      return a;
    }
    bool ok = false;
    for (const auto& al : allowed) ok = ok || al == o;
    if (!ok) throw Usage("unknown option '" + o + "' for " + a.command);
    if (i + 1 >= argc) throw Usage("option " + o + " needs a value");
    if (a.opt.count(o)) throw Usage("option " + o + " given twice");
    a.opt[o] = argv[++i];
  }
  return a;
}

double number_option(const Args& a, const std::string& name, double lo, double hi, double dflt) {
  auto it = a.opt.find(name);
  if (it == a.opt.end()) return dflt;
  // The HIL programs' grammar (number_text.hpp): a tolerance alone may take an exponent.
  double v = 0.0;
  if (!cp::plain_decimal(it->second, v, false, name == "--rtol")) {
    throw Usage("option " + name + ": not a plain decimal number: '" + it->second + "'");
  }
  if (v < lo || v > hi) {
    std::ostringstream range;
    range << "option " << name << ": " << it->second << " is outside [" << lo << ", " << hi << "]";
    throw Usage(range.str());
  }
  return v;
}

// The scenario of run/road, with --road-seed applied.
cp::Scenario scenario_option(const Args& a) {
  cp::Scenario sc = cp::load_scenario(cp::resolve_data_file(a.opt.at("--scenario"), "scenarios"));
  const auto it = a.opt.find("--road-seed");
  if (it != a.opt.end()) {
    const std::optional<std::uint64_t> seed = cp::parse_road_seed(it->second);
    if (!seed) throw Usage("option --road-seed: not an integer 0..2^63-1: '" + it->second + "'");
    cp::reseed_road(sc, *seed);
  }
  return sc;
}

struct Setup {
  cp::Params params;
  cp::DamperKind damper = cp::DamperKind::stock;
  double current_a = 0.0;
};

Setup common_setup(const Args& a) {
  Setup s;
  const std::string pname = a.opt.count("--params") ? a.opt.at("--params") : "table-3.2";
  s.params = cp::load_params(cp::resolve_data_file(pname, "params"));
  const std::string d = a.opt.count("--damper") ? a.opt.at("--damper") : "stock";
  if (d == "mr") {
    s.damper = cp::DamperKind::mr;
  } else if (d != "stock") {
    throw Usage("option --damper: must be stock or mr, got '" + d + "'");
  }
  if (a.opt.count("--current-a") && s.damper != cp::DamperKind::mr) {
    throw Usage("option --current-a: only with --damper mr");
  }
  s.current_a = number_option(a, "--current-a", 0.0, s.params.mr.i_max_a, 0.0);
  return s;
}

int cmd_modes(const Args& a) {
  const Setup s = common_setup(a);
  const cp::Model model(s.params, s.damper, /*leveling=*/true);
  for (const cp::Mode& m : cp::modes(model, {s.current_a, s.current_a})) {
    std::printf("mode=%s f_hz=%.6g zeta=%.6g\n", m.name.c_str(), m.f_hz, m.zeta);
  }
  // K(1,1): roll moment per radian of pure roll; the springs' part is sum k_c y_c^2.
  const double total = model.stiffness_matrix()(1, 1), bar = s.params.anti_roll_n_m_per_rad;
  std::printf("stiffness=roll springs_n_m_per_rad=%.6g bar_n_m_per_rad=%.6g total_n_m_per_rad=%.6g\n",
              total - bar, bar, total);
  return stdout_ok("the table is lost") ? 0 : 1;
}

int cmd_run(const Args& a) {
  const Setup s = common_setup(a);
  if (!a.opt.count("--scenario")) throw Usage("run: --scenario is required");
  if (!a.opt.count("--out")) throw Usage("run: --out is required");
  const cp::Scenario sc = scenario_option(a);
  cp::SimulationOptions so;
  if (a.opt.count("--integrator")) {
    const auto i = cp::integrator_from_name(a.opt.at("--integrator"));
    if (!i) {
      throw Usage("option --integrator: must be erk or cvode, got '" + a.opt.at("--integrator") + "'");
    }
    so.integrator = *i;
  }
  double& rtol = so.integrator == cp::Integrator::erk ? so.erk_rtol : so.rtol;
  rtol = number_option(a, "--rtol", 1e-13, 1e-3, rtol);
  const double duration_s =
      number_option(a, "--duration", so.sample_s, std::numeric_limits<double>::max(), sc.duration_s);
  if (duration_s > sc.duration_s) {
    std::ostringstream os;
    os << "option --duration: " << duration_s << " s is past the end of scenario " << sc.name << " ("
       << sc.source << ", duration_s = " << sc.duration_s << " s): its inputs end there";
    throw Usage(os.str());
  }

  // Everything that can be checked is checked before the first byte is written: the model
  // (a sleeper the cab cannot carry), the integrator's set-up, then the output file.
  const auto wall0 = std::chrono::steady_clock::now();
  so.duration_s = duration_s;
  cp::Simulation sim(s.params, sc, s.damper, {s.current_a, s.current_a}, so);
  const std::string out_path = a.opt.at("--out");
  std::unique_ptr<cp::TraceWriter> trace;
  try {
    trace = std::make_unique<cp::TraceWriter>(out_path, cp::trace_format_of(out_path));
  } catch (const cp::InputError& e) {
    throw Usage(std::string("option --out: ") + e.what());
  }
  cp::install_stop_handler(on_signal);

  const long n = std::lround(duration_s / so.sample_s);
  std::string failure;
  bool done = false;
  try {
    for (long k = 0;; ++k) {
      trace->row(sim);
      if (k >= n) {
        done = true;
        break;
      }
      if (g_stop) break;
      sim.step();
    }
    if (done) trace->commit();
  } catch (const cp::RunError& e) {
    failure = e.what();
    done = false;
  }
  if (!done) {
    try {
      trace->flush();
    } catch (const cp::RunError& e) {
      failure += (failure.empty() ? "" : "; ") + std::string(e.what());
    }
    const std::string what = failure.empty() ? "interrupted by " + cp::signal_text(g_stop) : "run failed: " + failure;
    std::fprintf(stderr, "cabsusp-plant: %s at t=%.3f s; %s\n", what.c_str(), sim.t(),
                 kept_text("the trace", trace->partial_path(), out_path).c_str());
    return 1;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const auto& b = sim.bump_stops();
  const auto& cl = sim.clipped_samples();
  std::printf("bump_stop_impacts=%ld impacts_L=%ld impacts_R=%ld peak_force_L_N=%.1f peak_force_R_N=%.1f\n",
              b.impacts[0] + b.impacts[1], b.impacts[0], b.impacts[1], b.peak_force_n[0],
              b.peak_force_n[1]);
  std::printf("clipped_samples llv=%ld rlv=%ld vrel_l=%ld vrel_r=%ld acc_l=%ld acc_r=%ld\n", cl[0],
              cl[1], cl[2], cl[3], cl[4], cl[5]);
  const cp::SolverStats cv = sim.solver_stats();
  std::printf("sim_s=%.3f wall_s=%.3f sim_per_wall=%.1f solver_steps=%ld rhs_evals=%ld "
              "jac_evals=%ld restarts=%ld integrator=%s trace=%s\n",
              sim.t(), wall, wall > 0 ? sim.t() / wall : 0.0, cv.steps, cv.rhs_evals, cv.jac_evals,
              sim.restarts(), cp::integrator_name(so.integrator), cp::trace_format_name(trace->format()));
  return stdout_ok("the summary is lost; " + out_path + " is written") ? 0 : 1;
}

int cmd_road(const Args& a) {
  if (!a.opt.count("--scenario")) throw Usage("road: --scenario is required");
  if (!a.opt.count("--out")) throw Usage("road: --out is required");
  const cp::Scenario sc = scenario_option(a);
  if (sc.kind != cp::Scenario::Kind::road) {
    throw cp::InputError(sc.source + ":input.kind: not a road scenario (road needs kind = \"road\")");
  }
  const cp::RoadProfile road = cp::make_road_profile(sc);
  const std::string out_path = a.opt.at("--out");
  if (cp::trace_format_of(out_path) == cp::TraceFormat::npy) {
    throw Usage("option --out: " + out_path + ": road writes CSV only, not .npy");
  }
  std::unique_ptr<cp::OutputFile> out;
  try {
    out = std::make_unique<cp::OutputFile>(out_path);
  } catch (const cp::InputError& e) {
    throw Usage(std::string("option --out: ") + e.what());
  }
  cp::install_stop_handler(on_signal);
  std::string failure;
  double s = 0.0;
  try {
    out->write(std::string("s_m,z_L_m,z_R_m,slope_L,slope_R\n"));
    // The last node is the table's end (the profile is 0 from there on): not written.
    for (long c = 0; c + 1 < road.nodes() && !g_stop; ++c) {
      s = static_cast<double>(road.first_node() + c) * cp::RoadProfile::kGrid_m;
      const Eigen::Vector2d z = road.height_m(s), g = road.slope(s);
      char line[128];  // five %.9g values take at most 5 * 16 characters, and the commas
      const int n = std::snprintf(line, sizeof line, "%.3f,%.9g,%.9g,%.9g,%.9g\n", s, z[0], z[1], g[0], g[1]);
      out->write(line, static_cast<std::size_t>(n));  // one whole row
    }
    if (!g_stop) out->commit();
  } catch (const cp::RunError& e) {
    failure = e.what();
  }
  if (!out->committed()) {
    try {
      out->flush();
    } catch (const cp::RunError& e) {
      failure = e.what();
    }
    const std::string what = failure.empty() ? "interrupted by " + cp::signal_text(g_stop) : "road failed: " + failure;
    std::fprintf(stderr, "cabsusp-plant: %s at s_m=%.3f; %s\n", what.c_str(), s,
                 kept_text("the profile", out->partial_path(), out_path).c_str());
    return 1;
  }
  std::printf("nodes=%ld s_from_m=%.3f s_to_m=%.3f\n", road.nodes() - 1,
              static_cast<double>(road.first_node()) * cp::RoadProfile::kGrid_m,
              static_cast<double>(road.first_node() + road.nodes() - 2) * cp::RoadProfile::kGrid_m);
  return stdout_ok("the summary is lost; " + out_path + " is written") ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "hil") == 0) {
#ifdef CABSUSP_PLANT_WITH_HIL
    return cabsusp_plant_hil_main(argc - 1, argv + 1);
#else
    std::fprintf(stderr, "cabsusp-plant: hil: this build has no HIL (hil/ not configured)\n");
    return 2;
#endif
  }
  try {
    const Args a = parse(argc, argv);
    if (a.command == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (a.command == "modes") return cmd_modes(a);
    return a.command == "road" ? cmd_road(a) : cmd_run(a);
  } catch (const Usage& e) {
    std::fprintf(stderr, "cabsusp-plant: %s\n%s", e.what(), kUsage);
    return 2;
  } catch (const cp::InputError& e) {
    std::fprintf(stderr, "cabsusp-plant: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cabsusp-plant: run failed: %s\n", e.what());
    return 1;
  }
}
