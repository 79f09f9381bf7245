// SPDX-License-Identifier: Apache-2.0
// plant_cli.hpp — the plant node's command line, shared by `cabsusp-hil run` and `cabsusp-plant hil`.
//
// Options: --scenario NAME|FILE (required), --params NAME|FILE (table-3.2),
// --controller stock|off|on|sa|nj|hsac (hsac), --bsky N (50000, N*s/m, step 250),
// --vo V (100, mm/s), --kf N, --endstop-zone-mm Z, --schedule-scale X (the ECU node's
// build: parse_ecu_build_option), --bus inproc|IFNAME, --realtime, --duration S, --out DIR,
// --trace-format csv|npy (csv), --integrator cvode|erk (cvode), --rtol X (cvode only),
// --timeout-ms N (2000), --check. A bad option or value throws HilUsage naming it; an unreadable or
// invalid parameter/scenario file throws plant::InputError ("FILE:KEY: what").
#ifndef CABSUSP_HIL_PLANT_CLI_HPP
#define CABSUSP_HIL_PLANT_CLI_HPP

#include <stdexcept>
#include <string>

#include "cabsusp/hil/ecu_node.hpp"
#include "cabsusp/hil/plant_node.hpp"
#include "cabsusp/plant/scenario.hpp"

namespace cabsusp::hil {

class HilUsage : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct HilCli {
  PlantNodeConfig node;
  EcuBuild ecu;                          // --kf, --endstop-zone-mm, --schedule-scale: the
                                         // ECU node's build
  plant::ScenarioOverrides overrides;    // --speed-mph, --sleeper-mass-kg (applied to
                                         // node.scenario; kept for the summary)
  std::string bus = "inproc";
  std::string out_dir;                   // empty: no files
  bool help = false;
  bool check = false;                    // --check: validate only
};

// Parse argv[first..argc).
HilCli parse_hil_cli(int argc, char** argv, int first);
// The summary lines' field for --speed-mph/--sleeper-mass-kg:
// " scenario_overrides=speed_mph:55,sleeper_mass_kg:120"; "" without them (the line as before).
std::string scenario_overrides_field(const plant::ScenarioOverrides& ov);
// The two programs on this command line: each --help lists only the options it accepts
// (cabsusp-plant hil refuses the ECU node's build and --bus inproc: its ECU runs elsewhere).
enum class HilProgram { hil_run, plant_hil };
// The options text of PROGRAM's --help.
std::string hil_cli_options(HilProgram program);

}  // namespace cabsusp::hil

#endif
