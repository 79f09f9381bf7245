// SPDX-License-Identifier: Apache-2.0
// tractor.hpp — the tractor that carries the cab: frame motion at the cab mounts from the road.
//
// Linear 10-DOF model (plant/MODEL.md "Tractor"): the frame a rigid body (heave z, roll phi,
// pitch theta, about its sprung-mass CG; x forward, y left, z up; pitch + = nose down) plus
// its first vertical bending ("beaming") mode q_b, on three solid axles (steer, drive 1,
// drive 2; heave and roll each) through the primary suspension (spring + damper per side),
// the axles on the tires (spring + damper per wheel side). Deflections from static
// equilibrium (gravity cancels). Inputs: the road height under the six wheels, their rates,
// and the lateral and braking accelerations (roll and pitch moments on the sprung mass).
// One-way coupling: the cab does not load the frame dynamically.
//
// FrameMotion integrates it exactly (matrix exponential, first-order hold on the inputs) on
// the 1 ms grid of a run (up to its duration, not the scenario's), once, and interpolates
// the cab-mount frame velocities with a cubic Hermite (C1) for the integrator.
#ifndef CABSUSP_PLANT_TRACTOR_HPP
#define CABSUSP_PLANT_TRACTOR_HPP

#include <Eigen/Dense>
#include <array>
#include <functional>
#include <string>

namespace cabsusp::plant {

struct TractorAxle {
  double x_m = 0.0;                 // from the frame CG, + forward
  double mass_kg = 0.0;             // unsprung mass (axle, wheels, brakes)
  double jx_kg_m2 = 0.0;            // its roll inertia
  double tire_half_track_m = 0.0;   // wheel (tire contact) lateral offset, +-
  double spring_half_spacing_m = 0.0;  // primary spring/damper lateral offset, +-
  double k_tire_n_per_m = 0.0;      // per side (duals: both tires of the side)
  double c_tire_n_s_per_m = 0.0;    // per side
  double k_spring_n_per_m = 0.0;    // primary suspension, per side
  double c_damper_n_s_per_m = 0.0;  // primary suspension, per side
};

// The frame's first free-free vertical bending mode, one modal coordinate q_b: the shape of a
// uniform free-free Euler-Bernoulli beam between the frame's ends, the same on both rails.
struct FrameBeaming {
  double frequency_hz = 0.0;   // f_b, uncoupled (frame on no suspension)
  double damping_ratio = 0.0;  // zeta_b, modal
  double modal_mass_kg = 0.0;  // m_b: generalised mass for the shape below
  double front_end_x_m = 0.0;  // frame ends, x from the frame CG, + forward
  double rear_end_x_m = 0.0;
  // Mode shape at x (between the ends): phi = cosh(bl xi) + cos(bl xi) - sigma (sinh(bl xi) +
  // sin(bl xi)), xi = (front_end_x_m - x) / L, bl = 4.7300..., so phi = 2 at both ends, the
  // mean of phi^2 over the length is 1 and the nodes are at xi = 0.2242 and 0.7758.
  double shape(double x_m) const;
  double stiffness_n_per_m() const;  // k_b = m_b (2 pi f_b)^2
  double damping_n_s_per_m() const;  // c_b = 2 zeta_b m_b (2 pi f_b)
};

struct TractorParams {
  std::string name;
  std::string source;
  double sprung_mass_kg = 0.0;  // frame, engine, cab, ballast: everything above the springs
  double jx_kg_m2 = 0.0;        // roll inertia of the sprung mass about its CG
  double jy_kg_m2 = 0.0;        // pitch inertia
  double h_cg_m = 0.0;          // sprung CG over the roll/pitch axis (lateral/braking moments)
  std::array<TractorAxle, 3> axles;  // steer, drive 1, drive 2 (x decreasing)
  // Cab mount points on the frame (x from the frame CG, +- half width).
  double cab_front_x_m = 0.0;
  double cab_front_half_width_m = 0.0;
  double cab_rear_x_m = 0.0;
  double cab_rear_half_width_m = 0.0;
  FrameBeaming beaming;
  // Distance from the steer axle back to axle a (0 for the steer axle).
  double axle_offset_m(int a) const { return axles[0].x_m - axles[static_cast<std::size_t>(a)].x_m; }
};

// Load and validate a tractor parameter file. Throws InputError("FILE:KEY: what").
TractorParams load_tractor_params(const std::string& path);

// Road input to the tractor at one instant. Wheel order: steer L, steer R, drive 1 L,
// drive 1 R, drive 2 L, drive 2 R.
struct TractorInput {
  Eigen::Matrix<double, 6, 1> z_m = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> zdot_mps = Eigen::Matrix<double, 6, 1>::Zero();
  double lateral_mps2 = 0.0;  // + toward the left
  double braking_mps2 = 0.0;  // + = braking
};

// The linear model: q = [z, phi, theta, z_s, phi_s, z_d1, phi_d1, z_d2, phi_d2, q_b],
// M qdd + C qd + K q = Ku u + Cu udot + Fw [a_y, a_b].
class TractorModel {
 public:
  static constexpr int kDof = 10;
  static constexpr int kBeaming = 9;  // index of q_b
  static constexpr int kStates = 2 * kDof;  // x = [q; qdot]
  static constexpr int kWheels = 6;
  explicit TractorModel(const TractorParams& p);

  const TractorParams& params() const { return p_; }
  const Eigen::MatrixXd& mass() const { return m_; }
  const Eigen::MatrixXd& stiffness() const { return k_; }
  const Eigen::MatrixXd& damping() const { return c_; }
  const Eigen::MatrixXd& input_stiffness() const { return ku_; }  // kDof x kWheels
  const Eigen::MatrixXd& input_damping() const { return cu_; }    // kDof x kWheels
  const Eigen::MatrixXd& accel_forcing() const { return fw_; }    // kDof x 2
  // First-order form xdot = A x + B0 [u; w] + B1 udot.
  Eigen::MatrixXd a() const;
  // Vertical velocity/acceleration of frame point (x, y): row over qdot (or qdd); the point
  // moves by z + y phi - x theta + shape(x) q_b.
  Eigen::RowVectorXd point_row(double x_m, double y_m) const;

 private:
  TractorParams p_;
  Eigen::MatrixXd m_, k_, c_, ku_, cu_, fw_, m_inv_;
};

// Frame motion of one scenario on a uniform grid, integrated exactly for inputs that vary
// linearly between grid points (first-order hold).
class FrameMotion {
 public:
  // Mount order: rear L, rear R, front L, front R.
  using Vec4 = Eigen::Vector4d;
  FrameMotion() = default;
  FrameMotion(const TractorParams& p, double duration_s, double h_s,
              const std::function<TractorInput(double)>& input);

  // Frame vertical velocity at the cab mounts, and displacement from the start, for t in
  // [0, end_s()] (before 0: the values at 0). Past end_s() the table has nothing: RunError
  // naming t and the end, never an extrapolation.
  Vec4 velocity_mps(double t) const;
  Vec4 displacement_m(double t) const;
  double end_s() const;                   // time of the last grid point (0 if empty)
  long size() const { return static_cast<long>(q_.cols()); }
  double step_s() const { return h_; }
  // Frame [z, phi, theta, q_b] at grid point j (t = j h): m, rad, rad, m (modal).
  Eigen::Vector4d frame(long j) const { return q_.col(j); }
  bool empty() const { return q_.cols() == 0; }

 private:
  long interval(double t, double& u) const;  // grid interval of t and the fraction in it
  double h_ = 1e-3;
  double t_max_s_ = 0.0;  // the last time interval() serves: end_s() and its rounding
  Eigen::Matrix<double, 4, Eigen::Dynamic> q_;        // frame z, phi, theta, q_b
  Eigen::Matrix<double, 4, Eigen::Dynamic> v_, a_, z_;  // mounts: velocity, accel, displacement
};

}  // namespace cabsusp::plant

#endif
