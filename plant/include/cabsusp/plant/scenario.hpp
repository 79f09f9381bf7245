// SPDX-License-Identifier: Apache-2.0
// scenario.hpp — what drives the plant: frame motion under the rear cross beam (and, on the
// road, at the front mounts), lateral and braking accelerations, the sleeper load, the
// leveling switch and sensor noise; the Scenario data and its loader (scenario_load.cpp).
//
// Scenario files live in plant/scenarios/ and are validated like parameter files
// ("FILE:KEY: what"). ScenarioInputs (scenario_inputs.hpp) turns a Scenario into time
// functions for the model. Road scenarios (kind = "road") drive a tractor model
// (tractor.hpp) with a road profile (road.hpp) at a speed profile.
#ifndef CABSUSP_PLANT_SCENARIO_HPP
#define CABSUSP_PLANT_SCENARIO_HPP

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cabsusp/plant/road.hpp"
#include "cabsusp/plant/tractor.hpp"

namespace cabsusp::plant {

// Trapezoidal pulse: 0 until start, linear ramp to magnitude over ramp_s, hold for hold_s,
// linear ramp back to 0 over ramp_s. (value and breakpoints: scenario_inputs.cpp, with the
// other input time functions.)
struct Trapezoid {
  double magnitude = 0.0;
  double start_s = 0.0;
  double ramp_s = 0.0;
  double hold_s = 0.0;
  double value(double t) const;
  void breakpoints(std::vector<double>& out) const;
};

// Sleeper load offset: a point mass rigidly fixed to the cab at (x, y, z) from the CG.
// Negative mass: a sleeper lighter than the design load the parameter file's mass carries.
struct SleeperLoad {
  double mass_kg = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
};

// Road run (plant/MODEL.md "Road"): the tractor, the speed profile and the road under it.
struct RoadScenario {
  TractorParams tractor;
  double speed_mps = 0.0;                 // at t = 0
  std::vector<SpeedChange> speed_changes;  // sorted, non-overlapping
  std::vector<IsoRoad> iso;
  std::vector<RoadBump> bumps;
  Crown crown;
  std::vector<Trapezoid> turns;  // lateral acceleration, + = toward the left (left turn)
};

// Standard gravity for the crown's lateral component (the cab's own g is in its Params).
constexpr double kRoadGravity_mps2 = 9.80665;

struct Scenario {
  enum class Kind { none, sine, random, bump, road };
  // heave: left = right; roll: right = -left; independent (random only): own phases.
  enum class Pattern { heave, roll, independent };

  std::string name;
  std::string source;
  double duration_s = 10.0;

  Kind kind = Kind::none;
  Pattern pattern = Pattern::heave;
  // sine: frame displacement z = A sin(2 pi f t) (left; right by pattern)
  double frequency_hz = 0.0;
  double amplitude_m = 0.0;
  // random: sum of sines on a grid f_min..f_max step resolution, random phases from seed,
  // flat velocity spectrum (displacement amplitude ~ 1/f), scaled to rms_m displacement.
  double rms_m = 0.0;
  double f_min_hz = 0.5;
  double f_max_hz = 15.0;
  double resolution_hz = 0.02;
  std::uint64_t seed = 1;
  // bump: z = h/2 (1 - cos(2 pi (t - t0)/T)) on [t0, t0 + T], right side delayed.
  double bump_start_s = 0.0;
  double bump_length_s = 0.0;
  double bump_height_left_m = 0.0;
  double bump_height_right_m = 0.0;
  double bump_right_delay_s = 0.0;

  // road: frame motion at the cab mounts from the tractor model
  RoadScenario road;

  Trapezoid lateral_mps2;  // lateral acceleration, + = toward the left (left turn)
  Trapezoid braking_mps2;  // deceleration, + = braking (nose dives)
  SleeperLoad sleeper;
  // The option that replaced [sleeper] mass_kg ("--sleeper-mass-kg"; "" = the file's), so
  // the model's check of the load (Simulation) names it.
  std::string sleeper_mass_origin;
  bool leveling = true;

  double noise_rms_mv = 0.0;  // sensor noise at the sensor output, 0 = off
  std::uint64_t noise_seed = 1;
};

// Values that replace a scenario file's own (cabsusp-hil run --speed-mph, --sleeper-mass-kg;
// sweep axes). Each replaces its key before the key is read, so it is checked as the file's
// (range, and what depends on it: a bump the tractor no longer reaches at a lower speed);
// an error names the option. speed_mph: [input] speed_mph, the speed at t = 0 (a road
// scenario only; [[road.speed_change]] keep their to_mph). sleeper_mass_kg: [sleeper]
// mass_kg, at the file's placement (a scenario with a [sleeper] table only).
struct ScenarioOverrides {
  std::optional<double> speed_mph;
  std::optional<double> sleeper_mass_kg;
};

Scenario load_scenario(const std::string& path, const ScenarioOverrides& overrides = {});

// Road-seed sweeps: a new realisation of the same road. Road seed 0 keeps the file's
// seeds; road seed n > 0 replaces the random seed of every ISO 8608 component by
// splitmix64(file seed XOR splitmix64(n)) (Steele, Lea & Flood 2014), so every component
// still gets its own stream and the same (file, n) always gives the same road. Throws
// InputError naming the file when the scenario has no ISO 8608 component (a seed would
// change nothing).
void reseed_road(Scenario& s, std::uint64_t road_seed);
// The text of a --road-seed option: decimal digits only, 0..2^63-1; nullopt otherwise.
std::optional<std::uint64_t> parse_road_seed(const std::string& text);

// Road scenarios: the farthest point of the road the steer axle reaches, its distance at
// duration_s + 10 ms plus 1 m (the axles behind it see less: the road they need starts
// -(their offset + 1 m) behind 0). The loader gives every ISO component this end, from the
// file's duration_s, so a shorter run (--duration) drives over the same road.
double road_end_m(const RoadScenario& rd, double duration_s);

}  // namespace cabsusp::plant

#endif
