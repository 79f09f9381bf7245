// test_road_tractor.cpp — plant/src/tractor.cpp: the tractor's frame heave per road input
// against a hand-built linear model (equations of motion written out force by force), and
// the wheelbase delay of the road input (scenario.cpp tractor_input).
#include <complex>
#include <vector>

#include "cabsusp/plant/errors.hpp"
#include "cabsusp/plant/scenario.hpp"
#include "cabsusp/plant/simulation.hpp"
#include "cabsusp/plant/tractor.hpp"

#include "plant_test.hpp"  // last: cmocka.h

namespace cp = cabsusp::plant;
using cd = std::complex<double>;

namespace {

cp::TractorParams tractor() {
  return cp::load_tractor_params(cp::resolve_data_file("tractor-class8", "params"));
}

// Hand-built frequency response of the frame heave z to the same road height U e^{iwt}
// under all six wheels. Unknowns Q = [z, phi, theta, (z_a, phi_a) x 3]; each equation is
// the sum of the forces (moments) on one body, spring by spring, with the complex
// impedance k + i w c of each element.
cd heave_per_road(const cp::TractorParams& p, double w) {
  Eigen::Matrix<cd, 9, 9> a = Eigen::Matrix<cd, 9, 9>::Zero();
  Eigen::Matrix<cd, 9, 1> f = Eigen::Matrix<cd, 9, 1>::Zero();
  const cd iw(0.0, w);
  // Inertia terms -w^2 m.
  a(0, 0) = -w * w * p.sprung_mass_kg;
  a(1, 1) = -w * w * p.jx_kg_m2;
  a(2, 2) = -w * w * p.jy_kg_m2;
  for (int ax = 0; ax < 3; ++ax) {
    const cp::TractorAxle& x = p.axles[static_cast<std::size_t>(ax)];
    const int za = 3 + 2 * ax, pa = za + 1;
    a(za, za) += -w * w * x.mass_kg;
    a(pa, pa) += -w * w * x.jx_kg_m2;
    for (double sgn : {1.0, -1.0}) {
      // Suspension element between frame point (x_a, y) and axle point y: its stretch is
      // e = z_a + y phi_a - (z + y phi - x_a theta); force on the frame +Z e, on the axle -Z e.
      const cd zs = x.k_spring_n_per_m + iw * x.c_damper_n_s_per_m;
      const double y = sgn * x.spring_half_spacing_m;
      const double lever_frame[3] = {1.0, y, -x.x_m};  // d(frame point height)/d(z, phi, theta)
      for (int i = 0; i < 3; ++i) {      // frame equations: generalized force lever_i * Z e
        a(i, za) -= lever_frame[i] * zs;      // move the unknowns to the left-hand side
        a(i, pa) -= lever_frame[i] * zs * y;
        for (int j = 0; j < 3; ++j) a(i, j) += lever_frame[i] * zs * lever_frame[j];
      }
      a(za, za) += zs;  // axle heave: -Z e
      a(za, pa) += zs * y;
      a(pa, za) += zs * y;  // axle roll: -y Z e
      a(pa, pa) += zs * y * y;
      for (int j = 0; j < 3; ++j) {
        a(za, j) -= zs * lever_frame[j];
        a(pa, j) -= zs * y * lever_frame[j];
      }
      // Tire at y_t: force Zt (U - z_a - y_t phi_a) on the axle.
      const cd zt = x.k_tire_n_per_m + iw * x.c_tire_n_s_per_m;
      const double yt = sgn * x.tire_half_track_m;
      a(za, za) += zt;
      a(za, pa) += zt * yt;
      a(pa, za) += zt * yt;
      a(pa, pa) += zt * yt * yt;
      f[za] += zt;
      f[pa] += zt * yt;
    }
  }
  const Eigen::Matrix<cd, 9, 1> q = a.fullPivLu().solve(f);
  return q[0];
}

}  // namespace

static void frame_heave_matches_hand_built_model(void** state) {
  (void)state;
  const cp::TractorParams p = tractor();
  for (double f_hz : {1.0, 2.5, 8.0}) {
    const double w = 2.0 * M_PI * f_hz, amp = 0.005;
    auto road = [&](double t) {
      cp::TractorInput in;
      in.z_m.setConstant(amp * std::sin(w * t));
      in.zdot_mps.setConstant(amp * w * std::cos(w * t));
      return in;
    };
    const double dur = 12.0;
    const cp::FrameMotion fm(p, dur, 1e-3, road);
    // Steady state: project the heave on e^{-iwt} over whole periods in [6, 12) s.
    const long periods = static_cast<long>(std::floor(6.0 * f_hz));
    const long n = static_cast<long>(std::llround(periods / f_hz / 1e-3));
    const long j0 = fm.size() - 2 - n;
    cd acc = 0.0;
    for (long j = j0; j < j0 + n; ++j) {
      const double t = static_cast<double>(j) * 1e-3;
      acc += fm.frame(j)[0] * std::exp(cd(0.0, -w * t));
    }
    // z = Re(H U e^{iwt}) with U = amp e^{-i pi/2} (a sine) -> projection 2/n sum = H U.
    const cd got = 2.0 * acc / static_cast<double>(n) / (amp * cd(0.0, -1.0));
    const cd want = heave_per_road(p, w);
    print_message("%.1f Hz: |H| sim %.6f, hand-built %.6f, phase %.5f vs %.5f rad\n", f_hz,
                  std::abs(got), std::abs(want), std::arg(got), std::arg(want));
    assert_true(std::abs(got - want) <= 0.01 * std::abs(want));
  }
}

static void bump_reaches_drive_axles_wheelbase_over_speed_later(void** state) {
  (void)state;
  cp::Scenario s = plant_test::still(3.0, true);
  s.kind = cp::Scenario::Kind::road;
  s.road.tractor = tractor();
  s.road.speed_mps = 35.0 * 0.44704;
  cp::RoadBump b;
  b.at_m = 8.0;
  b.length_m = 1.5;
  b.height_m = 0.03;
  s.road.bumps.push_back(b);
  const cp::ScenarioInputs in(s);
  const double v = s.road.speed_mps;
  const double t_steer = b.at_m / v;  // steer axle reaches the bump
  for (int a = 1; a < 3; ++a) {
    const double delay = s.road.tractor.axle_offset_m(a) / v;
    print_message("axle %d: %.4f m behind, delay %.6f s\n", a, s.road.tractor.axle_offset_m(a), delay);
    for (double u : {0.1, 0.25, 0.5, 0.77, 0.9}) {
      const double t = t_steer + u * b.length_m / v;
      const cp::TractorInput front = in.tractor_input(t), back = in.tractor_input(t + delay);
      assert_true(front.z_m[0] > 0.0);
      ASSERT_NEAR(back.z_m[2 * a], front.z_m[0], 1e-12);
      ASSERT_NEAR(back.z_m[2 * a + 1], front.z_m[1], 1e-12);
      ASSERT_NEAR(back.zdot_mps[2 * a], front.zdot_mps[0], 1e-10);
      // Just before the delay has passed, the drive axle is still on flat road.
      assert_true(in.tractor_input(t_steer + delay - 1e-6).z_m[2 * a] == 0.0);
    }
  }
  // Both tracks, steer first: nothing anywhere before the steer axle reaches the bump, and
  // the frame is still until then.
  assert_true(in.tractor_input(t_steer - 1e-6).z_m.cwiseAbs().maxCoeff() == 0.0);
  assert_true(in.frame_velocity(t_steer - 2e-3).cwiseAbs().maxCoeff() == 0.0);
  assert_true(in.front_frame_velocity(t_steer + 0.05).cwiseAbs().maxCoeff() > 1e-3);
}

// The frame-motion table ends at its last grid point, one step past duration_s: up to
// there it interpolates (the endpoints are grid values), past it RunError, never a cubic
// extrapolated into nonsense. Before 0: the values at 0.
static void frame_motion_table_refuses_past_its_end(void** state) {
  (void)state;
  const cp::TractorParams p = cp::load_tractor_params(cp::resolve_data_file("tractor-class8", "params"));
  const double h = 1e-3, dur = 0.0505;
  cp::TractorInput in;
  in.z_m.setConstant(0.01);  // a 10 mm step under every wheel at t = 0: the frame moves
  const cp::FrameMotion fm(p, dur, h, [&](double) { return in; });
  assert_int_equal(fm.size(), 52);  // floor(50.5) + 2 grid points: 0 .. 51 ms
  ASSERT_NEAR(fm.end_s(), 0.051, 1e-15);
  assert_true(fm.velocity_mps(fm.end_s()).allFinite());
  assert_true((fm.velocity_mps(-1.0) - fm.velocity_mps(0.0)).norm() == 0.0);
  for (double t : {0.0511, 0.06, 6.0, 60.0, 1e9}) {
    bool threw = false;
    try {
      (void)fm.velocity_mps(t);
    } catch (const cp::RunError& e) {
      threw = std::string(e.what()).find("past the end") != std::string::npos;
    }
    assert_true(threw);
    threw = false;
    try {
      (void)fm.displacement_m(t);
    } catch (const cp::RunError&) {
      threw = true;
    }
    assert_true(threw);
  }
}

// A simulation steps to its scenario's end and no further: the road scenario's inputs are
// tabulated for duration_s only (before the fix, 60 s of a 6 s scenario ran on an
// extrapolated table: u_L 591 m/s).
static void simulation_refuses_to_step_past_the_scenario(void** state) {
  (void)state;
  const cp::Params prm = plant_test::params("table-3.2");
  cp::Scenario sc = cp::load_scenario(cp::resolve_data_file("road-bump-35mph", "scenarios"));
  sc.duration_s = 0.02;
  cp::Simulation sim(prm, sc, cp::DamperKind::stock);
  for (int k = 0; k < 20; ++k) sim.step();
  ASSERT_NEAR(sim.t(), 0.02, 1e-12);
  bool threw = false;
  try {
    sim.step();
  } catch (const cp::RunError& e) {
    threw = std::string(e.what()).find("past the end of scenario road-bump-35mph") != std::string::npos;
  }
  assert_true(threw);
  cp::Scenario still = plant_test::still(0.0105, true);  // off the 1 ms grid: 11 steps (10.5 rounds up)
  cp::Simulation s2(prm, still, cp::DamperKind::stock);
  for (int k = 0; k < 11; ++k) s2.step();
  threw = false;
  try {
    s2.step();
  } catch (const cp::RunError&) {
    threw = true;
  }
  assert_true(threw);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(frame_heave_matches_hand_built_model),
      cmocka_unit_test(bump_reaches_drive_axles_wheelbase_over_speed_later),
      cmocka_unit_test(frame_motion_table_refuses_past_its_end),
      cmocka_unit_test(simulation_refuses_to_step_past_the_scenario),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
