// SPDX-License-Identifier: Apache-2.0
// fuzz_toml_params.cpp — cabsusp::plant::load_params() on any file content (plant/).
// Contract: a Params whose every value is in the range params.cpp validates (finite,
// masses and inertias > 0, ...), or InputError; any other exception or a crash: finding.
#include "cabsusp/plant/params.hpp"
#include "fuzz_toml_common.hpp"

using cabsusp::plant::Params;
using fuzz::in_range;

static void validate(const Params& p) {
  in_range(p.mass_kg, 100.0, 20000.0, true);
  in_range(p.jx_kg_m2, 10.0, 100000.0, true);
  in_range(p.jy_kg_m2, 10.0, 100000.0, true);
  in_range(p.l_front_m, 0.05, 5.0, true);
  in_range(p.l_rear_m, 0.05, 5.0, true);
  in_range(p.w_front_m, 0.05, 2.0, true);
  in_range(p.w_rear_m, 0.05, 2.0, true);
  in_range(p.h_cg_m, 0.0, 3.0);
  in_range(p.w_frame_input_m, 0.05, 2.0, true);
  in_range(p.b_post_x_m, -3.0, 3.0);
  in_range(p.b_post_y_m, -1.5, 1.5);
  in_range(p.b_post_z_m, -2.0, 2.0);
  for (int i = 0; i < 4; ++i) {
    in_range(p.k_n_per_m[i], 1.0e2, 1.0e8, true);
    in_range(p.c_n_s_per_m[i], 0.0, 1.0e6);
  }
  in_range(p.anti_roll_n_m_per_rad, 0.0, 1.0e8);
  in_range(p.mr.fy0_n, 0.0, 1.0e5);
  in_range(p.mr.fy1_n, 0.0, 1.0e5);
  in_range(p.mr.fy_gain_per_a, 0.0, 100.0);
  in_range(p.mr.c0_n_s_per_m, 0.0, 1.0e6);
  in_range(p.mr.c1_n_s_per_m_per_a, 0.0, 1.0e6);
  in_range(p.mr.v0_m_per_s, 1.0e-5, 10.0, true);
  in_range(p.mr.tau_current_s, 1.0e-5, 1.0, true);
  in_range(p.mr.i_max_a, 0.01, 20.0, true);
  in_range(p.bump.gap_m, 1.0e-3, 0.5, true);
  in_range(p.bump.k_linear_n_per_m, 0.0, 1.0e9);
  in_range(p.bump.k_cubic_n_per_m3, 0.0, 1.0e14);
  fuzz::check(p.bump.k_linear_n_per_m + p.bump.k_cubic_n_per_m3 > 0.0);
  in_range(p.leveling_tau_s, 0.05, 1000.0, true);
  in_range(p.g_mps2, 9.7, 9.9, true);
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::run(data, size, cabsusp::plant::load_params, validate);
  return 0;
}
