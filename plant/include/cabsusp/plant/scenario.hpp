// scenario.hpp — what drives the plant: frame motion under the rear cross beam, lateral and
// braking accelerations, the sleeper load, the leveling switch and sensor noise.
//
// Scenario files live in plant/scenarios/ and are validated like parameter files
// ("FILE:KEY: what"). ScenarioInputs turns a Scenario into time functions for the model.
#ifndef CABSUSP_PLANT_SCENARIO_HPP
#define CABSUSP_PLANT_SCENARIO_HPP

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

namespace cabsusp::plant {

// Trapezoidal pulse: 0 until start, linear ramp to magnitude over ramp_s, hold for hold_s,
// linear ramp back to 0 over ramp_s.
struct Trapezoid {
  double magnitude = 0.0;
  double start_s = 0.0;
  double ramp_s = 0.0;
  double hold_s = 0.0;
  double value(double t) const;
  void breakpoints(std::vector<double>& out) const;
};

// Sleeper load offset: a point mass rigidly fixed to the cab at (x, y, z) from the CG.
struct SleeperLoad {
  double mass_kg = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
};

struct Scenario {
  enum class Kind { none, sine, random, bump };
  // heave: left = right; roll: right = -left; independent (random only): own phases.
  enum class Pattern { heave, roll, independent };

  std::string name;
  std::string source;
  double duration_s = 10.0;

  Kind kind = Kind::none;
  Pattern pattern = Pattern::heave;
  // sine: frame displacement z = A sin(2 pi f t) (left; right by pattern)
  double frequency_hz = 0.0;
  double amplitude_m = 0.0;
  // random: sum of sines on a grid f_min..f_max step resolution, random phases from seed,
  // flat velocity spectrum (displacement amplitude ~ 1/f), scaled to rms_m displacement.
  double rms_m = 0.0;
  double f_min_hz = 0.5;
  double f_max_hz = 15.0;
  double resolution_hz = 0.02;
  std::uint64_t seed = 1;
  // bump: z = h/2 (1 - cos(2 pi (t - t0)/T)) on [t0, t0 + T], right side delayed.
  double bump_start_s = 0.0;
  double bump_length_s = 0.0;
  double bump_height_left_m = 0.0;
  double bump_height_right_m = 0.0;
  double bump_right_delay_s = 0.0;

  Trapezoid lateral_mps2;  // lateral acceleration, + = toward the left (left turn)
  Trapezoid braking_mps2;  // deceleration, + = braking (nose dives)
  SleeperLoad sleeper;
  bool leveling = true;

  double noise_rms_mv = 0.0;  // sensor noise at the sensor output, 0 = off
  std::uint64_t noise_seed = 1;
};

Scenario load_scenario(const std::string& path);

// Frame-input and disturbance time functions for one scenario. Deterministic: the same
// scenario (and seed) gives bit-identical values on every run.
class ScenarioInputs {
 public:
  explicit ScenarioInputs(const Scenario& s);
  // Vertical velocity of the left/right frame input points, m/s.
  Eigen::Vector2d frame_velocity(double t) const;
  // Their displacement from the start, m.
  Eigen::Vector2d frame_displacement(double t) const;
  double lateral_mps2(double t) const { return s_.lateral_mps2.value(t); }
  double braking_mps2(double t) const { return s_.braking_mps2.value(t); }
  // Times where an input or its first derivative jumps, sorted, within [0, duration].
  const std::vector<double>& breakpoints() const { return breakpoints_; }
  const Scenario& scenario() const { return s_; }

 private:
  void random_grid(long j) const;  // v1_, a1_ at grid point j (phasors advanced or re-anchored)
  Scenario s_;
  // random: component angular frequencies, amplitudes and phases (left, right)
  Eigen::VectorXd omega_, amp_, phase_l_, phase_r_;
  Eigen::VectorXd wa_, w2a_;       // omega amp, omega^2 amp
  Eigen::VectorXd rot_c_, rot_s_;  // cos, sin of omega h (one grid step)
  // random: phasors cos/sin(omega t_j + phase) at grid point grid_j_, left and right
  mutable Eigen::VectorXd pc_l_, ps_l_, pc_r_, ps_r_;
  mutable bool grid_valid_ = false;
  mutable long grid_j_ = 0;
  // random: cubic Hermite cache of velocity over one 1 ms interval [j, j+1]
  mutable bool cache_valid_ = false;
  mutable long cache_index_ = 0;
  mutable Eigen::Vector2d v0_, v1_, a0_, a1_;
  std::vector<double> breakpoints_;
};

}  // namespace cabsusp::plant

#endif
