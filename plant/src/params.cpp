// SPDX-License-Identifier: Apache-2.0
// params.cpp — parameter files (schema and ranges here; values only in plant/params/*.toml).
#include "cabsusp/plant/params.hpp"

#include <cstdlib>

#include "cabsusp/plant/errors.hpp"
#include "toml_reader.hpp"

#ifndef CABSUSP_PLANT_DATA_DIR
#define CABSUSP_PLANT_DATA_DIR "plant"
#endif

namespace cabsusp::plant {

using detail::Sign;
using detail::TomlReader;

std::string data_dir() {
  if (const char* env = std::getenv("CABSUSP_PLANT_DATA_DIR"); env && *env) return env;
  return CABSUSP_PLANT_DATA_DIR;
}

std::string resolve_data_file(const std::string& name_or_path, const std::string& subdir) {
  const bool is_path = name_or_path.find('/') != std::string::npos ||
                       (name_or_path.size() > 5 &&
                        name_or_path.compare(name_or_path.size() - 5, 5, ".toml") == 0);
  if (is_path) return name_or_path;
  return data_dir() + "/" + subdir + "/" + name_or_path + ".toml";
}

Params load_params(const std::string& path) {
  TomlReader r(path);
  Params p;
  p.source = path;
  p.name = r.string("name", {});

  // Ranges: wide enough for any road truck cab, narrow enough to catch unit slips
  // (a mass in tonnes, a length in mm, a stiffness in N/mm).
  p.mass_kg = r.number("cab.mass_kg", Sign::positive, 100.0, 20000.0);
  p.jx_kg_m2 = r.number("cab.jx_kg_m2", Sign::positive, 10.0, 100000.0);
  p.jy_kg_m2 = r.number("cab.jy_kg_m2", Sign::positive, 10.0, 100000.0);

  p.l_front_m = r.number("geometry.l_front_m", Sign::positive, 0.05, 5.0);
  p.l_rear_m = r.number("geometry.l_rear_m", Sign::positive, 0.05, 5.0);
  p.w_front_m = r.number("geometry.w_front_m", Sign::positive, 0.05, 2.0);
  p.w_rear_m = r.number("geometry.w_rear_m", Sign::positive, 0.05, 2.0);
  p.h_cg_m = r.number("geometry.h_cg_m", Sign::non_negative, 0.0, 3.0);
  p.w_frame_input_m = r.number("geometry.w_frame_input_m", Sign::positive, 0.05, 2.0);
  p.b_post_x_m = r.number("geometry.b_post_x_m", Sign::any, -3.0, 3.0);
  p.b_post_y_m = r.number("geometry.b_post_y_m", Sign::any, -1.5, 1.5);
  p.b_post_z_m = r.number("geometry.b_post_z_m", Sign::any, -2.0, 2.0);

  const char* sides[2] = {"left", "right"};
  for (int s = 0; s < 2; ++s) {
    const std::string side = sides[s];
    p.k_n_per_m[FL + s] = r.number("front.k_" + side + "_n_per_m", Sign::positive, 1.0e2, 1.0e8);
    p.c_n_s_per_m[FL + s] =
        r.number("front.c_" + side + "_n_s_per_m", Sign::non_negative, 0.0, 1.0e6);
    p.k_n_per_m[RL + s] = r.number("rear.k_" + side + "_n_per_m", Sign::positive, 1.0e2, 1.0e8);
    p.c_n_s_per_m[RL + s] =
        r.number("rear.c_" + side + "_n_s_per_m", Sign::non_negative, 0.0, 1.0e6);
  }

  // Up to 1e8 N*m/rad, the roll stiffness 2 k w^2 of two corner springs at their 1e8 N/m
  // limit 0.7 m apart from the centre; a cab's bar is ~1e5 (plant/MODEL.md).
  p.anti_roll_n_m_per_rad = r.number("front.anti_roll_n_m_per_rad", Sign::non_negative, 0.0, 1.0e8);

  auto& mr = p.mr;
  mr.fy0_n = r.number("mr_damper.fy0_n", Sign::non_negative, 0.0, 1.0e5);
  mr.fy1_n = r.number("mr_damper.fy1_n", Sign::non_negative, 0.0, 1.0e5);
  mr.fy_gain_per_a = r.number("mr_damper.fy_gain_per_a", Sign::non_negative, 0.0, 100.0);
  mr.c0_n_s_per_m = r.number("mr_damper.c0_n_s_per_m", Sign::non_negative, 0.0, 1.0e6);
  mr.c1_n_s_per_m_per_a = r.number("mr_damper.c1_n_s_per_m_per_a", Sign::non_negative, 0.0, 1.0e6);
  mr.v0_m_per_s = r.number("mr_damper.v0_m_per_s", Sign::positive, 1.0e-5, 10.0);
  mr.tau_current_s = r.number("mr_damper.tau_current_s", Sign::positive, 1.0e-5, 1.0);
  mr.i_max_a = r.number("mr_damper.i_max_a", Sign::positive, 0.01, 20.0);

  p.bump.gap_m = r.number("bump_stop.gap_m", Sign::positive, 1.0e-3, 0.5);
  p.bump.k_linear_n_per_m = r.number("bump_stop.k_linear_n_per_m", Sign::non_negative, 0.0, 1.0e9);
  p.bump.k_cubic_n_per_m3 = r.number("bump_stop.k_cubic_n_per_m3", Sign::non_negative, 0.0, 1.0e14);
  if (p.bump.k_linear_n_per_m + p.bump.k_cubic_n_per_m3 <= 0.0) {
    r.fail("bump_stop.k_linear_n_per_m", "bump stop has no stiffness (k_linear and k_cubic both 0)");
  }

  p.leveling_tau_s = r.number("leveling.tau_s", Sign::positive, 0.05, 1000.0);
  p.g_mps2 = r.number("environment.g_mps2", Sign::positive, 9.7, 9.9);

  r.finish();
  return p;
}

}  // namespace cabsusp::plant
