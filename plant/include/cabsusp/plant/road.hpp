// road.hpp — road profiles along the distance travelled, and the speed profile in time.
//
// ISO 8608 random roads (sum of sines, seeded), half-cosine bumps and a crowned (cross-sloped)
// section, for the left and right wheel tracks, as plant/MODEL.md "Road" describes. All
// values are deterministic functions of the scenario: the same file gives bit-identical
// profiles on every run and platform.
#ifndef CABSUSP_PLANT_ROAD_HPP
#define CABSUSP_PLANT_ROAD_HPP

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

namespace cabsusp::plant {

// ISO 8608: displacement PSD Gd(n) = Gd(n0) (n / n0)^-w, n0 = 0.1 cycles/m, w = 2, with
// Gd(n0) the geometric mean of the class: A 16e-6, B 64e-6, ... H 262144e-6 m^3.
constexpr double kIso8608N0CyclesPerM = 0.1;
constexpr double kIso8608Waviness = 2.0;
// Gd(n0) of class 'A'..'H' in m^3 (m^2 per cycle/m); throws std::invalid_argument otherwise.
double iso8608_gd_n0_m3(char road_class);
// Gd(n) of a class, m^3.
double iso8608_psd_m3(char road_class, double n_cycles_per_m);

// One ISO 8608 random profile component, active on [from_m, to_m] of the road with a
// raised-cosine taper of taper_m at each end (0 at from_m, full at from_m + taper_m).
struct IsoRoad {
  char road_class = 'A';
  std::uint64_t seed = 1;
  bool identical_tracks = false;  // true: right track = left; false: independent phases
  double n_min_cycles_per_m = 0.02;
  double n_max_cycles_per_m = 3.0;
  double resolution_cycles_per_m = 0.002;
  double from_m = 0.0;
  double to_m = 1.0e9;
  double taper_m = 10.0;
};

// The sum of sines of one IsoRoad: z(s) = sum_k amp_k sin(2 pi n_k s + phase_k), with
// amp_k = sqrt(2 Gd(n_k) dn) so that amp_k^2 / (2 dn) = Gd(n_k) exactly (one-sided PSD).
struct IsoLines {
  Eigen::VectorXd n_cycles_per_m, amp_m, phase_left, phase_right;
  double dn = 0.0;
};
IsoLines iso8608_lines(const IsoRoad& r);

// Half-cosine bump z = h/2 (1 - cos(2 pi (s - at)/L)) on [at, at + L].
struct RoadBump {
  double at_m = 0.0;
  double length_m = 1.0;
  double height_m = 0.0;
  bool left = true;
  bool right = true;
};

// Crowned road: a cross-slope (positive: the road falls toward the right), reached over
// ramp_m from start_m (raised-cosine transition) and held from there on.
struct Crown {
  double cross_slope = 0.0;  // rise per metre across, + = left side higher
  double start_m = 0.0;
  double ramp_m = 10.0;
  double factor(double s_m) const;  // 0 before, 1 after the transition
};

// Road under the vehicle: left/right track heights and slopes along the distance s.
class RoadProfile {
 public:
  static constexpr double kGrid_m = 0.025;  // ISO sums tabulated on this grid (Hermite)

  RoadProfile(const std::vector<IsoRoad>& iso, const std::vector<RoadBump>& bumps,
              const Crown& crown, double s_min_m, double s_max_m);
  // Track heights L/R (ISO + bumps; no crown), m, and their slopes dz/ds.
  Eigen::Vector2d height_m(double s_m) const;
  Eigen::Vector2d slope(double s_m) const;
  // Height of the crowned surface at lateral offset y (left +), m, and its d/ds.
  double crown_height_m(double s_m, double y_m) const;
  double crown_slope(double s_m, double y_m) const;
  const Crown& crown() const { return crown_; }

 private:
  void iso_at(double s_m, Eigen::Vector2d& z, Eigen::Vector2d& dz) const;
  std::vector<RoadBump> bumps_;
  Crown crown_;
  double s0_m_ = 0.0;
  long n_ = 0;
  Eigen::Matrix2Xd z_, dz_;  // ISO part at the grid nodes, L/R
};

// Smooth speed change: from the speed before it to to_mps over duration_s, with
// v = v0 + (v1 - v0) (1 - cos(pi tau / T)) / 2 (acceleration a half sine, continuous).
struct SpeedChange {
  double start_s = 0.0;
  double duration_s = 1.0;
  double to_mps = 0.0;
};

class SpeedProfile {
 public:
  SpeedProfile() = default;
  SpeedProfile(double v0_mps, std::vector<SpeedChange> changes);  // sorted, non-overlapping
  double speed_mps(double t) const;
  double accel_mps2(double t) const;   // dv/dt (negative when braking)
  double distance_m(double t) const;   // from t = 0, closed form
  void breakpoints(std::vector<double>& out) const;

 private:
  double v0_ = 0.0;
  std::vector<SpeedChange> c_;
  std::vector<double> v_before_, s_before_;  // speed and distance at each change's start
};

}  // namespace cabsusp::plant

#endif
