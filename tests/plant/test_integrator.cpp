// SPDX-License-Identifier: Apache-2.0
// test_integrator.cpp — plant/src/cvode_solver.cpp and the model's Jacobian; the whole
// plant against the closed-form solution of a single decoupled mode.
#include <algorithm>
#include <cstring>
#include <vector>

#include "cabsusp/plant/cvode_solver.hpp"
#include "cabsusp/plant/errors.hpp"
#include "cabsusp/plant/model.hpp"
#include "cabsusp/plant/simulation.hpp"

#include "plant_test.hpp"  // last: cmocka.h

namespace cp = cabsusp::plant;
using cp::CvodeSolver;
using cp::Model;

static CvodeSolver::Options opts(int n, double rtol, double atol) {
  CvodeSolver::Options o;
  o.rtol = rtol;
  o.atol = Eigen::VectorXd::Constant(n, atol);
  return o;
}

// Harmonic oscillator x'' = -w^2 x: stops exactly at tout, matches cos/sin.
static void solver_stops_exactly_and_is_accurate(void** state) {
  (void)state;
  const double w = 2 * M_PI * 1.3;
  auto rhs = [w](double, CvodeSolver::ConstVecRef x, CvodeSolver::VecRef xd) {
    xd[0] = x[1];
    xd[1] = -w * w * x[0];
  };
  auto jac = [w](double, CvodeSolver::ConstVecRef, CvodeSolver::MatRef j) {
    j(0, 1) = 1.0;
    j(1, 0) = -w * w;
  };
  CvodeSolver s(0.0, Eigen::Vector2d(1.0, 0.0), rhs, jac, 0, nullptr, opts(2, 1e-10, 1e-12));
  double worst = 0.0;
  for (int k = 1; k <= 2000; ++k) {
    const double tout = k * 1e-3;
    assert_true(s.advance(tout) == CvodeSolver::Stop::reached);
    assert_true(s.t() == tout);  // exactly, not interpolated past it
    worst = std::max(worst, std::fabs(s.x()[0] - std::cos(w * tout)));
  }
  print_message("oscillator: worst error %.3g over 2 s\n", worst);
  assert_true(worst < 1e-7);
}

// Root finding: x' = 1 from 0, root x - 0.3.
static void solver_finds_roots(void** state) {
  (void)state;
  auto rhs = [](double, CvodeSolver::ConstVecRef, CvodeSolver::VecRef xd) { xd[0] = 1.0; };
  auto root = [](double, CvodeSolver::ConstVecRef x, CvodeSolver::VecRef g) { g[0] = x[0] - 0.3; };
  CvodeSolver s(0.0, Eigen::VectorXd::Zero(1), rhs, nullptr, 1, root, opts(1, 1e-10, 1e-12));
  assert_true(s.advance(1.0) == CvodeSolver::Stop::root);
  ASSERT_NEAR(s.t(), 0.3, 1e-9);
  assert_int_equal(s.roots_found()[0], 1);
  assert_true(s.advance(1.0) == CvodeSolver::Stop::reached);
  ASSERT_NEAR(s.x()[0], 1.0, 1e-9);
}

// erk steps freely past the samples asked for: a root in a step beyond the sample is
// reported at the call whose sample is past it, and two roots in one step both, in order.
// x' = 1 from 0, roots x - 0.3 and x - 0.31 (one step of the linear solution covers both).
static void erk_reports_roots_past_the_sample_in_order(void** state) {
  (void)state;
  auto rhs = [](double, CvodeSolver::ConstVecRef, CvodeSolver::VecRef xd) { xd[0] = 1.0; };
  auto roots = [](double, CvodeSolver::ConstVecRef x, CvodeSolver::VecRef g) {
    g[0] = x[0] - 0.3;
    g[1] = x[0] - 0.31;
  };
  CvodeSolver::Options o = opts(1, 1e-6, 1e-8);
  o.method = CvodeSolver::Method::erk;
  CvodeSolver s(0.0, Eigen::VectorXd::Zero(1), rhs, nullptr, 2, roots, o);
  std::vector<double> root_t;
  std::vector<int> root_which;
  for (int k = 1; k <= 500; ++k) {
    const double tout = k * 1e-3;
    for (;;) {
      const CvodeSolver::Stop r = s.advance(tout, 1.0);
      if (r == CvodeSolver::Stop::reached) break;
      root_t.push_back(s.t());
      const std::vector<int> f = s.roots_found();
      root_which.push_back(f[0] != 0 ? 0 : 1);
      assert_true(s.t() <= tout + 1e-12);  // never a root after the sample it comes with
    }
    assert_true(s.t() == tout);
    ASSERT_NEAR(s.x()[0], tout, 1e-9);  // the sample itself, interpolated in the step
  }
  assert_int_equal(root_t.size(), 2);
  ASSERT_NEAR(root_t[0], 0.3, 1e-9);
  ASSERT_NEAR(root_t[1], 0.31, 1e-9);
  assert_int_equal(root_which[0], 0);
  assert_int_equal(root_which[1], 1);
  assert_true(s.integrator_t() > 0.5);  // it did step past the samples
}

// A failure is an exception naming the call, the flag and the simulated time.
static void solver_failure_names_call_flag_and_time(void** state) {
  (void)state;
  auto rhs = [](double t, CvodeSolver::ConstVecRef x, CvodeSolver::VecRef xd) {
    xd[0] = t < 0.5 ? -x[0] : std::nan("");
  };
  CvodeSolver s(0.0, Eigen::VectorXd::Ones(1), rhs, nullptr, 0, nullptr, opts(1, 1e-8, 1e-10));
  bool thrown = false;
  try {
    for (int k = 1; k <= 1000; ++k) s.advance(k * 1e-3);
  } catch (const cp::CvodeError& e) {
    thrown = true;
    print_message("got: %s\n", e.what());
    assert_true(e.flag() < 0);
    assert_true(e.t_s() >= 0.49 && e.t_s() <= 0.51);
    assert_non_null(std::strstr(e.what(), "CVode failed: flag"));
    assert_non_null(std::strstr(e.what(), "at t=0.5"));
  }
  assert_true(thrown);

  // An exception inside the right-hand side comes back out, named, not through C.
  auto throwing = [](double t, CvodeSolver::ConstVecRef, CvodeSolver::VecRef xd) {
    if (t > 0.2) throw std::runtime_error("model exploded");
    xd[0] = 0.0;
  };
  CvodeSolver s2(0.0, Eigen::VectorXd::Ones(1), throwing, nullptr, 0, nullptr, opts(1, 1e-8, 1e-10));
  thrown = false;
  try {
    s2.advance(1.0);
  } catch (const cp::CvodeError& e) {
    thrown = true;
    assert_non_null(std::strstr(e.what(), "model exploded"));
  }
  assert_true(thrown);
}

// The analytic Jacobian against central differences, MR dampers, bump stop engaged,
// leveling on, frame moving, front anti-roll bar twisted (q_FL != q_FR).
static void model_jacobian_matches_finite_differences(void** state) {
  (void)state;
  const cp::Params p = plant_test::params("table-3.2");
  assert_true(p.anti_roll_n_m_per_rad > 0.0);
  const cp::SleeperLoad sl{120.0, -0.7, 0.1, 0.2};
  const cp::Model model(p, cp::DamperKind::mr, true, sl);
  Eigen::VectorXd x(Model::kNumStates);
  x << 30.0, -12.0, 9.0, 0.004, -0.003, 0.031, -0.012, 150.0, 0.7, 1.3;  // RL beyond the gap
  cp::ModelInputs u;
  u.frame_velocity_mps = {0.05, -0.02};
  u.current_cmd_a = {1.0, 0.2};
  u.lateral_mps2 = 1.0;
  Eigen::MatrixXd j(Model::kNumStates, Model::kNumStates);
  model.jacobian(x, u, j);
  for (int c = 0; c < Model::kNumStates; ++c) {
    const double h = 1e-6 * std::max(1.0, std::fabs(x[c]));
    Eigen::VectorXd xp = x, xm = x, fp(Model::kNumStates), fm(Model::kNumStates);
    xp[c] += h;
    xm[c] -= h;
    model.rhs(xp, u, fp);
    model.rhs(xm, u, fm);
    const Eigen::VectorXd fd = (fp - fm) / (2 * h);
    for (int r = 0; r < Model::kNumStates; ++r) {
      ASSERT_NEAR(j(r, c), fd[r], 1e-6 * std::max(1.0, std::fabs(fd[r])));
    }
  }
  // The roll-moment entry of the front-left deflection by hand: the bushing's -k y and the
  // bar's couple, d/dq_FL of -k_bar (q_FL - q_FR)/(2 wf) on the roll axis.
  const double wf = p.w_front_m;
  ASSERT_REL(j(Model::P_X, Model::Q_FL), -p.k_n_per_m[cp::FL] * wf - p.anti_roll_n_m_per_rad / (2 * wf), 1e-12);
  ASSERT_REL(j(Model::P_X, Model::Q_FR), p.k_n_per_m[cp::FR] * wf + p.anti_roll_n_m_per_rad / (2 * wf), 1e-12);
}

// Whole plant, closed form: the nominal set is left/right symmetric, so a pure roll start
// stays pure roll, a single damped oscillator Jx th'' + c th' + k th = 0 with
// k = 2 kf wf^2 + 2 kr wr^2 + k_bar (the front anti-roll bar twists by th, front on ground),
// c = 2 cf wf^2 + 2 cr wr^2 (rear left corner d = wr th).
static void plant_matches_closed_form_roll_mode(void** state) {
  (void)state;
  const cp::Params p = plant_test::params("nominal");
  assert_true(p.k_n_per_m[cp::RL] == p.k_n_per_m[cp::RR] && p.c_n_s_per_m[cp::RL] == p.c_n_s_per_m[cp::RR]);
  cp::SimulationOptions o;
  o.rtol = 1e-10;
  cp::Simulation sim(p, plant_test::still(5.0, false), cp::DamperKind::stock, {0.0, 0.0}, o);
  const double rate0 = 0.02;  // rad/s
  Eigen::VectorXd x = sim.state();
  x[Model::P_X] = p.jx_kg_m2 * rate0;
  sim.set_state(x);

  const double wf = p.w_front_m, wr = p.w_rear_m;
  const double k = 2 * p.k_n_per_m[cp::FL] * wf * wf + 2 * p.k_n_per_m[cp::RL] * wr * wr +
                   p.anti_roll_n_m_per_rad;
  const double c = 2 * p.c_n_s_per_m[cp::FL] * wf * wf + 2 * p.c_n_s_per_m[cp::RL] * wr * wr;
  const double wn = std::sqrt(k / p.jx_kg_m2), zeta = c / (2 * std::sqrt(k * p.jx_kg_m2));
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  double worst = 0.0, peak = 0.0, worst_heave = 0.0;
  for (int n = 1; n <= 5000; ++n) {
    sim.step();
    const double t = sim.t();
    const double theta = rate0 / wd * std::exp(-zeta * wn * t) * std::sin(wd * t);
    const double want = wr * theta;
    peak = std::max(peak, std::fabs(want));
    worst = std::max(worst, std::fabs(sim.sample().phys.d_m[0] - want));
    worst_heave = std::max(worst_heave, std::fabs(sim.sample().phys.d_m.sum()));
  }
  print_message("roll closed form: peak %.4g m, worst error %.3g m (%.2g of peak), heave leak %.2g m\n",
                peak, worst, worst / peak, worst_heave);
  // Stated tolerance: 1e-6 of the peak at rtol 1e-10.
  assert_true(worst < 1e-6 * peak);
  assert_true(worst_heave < 1e-12);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(solver_stops_exactly_and_is_accurate),
      cmocka_unit_test(solver_finds_roots),
      cmocka_unit_test(erk_reports_roots_past_the_sample_in_order),
      cmocka_unit_test(solver_failure_names_call_flag_and_time),
      cmocka_unit_test(model_jacobian_matches_finite_differences),
      cmocka_unit_test(plant_matches_closed_form_roll_mode),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
