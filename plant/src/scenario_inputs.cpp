// SPDX-License-Identifier: Apache-2.0
// scenario_inputs.cpp — a scenario's input time functions (ScenarioInputs: scenario_inputs.hpp;
// Trapezoid: scenario.hpp).
#include "cabsusp/plant/scenario_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <utility>
#include <vector>

#include "plant_math.hpp"

namespace cabsusp::plant {

namespace {
constexpr double kHermiteStep_s = 1e-3;  // random input: Hermite interpolation interval
constexpr long kAnchorPoints = 1024;      // random input: grid points per exact re-anchoring
constexpr double kRoadStep_s = 1e-3;     // road: tractor frame motion grid

// Bisection for the first time the steer axle's distance (non-decreasing) reaches d_m on
// [0, t_max]: distance(lo) < d_m <= distance(hi). lo = -inf if it is there at t = 0; hi = +inf
// if it is not by t_max (then lo = t_max).
void bracket_distance(const SpeedProfile& sp, double d_m, double t_max, double& lo, double& hi) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (sp.distance_m(0.0) >= d_m) {
    lo = -inf;
    hi = 0.0;
    return;
  }
  lo = 0.0;
  hi = t_max;
  if (sp.distance_m(t_max) < d_m) {
    lo = t_max;
    hi = inf;
    return;
  }
  for (int k = 0; k < 200 && hi - lo > 1e-9; ++k) {
    const double mid = 0.5 * (lo + hi);
    (sp.distance_m(mid) < d_m ? lo : hi) = mid;
  }
}
}  // namespace

double Trapezoid::value(double t) const {
  if (magnitude == 0.0 || t <= start_s) return 0.0;
  const double t1 = start_s + ramp_s, t2 = t1 + hold_s, t3 = t2 + ramp_s;
  if (t < t1) return magnitude * (t - start_s) / ramp_s;
  if (t <= t2) return magnitude;
  if (t < t3) return magnitude * (t3 - t) / ramp_s;
  return 0.0;
}

void Trapezoid::breakpoints(std::vector<double>& out) const {
  if (magnitude == 0.0) return;
  const double t1 = start_s + ramp_s, t2 = t1 + hold_s;
  for (double t : {start_s, t1, t2, t2 + ramp_s}) out.push_back(t);
}

RoadProfile make_road_profile(const Scenario& s, double end_s) {
  const RoadScenario& rd = s.road;
  return RoadProfile(rd.iso, rd.bumps, rd.crown, -(rd.tractor.axle_offset_m(2) + 1.0),
                     road_end_m(rd, end_s < 0.0 ? s.duration_s : end_s));
}

ScenarioInputs::ScenarioInputs(const Scenario& s, double end_s)
    : s_(s), end_s_(end_s < 0.0 ? s.duration_s : std::min(end_s, s.duration_s)) {
  if (s_.kind == Scenario::Kind::random) {
    const auto n = static_cast<Eigen::Index>(
        std::floor((s_.f_max_hz - s_.f_min_hz) / s_.resolution_hz + 1e-9)) + 1;
    omega_.resize(n);
    amp_.resize(n);
    phase_l_.resize(n);
    phase_r_.resize(n);
    std::mt19937_64 rng(s_.seed);
    double sum_inv_w2 = 0.0;
    for (Eigen::Index k = 0; k < n; ++k) {
      omega_[k] = 2.0 * kPi * (s_.f_min_hz + static_cast<double>(k) * s_.resolution_hz);
      sum_inv_w2 += 1.0 / (omega_[k] * omega_[k]);
    }
    for (Eigen::Index k = 0; k < n; ++k) phase_l_[k] = 2.0 * kPi * uniform01(rng);
    for (Eigen::Index k = 0; k < n; ++k) phase_r_[k] = 2.0 * kPi * uniform01(rng);
    // Flat velocity amplitude V on every line: rms displacement^2 = sum (V/w_k)^2 / 2.
    const double v_amp = s_.rms_m / std::sqrt(0.5 * sum_inv_w2);
    for (Eigen::Index k = 0; k < n; ++k) amp_[k] = v_amp / omega_[k];
    wa_ = omega_.cwiseProduct(amp_);
    w2a_ = omega_.cwiseProduct(wa_);
    rot_c_ = (omega_ * kHermiteStep_s).array().cos();
    rot_s_ = (omega_ * kHermiteStep_s).array().sin();
    pc_l_.resize(n);
    ps_l_.resize(n);
    pc_r_.resize(n);
    ps_r_.resize(n);
    grid_v_.reserve(2 * kAnchorPoints);
    grid_a_.reserve(2 * kAnchorPoints);
  }

  std::vector<double> b{0.0};
  if (s_.kind == Scenario::Kind::road) {
    const RoadScenario& rd = s_.road;
    speed_ = SpeedProfile(rd.speed_mps, rd.speed_changes);
    if (rd.crown.cross_slope != 0.0) {
      // 1 mm of road either side of the ramp: far more than the distance's rounding.
      constexpr double margin_m = 1e-3;
      const double cg_m = rd.tractor.axles[0].x_m, t_max = end_s_ + 1.0;
      double lo = 0.0, hi = 0.0;
      bracket_distance(speed_, rd.crown.start_m + cg_m - margin_m, t_max, lo, hi);
      crown_t0_s_ = lo;
      bracket_distance(speed_, rd.crown.start_m + rd.crown.ramp_m + cg_m + margin_m, t_max, lo, hi);
      crown_t1_s_ = hi;
    }
    road_ = std::make_shared<const RoadProfile>(make_road_profile(s_, end_s_));
    frame_ = FrameMotion(rd.tractor, end_s_, kRoadStep_s,
                         [this](double t) { return tractor_input(t); });
    speed_.breakpoints(b);
    for (const Trapezoid& tz : rd.turns) tz.breakpoints(b);
  }
  if (s_.kind == Scenario::Kind::bump) {
    for (double t0 : {s_.bump_start_s, s_.bump_start_s + s_.bump_right_delay_s}) {
      b.push_back(t0);
      b.push_back(t0 + s_.bump_length_s);
    }
  }
  s_.lateral_mps2.breakpoints(b);
  s_.braking_mps2.breakpoints(b);
  std::sort(b.begin(), b.end());
  for (double t : b) {
    if (t >= 0.0 && t <= end_s_ && (breakpoints_.empty() || t > breakpoints_.back() + 1e-12)) {
      breakpoints_.push_back(t);
    }
  }
}

void ScenarioInputs::random_nodes(long j) const {
  // The grid points in order, once each: the phasors at t_k = k h advanced from t_(k-1) by
  // one rotation, re-anchored exactly every kAnchorPoints points (rounding drift stays at the
  // 1e-13 level). A point's value follows from its block's anchor alone, so it does not
  // depend on the order in which the integrator asks for times, nor does a step of several
  // grid intervals, or one back, cost a re-anchoring. Kept: the present block and the one
  // before (memory bounded whatever the duration); before them, or past the next block's
  // anchor, the grid restarts at j's anchor with the same values.
  const bool independent = s_.pattern == Scenario::Pattern::independent;
  const long next = grid_first_ + static_cast<long>(grid_v_.size());
  const long anchor = j - j % kAnchorPoints;
  if (j < grid_first_ || anchor > next) {
    grid_first_ = anchor;
    grid_v_.clear();
    grid_a_.clear();
  }
  while (grid_first_ + static_cast<long>(grid_v_.size()) <= j + 1) {
    const long k = grid_first_ + static_cast<long>(grid_v_.size());
    if (k % kAnchorPoints == 0 && k - grid_first_ >= 2 * kAnchorPoints) {
      grid_v_.erase(grid_v_.begin(), grid_v_.begin() + kAnchorPoints);
      grid_a_.erase(grid_a_.begin(), grid_a_.begin() + kAnchorPoints);
      grid_first_ += kAnchorPoints;
    }
    if (k % kAnchorPoints != 0) {
      for (Eigen::Index i = 0; i < omega_.size(); ++i) {
        const double c = pc_l_[i], sn = ps_l_[i];
        pc_l_[i] = c * rot_c_[i] - sn * rot_s_[i];
        ps_l_[i] = sn * rot_c_[i] + c * rot_s_[i];
        if (independent) {
          const double cr = pc_r_[i], sr = ps_r_[i];
          pc_r_[i] = cr * rot_c_[i] - sr * rot_s_[i];
          ps_r_[i] = sr * rot_c_[i] + cr * rot_s_[i];
        }
      }
    } else {
      const double t = static_cast<double>(k) * kHermiteStep_s;
      for (Eigen::Index i = 0; i < omega_.size(); ++i) {
        pc_l_[i] = std::cos(omega_[i] * t + phase_l_[i]);
        ps_l_[i] = std::sin(omega_[i] * t + phase_l_[i]);
        if (independent) {
          pc_r_[i] = std::cos(omega_[i] * t + phase_r_[i]);
          ps_r_[i] = std::sin(omega_[i] * t + phase_r_[i]);
        }
      }
    }
    Eigen::Vector2d v, a;
    v[0] = wa_.dot(pc_l_);
    a[0] = -w2a_.dot(ps_l_);
    if (independent) {
      v[1] = wa_.dot(pc_r_);
      a[1] = -w2a_.dot(ps_r_);
    } else {
      const double sign = s_.pattern == Scenario::Pattern::roll ? -1.0 : 1.0;
      v[1] = sign * v[0];
      a[1] = sign * a[0];
    }
    grid_v_.push_back(v);
    grid_a_.push_back(a);
  }
}

double ScenarioInputs::lateral_mps2(double t) const {
  return lateral_at(t, [&] { return speed_.distance_m(t); });
}

template <class Distance>
double ScenarioInputs::lateral_at(double t, Distance distance_m) const {
  double a = s_.lateral_mps2.value(t);
  if (road_) {
    const RoadScenario& rd = s_.road;
    for (const Trapezoid& tz : rd.turns) a += tz.value(t);
    // Crown: gravity's component along the tilted y axis, g sin(slope) ~ g slope toward the
    // low side, acts like a lateral acceleration toward the high side (evaluated at the
    // frame CG, x_steer behind the steer axle). Off the ramp its factor is 0 or 1 without
    // the distance (the same values Crown::factor gives there).
    double f = 0.0;
    if (t > crown_t1_s_) {
      f = 1.0;
    } else if (t > crown_t0_s_) {
      f = rd.crown.factor(distance_m() - rd.tractor.axles[0].x_m);
    }
    a += kRoadGravity_mps2 * rd.crown.cross_slope * f;
  }
  return a;
}

double ScenarioInputs::braking_mps2(double t) const {
  double a = s_.braking_mps2.value(t);
  if (road_) a -= speed_.accel_mps2(t);
  return a;
}

TractorInput ScenarioInputs::tractor_input(double t) const {
  TractorInput in;
  if (!road_) return in;
  const RoadScenario& rd = s_.road;
  const SpeedProfile::State sp = speed_.at(t);
  const double v = sp.speed_mps;
  for (int a = 0; a < 3; ++a) {
    const double sa = sp.distance_m - rd.tractor.axle_offset_m(a);  // wheelbase delay: same road, later
    const double yt = rd.tractor.axles[static_cast<std::size_t>(a)].tire_half_track_m;
    Eigen::Vector2d z, dz, cz, cdz;
    road_->surface(sa, z, dz);
    road_->crown(sa, yt, cz, cdz);
    in.z_m[2 * a] = z[0] + cz[0];
    in.z_m[2 * a + 1] = z[1] + cz[1];
    in.zdot_mps[2 * a] = v * (dz[0] + cdz[0]);
    in.zdot_mps[2 * a + 1] = v * (dz[1] + cdz[1]);
  }
  in.lateral_mps2 = lateral_at(t, [&] { return sp.distance_m; });
  in.braking_mps2 = s_.braking_mps2.value(t) - sp.accel_mps2;  // braking_mps2(t)
  return in;
}

Eigen::Vector2d ScenarioInputs::front_frame_velocity(double t) const {
  if (s_.kind != Scenario::Kind::road) return {0.0, 0.0};
  return frame_.velocity_mps(t).tail<2>();
}

void ScenarioInputs::frame_velocities(double t, Eigen::Vector2d& rear_mps, Eigen::Vector2d& front_mps) const {
  if (s_.kind != Scenario::Kind::road) {
    rear_mps = frame_velocity(t);
    front_mps.setZero();
    return;
  }
  const FrameMotion::Vec4 v = frame_.velocity_mps(t);  // one interpolation for the four mounts
  rear_mps = v.head<2>();
  front_mps = v.tail<2>();
}

Eigen::Vector2d ScenarioInputs::frame_velocity(double t) const {
  switch (s_.kind) {
    case Scenario::Kind::none:
      return {0.0, 0.0};
    case Scenario::Kind::road:
      return frame_.velocity_mps(t).head<2>();
    case Scenario::Kind::sine: {
      const double w = 2.0 * kPi * s_.frequency_hz;
      const double v = s_.amplitude_m * w * std::cos(w * t);
      return {v, s_.pattern == Scenario::Pattern::roll ? -v : v};
    }
    case Scenario::Kind::random: {
      // The sum of hundreds of sines is evaluated exactly (velocity and its derivative) at the
      // 1 ms grid and interpolated by a cubic Hermite in between: C1, and within ~(w h)^4/384
      // (2e-7 relative at 15 Hz) of the exact sum, at a fraction of the cost per RHS call.
      const double h = kHermiteStep_s;
      const bool before_start = t < 0.0;  // the value at t = 0
      const long j = before_start ? 0L : static_cast<long>(std::floor(t / h));
      random_nodes(j);
      const auto ju = static_cast<std::size_t>(j - grid_first_);
      const double u = before_start ? 0.0 : (t - static_cast<double>(j) * h) / h;
      const double h00 = (1 + 2 * u) * (1 - u) * (1 - u), h10 = u * (1 - u) * (1 - u);
      const double h01 = u * u * (3 - 2 * u), h11 = u * u * (u - 1);
      return h00 * grid_v_[ju] + h10 * h * grid_a_[ju] + h01 * grid_v_[ju + 1] +
             h11 * h * grid_a_[ju + 1];
    }
    case Scenario::Kind::bump: {
      Eigen::Vector2d v(0.0, 0.0);
      const double T = s_.bump_length_s;
      const double h[2] = {s_.bump_height_left_m, s_.bump_height_right_m};
      const double t0[2] = {s_.bump_start_s, s_.bump_start_s + s_.bump_right_delay_s};
      for (int i = 0; i < 2; ++i) {
        if (t > t0[i] && t < t0[i] + T) {
          v[i] = h[i] * kPi / T * std::sin(2.0 * kPi * (t - t0[i]) / T);
        }
      }
      return v;
    }
  }
  return {0.0, 0.0};
}

Eigen::Vector2d ScenarioInputs::frame_displacement(double t) const {
  switch (s_.kind) {
    case Scenario::Kind::none:
      return {0.0, 0.0};
    case Scenario::Kind::road:
      return frame_.displacement_m(t).head<2>();
    case Scenario::Kind::sine: {
      const double z = s_.amplitude_m * std::sin(2.0 * kPi * s_.frequency_hz * t);
      return {z, s_.pattern == Scenario::Pattern::roll ? -z : z};
    }
    case Scenario::Kind::random: {
      Eigen::Vector2d z(0.0, 0.0);
      for (Eigen::Index k = 0; k < omega_.size(); ++k) {
        z[0] += amp_[k] * (std::sin(omega_[k] * t + phase_l_[k]) - std::sin(phase_l_[k]));
        if (s_.pattern == Scenario::Pattern::independent) {
          z[1] += amp_[k] * (std::sin(omega_[k] * t + phase_r_[k]) - std::sin(phase_r_[k]));
        }
      }
      if (s_.pattern == Scenario::Pattern::heave) z[1] = z[0];
      if (s_.pattern == Scenario::Pattern::roll) z[1] = -z[0];
      return z;
    }
    case Scenario::Kind::bump: {
      Eigen::Vector2d z(0.0, 0.0);
      const double T = s_.bump_length_s;
      const double h[2] = {s_.bump_height_left_m, s_.bump_height_right_m};
      const double t0[2] = {s_.bump_start_s, s_.bump_start_s + s_.bump_right_delay_s};
      for (int i = 0; i < 2; ++i) {
        if (t > t0[i] && t < t0[i] + T) {
          z[i] = 0.5 * h[i] * (1.0 - std::cos(2.0 * kPi * (t - t0[i]) / T));
        }
      }
      return z;
    }
  }
  return {0.0, 0.0};
}

}  // namespace cabsusp::plant
