// SPDX-License-Identifier: Apache-2.0
// model.hpp — the cab and its suspension as a first-order ODE (bond graph states).
//
// See plant/MODEL.md for the equations; the names here follow it. State vector (10):
//   x = [ p_z, p_x, p_y,            generalized momenta of heave, roll, pitch (M * rdot)
//         q_FL, q_FR, q_RL, q_RR,   spring deflections = corner relative displacements d, m
//         dP,                       load-leveling preload trim per rear air spring, N
//         i_L, i_R ]                actual MR damper currents (after the lag), A
// Positive d is extension (cab corner above its equilibrium relative to the frame/ground).
#ifndef CABSUSP_PLANT_MODEL_HPP
#define CABSUSP_PLANT_MODEL_HPP

#include <Eigen/Dense>
#include <array>
#include <limits>
#include <string>

#include "cabsusp/plant/params.hpp"
#include "cabsusp/plant/scenario.hpp"

namespace cabsusp::plant {

enum class DamperKind { stock, mr };

// Force the MR damper law gives (docs/design.md §7), positive for extension (v > 0): the force on
// the cab is minus this.  F = (fy0 + fy1 tanh(k I)) tanh(v/v0) + (c0 + c1 I) v.
double mr_force_n(const MrDamperParams& mr, double v_mps, double i_a);
// Its two parts: the yield force fy0 + fy1 tanh(k I), and F given it.
double mr_yield_force_n(const MrDamperParams& mr, double i_a);
double mr_force_n(const MrDamperParams& mr, double v_mps, double i_a, double yield_force_n);
// dF/dv and dF/dI of mr_force_n.
double mr_dforce_dv(const MrDamperParams& mr, double v_mps, double i_a);
double mr_dforce_di(const MrDamperParams& mr, double v_mps, double i_a);

// Progressive elastomer bump stop: force on the cab (opposes d) for relative displacement d.
double bump_stop_force_n(const BumpStopParams& b, double d_m);
double bump_stop_dforce_dd(const BumpStopParams& b, double d_m);

struct ModelInputs {
  Eigen::Vector2d frame_velocity_mps{0.0, 0.0};  // frame input points under the beam, L/R
  // Frame under the front bushings L/R (road scenarios; 0 = bushings on ground, as in the lab).
  Eigen::Vector2d front_frame_velocity_mps{0.0, 0.0};
  double lateral_mps2 = 0.0;   // + toward the left
  double braking_mps2 = 0.0;   // + = braking
  Eigen::Vector2d current_cmd_a{0.0, 0.0};  // MR current commands L/R (clamped to [0, i_max])
};

// Physical outputs at the rear corners (above the dampers) and a few internals.
struct ModelOutputs {
  Eigen::Vector2d d_m;          // relative displacement, rear L/R
  Eigen::Vector2d vrel_mps;     // relative velocity, rear L/R
  Eigen::Vector2d acc_mps2;     // absolute vertical acceleration of the cab corner, rear L/R
  Eigen::Vector2d current_a;    // actual damper current L/R
  Eigen::Vector2d damper_force_n;     // force the rear dampers put on the cab
  Eigen::Vector2d bump_force_n;       // force the bump stops put on the cab
  Eigen::Vector3d rdot;         // [zdot, theta_x dot, theta_y dot]
  Eigen::Vector2d base_velocity_mps;  // velocity of the rear spring seats (cross beam)
  // Acceleration of the B-post point (params geometry.b_post_*), [x fore, y left, z up], of the
  // cab's rigid-body motion (heave, roll, pitch; small angles): x = thetay_dd z_b,
  // y = -thetax_dd z_b, z = z_dd + y_b thetax_dd - x_b thetay_dd. The vehicle's own lateral and
  // braking accelerations (inputs) are not included.
  Eigen::Vector3d bpost_acc_mps2;
};

class Model {
 public:
  static constexpr int kNumStates = 10;
  enum Index : int {
    P_Z = 0, P_X = 1, P_Y = 2, Q_FL = 3, Q_FR = 4, Q_RL = 5, Q_RR = 6, DP = 7, I_L = 8, I_R = 9
  };
  // The states before I_L: the ones a simulation integrates (the currents it has in closed
  // form, coil_current()).
  static constexpr int kNumIntegrated = I_L;
  static_assert(I_R == kNumStates - 1 && I_L == I_R - 1,
                "the currents must be the last two states (a simulation integrates the head)");
  using Vec = Eigen::Matrix<double, kNumStates, 1>;
  using Mat = Eigen::Matrix<double, kNumStates, kNumStates>;

  Model(const Params& p, DamperKind damper, bool leveling, const SleeperLoad& sleeper = {});

  // rhs() and outputs(), const, keep the MR yield force of the last current (a private memo):
  // one Model is not for two threads at once (a copy is).
  void rhs(const Eigen::Ref<const Eigen::VectorXd>& x, const ModelInputs& u,
           Eigen::Ref<Eigen::VectorXd> xdot) const;
  void jacobian(const Eigen::Ref<const Eigen::VectorXd>& x, const ModelInputs& u,
                Eigen::Ref<Eigen::MatrixXd> jac) const;
  ModelOutputs outputs(const Eigen::Ref<const Eigen::VectorXd>& x, const ModelInputs& u) const;

  // Static equilibrium with the frame still, no lateral/braking acceleration, the currents
  // settled at current_a, and (if leveling is on) the leveling settled: rear centre d = 0.
  Vec equilibrium(const Eigen::Vector2d& current_a = {0.0, 0.0}) const;

  // The currents' equation solved exactly: i(t0 + dt) for i(t0) = i0 and the command cmd
  // held since t0 (clamped to [0, i_max] as in rhs()):
  // cmd + (i0 - cmd) exp(-dt / tau).
  Eigen::Vector2d coil_current(const Eigen::Vector2d& i0_a, const Eigen::Vector2d& cmd_a,
                               double dt_s) const;

  // Bump-stop root functions: [d_L - gap, d_L + gap, d_R - gap, d_R + gap].
  static constexpr int kNumRoots = 4;
  void roots(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> g) const;

  // Rear spring seat velocities from the frame input velocities (massless rigid cross beam).
  Eigen::Vector2d beam(const Eigen::Vector2d& frame_velocity) const;

  const Params& params() const { return p_; }
  DamperKind damper() const { return damper_; }
  bool leveling() const { return leveling_; }
  const Eigen::Matrix3d& mass_matrix() const { return m_; }
  const Eigen::Vector3d& lever(int corner) const { return a_[static_cast<std::size_t>(corner)]; }
  double preload_n(int corner) const { return f_pre_[static_cast<std::size_t>(corner)]; }
  double leveling_gain_n_per_m_s() const { return g_lev_; }
  // Linear stiffness about the CG in r = [z, theta_x, theta_y], frame still, bump stops off:
  // K = sum_c k_c a_c a_c^T + k_bar e_x e_x^T (the anti-roll bar acts on roll alone).
  const Eigen::Matrix3d& stiffness_matrix() const { return k_; }
  // Vertical force the anti-roll bar puts on the cab at FL (FR gets minus this), N:
  // -k_bar phi_rel / (2 w_f), phi_rel = (q_FL - q_FR) / (2 w_f).
  double anti_roll_force_fl_n(double q_fl_m, double q_fr_m) const;

 private:
  // rhs(), and the rear dampers' forces on the way (F, not yet the force on the cab) if
  // rear_damper_n is not null: outputs() needs them, and the MR law costs a tanh each.
  void rhs_forces(const Eigen::Ref<const Eigen::VectorXd>& x, const ModelInputs& u,
                  Eigen::Ref<Eigen::VectorXd> xdot, Eigen::Vector2d* rear_damper_n) const;
  double mr_damper_force(int side, double vrel, double i) const;  // rear side 0 L, 1 R
  double damper_dfdv(int corner, double vrel, double i) const;

  Params p_;
  DamperKind damper_;
  bool leveling_;
  SleeperLoad sleeper_;
  Eigen::Matrix3d m_, m_inv_;
  std::array<Eigen::Vector3d, 4> a_;  // corner lever vectors [1, y, -x]
  Eigen::Vector3d a_sleeper_;
  Eigen::Matrix3d k_;                 // stiffness_matrix()
  std::array<double, 4> f_pre_{};     // nominal preloads (carry the params mass)
  double m_total_;
  double m_h_;                        // sum of mass x CG height (lateral/braking moments)
  double g_lev_ = 0.0;
  // Per rear side, the last current's MR yield force (mr_damper_force). Written by the const
  // rhs() and outputs(): one Model must not be evaluated by two threads at once.
  struct YieldMemo {
    double current_a = std::numeric_limits<double>::quiet_NaN();
    double force_n = 0.0;
  };
  mutable std::array<YieldMemo, 2> yield_memo_{};
};

}  // namespace cabsusp::plant

#endif
