// SPDX-License-Identifier: Apache-2.0
// ecu_build.cpp — the ECU's build options on a command line (ecu_node.hpp), one parser for
// cabsusp-hil run (through parse_hil_cli), cabsusp-ecu and cabsusp-replay --ecu.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cabsusp/hil/ecu_node.hpp"
#include "config.h"

namespace cabsusp::hil {

const char* const kEcuBuildOptionsHelp =
    "  --kf N                 the firmware's K_F, N/A, 100..20000 (1200)\n"
    "  --endstop-zone-mm Z    its endstop zone (Zone 2 from |d| >= Z), mm, 1..24 in steps\n"
    "                         of 0.001 (15)\n"
    "  --schedule-scale X     its scale of hsac's b_sky schedule excess, 1 + X (m - 1),\n"
    "                         0..4, to the nearest 1/65536 (1)\n"
    "                         Build-time settings (not on CAN): the firmware runs as one\n"
    "                         built with them. Give those of the run that made the log:\n"
    "                         cabsusp-hil run's summary line names them (ecu_build=...)\n";

namespace {
const char* const kBuildOptions[] = {"--kf", "--endstop-zone-mm", "--schedule-scale"};

std::string number_text(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

// x in fixed notation with `places` decimals, trailing zeros dropped: the plain decimal
// the options' grammar takes back (1/65536 is 0.0000152587890625, not 1.52587890625e-05).
std::string plain_text(double x, int places) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(places);
  os << x;
  std::string t = os.str();
  if (t.find('.') != std::string::npos) {
    t.erase(t.find_last_not_of('0') + 1);
    if (t.back() == '.') t.pop_back();
  }
  return t;
}
}  // namespace

bool is_ecu_build_option(const std::string& opt) {
  return std::find(std::begin(kBuildOptions), std::end(kBuildOptions), opt) != std::end(kBuildOptions);
}

void parse_ecu_build_option(const std::string& opt, const std::string& v, EcuBuild& build) {
  if (opt == "--kf") {
    const bool digits = !v.empty() && v.size() <= 9 && v.find_first_not_of("0123456789") == std::string::npos;
    const long k = digits ? std::strtol(v.c_str(), nullptr, 10) : -1;
    if (!digits) throw std::invalid_argument("option --kf: not an integer: '" + v + "'");
    if (k < CFG_KF_MIN_N_PER_A || k > CFG_KF_MAX_N_PER_A) {
      throw std::invalid_argument("option --kf: " + v + " is outside [" + std::to_string(CFG_KF_MIN_N_PER_A) +
                                  ", " + std::to_string(CFG_KF_MAX_N_PER_A) + "]");
    }
    build.kf_n_per_a = static_cast<std::uint16_t>(k);
  } else if (opt == "--endstop-zone-mm") {
    double mm = 0.0;
    const bool ok = plain_decimal(v, mm);
    const double um = mm * 1000.0;
    if (!ok || um < kEndstopZoneMin_um || um > kEndstopZoneMax_um || std::fabs(um - std::round(um)) > 1e-6) {
      throw std::invalid_argument("option --endstop-zone-mm: not a number of mm in [" +
                                  number_text(kEndstopZoneMin_um / 1000.0) + ", " +
                                  number_text(kEndstopZoneMax_um / 1000.0) + "] in steps of 0.001: '" + v +
                                  "'");
    }
    build.endstop_zone_um = static_cast<std::int32_t>(std::lround(um));
  } else if (opt == "--schedule-scale") {
    double x = 0.0;
    const double max = kSchedScaleMax_q16 / 65536.0;
    if (!plain_decimal(v, x) || x > max) {
      throw std::invalid_argument("option --schedule-scale: not a number in [0, " + number_text(max) +
                                  "]: '" + v + "'");
    }
    build.sched_scale_q16 = static_cast<std::uint32_t>(std::lround(x * 65536.0));
  } else {
    throw std::invalid_argument("not a build option: " + opt);
  }
}

std::string ecu_build_options(const EcuBuild& build) {
  // The zone in um and the scale in 1/65536 print exactly in 3 and 16 decimals.
  std::ostringstream os;
  if (build.kf_n_per_a) os << " --kf " << *build.kf_n_per_a;
  if (build.endstop_zone_um) os << " --endstop-zone-mm " << plain_text(*build.endstop_zone_um / 1000.0, 3);
  if (build.sched_scale_q16) os << " --schedule-scale " << plain_text(*build.sched_scale_q16 / 65536.0, 16);
  const std::string s = os.str();
  return s.empty() ? s : s.substr(1);
}

}  // namespace cabsusp::hil
