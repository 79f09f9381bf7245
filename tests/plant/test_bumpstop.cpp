// SPDX-License-Identifier: Apache-2.0
// test_bumpstop.cpp — bump stops: the force law, impact counting (CVODE root finding) and
// the peak force, against the 1 kHz trace read back here.
#include "cabsusp/plant/model.hpp"
#include "cabsusp/plant/simulation.hpp"

#include "plant_test.hpp"  // last: cmocka.h

namespace cp = cabsusp::plant;
using cp::Model;

static void force_law(void** state) {
  (void)state;
  const cp::Params p = plant_test::params("table-3.2");
  const double k1 = p.bump.k_linear_n_per_m, k3 = p.bump.k_cubic_n_per_m3;
  ASSERT_NEAR(cp::bump_stop_force_n(p.bump, 0.0), 0.0, 0.0);
  ASSERT_NEAR(cp::bump_stop_force_n(p.bump, 0.0249), 0.0, 0.0);
  ASSERT_NEAR(cp::bump_stop_force_n(p.bump, -0.0249), 0.0, 0.0);
  for (double e : {0.001, 0.005, 0.01}) {
    const double f = k1 * e + k3 * e * e * e;  // progressive
    ASSERT_REL(cp::bump_stop_force_n(p.bump, 0.025 + e), -f, 1e-12);  // pushes the cab down
    ASSERT_REL(cp::bump_stop_force_n(p.bump, -0.025 - e), f, 1e-12);  // pushes it up
  }
}

// Count entries into |d| > gap in a trace sampled every ms.
struct Seen {
  long entries[2] = {0, 0};
  double peak[2] = {0, 0};
  bool in[2] = {false, false};
  void add(const cp::Params& p, const Eigen::Vector2d& d) {
    for (int s = 0; s < 2; ++s) {
      const bool now = std::fabs(d[s]) > p.bump.gap_m;
      if (now && !in[s]) ++entries[s];
      in[s] = now;
      const double e = std::fabs(d[s]) - p.bump.gap_m;
      if (e > 0) peak[s] = std::max(peak[s], p.bump.k_linear_n_per_m * e + p.bump.k_cubic_n_per_m3 * e * e * e);
    }
  }
};

static void bump_pulse_impacts_and_peak_force(void** state) {
  (void)state;
  const cp::Params p = plant_test::params("table-3.2");
  const cp::Scenario s = cp::load_scenario(cp::resolve_data_file("bump-rear-left", "scenarios"));
  cp::Simulation sim(p, s, cp::DamperKind::stock);
  Seen seen;
  const long n = std::lround(s.duration_s / 1e-3);
  for (long k = 0; k < n; ++k) {
    sim.step();
    seen.add(p, sim.sample().phys.d_m);
  }
  const auto& b = sim.bump_stops();
  print_message("impacts L %ld R %ld (trace %ld %ld), peak L %.1f N (trace %.1f)\n", b.impacts[0],
                b.impacts[1], seen.entries[0], seen.entries[1], b.peak_force_n[0], seen.peak[0]);
  assert_true(b.impacts[0] >= 1);
  for (int side = 0; side < 2; ++side) {
    assert_int_equal(b.impacts[side], seen.entries[side]);
    ASSERT_REL(b.peak_force_n[side], seen.peak[side], 1e-9);
  }
}

// Undamped free oscillation from a large upward heave velocity: the cab bounces between the
// upper and lower stops; the root-found count matches the trace over many contacts.
static void free_bounce_counts_every_contact(void** state) {
  (void)state;
  cp::Params p = plant_test::params("table-3.2");
  for (double& c : p.c_n_s_per_m) c = 0.0;
  cp::SimulationOptions o;
  o.rtol = 1e-9;
  cp::Simulation sim(p, plant_test::still(4.0, false), cp::DamperKind::stock, {0.0, 0.0}, o);
  Eigen::VectorXd x = sim.state();
  x[Model::P_Z] = p.mass_kg * 0.4;  // 0.4 m/s upward
  sim.set_state(x);
  Seen seen;
  for (int k = 0; k < 4000; ++k) {
    sim.step();
    seen.add(p, sim.sample().phys.d_m);
  }
  const auto& b = sim.bump_stops();
  print_message("bounce: impacts L %ld R %ld (trace %ld %ld)\n", b.impacts[0], b.impacts[1],
                seen.entries[0], seen.entries[1]);
  assert_true(b.impacts[0] >= 4);  // up and down, repeatedly
  assert_int_equal(b.impacts[0], seen.entries[0]);
  assert_int_equal(b.impacts[1], seen.entries[1]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(force_law),
      cmocka_unit_test(bump_pulse_impacts_and_peak_force),
      cmocka_unit_test(free_bounce_counts_every_contact),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
