// SPDX-License-Identifier: Apache-2.0
// scenario_inputs.hpp — a scenario's input time functions for the model (ScenarioInputs,
// scenario_inputs.cpp): frame motion, lateral and braking accelerations, and on the road
// the road profile, the speed and the tractor's frame motion at the cab mounts, precomputed
// once.
#ifndef CABSUSP_PLANT_SCENARIO_INPUTS_HPP
#define CABSUSP_PLANT_SCENARIO_INPUTS_HPP

#include <Eigen/Dense>
#include <limits>
#include <memory>
#include <vector>

#include "cabsusp/plant/road.hpp"
#include "cabsusp/plant/scenario.hpp"
#include "cabsusp/plant/tractor.hpp"

namespace cabsusp::plant {

// The road under a road scenario, tabulated from behind the last axle at t = 0 to
// road_end_m(s.road, end_s) (end_s < 0: s.duration_s).
RoadProfile make_road_profile(const Scenario& s, double end_s = -1.0);

// Frame-input and disturbance time functions for one scenario, on [0, end_s()]. Deterministic:
// the same scenario (and seed) gives bit-identical values on every run, and a run shorter
// than the scenario (end_s < duration_s) the same values as the whole scenario up to its end.
// What is tabulated (a road scenario's road profile and tractor frame motion) covers only
// [0, end_s()], so the set-up cost follows the run's duration; the ISO 8608 components
// themselves are generated from the file (their extent set by the loader), whatever end_s.
class ScenarioInputs {
 public:
  // end_s < 0: the scenario's duration_s; else min(end_s, duration_s).
  explicit ScenarioInputs(const Scenario& s, double end_s = -1.0);
  double end_s() const { return end_s_; }
  // Vertical velocity of the left/right frame input points, m/s.
  Eigen::Vector2d frame_velocity(double t) const;
  // Their displacement from the start, m.
  Eigen::Vector2d frame_displacement(double t) const;
  // Vertical velocity of the frame under the front bushings L/R (road only; else 0), m/s.
  Eigen::Vector2d front_frame_velocity(double t) const;
  // Both of the above at t (the integrator's right-hand side needs them together).
  void frame_velocities(double t, Eigen::Vector2d& rear_mps, Eigen::Vector2d& front_mps) const;
  // Lateral acceleration (+ left): the [lateral] pulse, road turns and the crown's lateral
  // gravity component g * cross_slope.
  double lateral_mps2(double t) const;
  // Deceleration (+ braking): the [braking] pulse and, on the road, -dv/dt of the speed.
  double braking_mps2(double t) const;
  // Road only: speed, distance of the steer axle, the tractor's inputs, its frame motion.
  double speed_mps(double t) const { return speed_.speed_mps(t); }
  double distance_m(double t) const { return speed_.distance_m(t); }
  TractorInput tractor_input(double t) const;
  const FrameMotion& frame_motion() const { return frame_; }
  const RoadProfile* road_profile() const { return road_.get(); }
  // Times where an input or its first derivative jumps, sorted, within [0, end_s()].
  const std::vector<double>& breakpoints() const { return breakpoints_; }
  const Scenario& scenario() const { return s_; }

 private:
  void random_nodes(long j) const;  // grid_v_, grid_a_ holding grid points j and j + 1
  // lateral_mps2(t), asking distance_m() for the steer axle's distance at t only on the
  // crown's ramp (tractor_input has it already).
  template <class Distance>
  double lateral_at(double t, Distance distance_m) const;
  Scenario s_;
  double end_s_;
  // random: component angular frequencies, amplitudes and phases (left, right)
  Eigen::VectorXd omega_, amp_, phase_l_, phase_r_;
  Eigen::VectorXd wa_, w2a_;       // omega amp, omega^2 amp
  Eigen::VectorXd rot_c_, rot_s_;  // cos, sin of omega h (one grid step)
  // random: phasors cos/sin(omega t_k + phase) at the last grid point computed, left and right
  mutable Eigen::VectorXd pc_l_, ps_l_, pc_r_, ps_r_;
  // random: velocity and its time derivative at the grid points grid_first_, grid_first_ + 1,
  // ... computed so far (the cubic Hermite's nodes; computed in order from an anchor as the
  // run reaches them; at most two anchor blocks kept)
  mutable long grid_first_ = 0;
  mutable std::vector<Eigen::Vector2d> grid_v_, grid_a_;
  std::vector<double> breakpoints_;
  // road
  SpeedProfile speed_;
  // The crown's factor at the frame CG is exactly 0 up to crown_t0_s_ and exactly 1 after
  // crown_t1_s_ (+inf: never): lateral_mps2 needs the distance only between them.
  double crown_t0_s_ = std::numeric_limits<double>::infinity();
  double crown_t1_s_ = std::numeric_limits<double>::infinity();
  std::shared_ptr<const RoadProfile> road_;  // immutable once built; shared by copies
  FrameMotion frame_;
};

}  // namespace cabsusp::plant

#endif
