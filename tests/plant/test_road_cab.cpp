// SPDX-License-Identifier: Apache-2.0
// test_road_cab.cpp — the cab on the road (model.cpp, scenario_inputs.cpp road inputs through
// simulation.cpp): B-post accelerations are the rigid-body kinematics of the state
// derivatives; the front bushings follow the front frame input; the crowned road gives the
// static roll offset (right side low); its lateral input is g x cross slope x the crown's
// factor at the frame CG, exactly, on and off the ramp; road runs stay finite and start at
// rest.
#include <cstring>
#include <random>

#include "cabsusp/plant/model.hpp"
#include "cabsusp/plant/simulation.hpp"

#include "plant_test.hpp"  // last: cmocka.h

namespace cp = cabsusp::plant;

static void bpost_is_rigid_body_kinematics(void** state) {
  (void)state;
  const cp::Params p = plant_test::params("table-3.2");
  assert_true(p.b_post_z_m != 0.0 && p.b_post_y_m != 0.0 && p.b_post_x_m != 0.0);
  cp::SleeperLoad sl{150.0, -0.8, 0.2, 0.3};
  const cp::Model m(p, cp::DamperKind::mr, true, sl);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd x = m.equilibrium({0.5, 0.5});
    for (int i = 0; i < 3; ++i) x[i] += 200.0 * u(rng);
    for (int i = 3; i < 7; ++i) x[i] += 0.01 * u(rng);
    cp::ModelInputs in;
    in.frame_velocity_mps = {0.1 * u(rng), 0.1 * u(rng)};
    in.front_frame_velocity_mps = {0.1 * u(rng), 0.1 * u(rng)};
    in.lateral_mps2 = 2.0 * u(rng);
    in.braking_mps2 = 2.0 * u(rng);
    in.current_cmd_a = {0.7, 0.2};
    Eigen::VectorXd xdot(cp::Model::kNumStates);
    m.rhs(x, in, xdot);
    // Angular and linear accelerations of the cab from the momentum derivatives.
    const Eigen::Vector3d rdd = m.mass_matrix().ldlt().solve(Eigen::Vector3d(xdot.head<3>()));
    const double xb = p.b_post_x_m, yb = p.b_post_y_m, zb = p.b_post_z_m;
    // Point P = (xb, yb, zb) of a body rotating by (thx, thy, 0) and heaving z:
    // displacement = [0, 0, z] + theta x P = [thy zb, -thx zb, z + thx yb - thy xb].
    const Eigen::Vector3d want(rdd[2] * zb, -rdd[1] * zb, rdd[0] + rdd[1] * yb - rdd[2] * xb);
    const cp::ModelOutputs o = m.outputs(x, in);
    for (int i = 0; i < 3; ++i) ASSERT_NEAR(o.bpost_acc_mps2[i], want[i], 1e-9 * (1.0 + want.norm()));
    // Front bushings: relative velocity = corner velocity - front frame velocity.
    const Eigen::Vector3d rd = m.mass_matrix().ldlt().solve(Eigen::Vector3d(x.head<3>()));
    for (int c = 0; c < 2; ++c) {
      ASSERT_NEAR(xdot[cp::Model::Q_FL + c], m.lever(c).dot(rd) - in.front_frame_velocity_mps[c], 1e-12);
    }
  }
}

static void crowned_road_leans_right_by_the_static_roll(void** state) {
  (void)state;
  const cp::Params p = plant_test::params("table-3.2");
  const cp::Scenario s = cp::load_scenario(cp::resolve_data_file("road-crowned", "scenarios"));
  assert_true(s.road.crown.cross_slope > 0.0);  // falls toward the right
  cp::Simulation sim(p, s, cp::DamperKind::stock);
  const long n = static_cast<long>(std::llround(s.duration_s / 1e-3));
  double dl = 0.0, dr = 0.0;
  long cnt = 0;
  for (long k = 0; k < n; ++k) {
    sim.step();
    if (sim.t() > s.duration_s - 5.0) {
      dl += sim.sample().phys.d_m[0];
      dr += sim.sample().phys.d_m[1];
      ++cnt;
    }
  }
  dl /= static_cast<double>(cnt);
  dr /= static_cast<double>(cnt);
  // Static prediction: lateral gravity component g*slope toward the right = a roll moment
  // m h g slope (same sign as a left turn's), on the cab's linear stiffness: the corner
  // springs and the front anti-roll bar (k_bar on roll: its twist is the relative roll).
  const cp::Model& m = sim.model();
  Eigen::Matrix3d k = Eigen::Matrix3d::Zero();
  for (int c = 0; c < 4; ++c) k += p.k_n_per_m[static_cast<std::size_t>(c)] * m.lever(c) * m.lever(c).transpose();
  k(1, 1) += p.anti_roll_n_m_per_rad;
  const Eigen::Vector3d r =
      k.ldlt().solve(Eigen::Vector3d(0.0, p.mass_kg * p.h_cg_m * cp::kRoadGravity_mps2 * s.road.crown.cross_slope, 0.0));
  const double want = (m.lever(cp::RL) - m.lever(cp::RR)).dot(r);
  print_message("crowned road, last 5 s mean: d_L %.3f mm, d_R %.3f mm; d_L - d_R %.3f mm, static %.3f mm\n",
                dl * 1e3, dr * 1e3, (dl - dr) * 1e3, want * 1e3);
  assert_true(dl > 0.0);  // left above ride height
  assert_true(dr < 0.0);  // right below (Marcu 2009 Table 8.1 row 3)
  ASSERT_REL(dl - dr, want, 0.10);
}

static void road_runs_start_at_rest_and_stay_finite(void** state) {
  (void)state;
  const cp::Params p = plant_test::params("lab-3.5hz");
  for (const char* name : {"road-bump-55mph", "road-turn-right-25mph", "road-sleeper-light"}) {
    const cp::Scenario s = cp::load_scenario(cp::resolve_data_file(name, "scenarios"));
    cp::Simulation sim(p, s, cp::DamperKind::mr, {1.0, 1.0});
    assert_true(sim.sample().frame_velocity_mps.cwiseAbs().maxCoeff() == 0.0);
    assert_true(sim.inputs().front_frame_velocity(0.0).cwiseAbs().maxCoeff() == 0.0);
    double peak_bpost = 0.0, peak_front = 0.0;
    const long n = static_cast<long>(std::llround(std::min(s.duration_s, 6.0) / 1e-3));
    for (long k = 0; k < n; ++k) {
      sim.step();
      assert_true(sim.sample().phys.bpost_acc_mps2.allFinite());
      peak_bpost = std::max(peak_bpost, sim.sample().phys.bpost_acc_mps2.cwiseAbs().maxCoeff());
      peak_front = std::max(peak_front, sim.inputs().front_frame_velocity(sim.t()).cwiseAbs().maxCoeff());
    }
    print_message("%s: peak |B-post acc| %.3f m/s^2, peak front frame velocity %.3f m/s, impacts %ld/%ld\n",
                  name, peak_bpost, peak_front, sim.bump_stops().impacts[0], sim.bump_stops().impacts[1]);
    assert_true(peak_bpost > 0.01);
    assert_true(peak_front > 1e-3);
  }
  // Light sleeper, leveling off: the cab starts above ride height on both sides.
  const cp::Scenario light = cp::load_scenario(cp::resolve_data_file("road-sleeper-light", "scenarios"));
  const cp::Simulation at_rest(plant_test::params("table-3.2"), light, cp::DamperKind::stock);
  assert_true(at_rest.sample().phys.d_m[0] > 0.005 && at_rest.sample().phys.d_m[1] > 0.005);
  const cp::Scenario heavy = cp::load_scenario(cp::resolve_data_file("road-sleeper-heavy", "scenarios"));
  const cp::Simulation low(plant_test::params("table-3.2"), heavy, cp::DamperKind::stock);
  assert_true(low.sample().phys.d_m[0] < -0.005 && low.sample().phys.d_m[1] < -0.005);
}

// ScenarioInputs evaluates the crown's distance only on the ramp (it brackets the ramp's
// times once): every value must be the direct one, g cross_slope factor(s(t) - x_steer),
// bit for bit, also where the ramp falls in a speed change, a stop included.
static void crown_lateral_input_is_the_direct_formula(void** state) {
  (void)state;
  cp::Scenario s = cp::load_scenario(cp::resolve_data_file("road-crowned", "scenarios"));
  cp::Scenario slowed = s;  // 55 mph to a stop on the ramp (20..50 m at 24.6 m/s), then on
  slowed.road.speed_changes = {{0.5, 1.5, 0.0}, {2.5, 3.0, 10.0}};
  for (const cp::Scenario* sc : {&s, &slowed}) {
    const cp::ScenarioInputs in(*sc);
    const cp::RoadScenario& rd = sc->road;
    long on_ramp = 0;
    for (double t = 0.0; t <= sc->duration_s; t += 1.37e-4) {
      const double f = rd.crown.factor(in.distance_m(t) - rd.tractor.axles[0].x_m);
      double want = sc->lateral_mps2.value(t);
      for (const cp::Trapezoid& tz : rd.turns) want += tz.value(t);
      want += cp::kRoadGravity_mps2 * rd.crown.cross_slope * f;
      const double got = in.lateral_mps2(t);
      if (std::memcmp(&got, &want, sizeof got) != 0) fail_msg("t = %.6f s: %.17g, direct %.17g", t, got, want);
      on_ramp += f > 0.0 && f < 1.0;
    }
    assert_true(on_ramp > 1000);  // the ramp itself was crossed, not only its ends
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(bpost_is_rigid_body_kinematics),
      cmocka_unit_test(crowned_road_leans_right_by_the_static_roll),
      cmocka_unit_test(crown_lateral_input_is_the_direct_formula),
      cmocka_unit_test(road_runs_start_at_rest_and_stay_finite),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
