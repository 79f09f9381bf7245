// SPDX-License-Identifier: Apache-2.0
// test_mr_damper.cpp — the MR damper law (docs/design.md §7, numbers typed here from the design)
// and its first-order current lag through the whole plant.
#include <algorithm>
#include <array>
#include <cstring>
#include <vector>

#include "cabsusp/plant/model.hpp"
#include "cabsusp/plant/simulation.hpp"

#include "plant_test.hpp"  // last: cmocka.h

namespace cp = cabsusp::plant;
using cp::Model;

static double design_force(double v, double i) {
  return (30.0 + 1650.0 * std::tanh(0.72 * i)) * std::tanh(v / 0.015) + (350.0 + 550.0 * i) * v;
}

static void force_table_matches_design(void** state) {
  (void)state;
  const cp::Params p = plant_test::params("table-3.2");
  for (double i : {0.0, 0.25, 0.5, 1.0, 1.5, 2.0}) {
    for (double v : {-1.0, -0.5, -0.2, -0.05, -0.015, -0.001, 0.0, 0.001, 0.015, 0.05, 0.2, 0.5, 1.0}) {
      const double f = cp::mr_force_n(p.mr, v, i);
      ASSERT_NEAR(f, design_force(v, i), 1e-9 * (1.0 + std::fabs(f)));
      ASSERT_NEAR(cp::mr_force_n(p.mr, -v, i), -f, 1e-9 * (1.0 + std::fabs(f)));  // odd in v
    }
  }
  // "about 100 N at 0 A and about 1200 N at 1 A" (Marcu 2009 ch. 6) at 0.2 m/s.
  ASSERT_REL(cp::mr_force_n(p.mr, 0.2, 0.0), 100.0, 0.05);
  ASSERT_REL(cp::mr_force_n(p.mr, 0.2, 1.0), 1200.0, 0.05);
  // Monotone in current at fixed velocity.
  for (double i = 0.0; i < 2.0; i += 0.1) {
    assert_true(cp::mr_force_n(p.mr, 0.1, i + 0.1) > cp::mr_force_n(p.mr, 0.1, i));
  }
}

// In the plant the damper opposes the relative velocity: force on the cab = -F(v_rel, i).
static void plant_damper_force_opposes_relative_velocity(void** state) {
  (void)state;
  const cp::Params p = plant_test::params("table-3.2");
  const cp::Model model(p, cp::DamperKind::mr, false);
  Model::Vec x = model.equilibrium({0.8, 0.8});
  x[Model::P_Z] = p.mass_kg * 0.1;  // cab rising at 0.1 m/s, frame still: extension
  cp::ModelInputs u;
  u.current_cmd_a = {0.8, 0.8};
  const cp::ModelOutputs o = model.outputs(x, u);
  ASSERT_NEAR(o.vrel_mps[0], 0.1, 1e-12);
  ASSERT_NEAR(o.damper_force_n[0], -design_force(0.1, 0.8), 1e-9);
  assert_true(o.acc_mps2[0] < 0.0);  // decelerated
}

// A current step 0 -> (1.0, 0.5) A at t0: i(t) = I (1 - exp(-(t - t0)/tau)), tau = 8 ms.
static void current_lag_time_constant(void** state) {
  (void)state;
  const cp::Params p = plant_test::params("table-3.2");
  cp::SimulationOptions o;
  o.rtol = 1e-10;
  cp::Simulation sim(p, plant_test::still(1.0, false), cp::DamperKind::mr, {0.0, 0.0}, o);
  for (int k = 0; k < 100; ++k) sim.step();
  const double t0 = sim.t();
  sim.set_current_command({1.0, 0.5});
  for (int k = 0; k < 100; ++k) {
    sim.step();
    const double t = sim.t() - t0;
    const double i = sim.sample().phys.current_a[0];
    ASSERT_NEAR(i, 1.0 * (1 - std::exp(-t / 0.008)), 1e-6);
    ASSERT_NEAR(sim.sample().phys.current_a[1], 0.5 * (1 - std::exp(-t / 0.008)), 1e-6);
    // The time constant seen in each sample: tau = -t / ln(1 - i/I).
    if (k == 4 || k == 7 || k == 19) {
      const double tau = -t / std::log(1.0 - i / 1.0);
      print_message("t=%.3f s after the step: i=%.6f A, tau=%.6f s\n", t, i, tau);
      ASSERT_REL(tau, 0.008, 1e-3);
    }
  }
  assert_int_equal(sim.restarts(), 0);  // a command change restarts nothing, cvode included
  // The driver limit: a 3 A command settles at i_max = 2 A.
  sim.set_current_command({3.0, 3.0});
  for (int k = 0; k < 200; ++k) sim.step();
  ASSERT_NEAR(sim.sample().phys.current_a[0], p.mr.i_max_a, 1e-6);
}

// The same lag with --integrator erk and a new command every control period (the command
// grid erk stops on, SimulationOptions::command_period_s): each command's exponential from
// the current it found, and no restart for any of them (the lag is solved in closed form, so
// the derivatives ERKStep carries across a sample stay valid). At most three steps per
// sample, at most eight RHS evaluations per step. A command off that grid comes after erk
// has stepped past it: erk restarts there, once, and the current is still exact.
static void current_lag_erk(void** state) {
  (void)state;
  const cp::Params p = plant_test::params("table-3.2");
  cp::SimulationOptions o;
  o.integrator = cp::Integrator::erk;
  o.command_period_s = 0.005;
  cp::Simulation sim(p, plant_test::still(1.0, false), cp::DamperKind::mr, {0.0, 0.0}, o);
  for (int k = 0; k < 100; ++k) sim.step();
  double t0 = sim.t(), i0 = 0.0, cmd = 0.0;
  for (int k = 0; k < 200; ++k) {
    if (k % 5 == 0) {  // a new command every control period, as the ECU sends them
      i0 = i0 == 0.0 && k == 0 ? 0.0 : cmd + (i0 - cmd) * std::exp(-(sim.t() - t0) / 0.008);
      t0 = sim.t();
      cmd = 0.2 + 0.15 * (k / 5 % 7);
      sim.set_current_command({cmd, cmd});
    }
    sim.step();
    const double want = cmd + (i0 - cmd) * std::exp(-(sim.t() - t0) / 0.008);
    ASSERT_NEAR(sim.sample().phys.current_a[0], want, 1e-5);
  }
  assert_int_equal(sim.restarts(), 0);
  const cp::SolverStats st = sim.solver_stats();
  print_message("erk: %ld steps, %ld RHS over 300 samples, %ld restarts\n", st.steps, st.rhs_evals,
                sim.restarts());
  assert_true(st.steps >= 40 && st.steps <= 900);  // at least one per command period
  assert_true(st.rhs_evals <= 8 * st.steps);
  for (int k = 0; k < 2; ++k) sim.step();  // sample 302: off the 5 ms grid
  i0 = cmd + (i0 - cmd) * std::exp(-(sim.t() - t0) / 0.008);
  t0 = sim.t();
  cmd = 1.5;
  sim.set_current_command({cmd, cmd});
  for (int k = 0; k < 20; ++k) {
    sim.step();
    ASSERT_NEAR(sim.sample().phys.current_a[0], cmd + (i0 - cmd) * std::exp(-(sim.t() - t0) / 0.008),
                1e-5);
  }
  assert_int_equal(sim.restarts(), 1);
}

// erk's samples against cvode's at rtol 1e-10 on a bump that drives the MR dampers hard and
// into the stops, with the current command changing every control period: on erk's 5 ms
// command grid (no restart), off it (erk has stepped past the command under the old one
// and must restart there) and with no grid at all (command_period_s = 0, every command a
// restart). At every sample, both corners: deflection, relative velocity and acceleration
// within half an ADC count, and the same bump-stop impacts. One count is 5 V / 2^16 at the
// converter, x4 the conditioning divider, through the sensor's scale (plant/MODEL.md
// "Sensor chain": 5 mm/V, 0.1 (m/s)/V, 0.980665 (m/s2)/V): 1.53 um, 30.5 um/s,
// 2.99e-4 m/s2.
struct MrRun {
  std::vector<cp::PlantSample> samples;
  std::array<long, 2> impacts{0, 0};
  long restarts = 0;
};

static MrRun run_bump(const cp::Params& p, const cp::Scenario& s, cp::Integrator in,
                      double command_period_s, long phase, double duration_s) {
  cp::SimulationOptions o;
  o.integrator = in;
  o.rtol = 1e-10;  // cvode's; erk keeps its default erk_rtol
  o.command_period_s = command_period_s;
  o.duration_s = duration_s;
  cp::Simulation sim(p, s, cp::DamperKind::mr, {1.0, 1.0}, o);
  MrRun r;
  const long n = std::lround(duration_s / o.sample_s);
  for (long k = 0; k < n; ++k) {
    if (k > 0 && k % 5 == phase) {  // the sample before step() is at t = k ms
      const double left_a = 0.1 + 0.3 * static_cast<double>((k / 5) % 7);  // 0.1 .. 1.9 A
      sim.set_current_command({left_a, 2.0 - left_a});
    }
    sim.step();
    r.samples.push_back(sim.sample());
  }
  r.impacts = sim.bump_stops().impacts;
  r.restarts = sim.restarts();
  return r;
}

static void erk_matches_cvode_with_commands(void** state) {
  (void)state;
  const cp::Params p = plant_test::params("table-3.2");
  const cp::Scenario s = cp::load_scenario(cp::resolve_data_file("bump-rear-left", "scenarios"));
  const double count_v = 5.0 / 65536.0 * 4.0;  // sensor volts per ADC count
  const double count_d_m = 5e-3 * count_v, count_v_mps = 0.1 * count_v,
               count_a_mps2 = 0.980665 * count_v;
  const double duration_s = 2.0;  // the bump at 0.5 s, the stops, the ring-down
  struct Case {
    const char* name;
    double command_period_s;
    long phase;  // commands at samples k with k % 5 == phase
    bool restarts;
  };
  for (const Case& c : {Case{"on the 5 ms grid", 0.005, 0, false},
                        Case{"off the 5 ms grid", 0.005, 2, true},
                        Case{"no grid (command_period_s = 0)", 0.0, 0, true}}) {
    const MrRun ref = run_bump(p, s, cp::Integrator::cvode, c.command_period_s, c.phase, duration_s);
    const MrRun erk = run_bump(p, s, cp::Integrator::erk, c.command_period_s, c.phase, duration_s);
    double worst_d = 0.0, worst_v = 0.0, worst_a = 0.0;
    for (std::size_t k = 0; k < ref.samples.size(); ++k) {
      const cp::ModelOutputs& a = erk.samples[k].phys;
      const cp::ModelOutputs& b = ref.samples[k].phys;
      worst_d = std::max(worst_d, (a.d_m - b.d_m).cwiseAbs().maxCoeff() / count_d_m);
      worst_v = std::max(worst_v, (a.vrel_mps - b.vrel_mps).cwiseAbs().maxCoeff() / count_v_mps);
      worst_a = std::max(worst_a, (a.acc_mps2 - b.acc_mps2).cwiseAbs().maxCoeff() / count_a_mps2);
    }
    print_message("%s: worst %.3f count deflection, %.3f velocity, %.3f acceleration; "
                  "impacts erk %ld/%ld cvode %ld/%ld; erk restarts %ld\n",
                  c.name, worst_d, worst_v, worst_a, erk.impacts[0], erk.impacts[1], ref.impacts[0],
                  ref.impacts[1], erk.restarts);
    assert_true(worst_d <= 0.5);
    assert_true(worst_v <= 0.5);
    assert_true(worst_a <= 0.5);
    assert_true(ref.impacts[0] + ref.impacts[1] > 0);  // the case reaches the stops
    assert_true(erk.impacts == ref.impacts);
    // Off the grid every command is a restart of erk (each one differs from the last).
    if (c.restarts) {
      assert_true(erk.restarts > 0);
    } else {
      assert_int_equal(erk.restarts, 0);
    }
  }
}

static void command_period_is_checked(void** state) {
  (void)state;
  const cp::Params p = plant_test::params("table-3.2");
  for (double bad : {-0.005, 0.0025, 0.0004, std::nan(""), HUGE_VAL}) {
    cp::SimulationOptions o;
    o.integrator = cp::Integrator::erk;
    o.command_period_s = bad;
    try {
      cp::Simulation sim(p, plant_test::still(1.0, false), cp::DamperKind::mr, {0.0, 0.0}, o);
      print_error("no error for command_period_s = %g\n", bad);
      fail();
    } catch (const cp::RunError& e) {
      print_message("  %s\n", e.what());
      assert_non_null(std::strstr(e.what(), "SimulationOptions::command_period_s: "));
    }
  }
  for (double good : {0.0, 0.001, 0.005, 0.02}) {
    cp::SimulationOptions o;
    o.integrator = cp::Integrator::erk;
    o.command_period_s = good;
    cp::Simulation sim(p, plant_test::still(1.0, false), cp::DamperKind::mr, {0.0, 0.0}, o);
    sim.step();
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(force_table_matches_design),
      cmocka_unit_test(plant_damper_force_opposes_relative_velocity),
      cmocka_unit_test(current_lag_time_constant),
      cmocka_unit_test(current_lag_erk),
      cmocka_unit_test(erk_matches_cvode_with_commands),
      cmocka_unit_test(command_period_is_checked),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
