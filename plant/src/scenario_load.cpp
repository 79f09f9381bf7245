// SPDX-License-Identifier: Apache-2.0
// scenario_load.cpp — scenario files: reading and validating them, the road they need, and road
// reseeding (scenario.hpp).
#include "cabsusp/plant/scenario.hpp"

#include <cstdint>
#include <optional>
#include <sstream>
#include <string>

#include "cabsusp/plant/errors.hpp"
#include "cabsusp/plant/params.hpp"
#include "toml_reader.hpp"

namespace cabsusp::plant {

using detail::Sign;
using detail::TomlReader;

namespace {
constexpr double kMph_mps = 0.44704;     // 1 mph in m/s (exact)

// An event that starts at or after the end of the scenario can never happen: refused, so
// a typo (100 s in a 5 s scenario) is not a silent no-op.
void check_starts_in_time(TomlReader& r, const std::string& key, double start_s, double duration_s) {
  if (start_s >= duration_s) {
    std::ostringstream os;
    os << "starts at " << start_s << " s, at or after the end of the scenario (duration_s = "
       << duration_s << " s): it never happens";
    r.fail(key, os.str());
  }
}

// A place on the road the steer axle never reaches within the scenario.
void check_reached(TomlReader& r, const std::string& key, double at_m, double travelled_m) {
  if (at_m >= travelled_m) {
    std::ostringstream os;
    os << "at " << at_m << " m, but the tractor covers " << travelled_m
       << " m in the scenario (speed profile and duration_s): it is never reached";
    r.fail(key, os.str(), "input.speed_mph");
  }
}

Trapezoid read_trapezoid(TomlReader& r, const std::string& table, const std::string& mag_key,
                         Sign sign, double lo, double hi, double duration_s) {
  Trapezoid tz;
  if (!r.has(table)) return tz;
  tz.magnitude = r.number(table + "." + mag_key, sign, lo, hi);
  tz.start_s = r.number(table + ".start_s", Sign::non_negative, 0.0, 1.0e5);
  tz.ramp_s = r.number(table + ".ramp_s", Sign::positive, 1.0e-3, 1.0e3);
  tz.hold_s = r.number(table + ".hold_s", Sign::non_negative, 0.0, 1.0e5);
  if (tz.magnitude != 0.0) check_starts_in_time(r, table + ".start_s", tz.start_s, duration_s);
  return tz;
}

Scenario::Pattern read_pattern(TomlReader& r, bool allow_independent) {
  const std::string p = allow_independent
                            ? r.string("input.pattern", {"heave", "roll", "independent"})
                            : r.string("input.pattern", {"heave", "roll"});
  if (p == "roll") return Scenario::Pattern::roll;
  if (p == "independent") return Scenario::Pattern::independent;
  return Scenario::Pattern::heave;
}

void read_road(TomlReader& r, Scenario& s) {
  RoadScenario& rd = s.road;
  const std::string tractor = r.string("input.tractor", {});
  try {
    rd.tractor = load_tractor_params(resolve_data_file(tractor, "params"));
  } catch (const InputError& e) {
    r.fail("input.tractor", std::string("bad tractor file: ") + e.what());
  }
  rd.speed_mps = r.number("input.speed_mph", Sign::non_negative, 0.0, 90.0) * kMph_mps;

  double t_free = 0.0;
  for (std::size_t i = 0, n = r.table_array("road.speed_change"); i < n; ++i) {
    const std::string k = "road.speed_change[" + std::to_string(i) + "].";
    SpeedChange c;
    c.start_s = r.number(k + "start_s", Sign::non_negative, 0.0, 1.0e5);
    c.duration_s = r.number(k + "duration_s", Sign::positive, 0.1, 1000.0);
    c.to_mps = r.number(k + "to_mph", Sign::non_negative, 0.0, 90.0) * kMph_mps;
    if (c.start_s < t_free) r.fail(k + "start_s", "overlaps the previous speed change");
    check_starts_in_time(r, k + "start_s", c.start_s, s.duration_s);
    t_free = c.start_s + c.duration_s;
    rd.speed_changes.push_back(c);
  }
  // Open-ended ISO components and the transform length follow from the road this file's
  // speed profile covers in its duration_s (never from a run's --duration).
  const double end_m = road_end_m(rd, s.duration_s);
  // What the steer axle covers in the scenario: everything on the road must lie within it.
  const double travelled_m = SpeedProfile(rd.speed_mps, rd.speed_changes).distance_m(s.duration_s);
  if (!(travelled_m > 0.0)) {
    r.fail("input.speed_mph", "the tractor never moves (0 mph and no speed change to a higher "
                              "speed within duration_s): a road scenario needs it to drive");
  }
  for (std::size_t i = 0, n = r.table_array("road.iso8608"); i < n; ++i) {
    const std::string k = "road.iso8608[" + std::to_string(i) + "].";
    IsoRoad iso;
    iso.road_class = r.string(k + "class", {"A", "B", "C", "D", "E", "F", "G", "H"})[0];
    iso.seed = static_cast<std::uint64_t>(r.integer(k + "seed", 0, INT64_MAX));
    const std::string tracks = r.string(k + "tracks", {"independent", "identical", "isotropic"});
    if (tracks == "isotropic") {
      iso.tracks = IsoRoad::Tracks::isotropic;
      iso.track_width_m = r.number(k + "track_width_m", Sign::positive, 0.5, 4.0);
    } else {
      iso.tracks =
          tracks == "identical" ? IsoRoad::Tracks::identical : IsoRoad::Tracks::independent;
      if (r.has(k + "track_width_m")) {
        r.fail(k + "track_width_m", "only with tracks = \"isotropic\"");
      }
    }
    iso.n_min_cycles_per_m = r.number(k + "n_min_cycles_per_m", Sign::positive, 1.0e-3, 1.0);
    iso.n_max_cycles_per_m = r.number(k + "n_max_cycles_per_m", Sign::positive, 1.0e-2, 10.0);
    iso.resolution_cycles_per_m =
        r.optional_number(k + "resolution_cycles_per_m", Sign::positive, 1.0e-4, 1.0);
    iso.from_m = r.optional_number(k + "from_m", Sign::non_negative, 0.0, 1.0e6).value_or(0.0);
    const std::optional<double> to = r.optional_number(k + "to_m", Sign::positive, 1.0, 1.0e9);
    iso.taper_m = r.optional_number(k + "taper_m", Sign::positive, 0.5, 1000.0).value_or(10.0);
    if (iso.n_max_cycles_per_m <= iso.n_min_cycles_per_m) {
      r.fail(k + "n_max_cycles_per_m", "must be above n_min_cycles_per_m");
    }
    if (to) {
      iso.to_m = *to;
      if (iso.to_m < iso.from_m + 2.0 * iso.taper_m) {
        r.fail(k + "to_m", "must be at least from_m + 2 taper_m");
      }
    }
    iso.road_end_m = end_m;
    check_reached(r, k + "from_m", iso.from_m, travelled_m);
    rd.iso.push_back(iso);
  }
  for (std::size_t i = 0, n = r.table_array("road.bump"); i < n; ++i) {
    const std::string k = "road.bump[" + std::to_string(i) + "].";
    RoadBump b;
    b.at_m = r.number(k + "at_m", Sign::non_negative, 0.0, 1.0e6);
    b.length_m = r.number(k + "length_m", Sign::positive, 0.05, 100.0);
    b.height_m = r.number(k + "height_m", Sign::any, -0.2, 0.2);
    const std::string tracks = r.string(k + "tracks", {"both", "left", "right"});
    b.left = tracks != "right";
    b.right = tracks != "left";
    check_reached(r, k + "at_m", b.at_m, travelled_m);
    rd.bumps.push_back(b);
  }
  if (r.has("road.crown")) {
    rd.crown.cross_slope = r.number("road.crown.cross_slope_pct", Sign::any, -10.0, 10.0) / 100.0;
    rd.crown.start_m = r.number("road.crown.start_m", Sign::non_negative, 0.0, 1.0e6);
    rd.crown.ramp_m = r.number("road.crown.ramp_m", Sign::positive, 0.5, 1000.0);
    if (rd.crown.cross_slope != 0.0) check_reached(r, "road.crown.start_m", rd.crown.start_m, travelled_m);
  }
  for (std::size_t i = 0, n = r.table_array("road.turn"); i < n; ++i) {
    const std::string k = "road.turn[" + std::to_string(i) + "].";
    const bool left = r.string(k + "direction", {"left", "right"}) == "left";
    Trapezoid tz;
    tz.magnitude = r.number(k + "lateral_mps2", Sign::positive, 0.05, 8.0) * (left ? 1.0 : -1.0);
    tz.start_s = r.number(k + "start_s", Sign::non_negative, 0.0, 1.0e5);
    tz.ramp_s = r.number(k + "ramp_s", Sign::positive, 1.0e-2, 1.0e3);
    tz.hold_s = r.number(k + "hold_s", Sign::non_negative, 0.0, 1.0e5);
    check_starts_in_time(r, k + "start_s", tz.start_s, s.duration_s);
    rd.turns.push_back(tz);
  }
}
}  // namespace

Scenario load_scenario(const std::string& path, const ScenarioOverrides& overrides) {
  TomlReader r(path);
  Scenario s;
  s.source = path;
  s.name = r.string("name", {});
  s.duration_s = r.number("duration_s", Sign::positive, 1.0e-3, 1.0e5);

  const std::string kind = r.string("input.kind", {"none", "sine", "random", "bump", "road"});
  if (overrides.speed_mph) {
    if (kind != "road") {
      throw InputError("option --speed-mph: " + path + " is a " + kind +
                       " scenario (input.kind), not a road one: it has no road speed");
    }
    r.override_number("input.speed_mph", *overrides.speed_mph, "--speed-mph");
  }
  if (overrides.sleeper_mass_kg) {
    if (!r.has("sleeper")) {
      throw InputError("option --sleeper-mass-kg: " + path +
                       " has no [sleeper] table: the load's placement (x_m, y_m, z_m) is "
                       "the scenario's, give it there");
    }
    r.override_number("sleeper.mass_kg", *overrides.sleeper_mass_kg, "--sleeper-mass-kg");
    s.sleeper_mass_origin = "--sleeper-mass-kg";
  }
  if (kind == "sine") {
    s.kind = Scenario::Kind::sine;
    s.pattern = read_pattern(r, false);
    s.frequency_hz = r.number("input.frequency_hz", Sign::positive, 0.01, 100.0);
    s.amplitude_m = r.number("input.amplitude_m", Sign::positive, 1.0e-6, 0.1);
  } else if (kind == "random") {
    s.kind = Scenario::Kind::random;
    s.pattern = read_pattern(r, true);
    s.rms_m = r.number("input.rms_m", Sign::positive, 1.0e-6, 0.1);
    s.f_min_hz = r.number("input.f_min_hz", Sign::positive, 0.01, 100.0);
    s.f_max_hz = r.number("input.f_max_hz", Sign::positive, 0.01, 100.0);
    s.resolution_hz = r.number("input.resolution_hz", Sign::positive, 1.0e-3, 10.0);
    s.seed = static_cast<std::uint64_t>(r.integer("input.seed", 0, INT64_MAX));
    if (s.f_max_hz <= s.f_min_hz) r.fail("input.f_max_hz", "must be above input.f_min_hz");
    if ((s.f_max_hz - s.f_min_hz) / s.resolution_hz > 20000.0) {
      r.fail("input.resolution_hz", "too fine: more than 20000 components");
    }
  } else if (kind == "bump") {
    s.kind = Scenario::Kind::bump;
    s.bump_start_s = r.number("input.start_s", Sign::non_negative, 0.0, 1.0e5);
    s.bump_length_s = r.number("input.length_s", Sign::positive, 1.0e-3, 100.0);
    s.bump_height_left_m = r.number("input.height_left_m", Sign::any, -0.2, 0.2);
    s.bump_height_right_m = r.number("input.height_right_m", Sign::any, -0.2, 0.2);
    s.bump_right_delay_s = r.optional_number("input.right_delay_s", Sign::non_negative, 0.0, 100.0)
                               .value_or(0.0);
    check_starts_in_time(r, "input.start_s", s.bump_start_s, s.duration_s);
    if (s.bump_height_right_m != 0.0 && s.bump_right_delay_s > 0.0) {
      check_starts_in_time(r, "input.right_delay_s", s.bump_start_s + s.bump_right_delay_s, s.duration_s);
    }
  } else if (kind == "road") {
    s.kind = Scenario::Kind::road;
    // The tractor's frame motion is tabulated at 1 kHz (~100 bytes per ms).
    if (s.duration_s > 600.0) r.fail("duration_s", "road scenarios: at most 600 s");
    read_road(r, s);
  }

  s.lateral_mps2 = read_trapezoid(r, "lateral", "accel_mps2", Sign::any, -8.0, 8.0, s.duration_s);
  s.braking_mps2 = read_trapezoid(r, "braking", "decel_mps2", Sign::non_negative, 0.0, 10.0, s.duration_s);

  if (r.has("sleeper")) {
    // Negative: lighter than the design load (a light sleeper); the model checks that the
    // mass matrix stays positive definite.
    s.sleeper.mass_kg = r.number("sleeper.mass_kg", Sign::any, -500.0, 2000.0);
    s.sleeper.x_m = r.number("sleeper.x_m", Sign::any, -3.0, 3.0);
    s.sleeper.y_m = r.number("sleeper.y_m", Sign::any, -1.5, 1.5);
    s.sleeper.z_m = r.optional_number("sleeper.z_m", Sign::any, -2.0, 2.0).value_or(0.0);
  }
  s.leveling = r.optional_boolean("leveling.enabled").value_or(true);
  if (r.has("sensor")) {
    s.noise_rms_mv = r.number("sensor.noise_rms_mv", Sign::non_negative, 0.0, 1000.0);
    s.noise_seed = static_cast<std::uint64_t>(r.integer("sensor.noise_seed", 0, INT64_MAX));
  }
  r.finish();
  return s;
}

namespace {
// SplitMix64's output function (Steele, Lea & Flood 2014): a bijection that scatters
// neighbouring seeds.
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}
}  // namespace

double road_end_m(const RoadScenario& rd, double duration_s) {
  return SpeedProfile(rd.speed_mps, rd.speed_changes).distance_m(duration_s + 0.01) + 1.0;
}

std::optional<std::uint64_t> parse_road_seed(const std::string& text) {
  constexpr std::uint64_t kMax = 9223372036854775807ULL;  // 2^63 - 1, as the files' seeds
  if (text.empty() || text.size() > 19U) return std::nullopt;
  std::uint64_t v = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    const auto digit = static_cast<std::uint64_t>(c - '0');
    if (v > (kMax - digit) / 10U) return std::nullopt;
    v = v * 10U + digit;
  }
  return v;
}

void reseed_road(Scenario& s, std::uint64_t road_seed) {
  if (s.kind != Scenario::Kind::road || s.road.iso.empty()) {
    throw InputError(s.source + ": a road seed needs an ISO 8608 road component ([[road.iso8608]])");
  }
  if (road_seed == 0U) return;
  const std::uint64_t mix = splitmix64(road_seed);
  for (IsoRoad& iso : s.road.iso) iso.seed = splitmix64(iso.seed ^ mix);
}

}  // namespace cabsusp::plant
