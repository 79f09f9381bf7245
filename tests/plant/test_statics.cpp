// SPDX-License-Identifier: Apache-2.0
// test_statics.cpp — static equilibrium and energy conservation of plant/src/model.cpp.
#include <algorithm>

#include "cabsusp/plant/model.hpp"
#include "cabsusp/plant/simulation.hpp"

#include "plant_test.hpp"  // last: cmocka.h

namespace cp = cabsusp::plant;
using cp::Model;

// A 200 kg sleeper load 0.8 m behind the CG on the centreline, leveling on. Reference by
// hand: the leveling holds both rear deflections at 0, so the cab pivots on the front
// bushings: vertical and pitch balance give the front deflection d_f and the trim dP.
static void equilibrium_matches_hand_statics_and_does_not_move(void** state) {
  (void)state;
  const cp::Params p = plant_test::params("table-3.2");
  cp::Scenario s = plant_test::still(10.0, true);
  s.sleeper = {200.0, -0.8, 0.0, 0.0};

  const double g = p.g_mps2, m = p.mass_kg, ms = s.sleeper.mass_kg, xs = s.sleeper.x_m;
  const double lf = p.l_front_m, lr = p.l_rear_m, L = lf + lr, kf = p.k_n_per_m[cp::FL];
  const double ff0 = m * g * lr / (2 * L), fr0 = m * g * lf / (2 * L);  // nominal per mount
  // vertical:            2(ff0 - kf df) + 2(fr0 + dP) = (m + ms) g
  // moments about the CG: 2 lf (ff0 - kf df) - 2 lr (fr0 + dP) - ms g xs = 0   (sum x F_up)
  Eigen::Matrix2d a;
  Eigen::Vector2d b;
  a << -2 * kf, 2, -2 * lf * kf, -2 * lr;
  b << (m + ms) * g - 2 * ff0 - 2 * fr0, -2 * lf * ff0 + 2 * lr * fr0 + ms * g * xs;
  const Eigen::Vector2d sol = a.lu().solve(b);
  const double df = sol[0], dp = sol[1];
  // The load sits between the mounts: both ends carry part of it (front ms (xs + lr)/L).
  ASSERT_REL(-2 * kf * df, ms * g * (xs + lr) / L, 1e-12);
  assert_true(dp > 0.0);

  cp::Simulation sim(p, s, cp::DamperKind::stock);
  const Eigen::VectorXd x0 = sim.state();
  ASSERT_NEAR(x0[Model::Q_FL], df, 1e-12);
  ASSERT_NEAR(x0[Model::Q_FR], df, 1e-12);
  ASSERT_NEAR(x0[Model::Q_RL], 0.0, 1e-12);
  ASSERT_NEAR(x0[Model::Q_RR], 0.0, 1e-12);
  ASSERT_REL(x0[Model::DP], dp, 1e-9);

  double max_dev = 0.0, max_v = 0.0;
  for (int k = 0; k < 10000; ++k) {
    sim.step();
    const Eigen::VectorXd& x = sim.state();
    for (int i = Model::Q_FL; i <= Model::Q_RR; ++i) max_dev = std::max(max_dev, std::fabs(x[i] - x0[i]));
    max_v = std::max(max_v, sim.sample().phys.vrel_mps.cwiseAbs().maxCoeff());
  }
  print_message("equilibrium: df=%.9g m dP=%.6g N; max drift %.3g m, max |vrel| %.3g m/s\n", df,
                dp, max_dev, max_v);
  assert_true(max_dev < 1e-12);
  assert_true(max_v < 1e-12);
  assert_true(std::fabs(sim.state()[Model::DP] - dp) < 1e-6 * dp);
}

// Sign checks: a load ahead of the CG compresses the front (d < 0); a load on the left
// leans the cab left, which the single centre height sensor cannot see.
static void load_ahead_compresses_front(void** state) {
  (void)state;
  const cp::Params p = plant_test::params("table-3.2");
  cp::Scenario s = plant_test::still(1.0, true);
  s.sleeper = {150.0, +0.5, 0.0, 0.0};
  const cp::Model model(p, cp::DamperKind::stock, true, s.sleeper);
  const Model::Vec x0 = model.equilibrium();
  assert_true(x0[Model::Q_FL] < 0.0);
  assert_true(x0[Model::Q_FR] < 0.0);
  // A load on the left leans the cab left: left corners lower than right ones.
  s.sleeper = {150.0, -0.8, +0.3, 0.0};
  const cp::Model model2(p, cp::DamperKind::stock, true, s.sleeper);
  const Model::Vec x1 = model2.equilibrium();
  assert_true(x1[Model::Q_RL] < x1[Model::Q_RR]);
  ASSERT_NEAR(0.5 * (x1[Model::Q_RL] + x1[Model::Q_RR]), 0.0, 1e-12);  // leveling sees the centre
}

// Static equilibrium with a load off the centreline (nominal set: left/right symmetric, so
// roll decouples): the sleeper weight's roll moment -m_s g y_s over the roll stiffness
// 2 k_f w_f^2 + 2 k_r w_r^2 + k_bar (corner springs and front anti-roll bar) gives the lean;
// the centre leveling trim acts on both rear springs alike and adds no roll moment. The run
// from there does not move.
static void side_load_leans_by_its_moment_over_roll_stiffness(void** state) {
  (void)state;
  const cp::Params p = plant_test::params("nominal");
  cp::Scenario s = plant_test::still(2.0, true);
  s.sleeper = {150.0, -0.8, +0.3, 0.2};
  const double wf = p.w_front_m, wr = p.w_rear_m;
  const double k_roll = 2 * p.k_n_per_m[cp::FL] * wf * wf + 2 * p.k_n_per_m[cp::RL] * wr * wr +
                        p.anti_roll_n_m_per_rad;
  const double want = -s.sleeper.mass_kg * p.g_mps2 * s.sleeper.y_m / k_roll;
  cp::Simulation sim(p, s, cp::DamperKind::stock);
  const Eigen::VectorXd x0 = sim.state();
  const double th_front = (x0[Model::Q_FL] - x0[Model::Q_FR]) / (2 * wf);
  const double th_rear = (x0[Model::Q_RL] - x0[Model::Q_RR]) / (2 * wr);
  print_message("side load: roll front %.9g rad, rear %.9g rad, hand %.9g rad\n", th_front, th_rear, want);
  ASSERT_REL(th_front, want, 1e-9);
  ASSERT_REL(th_rear, want, 1e-9);
  double max_dev = 0.0;
  for (int k = 0; k < 2000; ++k) {
    sim.step();
    for (int i = Model::Q_FL; i <= Model::Q_RR; ++i) max_dev = std::max(max_dev, std::fabs(sim.state()[i] - x0[i]));
  }
  assert_true(max_dev < 1e-12);
}

// All damping zero, no input, leveling off: E = 1/2 v^T M v + sum 1/2 k q^2 + 1/2 k_bar phi^2
// (phi = (q_FL - q_FR) / (2 wf), the front anti-roll bar's twist; the preloads carry the
// weight exactly, so gravity and preload work cancel) is constant.
static void energy_conserved_without_damping(void** state) {
  (void)state;
  cp::Params p = plant_test::params("table-3.2");
  for (double& c : p.c_n_s_per_m) c = 0.0;
  const cp::Scenario s = plant_test::still(10.0, false);
  cp::Simulation sim(p, s, cp::DamperKind::stock);  // default tolerances (rtol 1e-8)

  // Hand-built mass matrix and corner levers (z_c = z + y theta_x - x theta_y).
  Eigen::Matrix3d mm = Eigen::Vector3d(p.mass_kg, p.jx_kg_m2, p.jy_kg_m2).asDiagonal();
  Eigen::VectorXd x = sim.state();
  const Eigen::Vector3d v0(0.05, 0.02, -0.02);  // heave, roll, pitch rates
  x.segment<3>(Model::P_Z) = mm * v0;
  sim.set_state(x);

  assert_true(p.anti_roll_n_m_per_rad > 0.0);
  auto bar_energy = [&](const Eigen::VectorXd& xs) {
    const double phi = (xs[Model::Q_FL] - xs[Model::Q_FR]) / (2 * p.w_front_m);
    return 0.5 * p.anti_roll_n_m_per_rad * phi * phi;
  };
  auto energy = [&](const Eigen::VectorXd& xs) {
    const Eigen::Vector3d v = mm.inverse() * xs.segment<3>(Model::P_Z);
    double e = 0.5 * v.dot(mm * v);
    for (int c = 0; c < 4; ++c) e += 0.5 * p.k_n_per_m[c] * xs[Model::Q_FL + c] * xs[Model::Q_FL + c];
    return e + bar_energy(xs);
  };
  const double e0 = energy(sim.state());
  double worst = 0.0, max_d = 0.0, max_bar = 0.0;
  for (int k = 0; k < 10000; ++k) {
    sim.step();
    worst = std::max(worst, std::fabs(energy(sim.state()) - e0) / e0);
    max_d = std::max(max_d, sim.sample().phys.d_m.cwiseAbs().maxCoeff());
    max_bar = std::max(max_bar, bar_energy(sim.state()));
  }
  print_message("energy: E0=%.9g J, worst relative change over 10 s %.3g (max |d| %.4f m, "
                "bar up to %.3g J)\n", e0, worst, max_d, max_bar);
  assert_true(max_d < p.bump.gap_m);  // stays off the bump stops (they would still conserve)
  assert_true(max_d > 1e-3);          // and it really moved
  assert_true(max_bar > 0.1 * e0);    // the bar stores a real part of it
  assert_true(worst < 1e-6);
}

// Lateral acceleration (roll moment m a_y h) and braking (pitch moment m a_x h), held long
// enough for the motion to die out: the corner deflections equal the static solution of
// K r = [0, m a_y h, m a_b h] with K written out here (nominal set, leveling off; the front
// anti-roll bar's torque -k_bar theta_x adds k_bar to the roll entry).
static void lateral_and_braking_moments_match_hand_statics(void** state) {
  (void)state;
  const cp::Params p = plant_test::params("nominal");
  const double lf = p.l_front_m, lr = p.l_rear_m, wf = p.w_front_m, wr = p.w_rear_m;
  const double kf = p.k_n_per_m[cp::FL], kr = p.k_n_per_m[cp::RL];  // symmetric set
  Eigen::Matrix3d k;
  k << 2 * kf + 2 * kr, 0, -2 * kf * lf + 2 * kr * lr,
       0, 2 * kf * wf * wf + 2 * kr * wr * wr + p.anti_roll_n_m_per_rad, 0,
       -2 * kf * lf + 2 * kr * lr, 0, 2 * kf * lf * lf + 2 * kr * lr * lr;
  const double mh = p.mass_kg * p.h_cg_m;
  struct Case { double lat, brake; };
  for (const Case c : {Case{1.0, 0.0}, Case{0.0, 2.0}}) {
    cp::Scenario s = plant_test::still(16.0, false);
    s.lateral_mps2 = {c.lat, 0.5, 1.0, 20.0};
    s.braking_mps2 = {c.brake, 0.5, 1.0, 20.0};
    cp::Simulation sim(p, s, cp::DamperKind::stock);
    for (int n = 0; n < 16000; ++n) sim.step();
    const Eigen::Vector3d r = k.lu().solve(Eigen::Vector3d(0.0, mh * c.lat, mh * c.brake));
    const double d_rl = r[0] + wr * r[1] + lr * r[2], d_rr = r[0] - wr * r[1] + lr * r[2];
    const Eigen::VectorXd& x = sim.state();
    print_message("lat %.1f brake %.1f: d_RL %.6f (hand %.6f) d_RR %.6f (hand %.6f) d_FL %.6f\n",
                  c.lat, c.brake, x[Model::Q_RL], d_rl, x[Model::Q_RR], d_rr, x[Model::Q_FL]);
    // Tolerance: what is left of the roll transient (decay e^-(zeta w t), ~1e-5) after 14.5 s.
    ASSERT_NEAR(x[Model::Q_RL], d_rl, 1e-4 * std::fabs(d_rl) + 1e-9);
    ASSERT_NEAR(x[Model::Q_RR], d_rr, 1e-4 * std::fabs(d_rr) + 1e-9);
    const double d_fl = r[0] + wf * r[1] - lf * r[2];
    ASSERT_NEAR(x[Model::Q_FL], d_fl, 1e-4 * std::fabs(d_fl) + 1e-9);
    if (c.lat > 0) assert_true(x[Model::Q_RL] > 0 && x[Model::Q_RR] < 0);  // left turn: leans right
    if (c.brake > 0) assert_true(x[Model::Q_FL] < 0 && x[Model::Q_RL] > 0);  // nose dives
  }
}

// A steady turn on the symmetric nominal set: roll decouples from heave and pitch, so the
// cab rolls by theta = m h a_y / K_roll with K_roll = 2 k_f w_f^2 + k_RL w_r^2 + k_RR w_r^2
// + k_bar (roll moment of the inertial side force over the corner springs and the front
// anti-roll bar), positive (right side down) in a left turn, and the front and rear mounts
// see the same rigid-body roll angle.
static void steady_turn_rolls_by_moment_over_roll_stiffness(void** state) {
  (void)state;
  const cp::Params p = plant_test::params("nominal");
  assert_true(p.anti_roll_n_m_per_rad > 0.0);
  const auto& k = p.k_n_per_m;
  const double wf = p.w_front_m, wr = p.w_rear_m, a_y = 1.5;
  const double k_roll = 2 * k[cp::FL] * wf * wf + (k[cp::RL] + k[cp::RR]) * wr * wr + p.anti_roll_n_m_per_rad;
  const double want = p.mass_kg * p.h_cg_m * a_y / k_roll;
  cp::Scenario s = plant_test::still(16.0, false);
  s.lateral_mps2 = {a_y, 0.5, 1.0, 20.0};
  cp::Simulation sim(p, s, cp::DamperKind::stock);
  for (int n = 0; n < 16000; ++n) sim.step();
  const Eigen::VectorXd& x = sim.state();
  const double th_front = (x[Model::Q_FL] - x[Model::Q_FR]) / (2 * wf);
  const double th_rear = (x[Model::Q_RL] - x[Model::Q_RR]) / (2 * wr);
  print_message("turn %.1f m/s^2: roll front %.6g rad, rear %.6g rad, hand %.6g rad (K_roll %.1f)\n",
                a_y, th_front, th_rear, want, k_roll);
  // Tolerance: what is left of the roll transient after 14.5 s (e^-(c_roll/2Jx) t, ~2e-5).
  ASSERT_REL(th_front, want, 1e-4);
  ASSERT_REL(th_rear, want, 1e-4);
}

// The default set in a steady sharp turn (2 and 3 m/s^2, ramped in over 1 s and held): the
// rear roll deflection |d_L - d_R|/2 stays under the 23 mm Marcu (2009) Table 7.7 measured
// as the stock peak over a whole road run with 25 mph turns, and neither rear corner
// reaches the 25 mm bump stops, transient included. The settled deflections also match
// K r = [0, m h a_y, 0] with K written out here (table-3.2's rear springs differ by 10 N/m,
// so heave and pitch take a little part).
static void sharp_turn_on_table_3_2_stays_off_the_stops(void** state) {
  (void)state;
  const cp::Params p = plant_test::params("table-3.2");
  const double lf = p.l_front_m, lr = p.l_rear_m, wf = p.w_front_m, wr = p.w_rear_m;
  const auto& k = p.k_n_per_m;
  const Eigen::Vector3d a_rl(1, wr, lr), a_rr(1, -wr, lr);
  Eigen::Matrix3d kk;
  kk << k[0] + k[1] + k[2] + k[3], (k[0] - k[1]) * wf + (k[2] - k[3]) * wr,
        -(k[0] + k[1]) * lf + (k[2] + k[3]) * lr,
        0, (k[0] + k[1]) * wf * wf + (k[2] + k[3]) * wr * wr + p.anti_roll_n_m_per_rad,
        -(k[0] - k[1]) * wf * lf + (k[2] - k[3]) * wr * lr,
        0, 0, (k[0] + k[1]) * lf * lf + (k[2] + k[3]) * lr * lr;
  kk(1, 0) = kk(0, 1);
  kk(2, 0) = kk(0, 2);
  kk(2, 1) = kk(1, 2);
  for (const double a_y : {2.0, 3.0}) {
    cp::Scenario s = plant_test::still(15.0, false);
    s.lateral_mps2 = {a_y, 0.5, 1.0, 30.0};
    cp::Simulation sim(p, s, cp::DamperKind::stock);
    double peak = 0.0;
    for (int n = 0; n < 15000; ++n) {
      sim.step();
      peak = std::max(peak, sim.sample().phys.d_m.cwiseAbs().maxCoeff());
    }
    const Eigen::Vector2d d = sim.sample().phys.d_m;
    const Eigen::Vector3d r = kk.lu().solve(Eigen::Vector3d(0.0, p.mass_kg * p.h_cg_m * a_y, 0.0));
    const double roll_def = 0.5 * (d[0] - d[1]), want = 0.5 * (a_rl - a_rr).dot(r);
    print_message("turn %.1f m/s^2: rear roll deflection %.3f mm (hand %.3f mm), d_L %.3f d_R %.3f mm, "
                  "peak |d| %.3f mm\n", a_y, roll_def * 1e3, want * 1e3, d[0] * 1e3, d[1] * 1e3, peak * 1e3);
    // Tolerance: the roll transient after 13.5 s (e^-(c_roll/2Jx) t, ~4e-4).
    ASSERT_REL(roll_def, want, 1e-3);
    ASSERT_NEAR(d[0], a_rl.dot(r), 1e-3 * std::fabs(want));
    ASSERT_NEAR(d[1], a_rr.dot(r), 1e-3 * std::fabs(want));
    assert_true(roll_def > 0.0);    // a left turn leans the cab right
    assert_true(roll_def < 0.023);  // Table 7.7
    assert_true(peak < p.bump.gap_m);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(equilibrium_matches_hand_statics_and_does_not_move),
      cmocka_unit_test(load_ahead_compresses_front),
      cmocka_unit_test(side_load_leans_by_its_moment_over_roll_stiffness),
      cmocka_unit_test(energy_conserved_without_damping),
      cmocka_unit_test(lateral_and_braking_moments_match_hand_statics),
      cmocka_unit_test(steady_turn_rolls_by_moment_over_roll_stiffness),
      cmocka_unit_test(sharp_turn_on_table_3_2_stays_off_the_stops),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
