// SPDX-License-Identifier: Apache-2.0
// test_scenario.cpp — plant/src/scenario_inputs.cpp input time functions: the random input's
// rms, band limit, seeding and smooth interpolation (the same values in any query order);
// sine and bump pulse shapes; trapezoids.
#include <complex>
#include <cstring>
#include <vector>

#include "plant_test.hpp"  // last: cmocka.h

namespace cp = cabsusp::plant;

static cp::Scenario random_scenario(std::uint64_t seed, cp::Scenario::Pattern pattern) {
  cp::Scenario s = plant_test::still(50.0, false);
  s.kind = cp::Scenario::Kind::random;
  s.pattern = pattern;
  s.rms_m = 0.002;
  s.f_min_hz = 0.5;
  s.f_max_hz = 15.0;
  s.resolution_hz = 0.02;  // period 50 s
  s.seed = seed;
  return s;
}

static void random_input_rms_band_and_seed(void** state) {
  (void)state;
  const cp::ScenarioInputs in(random_scenario(11, cp::Scenario::Pattern::independent));
  const cp::ScenarioInputs again(random_scenario(11, cp::Scenario::Pattern::independent));
  const cp::ScenarioInputs other(random_scenario(12, cp::Scenario::Pattern::independent));
  const int n = 50000;  // one period at 1 kHz
  std::vector<double> v(n);
  double sum = 0, sum2 = 0, v2 = 0, vr2 = 0, cross = 0;
  bool differs = false;
  for (int k = 0; k < n; ++k) {
    const double t = k * 1e-3;
    const Eigen::Vector2d z = in.frame_displacement(t);
    const Eigen::Vector2d vel = in.frame_velocity(t);
    const Eigen::Vector2d vel2 = again.frame_velocity(t);
    assert_true(vel == vel2);  // deterministic, from the first sample on
    differs = differs || other.frame_velocity(t)[0] != vel[0];
    v[static_cast<std::size_t>(k)] = vel[0];
    sum += z[0];
    sum2 += z[0] * z[0];
    v2 += vel[0] * vel[0];
    vr2 += vel[1] * vel[1];
    cross += vel[0] * vel[1];
  }
  assert_true(differs);
  const double mean = sum / n, rms = std::sqrt(sum2 / n - mean * mean);
  const double corr = cross / std::sqrt(v2 * vr2);
  print_message("random: rms %.6f m (want 0.002), left/right velocity correlation %.3f\n", rms, corr);
  ASSERT_REL(rms, 0.002, 0.01);
  // Independent tracks: 726 lines of equal velocity amplitude, |corr| ~ 1/sqrt(726) = 0.04.
  assert_true(std::fabs(corr) < 0.15);
  // Band limit: DFT lines of the velocity above 15 Hz are empty, in-band ones are not.
  auto line = [&](double f) {
    std::complex<double> acc = 0;
    for (int k = 0; k < n; ++k) acc += v[static_cast<std::size_t>(k)] * std::exp(std::complex<double>(0, -2 * M_PI * f * k * 1e-3));
    return 2.0 * std::abs(acc) / n;
  };
  const double in_band = line(5.0), out1 = line(16.0), out2 = line(30.0);
  print_message("velocity line amplitude at 5 Hz %.3g, 16 Hz %.3g, 30 Hz %.3g m/s\n", in_band, out1, out2);
  assert_true(in_band > 1e-4);
  assert_true(out1 < 1e-3 * in_band);
  assert_true(out2 < 1e-3 * in_band);
}

// The Hermite-interpolated velocity is the derivative of the exact displacement sum, also
// between grid points and after jumping around in time.
static void random_velocity_is_the_derivative(void** state) {
  (void)state;
  const cp::ScenarioInputs in(random_scenario(5, cp::Scenario::Pattern::roll));
  double vmax = 0, worst = 0;
  for (double t : {0.0, 0.0004, 0.0123456, 3.2109, 1.5, 47.77777, 0.7}) {
    const double h = 1e-6;
    const Eigen::Vector2d fd = (in.frame_displacement(t + h) - in.frame_displacement(t - h)) / (2 * h);
    const Eigen::Vector2d vel = in.frame_velocity(t);
    assert_true(vel[1] == -vel[0]);  // roll pattern
    vmax = std::max(vmax, std::fabs(fd[0]));
    worst = std::max(worst, std::fabs(vel[0] - fd[0]));
  }
  print_message("Hermite vs exact derivative: worst %.3g m/s (|v| up to %.3g)\n", worst, vmax);
  assert_true(worst < 1e-6 * std::max(vmax, 0.01) + 1e-8);
}

// The random input's value at t does not depend on the times asked before it (the grid's
// nodes follow from their block's exact anchor), and what is kept stays bounded: times
// asked in order and the same times asked jumping ahead by several seconds, back by more
// than the nodes kept, and to and fro within a step, agree bit for bit.
static void random_input_is_independent_of_the_query_order(void** state) {
  (void)state;
  const cp::ScenarioInputs ordered(random_scenario(7, cp::Scenario::Pattern::independent));
  const cp::ScenarioInputs jumping(random_scenario(7, cp::Scenario::Pattern::independent));
  std::vector<double> ts;
  for (double t = 0.0; t < 12.0; t += 3.3e-4) ts.push_back(t);
  std::vector<Eigen::Vector2d> want;
  for (double t : ts) want.push_back(ordered.frame_velocity(t));
  // Jumps first (ahead by blocks, back past the nodes kept, within a step), then every time
  // in reverse order.
  std::vector<std::size_t> order;
  for (double t : {11.0, 0.2, 6.0, 5.9995, 3.0, 9.0, 0.0, 11.9}) {
    order.push_back(static_cast<std::size_t>(t / 3.3e-4));
  }
  for (std::size_t k = ts.size(); k-- > 0;) order.push_back(k);
  for (std::size_t k : order) {
    const Eigen::Vector2d got = jumping.frame_velocity(ts[k]);
    if (std::memcmp(got.data(), want[k].data(), sizeof(double) * 2) != 0) {
      fail_msg("t = %.6f s: %.17g %.17g, in order %.17g %.17g", ts[k], got[0], got[1],
               want[k][0], want[k][1]);
    }
  }
}

static void sine_and_bump_shapes(void** state) {
  (void)state;
  cp::Scenario s = plant_test::still(5.0, false);
  s.kind = cp::Scenario::Kind::sine;
  s.pattern = cp::Scenario::Pattern::roll;
  s.frequency_hz = 3.5;
  s.amplitude_m = 0.002;
  const cp::ScenarioInputs sine(s);
  for (double t : {0.0, 0.1, 0.25, 1.0}) {
    const double w = 2 * M_PI * 3.5;
    ASSERT_NEAR(sine.frame_displacement(t)[0], 0.002 * std::sin(w * t), 1e-15);
    ASSERT_NEAR(sine.frame_velocity(t)[0], 0.002 * w * std::cos(w * t), 1e-13);
    ASSERT_NEAR(sine.frame_velocity(t)[1], -sine.frame_velocity(t)[0], 0.0);
  }
  s.kind = cp::Scenario::Kind::bump;
  s.bump_start_s = 0.5;
  s.bump_length_s = 0.1;
  s.bump_height_left_m = 0.03;
  s.bump_height_right_m = 0.02;
  s.bump_right_delay_s = 0.05;
  const cp::ScenarioInputs bump(s);
  ASSERT_NEAR(bump.frame_displacement(0.55)[0], 0.03, 1e-15);
  ASSERT_NEAR(bump.frame_displacement(0.60)[1], 0.02, 1e-15);
  ASSERT_NEAR(bump.frame_displacement(0.49)[0], 0.0, 0.0);
  ASSERT_NEAR(bump.frame_displacement(0.66)[1], 0.0, 0.0);
  ASSERT_NEAR(bump.frame_velocity(0.525)[0], 0.03 * M_PI / 0.1, 1e-12);  // peak rise rate
  // Breakpoints at both pulse ends, sorted.
  const std::vector<double> want = {0.0, 0.5, 0.55, 0.6, 0.65};
  assert_int_equal(bump.breakpoints().size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) ASSERT_NEAR(bump.breakpoints()[i], want[i], 1e-15);
}

static void trapezoid_profile(void** state) {
  (void)state;
  const cp::Trapezoid tz{3.0, 1.0, 0.5, 2.0};
  ASSERT_NEAR(tz.value(0.5), 0.0, 0.0);
  ASSERT_NEAR(tz.value(1.25), 1.5, 1e-15);
  ASSERT_NEAR(tz.value(2.0), 3.0, 0.0);
  ASSERT_NEAR(tz.value(3.75), 1.5, 1e-15);
  ASSERT_NEAR(tz.value(5.0), 0.0, 0.0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(random_input_rms_band_and_seed),
      cmocka_unit_test(random_velocity_is_the_derivative),
      cmocka_unit_test(random_input_is_independent_of_the_query_order),
      cmocka_unit_test(sine_and_bump_shapes),
      cmocka_unit_test(trapezoid_profile),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
