// SPDX-License-Identifier: Apache-2.0
// sensor_chain.cpp — see sensor_chain.hpp.
#include "cabsusp/plant/sensor_chain.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "cabsusp/plant/errors.hpp"
#include "cs_sensor_cal.h"  // the single source of the calibration (firmware/include)
#include "plant_math.hpp"

namespace cabsusp::plant {

namespace {
// Physical units per sensor volt, by channel (the calibration's, in SI units).
constexpr std::array<double, kNumChannels> kUnitsPerVolt = {
    CS_CAL_DISP_UM_PER_V * 1e-6,   CS_CAL_DISP_UM_PER_V * 1e-6,   CS_CAL_VREL_UMPS_PER_V * 1e-6,
    CS_CAL_VREL_UMPS_PER_V * 1e-6, CS_CAL_ACC_UMPS2_PER_V * 1e-6, CS_CAL_ACC_UMPS2_PER_V * 1e-6};

// std::round for 0 <= x < 2^52 without its libm call: the fraction x - trunc(x) is exact.
double round_non_negative(double x) {
  const double t = static_cast<double>(static_cast<std::int64_t>(x));
  return x - t >= 0.5 ? t + 1.0 : t;
}
}  // namespace

double SensorChain::units_per_volt(int channel) {
  if (channel < 0 || channel >= kNumChannels) {
    throw RunError("SensorChain: no channel " + std::to_string(channel));
  }
  return kUnitsPerVolt[static_cast<std::size_t>(channel)];
}

double SensorChain::highpass_corner_hz() { return CS_CAL_ACC_HIGHPASS_MHZ * 1e-3; }

std::uint16_t SensorChain::counts_from_sensor_volts(double v_s, bool* clipped) {
  const double limit_v = CS_CAL_SENSOR_LIMIT_MV * 1e-3;
  const bool clip = !(std::fabs(v_s) <= limit_v);
  if (clipped) *clipped = clip;
  if (clip) v_s = std::isnan(v_s) ? 0.0 : std::clamp(v_s, -limit_v, limit_v);
  const double v_adc = v_s / CS_CAL_BOX_DIVIDER + CS_CAL_BOX_OFFSET_MV * 1e-3;
  const double full_scale = static_cast<double>(1L << CS_CAL_ADC_COUNTS_LOG2);
  // v_adc is 0..5 V here (V_s clipped to +-10 V), so the rounding's argument is not negative.
  const double counts = round_non_negative(v_adc / (CS_CAL_ADC_FULL_SCALE_MV * 1e-3) * full_scale);
  return static_cast<std::uint16_t>(std::clamp(counts, 0.0, static_cast<double>(CS_CAL_ADC_MAX_COUNTS)));
}

SensorChain::SensorChain(double sample_s, double noise_rms_mv, std::uint64_t noise_seed)
    : noise_v_(noise_rms_mv * 1e-3), rng_(noise_seed) {
  // s/(s + wc) by the bilinear transform pre-warped at wc.
  const double wc = 2.0 * kPi * highpass_corner_hz();
  const double c = 1.0 / std::tan(wc * sample_s / 2.0);
  hp_b_ = c / (c + 1.0);
  hp_a_ = (1.0 - c) / (1.0 + c);
}

double SensorChain::gaussian() {
  // Box-Muller on the top 53 bits of mt19937_64: the same numbers on every platform.
  const double u1 = uniform01_open(rng_), u2 = uniform01_open(rng_);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

SensorSample SensorChain::sample(const std::array<double, kNumChannels>& physical) {
  SensorSample out;
  for (int ch = 0; ch < kNumChannels; ++ch) {
    const auto i = static_cast<std::size_t>(ch);
    double v = physical[i] / kUnitsPerVolt[i];
    if (ch >= ACC_L) {
      const auto k = static_cast<std::size_t>(ch - ACC_L);
      const double y = hp_b_ * (v - hp_x_[k]) - hp_a_ * hp_y_[k];
      hp_x_[k] = v;
      hp_y_[k] = y;
      v = y;
    }
    if (noise_v_ > 0.0) v += noise_v_ * gaussian();
    bool clipped = false;
    out.counts[i] = counts_from_sensor_volts(v, &clipped);
    out.clipped[i] = clipped;
    const double limit_v = CS_CAL_SENSOR_LIMIT_MV * 1e-3;
    out.sensor_v[i] = std::clamp(v, -limit_v, limit_v);
  }
  return out;
}

}  // namespace cabsusp::plant
