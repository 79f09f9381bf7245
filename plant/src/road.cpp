// road.cpp — see road.hpp and plant/MODEL.md "Road".
#include "cabsusp/plant/road.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace cabsusp::plant {

namespace {
constexpr double kPi = 3.14159265358979323846;

// Uniform [0, 1) from the top 53 bits: the same on every platform.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Raised-cosine window of an IsoRoad and its derivative.
void window(const IsoRoad& r, double s, double& w, double& dw) {
  w = 0.0;
  dw = 0.0;
  if (s <= r.from_m || s >= r.to_m) return;
  const double t = r.taper_m;
  w = 1.0;
  if (s < r.from_m + t) {
    const double u = (s - r.from_m) / t;
    w = 0.5 * (1.0 - std::cos(kPi * u));
    dw = 0.5 * kPi / t * std::sin(kPi * u);
  } else if (s > r.to_m - t) {
    const double u = (r.to_m - s) / t;
    w = 0.5 * (1.0 - std::cos(kPi * u));
    dw = -0.5 * kPi / t * std::sin(kPi * u);
  }
}
}  // namespace

double iso8608_gd_n0_m3(char road_class) {
  if (road_class < 'A' || road_class > 'H') {
    throw std::invalid_argument(std::string("ISO 8608 class must be A..H, got ") + road_class);
  }
  // A = 16e-6 m^3, each class 4 times the previous one (a factor 2 in amplitude).
  return 16.0e-6 * std::pow(4.0, static_cast<double>(road_class - 'A'));
}

double iso8608_psd_m3(char road_class, double n) {
  return iso8608_gd_n0_m3(road_class) * std::pow(n / kIso8608N0CyclesPerM, -kIso8608Waviness);
}

IsoLines iso8608_lines(const IsoRoad& r) {
  IsoLines l;
  l.dn = r.resolution_cycles_per_m;
  const auto count = static_cast<Eigen::Index>(
      std::floor((r.n_max_cycles_per_m - r.n_min_cycles_per_m) / l.dn + 1e-9)) + 1;
  l.n_cycles_per_m.resize(count);
  l.amp_m.resize(count);
  l.phase_left.resize(count);
  l.phase_right.resize(count);
  std::mt19937_64 rng(r.seed);
  for (Eigen::Index k = 0; k < count; ++k) {
    const double n = r.n_min_cycles_per_m + static_cast<double>(k) * l.dn;
    l.n_cycles_per_m[k] = n;
    l.amp_m[k] = std::sqrt(2.0 * iso8608_psd_m3(r.road_class, n) * l.dn);
  }
  for (Eigen::Index k = 0; k < count; ++k) l.phase_left[k] = 2.0 * kPi * uniform01(rng);
  for (Eigen::Index k = 0; k < count; ++k) l.phase_right[k] = 2.0 * kPi * uniform01(rng);
  if (r.identical_tracks) l.phase_right = l.phase_left;
  return l;
}

double Crown::factor(double s) const {
  if (cross_slope == 0.0 || s <= start_m) return 0.0;
  if (s >= start_m + ramp_m) return 1.0;
  return 0.5 * (1.0 - std::cos(kPi * (s - start_m) / ramp_m));
}

RoadProfile::RoadProfile(const std::vector<IsoRoad>& iso, const std::vector<RoadBump>& bumps,
                         const Crown& crown, double s_min_m, double s_max_m)
    : bumps_(bumps), crown_(crown), s0_m_(s_min_m) {
  n_ = static_cast<long>(std::ceil((s_max_m - s_min_m) / kGrid_m)) + 2;
  z_ = Eigen::Matrix2Xd::Zero(2, n_);
  dz_ = Eigen::Matrix2Xd::Zero(2, n_);
  for (const IsoRoad& r : iso) {
    const IsoLines l = iso8608_lines(r);
    const Eigen::VectorXd kw = 2.0 * kPi * l.n_cycles_per_m;  // rad/m
    const Eigen::ArrayXd rc = (kw * kGrid_m).array().cos(), rs = (kw * kGrid_m).array().sin();
    const Eigen::VectorXd ka = kw.cwiseProduct(l.amp_m);
    Eigen::ArrayXd pc[2], ps[2];
    const Eigen::VectorXd* ph[2] = {&l.phase_left, &l.phase_right};
    const long j0 = std::max(0L, static_cast<long>(std::floor((r.from_m - s0_m_) / kGrid_m)));
    const long j1 = std::min(n_ - 1, static_cast<long>(std::ceil((r.to_m - s0_m_) / kGrid_m)));
    for (long j = j0; j <= j1; ++j) {
      const double s = s0_m_ + static_cast<double>(j) * kGrid_m;
      // Phasors cos/sin(k s + phase): rotated by one grid step, recomputed exactly every
      // 1024 nodes, so rounding drift stays at the 1e-13 level.
      for (int t = 0; t < 2; ++t) {
        if (j == j0 || ((j - j0) % 1024) == 0) {
          const Eigen::ArrayXd arg = (kw * s + *ph[t]).array();
          pc[t] = arg.cos();
          ps[t] = arg.sin();
        } else {
          const Eigen::ArrayXd c = pc[t];
          pc[t] = c * rc - ps[t] * rs;
          ps[t] = ps[t] * rc + c * rs;
        }
      }
      double w = 0.0, dw = 0.0;
      window(r, s, w, dw);
      if (w == 0.0 && dw == 0.0) continue;
      for (int t = 0; t < 2; ++t) {
        const double zs = (l.amp_m.array() * ps[t]).sum();
        const double dzs = (ka.array() * pc[t]).sum();
        z_(t, j) += w * zs;
        dz_(t, j) += dw * zs + w * dzs;
      }
    }
  }
}

void RoadProfile::iso_at(double s, Eigen::Vector2d& z, Eigen::Vector2d& dz) const {
  z.setZero();
  dz.setZero();
  const double x = (s - s0_m_) / kGrid_m;
  if (!(x >= 0.0) || x >= static_cast<double>(n_ - 1)) return;
  const long j = static_cast<long>(std::floor(x));
  const double u = x - static_cast<double>(j), h = kGrid_m;
  const double h00 = (1 + 2 * u) * (1 - u) * (1 - u), h10 = u * (1 - u) * (1 - u);
  const double h01 = u * u * (3 - 2 * u), h11 = u * u * (u - 1);
  const double d00 = 6 * u * u - 6 * u, d10 = 3 * u * u - 4 * u + 1;
  const double d01 = -d00, d11 = 3 * u * u - 2 * u;
  z = h00 * z_.col(j) + h10 * h * dz_.col(j) + h01 * z_.col(j + 1) + h11 * h * dz_.col(j + 1);
  dz = (d00 * z_.col(j) + d01 * z_.col(j + 1)) / h + d10 * dz_.col(j) + d11 * dz_.col(j + 1);
}

Eigen::Vector2d RoadProfile::height_m(double s) const {
  Eigen::Vector2d z, dz;
  iso_at(s, z, dz);
  for (const RoadBump& b : bumps_) {
    if (s > b.at_m && s < b.at_m + b.length_m) {
      const double v = 0.5 * b.height_m * (1.0 - std::cos(2.0 * kPi * (s - b.at_m) / b.length_m));
      if (b.left) z[0] += v;
      if (b.right) z[1] += v;
    }
  }
  return z;
}

Eigen::Vector2d RoadProfile::slope(double s) const {
  Eigen::Vector2d z, dz;
  iso_at(s, z, dz);
  for (const RoadBump& b : bumps_) {
    if (s > b.at_m && s < b.at_m + b.length_m) {
      const double v =
          b.height_m * kPi / b.length_m * std::sin(2.0 * kPi * (s - b.at_m) / b.length_m);
      if (b.left) dz[0] += v;
      if (b.right) dz[1] += v;
    }
  }
  return dz;
}

double RoadProfile::crown_height_m(double s, double y) const {
  return crown_.cross_slope * y * crown_.factor(s);
}

double RoadProfile::crown_slope(double s, double y) const {
  const Crown& c = crown_;
  if (c.cross_slope == 0.0 || s <= c.start_m || s >= c.start_m + c.ramp_m) return 0.0;
  return c.cross_slope * y * 0.5 * kPi / c.ramp_m * std::sin(kPi * (s - c.start_m) / c.ramp_m);
}

SpeedProfile::SpeedProfile(double v0_mps, std::vector<SpeedChange> changes)
    : v0_(v0_mps), c_(std::move(changes)) {
  double v = v0_, s = 0.0, t = 0.0;
  for (const SpeedChange& c : c_) {
    if (c.start_s < t) throw std::invalid_argument("speed changes overlap or are not sorted");
    s += v * (c.start_s - t);
    v_before_.push_back(v);
    s_before_.push_back(s);
    s += 0.5 * (v + c.to_mps) * c.duration_s;
    v = c.to_mps;
    t = c.start_s + c.duration_s;
  }
}

double SpeedProfile::speed_mps(double t) const {
  double v = v0_;
  for (std::size_t i = 0; i < c_.size(); ++i) {
    const SpeedChange& c = c_[i];
    if (t <= c.start_s) break;
    const double tau = t - c.start_s;
    if (tau < c.duration_s) {
      return v_before_[i] +
             (c.to_mps - v_before_[i]) * 0.5 * (1.0 - std::cos(kPi * tau / c.duration_s));
    }
    v = c.to_mps;
  }
  return v;
}

double SpeedProfile::accel_mps2(double t) const {
  for (std::size_t i = 0; i < c_.size(); ++i) {
    const SpeedChange& c = c_[i];
    if (t <= c.start_s) break;
    const double tau = t - c.start_s;
    if (tau < c.duration_s) {
      return (c.to_mps - v_before_[i]) * 0.5 * kPi / c.duration_s *
             std::sin(kPi * tau / c.duration_s);
    }
  }
  return 0.0;
}

double SpeedProfile::distance_m(double t) const {
  double v = v0_, s = 0.0, t_end = 0.0;
  for (std::size_t i = 0; i < c_.size(); ++i) {
    const SpeedChange& c = c_[i];
    if (t <= c.start_s) break;
    const double tau = t - c.start_s, T = c.duration_s, v0 = v_before_[i], v1 = c.to_mps;
    if (tau < T) {
      return s_before_[i] + v0 * tau +
             0.5 * (v1 - v0) * (tau - T / kPi * std::sin(kPi * tau / T));
    }
    s = s_before_[i] + 0.5 * (v0 + v1) * T;
    v = v1;
    t_end = c.start_s + T;
  }
  return s + v * (t - t_end);
}

void SpeedProfile::breakpoints(std::vector<double>& out) const {
  for (const SpeedChange& c : c_) {
    out.push_back(c.start_s);
    out.push_back(c.start_s + c.duration_s);
  }
}

}  // namespace cabsusp::plant
