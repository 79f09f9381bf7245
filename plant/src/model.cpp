// SPDX-License-Identifier: Apache-2.0
// model.cpp — equations of plant/MODEL.md. Keep the two in step.
#include "cabsusp/plant/model.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "cabsusp/plant/errors.hpp"

namespace cabsusp::plant {

double mr_yield_force_n(const MrDamperParams& mr, double i) {
  return mr.fy0_n + mr.fy1_n * std::tanh(mr.fy_gain_per_a * i);
}

double mr_force_n(const MrDamperParams& mr, double v, double i, double fy) {
  const double c = mr.c0_n_s_per_m + mr.c1_n_s_per_m_per_a * i;
  return fy * std::tanh(v / mr.v0_m_per_s) + c * v;
}

double mr_force_n(const MrDamperParams& mr, double v, double i) {
  return mr_force_n(mr, v, i, mr_yield_force_n(mr, i));
}

double mr_dforce_dv(const MrDamperParams& mr, double v, double i) {
  const double fy = mr.fy0_n + mr.fy1_n * std::tanh(mr.fy_gain_per_a * i);
  const double th = std::tanh(v / mr.v0_m_per_s);
  return fy * (1.0 - th * th) / mr.v0_m_per_s + mr.c0_n_s_per_m + mr.c1_n_s_per_m_per_a * i;
}

double mr_dforce_di(const MrDamperParams& mr, double v, double i) {
  const double ti = std::tanh(mr.fy_gain_per_a * i);
  return mr.fy1_n * mr.fy_gain_per_a * (1.0 - ti * ti) * std::tanh(v / mr.v0_m_per_s) +
         mr.c1_n_s_per_m_per_a * v;
}

double bump_stop_force_n(const BumpStopParams& b, double d) {
  const double e = std::fabs(d) - b.gap_m;
  if (e <= 0.0) return 0.0;
  const double f = b.k_linear_n_per_m * e + b.k_cubic_n_per_m3 * e * e * e;
  return d > 0.0 ? -f : f;
}

double bump_stop_dforce_dd(const BumpStopParams& b, double d) {
  const double e = std::fabs(d) - b.gap_m;
  if (e <= 0.0) return 0.0;
  return -(b.k_linear_n_per_m + 3.0 * b.k_cubic_n_per_m3 * e * e);
}

Model::Model(const Params& p, DamperKind damper, bool leveling, const SleeperLoad& sleeper)
    : p_(p), damper_(damper), leveling_(leveling), sleeper_(sleeper) {
  // Corner lever vectors: corner vertical velocity = a^T [zdot, theta_x dot, theta_y dot]
  // with z_corner = z + y theta_x - x theta_y (x forward, y left, z up; small angles).
  const double xf = p.l_front_m, xr = -p.l_rear_m;
  a_[FL] = {1.0, +p.w_front_m, -xf};
  a_[FR] = {1.0, -p.w_front_m, -xf};
  a_[RL] = {1.0, +p.w_rear_m, -xr};
  a_[RR] = {1.0, -p.w_rear_m, -xr};

  // Mass matrix about the nominal CG; the sleeper load is a point mass at (xs, ys, zs).
  const double ms = sleeper.mass_kg;
  a_sleeper_ = {1.0, sleeper.y_m, -sleeper.x_m};
  m_.setZero();
  m_.diagonal() << p.mass_kg, p.jx_kg_m2, p.jy_kg_m2;
  m_ += ms * a_sleeper_ * a_sleeper_.transpose();
  m_(1, 1) += ms * sleeper.z_m * sleeper.z_m;
  m_(2, 2) += ms * sleeper.z_m * sleeper.z_m;
  if (!(p.mass_kg + ms > 0.0) || m_.llt().info() != Eigen::Success) {
    throw InputError("sleeper load: " + std::to_string(ms) +
                     " kg leaves the cab without positive mass or inertia");
  }
  m_inv_ = m_.inverse();
  m_total_ = p.mass_kg + ms;
  m_h_ = p.mass_kg * p.h_cg_m + ms * (p.h_cg_m + sleeper.z_m);

  // Nominal preloads: the params mass on the four mounts (statically determinate by symmetry:
  // equal left/right, pitch moment balance front/rear).
  const double wheelbase = p.l_front_m + p.l_rear_m;
  const double w = p.mass_kg * p.g_mps2;
  f_pre_[FL] = f_pre_[FR] = 0.5 * w * p.l_rear_m / wheelbase;
  f_pre_[RL] = f_pre_[RR] = 0.5 * w * p.l_front_m / wheelbase;

  // Leveling gain: the quasi-static loop dP/dt = -g_lev d_c closes with time constant tau.
  // A trim dP on both rear springs gives d_c = 2 b^T K^-1 b dP, b = (a_RL + a_RR)/2.
  k_.setZero();
  for (int c = 0; c < 4; ++c) k_ += p.k_n_per_m[static_cast<std::size_t>(c)] * a_[c] * a_[c].transpose();
  k_(1, 1) += p.anti_roll_n_m_per_rad;  // the bar: torque -k_bar theta_x with the frame still
  const Eigen::Vector3d b = 0.5 * (a_[RL] + a_[RR]);
  g_lev_ = 1.0 / (2.0 * b.dot(k_.ldlt().solve(b)) * p.leveling_tau_s);
}

double Model::anti_roll_force_fl_n(double q_fl, double q_fr) const {
  // Torque -k phi on the relative roll angle, as a vertical couple at the two front mounts.
  const double two_wf = 2.0 * p_.w_front_m;
  return -p_.anti_roll_n_m_per_rad * (q_fl - q_fr) / (two_wf * two_wf);
}

Eigen::Vector2d Model::beam(const Eigen::Vector2d& v) const {
  // Rigid massless beam through the two frame inputs at y = +-w_in: heave + roll, evaluated
  // at the spring seats y = +-w_rear.
  const double heave = 0.5 * (v[0] + v[1]);
  const double roll = 0.5 * (v[0] - v[1]) * (p_.w_rear_m / p_.w_frame_input_m);
  return {heave + roll, heave - roll};
}

double Model::mr_damper_force(int side, double vrel, double i) const {
  // The current stays put between commands (with a constant one, in every evaluation): its
  // tanh is computed once per current value and side.
  YieldMemo& m = yield_memo_[static_cast<std::size_t>(side)];
  if (!(i == m.current_a && std::signbit(i) == std::signbit(m.current_a))) {
    m.current_a = i;
    m.force_n = mr_yield_force_n(p_.mr, i);
  }
  return mr_force_n(p_.mr, vrel, i, m.force_n);
}

double Model::damper_dfdv(int c, double vrel, double i) const {
  if (c >= RL && damper_ == DamperKind::mr) return mr_dforce_dv(p_.mr, vrel, i);
  return p_.c_n_s_per_m[static_cast<std::size_t>(c)];
}

void Model::rhs(const Eigen::Ref<const Eigen::VectorXd>& x, const ModelInputs& u,
                Eigen::Ref<Eigen::VectorXd> xdot) const {
  rhs_forces(x, u, xdot, nullptr);
}

void Model::rhs_forces(const Eigen::Ref<const Eigen::VectorXd>& x, const ModelInputs& u,
                       Eigen::Ref<Eigen::VectorXd> xdot, Eigen::Vector2d* rear_damper_n) const {
  const Eigen::Vector3d rdot = m_inv_ * x.segment<3>(P_Z);
  const Eigen::Vector2d base = beam(u.frame_velocity_mps);
  // Front bushing seats: the frame under them (0 in the lab: on ground).
  const double base_v[4] = {u.front_frame_velocity_mps[0], u.front_frame_velocity_mps[1], base[0],
                            base[1]};
  const double f_bar = anti_roll_force_fl_n(x[Q_FL], x[Q_FR]);
  Eigen::Vector3d pdot = Eigen::Vector3d::Zero();
  // One corner, its kind known at compile time (the loop over the four with its tests cost a
  // third of the model's evaluation); FL, FR, RL, RR in that order.
  auto corner = [&](auto corner_index) {
    constexpr int c = decltype(corner_index)::value;
    constexpr auto ci = static_cast<std::size_t>(c);
    const double q = x[Q_FL + c];
    const double vrel = a_[ci].dot(rdot) - base_v[c];
    double f = 0.0;
    if constexpr (c >= RL) {
      const double f_damper = damper_ == DamperKind::mr ? mr_damper_force(c - RL, vrel, x[I_L + (c - RL)])
                                                        : p_.c_n_s_per_m[ci] * vrel;
      if (rear_damper_n) (*rear_damper_n)[c - RL] = f_damper;
      f = f_pre_[ci] - p_.k_n_per_m[ci] * q - f_damper;
      f += x[DP] + bump_stop_force_n(p_.bump, q);
    } else {
      f = f_pre_[ci] - p_.k_n_per_m[ci] * q - p_.c_n_s_per_m[ci] * vrel;
      f += c == FL ? f_bar : -f_bar;
    }
    pdot += a_[ci] * f;
    xdot[Q_FL + c] = vrel;
  };
  corner(std::integral_constant<int, FL>{});
  corner(std::integral_constant<int, FR>{});
  corner(std::integral_constant<int, RL>{});
  corner(std::integral_constant<int, RR>{});
  pdot[0] -= p_.mass_kg * p_.g_mps2;
  pdot -= sleeper_.mass_kg * p_.g_mps2 * a_sleeper_;
  pdot[1] += m_h_ * u.lateral_mps2;  // inertial side force at the CG height -> roll moment
  pdot[2] += m_h_ * u.braking_mps2;  // braking inertial force -> nose-down pitch moment
  xdot.segment<3>(P_Z) = pdot;
  xdot[DP] = leveling_ ? -g_lev_ * 0.5 * (x[Q_RL] + x[Q_RR]) : 0.0;
  for (int s = 0; s < 2; ++s) {
    const double cmd = std::clamp(u.current_cmd_a[s], 0.0, p_.mr.i_max_a);
    xdot[I_L + s] = (cmd - x[I_L + s]) / p_.mr.tau_current_s;
  }
}

Eigen::Vector2d Model::coil_current(const Eigen::Vector2d& i0_a, const Eigen::Vector2d& cmd_a,
                                    double dt_s) const {
  const Eigen::Vector2d c = cmd_a.cwiseMax(0.0).cwiseMin(p_.mr.i_max_a);
  // Settled (i0 = c): (i0 - c) exp(-dt/tau) is +-0 for dt >= 0 (tau > 0; -0 only for i0 = -0,
  // c = +0), so the sum is c + 0 without the exp (a constant command: every evaluation).
  if (i0_a == c && dt_s >= 0.0) return c + Eigen::Vector2d::Zero();
  return c + (i0_a - c) * std::exp(-dt_s / p_.mr.tau_current_s);
}

void Model::jacobian(const Eigen::Ref<const Eigen::VectorXd>& x, const ModelInputs& u,
                     Eigen::Ref<Eigen::MatrixXd> jac) const {
  jac.setZero();
  const Eigen::Vector3d rdot = m_inv_ * x.segment<3>(P_Z);
  const Eigen::Vector2d base = beam(u.frame_velocity_mps);
  const double base_v[4] = {u.front_frame_velocity_mps[0], u.front_frame_velocity_mps[1], base[0],
                            base[1]};
  for (int c = 0; c < 4; ++c) {
    const auto ci = static_cast<std::size_t>(c);
    const double q = x[Q_FL + c];
    const double vrel = a_[ci].dot(rdot) - base_v[c];
    const double i = c >= RL ? x[I_L + (c - RL)] : 0.0;
    const Eigen::RowVector3d dv_dp = a_[ci].transpose() * m_inv_;  // d vrel / d p
    // pdot = sum a_c F_c;  F_c = f_pre - k q - F_damp(vrel, i) [+ dP + F_bs(q)]
    jac.block<3, 3>(P_Z, P_Z) -= damper_dfdv(c, vrel, i) * a_[ci] * dv_dp;
    double df_dq = -p_.k_n_per_m[ci];
    if (c >= RL) {
      df_dq += bump_stop_dforce_dd(p_.bump, q);
      jac.block<3, 1>(P_Z, DP) += a_[ci];
      if (damper_ == DamperKind::mr) {
        jac.block<3, 1>(P_Z, I_L + (c - RL)) -= mr_dforce_di(p_.mr, vrel, i) * a_[ci];
      }
    }
    jac.block<3, 1>(P_Z, Q_FL + c) += df_dq * a_[ci];
    jac.block<1, 3>(Q_FL + c, P_Z) = dv_dp;
  }
  // Anti-roll bar: pdot += (a_FL - a_FR) f_bar, f_bar = -k (q_FL - q_FR) / (2 w_f)^2.
  const double dfbar_dq = anti_roll_force_fl_n(1.0, 0.0);
  const Eigen::Vector3d a_diff = a_[FL] - a_[FR];
  jac.block<3, 1>(P_Z, Q_FL) += dfbar_dq * a_diff;
  jac.block<3, 1>(P_Z, Q_FR) -= dfbar_dq * a_diff;
  if (leveling_) {
    jac(DP, Q_RL) = -0.5 * g_lev_;
    jac(DP, Q_RR) = -0.5 * g_lev_;
  }
  jac(I_L, I_L) = -1.0 / p_.mr.tau_current_s;
  jac(I_R, I_R) = -1.0 / p_.mr.tau_current_s;
}

ModelOutputs Model::outputs(const Eigen::Ref<const Eigen::VectorXd>& x, const ModelInputs& u) const {
  Vec xdot;
  Eigen::Vector2d rear_damper_n;  // the rear dampers' forces as rhs computed them (MR: tanh)
  rhs_forces(x, u, xdot, &rear_damper_n);
  ModelOutputs o;
  o.rdot = m_inv_ * x.segment<3>(P_Z);
  const Eigen::Vector3d rddot = m_inv_ * xdot.segment<3>(P_Z);
  o.base_velocity_mps = beam(u.frame_velocity_mps);
  const double xb = p_.b_post_x_m, yb = p_.b_post_y_m, zb = p_.b_post_z_m;
  o.bpost_acc_mps2 = {rddot[2] * zb, -rddot[1] * zb, rddot[0] + yb * rddot[1] - xb * rddot[2]};
  for (int s = 0; s < 2; ++s) {
    const int c = RL + s;
    const auto ci = static_cast<std::size_t>(c);
    o.d_m[s] = x[Q_FL + c];
    o.vrel_mps[s] = xdot[Q_FL + c];
    o.acc_mps2[s] = a_[ci].dot(rddot);
    o.current_a[s] = x[I_L + s];
    o.damper_force_n[s] = -rear_damper_n[s];
    o.bump_force_n[s] = bump_stop_force_n(p_.bump, x[Q_FL + c]);
  }
  return o;
}

void Model::roots(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> g) const {
  const double gap = p_.bump.gap_m;
  g[0] = x[Q_RL] - gap;
  g[1] = x[Q_RL] + gap;
  g[2] = x[Q_RR] - gap;
  g[3] = x[Q_RR] + gap;
}

Model::Vec Model::equilibrium(const Eigen::Vector2d& current_a) const {
  // Unknowns y = [z, theta_x, theta_y, dP]; corner deflections q_c = a_c^T r (frame at rest).
  // Residual: sum a_c F_c(q_c) + gravity = 0, and (leveling) (q_RL + q_RR)/2 = 0 (else dP = 0).
  Eigen::Vector4d y = Eigen::Vector4d::Zero();
  for (int it = 0; it < 60; ++it) {
    const Eigen::Vector3d r = y.head<3>();
    Eigen::Vector4d res = Eigen::Vector4d::Zero();
    Eigen::Matrix4d jac = Eigen::Matrix4d::Zero();
    for (int c = 0; c < 4; ++c) {
      const auto ci = static_cast<std::size_t>(c);
      const double q = a_[ci].dot(r);
      double f = f_pre_[ci] - p_.k_n_per_m[ci] * q;
      double df = -p_.k_n_per_m[ci];
      if (c >= RL) {
        f += y[3] + bump_stop_force_n(p_.bump, q);
        df += bump_stop_dforce_dd(p_.bump, q);
        jac.block<3, 1>(0, 3) += a_[ci];
      }
      res.head<3>() += a_[ci] * f;
      jac.block<3, 3>(0, 0) += df * a_[ci] * a_[ci].transpose();
    }
    // Anti-roll bar (linear): its force couple at FL/FR, derivative through q_FL - q_FR.
    const Eigen::Vector3d a_diff = a_[FL] - a_[FR];
    res.head<3>() += a_diff * anti_roll_force_fl_n(a_[FL].dot(r), a_[FR].dot(r));
    jac.block<3, 3>(0, 0) += anti_roll_force_fl_n(1.0, 0.0) * a_diff * a_diff.transpose();
    res[0] -= p_.mass_kg * p_.g_mps2;
    res.head<3>() -= sleeper_.mass_kg * p_.g_mps2 * a_sleeper_;
    if (leveling_) {
      res[3] = 0.5 * (a_[RL] + a_[RR]).dot(r);
      jac.block<1, 3>(3, 0) = 0.5 * (a_[RL] + a_[RR]).transpose();
    } else {
      res[3] = y[3];
      jac(3, 3) = 1.0;
    }
    const Eigen::Vector4d step = jac.fullPivLu().solve(-res);
    y += step;
    if (step.head<3>().norm() <= 1e-14 * (1e-3 + y.head<3>().norm()) &&
        std::fabs(step[3]) <= 1e-12 * (1.0 + std::fabs(y[3]))) {
      Vec x = Vec::Zero();
      for (int c = 0; c < 4; ++c) x[Q_FL + c] = a_[static_cast<std::size_t>(c)].dot(y.head<3>());
      x[DP] = y[3];
      x[I_L] = std::clamp(current_a[0], 0.0, p_.mr.i_max_a);
      x[I_R] = std::clamp(current_a[1], 0.0, p_.mr.i_max_a);
      return x;
    }
  }
  throw RunError("static equilibrium: Newton iteration did not converge (load beyond the bump stops?)");
}

}  // namespace cabsusp::plant
