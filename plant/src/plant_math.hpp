// SPDX-License-Identifier: Apache-2.0
// plant_math.hpp — the small numeric helpers the plant's sources share (one definition each):
// pi and the platform-independent uniform draws from std::mt19937_64 (the std
// distributions differ between standard libraries; these do not).
#ifndef CABSUSP_PLANT_SRC_PLANT_MATH_HPP
#define CABSUSP_PLANT_SRC_PLANT_MATH_HPP

#include <random>

namespace cabsusp::plant {

inline constexpr double kPi = 3.14159265358979323846;

// Uniform [0, 1) from the top 53 bits of one draw.
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// Uniform (0, 1), the centre of the same 2^53 cells: never 0, so log(u) is finite.
inline double uniform01_open(std::mt19937_64& rng) {
  return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
}

}  // namespace cabsusp::plant

#endif
