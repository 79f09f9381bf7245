// SPDX-License-Identifier: Apache-2.0
// fuzz_toml_scenario.cpp — cabsusp::plant::load_scenario() on any file content (plant/).
// Contract: a Scenario whose values are in the ranges scenario_load.cpp validates (finite,
// duration > 0, per kind: frequency, amplitude, rms, f_min < f_max, at most 20000 random
// components, road at most 600 s, its ISO components' band, tracks and track width, and the
// road they are generated on no longer than the speed profile can reach in 600 s, ...), or
// InputError; any other exception or a crash is a finding. (A road scenario may name a
// tractor file: that load is checked the same.)
#include "cabsusp/plant/scenario.hpp"
#include "fuzz_toml_common.hpp"

using cabsusp::plant::IsoRoad;
using cabsusp::plant::Scenario;
using cabsusp::plant::Trapezoid;
using fuzz::check;
using fuzz::in_range;

static void trapezoid(const Trapezoid& t, double lo, double hi) {
  in_range(t.magnitude, lo, hi);
  in_range(t.start_s, 0.0, 1.0e5);
  check(t.magnitude == 0.0 || (std::isfinite(t.ramp_s) && t.ramp_s > 0.0));
  in_range(t.hold_s, 0.0, 1.0e5);
}

static void validate(const Scenario& s) {
  in_range(s.duration_s, 1.0e-3, 1.0e5, true);
  switch (s.kind) {
    case Scenario::Kind::sine:
      check(s.pattern != Scenario::Pattern::independent);
      in_range(s.frequency_hz, 0.01, 100.0, true);
      in_range(s.amplitude_m, 1.0e-6, 0.1, true);
      break;
    case Scenario::Kind::random:
      in_range(s.rms_m, 1.0e-6, 0.1, true);
      in_range(s.f_min_hz, 0.01, 100.0, true);
      in_range(s.f_max_hz, 0.01, 100.0, true);
      in_range(s.resolution_hz, 1.0e-3, 10.0, true);
      check(s.f_max_hz > s.f_min_hz);
      check((s.f_max_hz - s.f_min_hz) / s.resolution_hz <= 20000.0);
      check(s.seed <= static_cast<std::uint64_t>(INT64_MAX));
      break;
    case Scenario::Kind::bump:
      in_range(s.bump_start_s, 0.0, 1.0e5);
      in_range(s.bump_length_s, 1.0e-3, 100.0, true);
      in_range(s.bump_height_left_m, -0.2, 0.2);
      in_range(s.bump_height_right_m, -0.2, 0.2);
      in_range(s.bump_right_delay_s, 0.0, 100.0);
      break;
    case Scenario::Kind::road:
      check(s.duration_s <= 600.0);
      check(std::isfinite(s.road.speed_mps) && s.road.speed_mps >= 0.0);
      check(s.road.speed_mps <= 90.0 * 0.44704 + 1e-9);
      for (const IsoRoad& r : s.road.iso) {
        check(r.road_class >= 'A' && r.road_class <= 'H');
        if (r.tracks == IsoRoad::Tracks::isotropic) {
          in_range(r.track_width_m, 0.5, 4.0, true);
        } else {
          check(r.track_width_m == 0.0);
        }
        in_range(r.n_min_cycles_per_m, 1.0e-3, 1.0, true);
        in_range(r.n_max_cycles_per_m, 1.0e-2, 10.0, true);
        check(r.n_max_cycles_per_m > r.n_min_cycles_per_m);
        if (r.resolution_cycles_per_m) in_range(*r.resolution_cycles_per_m, 1.0e-4, 1.0, true);
        in_range(r.from_m, 0.0, 1.0e6);
        in_range(r.taper_m, 0.5, 1000.0, true);
        check(std::isinf(r.to_m) ? r.to_m > 0.0
                                 : r.to_m <= 1.0e9 && r.to_m >= r.from_m + 2.0 * r.taper_m);
        // The generator's transform covers [from_m, min(to_m, road_end_m)]: 600 s at 90 mph.
        in_range(r.road_end_m, 1.0, 600.01 * 90.0 * 0.44704 + 1.0 + 1e-6, true);
      }
      for (const auto& b : s.road.bumps) {
        in_range(b.at_m, 0.0, 1.0e6);
        in_range(b.length_m, 0.05, 100.0, true);
        in_range(b.height_m, -0.2, 0.2);
      }
      break;
    case Scenario::Kind::none:
      break;
  }
  trapezoid(s.lateral_mps2, -8.0, 8.0);
  trapezoid(s.braking_mps2, 0.0, 10.0);
  in_range(s.sleeper.mass_kg, -500.0, 2000.0);
  in_range(s.sleeper.x_m, -3.0, 3.0);
  in_range(s.sleeper.y_m, -1.5, 1.5);
  in_range(s.sleeper.z_m, -2.0, 2.0);
  in_range(s.noise_rms_mv, 0.0, 1000.0);
  check(s.noise_seed <= static_cast<std::uint64_t>(INT64_MAX));
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // the file alone (no command-line overrides)
  fuzz::run(data, size, [](const std::string& p) { return cabsusp::plant::load_scenario(p); }, validate);
  return 0;
}
