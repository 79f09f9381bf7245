// SPDX-License-Identifier: Apache-2.0
// test_mr_damper.cpp — the MR damper law (docs/design.md §7, numbers typed here from the design)
// and its first-order current lag through the whole plant.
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

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(force_table_matches_design),
      cmocka_unit_test(plant_damper_force_opposes_relative_velocity),
      cmocka_unit_test(current_lag_time_constant),
      cmocka_unit_test(current_lag_erk),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
