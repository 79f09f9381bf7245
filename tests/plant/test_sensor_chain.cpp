// SPDX-License-Identifier: Apache-2.0
// test_sensor_chain.cpp — plant/src/sensor_chain.cpp: physical value -> ADC counts.
// Reference: docs/design.md §4 chain written out here; the sensitivities come from
// cs_sensor_cal.h (the single source) and are checked against the design numbers once.
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>

#include "cabsusp/plant/sensor_chain.hpp"
#include "cs_sensor_cal.h"

#include "plant_test.hpp"  // last: cmocka.h

namespace cp = cabsusp::plant;
using cp::SensorChain;

// counts = clamp(round((V_s/4 + 2.5 V) / 5 V * 65536), 0, 65535)
static long ref_counts(double v_s) {
  const double v_adc = v_s / 4.0 + 2.5;
  const double c = std::floor(v_adc / 5.0 * 65536.0 + 0.5);
  return static_cast<long>(std::min(65535.0, std::max(0.0, c)));
}

static std::array<double, 6> zeros() { return {0, 0, 0, 0, 0, 0}; }

static void calibration_header_matches_design(void** state) {
  (void)state;
  // docs/design.md §4: 5 mm/V, 0.1 (m/s)/V, 10 V/g; +-10 V; 0.5 Hz; 16-bit over 5 V.
  ASSERT_NEAR(SensorChain::units_per_volt(cp::LLV), 0.005, 1e-15);
  ASSERT_NEAR(SensorChain::units_per_volt(cp::VREL_R), 0.1, 1e-15);
  ASSERT_NEAR(SensorChain::units_per_volt(cp::ACC_L), 9.80665 / 10.0, 1e-12);
  ASSERT_NEAR(SensorChain::highpass_corner_hz(), 0.5, 1e-15);
  assert_int_equal(CS_CAL_SENSOR_LIMIT_MV, 10000);
}

static void known_values_map_to_expected_counts(void** state) {
  (void)state;
  SensorChain sc(1e-3);
  // Zero everywhere -> mid-scale 2.5 V = 32768 counts.
  const cp::SensorSample z = sc.sample(zeros());
  for (int c = 0; c < 6; ++c) assert_int_equal(z.counts[c], 32768);
  // d_L = +10 mm -> 2 V -> 3.0 V -> 39321.6 -> 39322; d_R = -7.5 mm -> -1.5 V -> 2.125 V.
  // vrel_L = 0.5 m/s -> 5 V -> 3.75 V -> 49152; vrel_R = -0.25 m/s -> -2.5 V -> 1.875 V.
  SensorChain sc2(1e-3);
  const cp::SensorSample s = sc2.sample({0.010, -0.0075, 0.5, -0.25, 0.0, 0.0});
  assert_int_equal(s.counts[cp::LLV], 39322);
  assert_int_equal(s.counts[cp::RLV], ref_counts(-1.5));
  assert_int_equal(s.counts[cp::RLV], 27853);
  assert_int_equal(s.counts[cp::VREL_L], 49152);
  assert_int_equal(s.counts[cp::VREL_R], ref_counts(-2.5));
  for (int c = 0; c < 6; ++c) assert_false(s.clipped[c]);
  // Direct volts path for the whole range, one count resolution.
  for (double v = -10.0; v <= 10.0; v += 0.37) {
    bool clipped = true;
    assert_int_equal(SensorChain::counts_from_sensor_volts(v, &clipped), ref_counts(v));
    assert_false(clipped);
  }
}

// The counts are std::round of the converter's argument (half a count away from zero), at
// the half-count ties and next to them, over the whole range.
static void counts_round_half_up(void** state) {
  (void)state;
  for (long k = 0; k < 65536; k += 7) {
    for (double off : {-1e-7, 0.0, 1e-7}) {
      const double v_s = ((static_cast<double>(k) + 0.5 + off) / 65536.0 * 5.0 - 2.5) * 4.0;
      if (v_s < -10.0 || v_s > 10.0) continue;
      const double arg = (v_s / CS_CAL_BOX_DIVIDER + CS_CAL_BOX_OFFSET_MV * 1e-3) /
                         (CS_CAL_ADC_FULL_SCALE_MV * 1e-3) * 65536.0;
      const long want = static_cast<long>(std::min(65535.0, std::round(arg)));
      bool clipped = true;
      assert_int_equal(SensorChain::counts_from_sensor_volts(v_s, &clipped), want);
    }
  }
}

static void clipping_at_the_rails(void** state) {
  (void)state;
  SensorChain sc(1e-3);
  // +-60 mm is +-12 V: clipped to +-10 V -> 5 V (65536, saturates at 65535) and 0 V.
  const cp::SensorSample s = sc.sample({0.060, -0.060, 1.5, -3.0, 0.0, 0.0});
  assert_int_equal(s.counts[cp::LLV], 65535);
  assert_int_equal(s.counts[cp::RLV], 0);
  assert_int_equal(s.counts[cp::VREL_L], 65535);
  assert_int_equal(s.counts[cp::VREL_R], 0);
  assert_true(s.clipped[cp::LLV] && s.clipped[cp::RLV] && s.clipped[cp::VREL_L] && s.clipped[cp::VREL_R]);
  ASSERT_NEAR(s.sensor_v[cp::LLV], 10.0, 0.0);
  // Exactly +-50 mm is the full swing: not flagged, counts at the rails.
  SensorChain sc2(1e-3);
  const cp::SensorSample e = sc2.sample({0.050, -0.050, 0.0, 0.0, 0.0, 0.0});
  assert_int_equal(e.counts[cp::LLV], 65535);
  assert_int_equal(e.counts[cp::RLV], 0);
  assert_false(e.clipped[cp::LLV]);
  // Accelerometer: 2 g at 20 Hz (well above the corner) clips at +-1 g.
  SensorChain sc3(1e-3);
  long clipped = 0;
  for (int k = 0; k < 1000; ++k) {
    const double a = 2 * 9.80665 * std::sin(2 * M_PI * 20.0 * k * 1e-3);
    const cp::SensorSample q = sc3.sample({0, 0, 0, 0, a, 0});
    clipped += q.clipped[cp::ACC_L] ? 1 : 0;
    assert_true(q.counts[cp::ACC_L] <= 65535);
  }
  assert_true(clipped > 500);  // |sin| > 1/2 two thirds of the time
}

// AC coupling: first-order high-pass at 0.5 Hz. Steady sine amplitude ratio and phase vs
// H(jw) = jw / (jw + wc) at the corner (1/sqrt 2, +45 deg) and a decade either side; the
// step response decays with tau = 1/wc.
static void ac_coupling_corner(void** state) {
  (void)state;
  const double wc = 2 * M_PI * 0.5;
  for (double f : {0.05, 0.5, 5.0}) {
    SensorChain sc(1e-3);
    const double w = 2 * M_PI * f, amp = 4.0;  // m/s^2 (0.41 g, inside the +-1 g swing)
    const int settle = static_cast<int>(12.0 / std::min(f, 0.5) * 1000), n = static_cast<int>(10.0 / f * 1000);
    std::complex<double> acc = 0.0;
    for (int k = 0; k < settle + n; ++k) {
      const double t = k * 1e-3;
      const cp::SensorSample s = sc.sample({0, 0, 0, 0, amp * std::sin(w * t), 0});
      if (k >= settle) acc += s.sensor_v[cp::ACC_L] * std::exp(std::complex<double>(0, -w * t));
    }
    const std::complex<double> got = 2.0 * acc / static_cast<double>(n) *
                                     SensorChain::units_per_volt(cp::ACC_L) / std::complex<double>(0, -amp);
    const std::complex<double> want = std::complex<double>(0, w) / std::complex<double>(wc, w);
    print_message("AC coupling at %.2f Hz: |H| %.5f (want %.5f), phase %.3f deg (want %.3f)\n", f,
                  std::abs(got), std::abs(want), std::arg(got) * 180 / M_PI, std::arg(want) * 180 / M_PI);
    ASSERT_REL(std::abs(got), std::abs(want), 0.005);
    ASSERT_NEAR(std::arg(got), std::arg(want), 0.5 * M_PI / 180);
  }
  SensorChain sc(1e-3);
  const double a = 2.0;
  double at_tau = 0.0;
  const int k_tau = static_cast<int>(std::lround(1000.0 / wc));
  for (int k = 0; k <= k_tau; ++k) at_tau = sc.sample({0, 0, 0, 0, a, 0}).sensor_v[cp::ACC_L];
  ASSERT_REL(at_tau * SensorChain::units_per_volt(cp::ACC_L), a * std::exp(-k_tau * 1e-3 * wc), 0.01);
}

static void noise_is_seeded_and_scaled(void** state) {
  (void)state;
  SensorChain a(1e-3, 20.0, 42), b(1e-3, 20.0, 42), c(1e-3, 20.0, 43);
  double sum = 0, sum2 = 0;
  bool differs = false;
  const int n = 100000;
  for (int k = 0; k < n; ++k) {
    const cp::SensorSample sa = a.sample(zeros()), sb = b.sample(zeros()), sc = c.sample(zeros());
    for (int ch = 0; ch < 6; ++ch) assert_int_equal(sa.counts[ch], sb.counts[ch]);
    differs = differs || sa.counts[0] != sc.counts[0];
    sum += sa.sensor_v[0];
    sum2 += sa.sensor_v[0] * sa.sensor_v[0];
  }
  const double mean = sum / n, rms = std::sqrt(sum2 / n - mean * mean);
  print_message("noise: mean %.3g V, rms %.5f V (want 0.020)\n", mean, rms);
  assert_true(differs);
  ASSERT_NEAR(mean, 0.0, 0.0005);
  ASSERT_REL(rms, 0.020, 0.02);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(calibration_header_matches_design),
      cmocka_unit_test(known_values_map_to_expected_counts),
      cmocka_unit_test(counts_round_half_up),
      cmocka_unit_test(clipping_at_the_rails),
      cmocka_unit_test(ac_coupling_corner),
      cmocka_unit_test(noise_is_seeded_and_scaled),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
