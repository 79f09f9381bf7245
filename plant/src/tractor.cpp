// SPDX-License-Identifier: Apache-2.0
// tractor.cpp — see tractor.hpp and plant/MODEL.md "Tractor".
#include "cabsusp/plant/tractor.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <unsupported/Eigen/MatrixFunctions>

#include "cabsusp/plant/errors.hpp"
#include "plant_math.hpp"
#include "toml_reader.hpp"

namespace cabsusp::plant {

using detail::Sign;
using detail::TomlReader;

TractorParams load_tractor_params(const std::string& path) {
  TomlReader r(path);
  TractorParams p;
  p.source = path;
  p.name = r.string("name", {});
  // Ranges: any road tractor, narrow enough to catch unit slips (tonnes, mm, N/mm).
  p.sprung_mass_kg = r.number("frame.sprung_mass_kg", Sign::positive, 1000.0, 60000.0);
  p.jx_kg_m2 = r.number("frame.jx_kg_m2", Sign::positive, 100.0, 1.0e6);
  p.jy_kg_m2 = r.number("frame.jy_kg_m2", Sign::positive, 100.0, 1.0e7);
  p.h_cg_m = r.number("frame.h_cg_m", Sign::non_negative, 0.0, 3.0);
  const char* tables[3] = {"steer_axle", "drive_axle_1", "drive_axle_2"};
  for (std::size_t a = 0; a < 3; ++a) {
    const std::string t = std::string(tables[a]) + ".";
    TractorAxle& ax = p.axles[a];
    ax.x_m = r.number(t + "x_m", Sign::any, -15.0, 15.0);
    ax.mass_kg = r.number(t + "mass_kg", Sign::positive, 50.0, 5000.0);
    ax.jx_kg_m2 = r.number(t + "jx_kg_m2", Sign::positive, 5.0, 1.0e4);
    ax.tire_half_track_m = r.number(t + "tire_half_track_m", Sign::positive, 0.3, 1.5);
    ax.spring_half_spacing_m = r.number(t + "spring_half_spacing_m", Sign::positive, 0.1, 1.5);
    ax.k_tire_n_per_m = r.number(t + "k_tire_n_per_m", Sign::positive, 1.0e4, 1.0e8);
    ax.c_tire_n_s_per_m = r.number(t + "c_tire_n_s_per_m", Sign::non_negative, 0.0, 1.0e6);
    ax.k_spring_n_per_m = r.number(t + "k_spring_n_per_m", Sign::positive, 1.0e3, 1.0e8);
    ax.c_damper_n_s_per_m = r.number(t + "c_damper_n_s_per_m", Sign::non_negative, 0.0, 1.0e6);
  }
  if (!(p.axles[0].x_m > p.axles[1].x_m)) {
    r.fail("drive_axle_1.x_m", "must be behind the steer axle (smaller than steer_axle.x_m)");
  }
  if (!(p.axles[1].x_m > p.axles[2].x_m)) {
    r.fail("drive_axle_2.x_m", "must be behind drive axle 1 (smaller than drive_axle_1.x_m)");
  }
  p.cab_front_x_m = r.number("cab_mounts.front_x_m", Sign::any, -15.0, 15.0);
  p.cab_front_half_width_m = r.number("cab_mounts.front_half_width_m", Sign::positive, 0.05, 1.5);
  p.cab_rear_x_m = r.number("cab_mounts.rear_x_m", Sign::any, -15.0, 15.0);
  p.cab_rear_half_width_m = r.number("cab_mounts.rear_half_width_m", Sign::positive, 0.05, 1.5);
  if (!(p.cab_front_x_m > p.cab_rear_x_m)) {
    r.fail("cab_mounts.rear_x_m", "must be behind the front cab mounts (smaller than front_x_m)");
  }
  // The first bending mode of a loaded truck frame lies at 6-9 Hz (Marcu 2009 §2.1.3); the
  // range catches a period or rad/s typed for Hz. The frame ends enclose every point the
  // model attaches to it (axles, cab mounts).
  FrameBeaming& b = p.beaming;
  b.frequency_hz = r.number("frame_beaming.frequency_hz", Sign::positive, 2.0, 40.0);
  b.damping_ratio = r.number("frame_beaming.damping_ratio", Sign::non_negative, 0.0, 0.5);
  b.modal_mass_kg = r.number("frame_beaming.modal_mass_kg", Sign::positive, 100.0, 60000.0);
  b.front_end_x_m = r.number("frame_beaming.front_end_x_m", Sign::any, -15.0, 15.0);
  b.rear_end_x_m = r.number("frame_beaming.rear_end_x_m", Sign::any, -15.0, 15.0);
  if (!(b.front_end_x_m > p.axles[0].x_m)) {
    r.fail("frame_beaming.front_end_x_m", "must be ahead of the steer axle (larger than steer_axle.x_m)");
  }
  if (!(b.rear_end_x_m < p.axles[2].x_m)) {
    r.fail("frame_beaming.rear_end_x_m", "must be behind drive axle 2 (smaller than drive_axle_2.x_m)");
  }
  if (!(p.cab_front_x_m < b.front_end_x_m)) {
    r.fail("cab_mounts.front_x_m", "must be on the frame (smaller than frame_beaming.front_end_x_m)");
  }
  if (!(p.cab_rear_x_m > b.rear_end_x_m)) {
    r.fail("cab_mounts.rear_x_m", "must be on the frame (larger than frame_beaming.rear_end_x_m)");
  }
  r.finish();
  return p;
}

namespace {
// y = A x, every row summed over the columns in order from 0: the order (and so the rounding)
// of Eigen's matrix-vector kernel for these sizes, without its per-call cost (blocking and
// packet-size dispatch: the products were half of the precompute). B rows at a time, their
// sums in registers. Bit for bit only without FMA: with it Eigen's kernel fuses each
// multiply-add, and these loops (-ffp-contract=off) do not (plant/MODEL.md).
template <int B, int R, int C>
void mat_vec_rows(const Eigen::Matrix<double, R, C>& a, const double* x, int i,
                  Eigen::Matrix<double, R, 1>& y) {
  Eigen::Matrix<double, B, 1> s = Eigen::Matrix<double, B, 1>::Zero();
  int k = 0;
  for (; k + 4 <= C; k += 4) {  // four columns a turn: a quarter of the loop's own instructions
    s += a.template block<B, 1>(i, k) * x[k];
    s += a.template block<B, 1>(i, k + 1) * x[k + 1];
    s += a.template block<B, 1>(i, k + 2) * x[k + 2];
    s += a.template block<B, 1>(i, k + 3) * x[k + 3];
  }
  for (; k < C; ++k) s += a.template block<B, 1>(i, k) * x[k];
  y.template segment<B>(i) = s;
}

template <int R, int C>
Eigen::Matrix<double, R, 1> mat_vec(const Eigen::Matrix<double, R, C>& a, const double* x) {
  Eigen::Matrix<double, R, 1> y;
  int i = 0;
  for (; i + 8 <= R; i += 8) mat_vec_rows<8>(a, x, i, y);
  if (i + 4 <= R) {
    mat_vec_rows<4>(a, x, i, y);
    i += 4;
  }
  if (i + 2 <= R) {
    mat_vec_rows<2>(a, x, i, y);
    i += 2;
  }
  if (i < R) mat_vec_rows<1>(a, x, i, y);
  return y;
}

// rows f: each row from its first product on, in column order, as Eigen's product of these
// fixed sizes sums it. Leaving out point_row's zero columns changes no bit: the first term is
// 1 times a frame coordinate, never -0, and adding +-0 to anything but -0 is exact.
Eigen::Vector4d mounts(const Eigen::Matrix4d& rows, const Eigen::Vector4d& f) {
  Eigen::Vector4d y = rows.col(0) * f[0];
  y += rows.col(1) * f[1];
  y += rows.col(2) * f[2];
  y += rows.col(3) * f[3];
  return y;
}
}  // namespace

double FrameBeaming::shape(double x_m) const {
  // First free-free mode of a uniform Euler-Bernoulli beam: bl the first non-zero root of
  // cosh(bl) cos(bl) = 1; this sigma makes the shear and the moment vanish at both ends.
  constexpr double bl = 4.730040744862704;
  const double sigma = (std::cosh(bl) - std::cos(bl)) / (std::sinh(bl) - std::sin(bl));
  const double u = bl * (front_end_x_m - x_m) / (front_end_x_m - rear_end_x_m);
  return std::cosh(u) + std::cos(u) - sigma * (std::sinh(u) + std::sin(u));
}

double FrameBeaming::stiffness_n_per_m() const {
  const double w = 2.0 * kPi * frequency_hz;
  return modal_mass_kg * w * w;
}

double FrameBeaming::damping_n_s_per_m() const {
  return 2.0 * damping_ratio * modal_mass_kg * 2.0 * kPi * frequency_hz;
}

TractorModel::TractorModel(const TractorParams& p) : p_(p) {
  const int n = kDof;
  m_ = Eigen::MatrixXd::Zero(n, n);
  k_ = Eigen::MatrixXd::Zero(n, n);
  c_ = Eigen::MatrixXd::Zero(n, n);
  ku_ = Eigen::MatrixXd::Zero(n, kWheels);
  cu_ = Eigen::MatrixXd::Zero(n, kWheels);
  fw_ = Eigen::MatrixXd::Zero(n, 2);
  m_(0, 0) = p.sprung_mass_kg;
  m_(1, 1) = p.jx_kg_m2;
  m_(2, 2) = p.jy_kg_m2;
  // Beaming: its own modal mass, stiffness and damping; no inertial coupling to heave and
  // pitch (the mode is mass-orthogonal to them, as on a uniform beam) nor to roll (both
  // rails bend alike).
  const int ib = kBeaming;
  m_(ib, ib) = p.beaming.modal_mass_kg;
  k_(ib, ib) = p.beaming.stiffness_n_per_m();
  c_(ib, ib) = p.beaming.damping_n_s_per_m();
  for (int a = 0; a < 3; ++a) {
    const TractorAxle& ax = p.axles[static_cast<std::size_t>(a)];
    const int iz = 3 + 2 * a, ir = iz + 1;  // axle heave, roll
    m_(iz, iz) = ax.mass_kg;
    m_(ir, ir) = ax.jx_kg_m2;
    for (int side = 0; side < 2; ++side) {
      const double sgn = side == 0 ? 1.0 : -1.0;  // left +y
      // Primary suspension: deflection = frame point (x_a, y_s) - axle point (y_s); the frame
      // point bends with the frame.
      const double ys = sgn * ax.spring_half_spacing_m;
      Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
      e[0] = 1.0;
      e[1] = ys;
      e[2] = -ax.x_m;
      e[ib] = p.beaming.shape(ax.x_m);
      e[iz] = -1.0;
      e[ir] = -ys;
      k_ += ax.k_spring_n_per_m * e * e.transpose();
      c_ += ax.c_damper_n_s_per_m * e * e.transpose();
      // Tire: road height u under the wheel at y_t minus the axle point there.
      const double yt = sgn * ax.tire_half_track_m;
      Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
      b[iz] = 1.0;
      b[ir] = yt;
      k_ += ax.k_tire_n_per_m * b * b.transpose();
      c_ += ax.c_tire_n_s_per_m * b * b.transpose();
      const int w = 2 * a + side;
      ku_.col(w) = ax.k_tire_n_per_m * b;
      cu_.col(w) = ax.c_tire_n_s_per_m * b;
    }
  }
  // Inertial side force -m a_y at h over the roll axis: roll moment +m h a_y (leans right in
  // a left turn); braking: pitch moment +m h a_b (nose down). Same signs as the cab model.
  fw_(1, 0) = p.sprung_mass_kg * p.h_cg_m;
  fw_(2, 1) = p.sprung_mass_kg * p.h_cg_m;
  m_inv_ = m_.inverse();  // diagonal
}

Eigen::MatrixXd TractorModel::a() const {
  const int n = kDof;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(kStates, kStates);
  a.block(0, n, n, n).setIdentity();
  a.block(n, 0, n, n) = -m_inv_ * k_;
  a.block(n, n, n, n) = -m_inv_ * c_;
  return a;
}

Eigen::RowVectorXd TractorModel::point_row(double x_m, double y_m) const {
  Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(kDof);
  r[0] = 1.0;
  r[1] = y_m;
  r[2] = -x_m;
  r[kBeaming] = p_.beaming.shape(x_m);
  return r;
}

FrameMotion::FrameMotion(const TractorParams& p, double duration_s, double h_s,
                         const std::function<TractorInput(double)>& input)
    : h_(h_s) {
  const TractorModel model(p);
  constexpr int n = TractorModel::kStates, dof = TractorModel::kDof;
  constexpr int mu = TractorModel::kWheels + 2;  // inputs U = [u (6); a_y; a_b]
  // Exact discretisation for inputs linear over each step (first-order hold): augment the
  // state with U and its constant slope S, z = [x; U; S], zdot = [A x + B0 U + B1 S; S; 0].
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + 2 * mu, n + 2 * mu);
  aug.topLeftCorner(n, n) = model.a();
  const Eigen::MatrixXd minv = model.mass().inverse();
  aug.block(dof, n, dof, TractorModel::kWheels) = minv * model.input_stiffness();
  aug.block(dof, n + TractorModel::kWheels, dof, 2) = minv * model.accel_forcing();
  aug.block(dof, n + mu, dof, TractorModel::kWheels) = minv * model.input_damping();
  aug.block(n, n + mu, mu, mu).setIdentity();
  const Eigen::MatrixXd e = (aug * h_).exp();
  // Fixed-size copies for the loop (no allocation per step): x_{j+1} = Exx x_j + Exu U_j + Exs S_j.
  using MatX = Eigen::Matrix<double, n, n>;
  using MatU = Eigen::Matrix<double, n, mu>;
  using MatQ = Eigen::Matrix<double, dof, dof>;
  const MatX exx = e.topLeftCorner(n, n);
  const MatU exu = e.block(0, n, n, mu);
  const MatU exs = e.block(0, n + mu, n, mu);
  // qdd = M^-1 (-K q - C qd + Ku u + Cu udot + Fw w), for the mount accelerations. A frame
  // point moves with the frame DOFs alone (point_row), so only their rows of qdd are needed;
  // the tires act on the axles alone, so Ku and Cu have nothing in those rows.
  const MatQ mk = minv * model.stiffness(), mc = minv * model.damping();
  const Eigen::Matrix<double, dof, 2> mfw = minv * model.accel_forcing();
  constexpr std::array<int, 4> frame_dofs = {0, 1, 2, TractorModel::kBeaming};
  Eigen::Matrix<double, 4, dof> mk_f, mc_f;
  Eigen::Matrix<double, 4, 2> mfw_f;
  for (int i = 0; i < 4; ++i) {
    const int r = frame_dofs[static_cast<std::size_t>(i)];
    mk_f.row(i) = mk.row(r);
    mc_f.row(i) = mc.row(r);
    mfw_f.row(i) = mfw.row(r);
  }

  const long count = static_cast<long>(std::floor(duration_s / h_ + 1e-9)) + 2;
  q_.resize(4, count);
  v_.resize(4, count);
  a_.resize(4, count);
  z_.resize(4, count);
  const double mx[4] = {p.cab_rear_x_m, p.cab_rear_x_m, p.cab_front_x_m, p.cab_front_x_m};
  const double my[4] = {p.cab_rear_half_width_m, -p.cab_rear_half_width_m,
                        p.cab_front_half_width_m, -p.cab_front_half_width_m};
  // The mounts' rows over the frame DOFs (point_row's other entries are 0).
  Eigen::Matrix4d rows;
  for (int m = 0; m < 4; ++m) {
    const Eigen::RowVectorXd r = model.point_row(mx[m], my[m]);
    for (int i = 0; i < 4; ++i) rows(m, i) = r[frame_dofs[static_cast<std::size_t>(i)]];
  }

  auto pack = [](const TractorInput& in) {
    Eigen::Matrix<double, mu, 1> u;
    u << in.z_m, in.lateral_mps2, in.braking_mps2;
    return u;
  };
  Eigen::Matrix<double, n, 1> x = Eigen::Matrix<double, n, 1>::Zero();  // static equilibrium
  TractorInput in = input(0.0);
  Eigen::Matrix<double, mu, 1> u = pack(in);
  for (long j = 0; j < count; ++j) {
    Eigen::Vector4d qf, vf;  // frame DOFs: position, velocity
    for (int i = 0; i < 4; ++i) {
      const int r = frame_dofs[static_cast<std::size_t>(i)];
      qf[i] = x[r];
      vf[i] = x[dof + r];
    }
    // -mk q - mc qd + mfw w, term by term in that order; the first as 0 - mk q (the kernel
    // added -1 times its sum to a zeroed result: +0 at rest, not -0).
    Eigen::Vector4d af = (0.0 - mat_vec(mk_f, x.data()).array()).matrix() - mat_vec(mc_f, x.data() + dof);
    af += mfw_f.col(0) * in.lateral_mps2 + mfw_f.col(1) * in.braking_mps2;
    q_.col(j) = qf;
    v_.col(j) = mounts(rows, vf);
    a_.col(j) = mounts(rows, af);
    z_.col(j) = mounts(rows, qf);
    if (j + 1 == count) break;
    const TractorInput next = input(static_cast<double>(j + 1) * h_);
    const Eigen::Matrix<double, mu, 1> un = pack(next);
    const Eigen::Matrix<double, mu, 1> slope = (un - u) / h_;
    x = mat_vec(exx, x.data()) + mat_vec(exu, u.data()) + mat_vec(exs, slope.data());
    in = next;
    u = un;
  }
  if (!q_.allFinite() || !v_.allFinite()) throw RunError("FrameMotion: non-finite tractor state");
  t_max_s_ = end_s() * (1.0 + 1e-12);
}

namespace {
// Cubic Hermite on grid interval j of (f, df) at fraction u.
Eigen::Vector4d hermite(const Eigen::Matrix<double, 4, Eigen::Dynamic>& f,
                        const Eigen::Matrix<double, 4, Eigen::Dynamic>& df, long j, double u,
                        double h) {
  const double h00 = (1 + 2 * u) * (1 - u) * (1 - u), h10 = u * (1 - u) * (1 - u);
  const double h01 = u * u * (3 - 2 * u), h11 = u * u * (u - 1);
  return h00 * f.col(j) + h10 * h * df.col(j) + h01 * f.col(j + 1) + h11 * h * df.col(j + 1);
}
}  // namespace

double FrameMotion::end_s() const { return q_.cols() < 2 ? 0.0 : static_cast<double>(size() - 1) * h_; }

long FrameMotion::interval(double t, double& u) const {
  // Past the last grid point the Hermite would extrapolate (a cubic running away): the
  // table ends there, and so does every input built on it.
  if (!(t <= t_max_s_)) {
    std::ostringstream os;
    os << "FrameMotion: t = " << t << " s is past the end of the tractor's frame motion, "
       << end_s() << " s (precomputed for the scenario's duration_s)";
    throw RunError(os.str());
  }
  const double xt = std::max(0.0, t / h_);  // before the start: the state at t = 0
  const long j = std::min(static_cast<long>(xt), size() - 2);  // xt >= 0: the floor
  u = std::min(1.0, xt - static_cast<double>(j));
  return j;
}

FrameMotion::Vec4 FrameMotion::velocity_mps(double t) const {
  if (q_.cols() < 2) return Vec4::Zero();
  double u = 0.0;
  const long j = interval(t, u);
  return hermite(v_, a_, j, u, h_);
}

FrameMotion::Vec4 FrameMotion::displacement_m(double t) const {
  if (q_.cols() < 2) return Vec4::Zero();
  double u = 0.0;
  const long j = interval(t, u);
  return hermite(z_, v_, j, u, h_);
}

}  // namespace cabsusp::plant
