// SPDX-License-Identifier: Apache-2.0
// road.cpp — see road.hpp and plant/MODEL.md "Road".
#include "cabsusp/plant/road.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>

#include <unsupported/Eigen/FFT>

#include "plant_math.hpp"

namespace cabsusp::plant {

namespace {
constexpr long kMaxTransform = 1L << 22;  // 105 km of 25 mm nodes; road runs reach 24 km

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

double isotropic_track_correlation(double n, double track_width_m) {
  const double x = 2.0 * kPi * n * track_width_m;
  if (x == 0.0) return 1.0;  // the limit of x K1(x)
  return x * std::cyl_bessel_k(1.0, x);
}

IsoLines iso8608_lines(const IsoRoad& r) {
  IsoLines l;
  const double h = RoadProfile::kGrid_m;
  const double end_m = std::min(r.to_m, r.road_end_m);
  if (!(end_m > r.from_m)) return l;  // never reached: nothing to generate
  if (!(r.n_max_cycles_per_m < 0.5 / h)) {
    throw std::invalid_argument("ISO 8608 n_max must be below the grid's Nyquist wavenumber");
  }
  l.node0 = static_cast<long>(std::floor(r.from_m / h));
  const double nodes = std::ceil(end_m / h) - static_cast<double>(l.node0) + 1.0;
  if (nodes > static_cast<double>(kMaxTransform)) {
    throw std::invalid_argument("ISO 8608 component too long");
  }
  l.nodes = static_cast<long>(nodes);
  const std::optional<double>& res = r.resolution_cycles_per_m;
  const double period_nodes = std::max(nodes, res ? std::ceil(1.0 / (*res * h)) : 0.0);
  l.nfft = 4;  // kissfft's real transform wants a multiple of 4
  while (static_cast<double>(l.nfft) < period_nodes) {
    if (l.nfft >= kMaxTransform) throw std::invalid_argument("ISO 8608 component too long");
    l.nfft *= 2;
  }
  l.dn = 1.0 / (static_cast<double>(l.nfft) * h);
  const auto k0 = static_cast<Eigen::Index>(std::ceil(r.n_min_cycles_per_m / l.dn - 1e-9));
  const auto k1 = static_cast<Eigen::Index>(std::floor(r.n_max_cycles_per_m / l.dn + 1e-9));
  const Eigen::Index count = std::max<Eigen::Index>(0, k1 - k0 + 1);
  l.first_bin = k0;
  l.n_cycles_per_m.resize(count);
  l.amp_m.resize(count);
  l.phase_left.resize(count);
  l.phase_other.resize(count);
  l.rho.resize(count);
  for (Eigen::Index k = 0; k < count; ++k) {
    const double n = static_cast<double>(k0 + k) * l.dn;
    l.n_cycles_per_m[k] = n;
    l.amp_m[k] = std::sqrt(2.0 * iso8608_psd_m3(r.road_class, n) * l.dn);
    switch (r.tracks) {
      case IsoRoad::Tracks::independent: l.rho[k] = 0.0; break;
      case IsoRoad::Tracks::identical: l.rho[k] = 1.0; break;
      case IsoRoad::Tracks::isotropic:
        l.rho[k] = isotropic_track_correlation(n, r.track_width_m);
        break;
    }
  }
  std::mt19937_64 rng(r.seed);
  for (Eigen::Index k = 0; k < count; ++k) l.phase_left[k] = 2.0 * kPi * uniform01(rng);
  for (Eigen::Index k = 0; k < count; ++k) l.phase_other[k] = 2.0 * kPi * uniform01(rng);
  return l;
}

double Crown::factor(double s) const {
  if (cross_slope == 0.0 || s <= start_m) return 0.0;
  if (s >= start_m + ramp_m) return 1.0;
  return 0.5 * (1.0 - std::cos(kPi * (s - start_m) / ramp_m));
}

RoadProfile::RoadProfile(const std::vector<IsoRoad>& iso, const std::vector<RoadBump>& bumps,
                         const Crown& crown, double s_min_m, double s_max_m)
    : bumps_(bumps), crown_(crown) {
  node0_ = static_cast<long>(std::floor(s_min_m / kGrid_m));
  n_ = static_cast<long>(std::ceil(s_max_m / kGrid_m)) - node0_ + 2;
  z_ = Eigen::Matrix2Xd::Zero(2, n_);
  dz_ = Eigen::Matrix2Xd::Zero(2, n_);
  for (const IsoRoad& r : iso) add_iso(r);
}

void RoadProfile::add_iso(const IsoRoad& r) {
  const IsoLines l = iso8608_lines(r);
  if (l.nfft == 0) return;
  // Table columns of the generated nodes (within one period of the transform: no repeat).
  const long c0 = std::max(0L, l.node0 - node0_);
  const long c1 = std::min(n_ - 1, l.node0 + l.nodes - 1 - node0_);
  if (c1 < c0) return;

  // Half spectra (bins 0 .. nfft/2) of the heights and slopes. A line a sin(theta + phase)
  // is the bin pair X, conj(X) with X = (a/2)(sin(phase) - i cos(phase)) in the unscaled
  // inverse sum_k X_k exp(+i 2 pi k j / nfft); its slope has i 2 pi n X.
  using Complex = std::complex<double>;
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::Unscaled);
  const auto half = static_cast<std::size_t>(l.nfft / 2 + 1);
  std::vector<Complex> spec_z(half), spec_dz(half);
  std::vector<double> zs(static_cast<std::size_t>(l.nfft)), dzs(static_cast<std::size_t>(l.nfft));
  const Eigen::Index lines = l.amp_m.size();
  for (int t = 0; t < 2; ++t) {
    if (t == 1 && r.tracks == IsoRoad::Tracks::identical) {
      // right = left exactly: zs, dzs are still the left track's
    } else {
      std::fill(spec_z.begin(), spec_z.end(), Complex(0.0, 0.0));
      std::fill(spec_dz.begin(), spec_dz.end(), Complex(0.0, 0.0));
      for (Eigen::Index k = 0; k < lines; ++k) {
        const double a = 0.5 * l.amp_m[k], pl = l.phase_left[k], po = l.phase_other[k];
        const Complex left = a * Complex(std::sin(pl), -std::cos(pl));
        Complex x = left;
        if (t == 1) {
          const Complex other = a * Complex(std::sin(po), -std::cos(po));
          const double rho = l.rho[k];
          x = rho == 0.0 ? other : rho * left + std::sqrt(1.0 - rho * rho) * other;
        }
        const auto bin = static_cast<std::size_t>(l.first_bin + k);
        spec_z[bin] = x;
        spec_dz[bin] = Complex(0.0, 2.0 * kPi * l.n_cycles_per_m[k]) * x;
      }
      fft.inv(zs.data(), spec_z.data(), l.nfft);
      fft.inv(dzs.data(), spec_dz.data(), l.nfft);
    }
    for (long c = c0; c <= c1; ++c) {
      const long node = node0_ + c;
      double w = 0.0, dw = 0.0;
      window(r, static_cast<double>(node) * kGrid_m, w, dw);
      if (w == 0.0 && dw == 0.0) continue;
      const auto j = static_cast<std::size_t>(node - l.node0);
      z_(t, c) += w * zs[j];
      dz_(t, c) += dw * zs[j] + w * dzs[j];
    }
  }
}

void RoadProfile::iso_at(double s, Eigen::Vector2d& z, Eigen::Vector2d& dz) const {
  z.setZero();
  dz.setZero();
  const double x = s / kGrid_m - static_cast<double>(node0_);
  if (!(x >= 0.0) || x >= static_cast<double>(n_ - 1)) return;
  const long j = static_cast<long>(x);  // x >= 0: the floor, without the call
  const double u = x - static_cast<double>(j), h = kGrid_m;
  const double h00 = (1 + 2 * u) * (1 - u) * (1 - u), h10 = u * (1 - u) * (1 - u);
  const double h01 = u * u * (3 - 2 * u), h11 = u * u * (u - 1);
  const double d00 = 6 * u * u - 6 * u, d10 = 3 * u * u - 4 * u + 1;
  const double d01 = -d00, d11 = 3 * u * u - 2 * u;
  z = h00 * z_.col(j) + h10 * h * dz_.col(j) + h01 * z_.col(j + 1) + h11 * h * dz_.col(j + 1);
  dz = (d00 * z_.col(j) + d01 * z_.col(j + 1)) / h + d10 * dz_.col(j) + d11 * dz_.col(j + 1);
}

void RoadProfile::surface(double s, Eigen::Vector2d& z, Eigen::Vector2d& dz) const {
  iso_at(s, z, dz);
  for (const RoadBump& b : bumps_) {
    if (s > b.at_m && s < b.at_m + b.length_m) {
      const double arg = 2.0 * kPi * (s - b.at_m) / b.length_m;
      const double v = 0.5 * b.height_m * (1.0 - std::cos(arg));
      const double dv = b.height_m * kPi / b.length_m * std::sin(arg);
      if (b.left) {
        z[0] += v;
        dz[0] += dv;
      }
      if (b.right) {
        z[1] += v;
        dz[1] += dv;
      }
    }
  }
}

Eigen::Vector2d RoadProfile::height_m(double s) const {
  Eigen::Vector2d z, dz;
  surface(s, z, dz);
  return z;
}

Eigen::Vector2d RoadProfile::slope(double s) const {
  Eigen::Vector2d z, dz;
  surface(s, z, dz);
  return dz;
}

void RoadProfile::crown(double s, double y, Eigen::Vector2d& height_m, Eigen::Vector2d& slope) const {
  const Crown& c = crown_;
  const double f = c.factor(s);
  height_m = {c.cross_slope * y * f, c.cross_slope * -y * f};
  slope = {0.0, 0.0};
  if (c.cross_slope == 0.0 || s <= c.start_m || s >= c.start_m + c.ramp_m) return;
  const double g = std::sin(kPi * (s - c.start_m) / c.ramp_m);
  slope = {c.cross_slope * y * 0.5 * kPi / c.ramp_m * g, c.cross_slope * -y * 0.5 * kPi / c.ramp_m * g};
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

double SpeedProfile::speed_mps(double t) const { return at(t).speed_mps; }

double SpeedProfile::accel_mps2(double t) const { return at(t).accel_mps2; }

double SpeedProfile::distance_m(double t) const { return at(t).distance_m; }

SpeedProfile::State SpeedProfile::at(double t) const {
  // The three in one pass: the speed a raised cosine over each change, the acceleration
  // its derivative, the distance its integral.
  double v = v0_, s = 0.0, t_end = 0.0;
  for (std::size_t i = 0; i < c_.size(); ++i) {
    const SpeedChange& c = c_[i];
    if (t <= c.start_s) break;
    const double tau = t - c.start_s, T = c.duration_s, v0 = v_before_[i], v1 = c.to_mps;
    if (tau < T) {
      const double arg = kPi * tau / T;
      return {s_before_[i] + v0 * tau + 0.5 * (v1 - v0) * (tau - T / kPi * std::sin(arg)),
              v0 + (v1 - v0) * 0.5 * (1.0 - std::cos(arg)), (v1 - v0) * 0.5 * kPi / T * std::sin(arg)};
    }
    s = s_before_[i] + 0.5 * (v0 + v1) * T;
    v = v1;
    t_end = c.start_s + T;
  }
  return {s + v * (t - t_end), v, 0.0};
}

void SpeedProfile::breakpoints(std::vector<double>& out) const {
  for (const SpeedChange& c : c_) {
    out.push_back(c.start_s);
    out.push_back(c.start_s + c.duration_s);
  }
}

}  // namespace cabsusp::plant
