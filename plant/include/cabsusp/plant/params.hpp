// SPDX-License-Identifier: Apache-2.0
// params.hpp — the cab and suspension parameters, loaded from a TOML file.
//
// Files live in plant/params/ (table-3.2 default, nominal, lab-3.5hz). Every key carries its
// unit; load_params() validates every value (type, sign, range), rejects unknown keys and
// names the file and the key in the error: "FILE:section.key: what".
#ifndef CABSUSP_PLANT_PARAMS_HPP
#define CABSUSP_PLANT_PARAMS_HPP

#include <array>
#include <string>

namespace cabsusp::plant {

// Mount corners, used as array indices everywhere in the plant.
enum Corner : int { FL = 0, FR = 1, RL = 2, RR = 3 };
// Rear sides (dampers, sensors): 0 = left, 1 = right.
enum Side : int { LEFT = 0, RIGHT = 1 };

struct MrDamperParams {
  // F = F_y(I) tanh(v/v0) + c(I) v, F_y = fy0 + fy1 tanh(fy_gain I), c = c0 + c1 I
  double fy0_n = 30.0;
  double fy1_n = 1650.0;
  double fy_gain_per_a = 0.72;
  double c0_n_s_per_m = 350.0;
  double c1_n_s_per_m_per_a = 550.0;
  double v0_m_per_s = 0.015;
  double tau_current_s = 0.008;  // first-order current lag
  double i_max_a = 2.0;          // current driver limit
};

struct BumpStopParams {
  double gap_m = 0.025;                 // engages at |d| >= gap
  double k_linear_n_per_m = 2.0e5;      // F = k1 e + k3 e^3, e = |d| - gap
  double k_cubic_n_per_m3 = 2.0e9;
};

struct Params {
  std::string name;
  std::string source;  // file it came from ("" if built in code)

  double mass_kg = 0.0;
  double jx_kg_m2 = 0.0;  // roll inertia about the CG
  double jy_kg_m2 = 0.0;  // pitch inertia about the CG

  // Geometry, from the CG (x forward, y left, z up).
  double l_front_m = 0.0;        // CG to the front mounts, along x
  double l_rear_m = 0.0;         // CG to the rear mounts, along x
  double w_front_m = 0.0;        // half-width of the front mounts
  double w_rear_m = 0.0;         // half-width of the rear air springs / dampers
  double h_cg_m = 0.0;           // CG height over the mounts (lateral and braking moments)
  double w_frame_input_m = 0.0;  // half-spacing of the frame inputs under the cross beam
  // B-post accelerometer point, from the CG (assumed; ModelOutputs::bpost_acc_mps2).
  double b_post_x_m = 0.0;
  double b_post_y_m = 0.0;
  double b_post_z_m = 0.0;

  // Springs and (stock) dampers per corner (FL, FR, RL, RR).
  std::array<double, 4> k_n_per_m{};
  std::array<double, 4> c_n_s_per_m{};
  // Front anti-roll (torsion) bar across FL/FR: torque -k phi_rel on the relative roll angle
  // at the front mounts, phi_rel = (q_FL - q_FR) / (2 w_front) (plant/MODEL.md).
  double anti_roll_n_m_per_rad = 0.0;

  MrDamperParams mr;
  BumpStopParams bump;
  double leveling_tau_s = 5.0;  // load-leveling valve, quasi-static time constant
  double g_mps2 = 9.80665;
};

// Load and validate a parameter file. Throws InputError("FILE:KEY: what").
Params load_params(const std::string& path);

// The directory holding params/ and scenarios/ (the source plant/ directory, set at build
// time; CABSUSP_PLANT_DATA_DIR in the environment overrides it).
std::string data_dir();

// NAME (no '/' and no ".toml") -> data_dir()/SUBDIR/NAME.toml; anything else is a path.
std::string resolve_data_file(const std::string& name_or_path, const std::string& subdir);

}  // namespace cabsusp::plant

#endif
