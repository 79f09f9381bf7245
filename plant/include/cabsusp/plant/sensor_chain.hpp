// SPDX-License-Identifier: Apache-2.0
// sensor_chain.hpp — physical values to the ADC counts the ECU reads (docs/design.md §4).
//
// Per sample (1 kHz), channel order everywhere: llv, rlv, vrel_l, vrel_r, acc_l, acc_r.
//   sensor output  V_s = value / sensitivity               (cs_sensor_cal.h)
//   accelerometers AC-coupled: first-order high-pass at CS_CAL_ACC_HIGHPASS_MHZ, as a
//                  discrete filter (bilinear, pre-warped so |H| = 1/sqrt(2) exactly at the
//                  corner), starting from rest (zero input before the first sample, as the
//                  plant starts at static equilibrium where the acceleration is 0)
//   optional seeded Gaussian noise on V_s (mV rms)
//   clip V_s to +-CS_CAL_SENSOR_LIMIT_MV (flagged)
//   conditioning box V_adc = V_s / 4 + 2.5 V
//   counts = clamp(round(V_adc / 5 V * 65536), 0, 65535)   (16-bit, left-justified word)
// The calibration numbers come only from firmware/include/cs_sensor_cal.h.
#ifndef CABSUSP_PLANT_SENSOR_CHAIN_HPP
#define CABSUSP_PLANT_SENSOR_CHAIN_HPP

#include <array>
#include <cstdint>
#include <random>

namespace cabsusp::plant {

enum Channel : int { LLV = 0, RLV = 1, VREL_L = 2, VREL_R = 3, ACC_L = 4, ACC_R = 5 };
constexpr int kNumChannels = 6;

struct SensorSample {
  std::array<std::uint16_t, kNumChannels> counts{};
  std::array<double, kNumChannels> sensor_v{};   // V_s after coupling, noise and clipping
  std::array<bool, kNumChannels> clipped{};
};

class SensorChain {
 public:
  SensorChain(double sample_s, double noise_rms_mv = 0.0, std::uint64_t noise_seed = 1);

  // physical: d_L, d_R [m], vrel_L, vrel_R [m/s], acc_L, acc_R [m/s^2]. Advances the filters.
  SensorSample sample(const std::array<double, kNumChannels>& physical);

  // Physical units per volt of sensor output for a channel (m/V, (m/s)/V, (m/s^2)/V).
  static double units_per_volt(int channel);
  // Sensor volts -> counts through the conditioning box and the ADC; sets *clipped if V_s
  // was beyond the +-10 V swing.
  static std::uint16_t counts_from_sensor_volts(double v_s, bool* clipped);
  static double highpass_corner_hz();

 private:
  double gaussian();
  double hp_b_, hp_a_;                 // y[n] = b (x[n] - x[n-1]) - a y[n-1]
  std::array<double, 2> hp_x_{}, hp_y_{};
  double noise_v_;
  std::mt19937_64 rng_;
};

}  // namespace cabsusp::plant

#endif
