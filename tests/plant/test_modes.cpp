// SPDX-License-Identifier: Apache-2.0
// test_modes.cpp — plant/src/modal.cpp against M, K, C matrices built here by hand.
#include <Eigen/Eigenvalues>
#include <complex>
#include <vector>

#include "cabsusp/plant/modal.hpp"
#include "cabsusp/plant/model.hpp"

#include "plant_test.hpp"  // last: cmocka.h

namespace cp = cabsusp::plant;

namespace {

// Second-order model in r = [z, theta_x, theta_y], corner height z + y theta_x - x theta_y,
// corners FL (lf, wf), FR (lf, -wf), RL (-lr, wr), RR (-lr, -wr); entries written out.
Eigen::Matrix3d corner_matrix(const cp::Params& p, double fl, double fr, double rl, double rr) {
  const double lf = p.l_front_m, lr = p.l_rear_m, wf = p.w_front_m, wr = p.w_rear_m;
  Eigen::Matrix3d k;
  k(0, 0) = fl + fr + rl + rr;
  k(0, 1) = (fl - fr) * wf + (rl - rr) * wr;
  k(0, 2) = -(fl + fr) * lf + (rl + rr) * lr;
  k(1, 1) = (fl + fr) * wf * wf + (rl + rr) * wr * wr;
  k(1, 2) = -(fl - fr) * wf * lf + (rl - rr) * wr * lr;
  k(2, 2) = (fl + fr) * lf * lf + (rl + rr) * lr * lr;
  k(1, 0) = k(0, 1);
  k(2, 0) = k(0, 2);
  k(2, 1) = k(1, 2);
  return k;
}

// Eigenvalues of [0 I; -M^-1 K, -M^-1 C], upper half-plane members and real ones. The front
// anti-roll bar: torque -k_bar phi on the front mounts' relative roll angle
// phi = (d_FL - d_FR) / (2 wf) = theta_x (front on ground), so it adds k_bar to K(roll, roll).
std::vector<std::complex<double>> hand_eigenvalues(const cp::Params& p, double c_rear_l,
                                                   double c_rear_r) {
  const Eigen::Matrix3d m = Eigen::Vector3d(p.mass_kg, p.jx_kg_m2, p.jy_kg_m2).asDiagonal();
  const auto& k = p.k_n_per_m;
  const auto& c = p.c_n_s_per_m;
  Eigen::Matrix3d kk = corner_matrix(p, k[0], k[1], k[2], k[3]);
  kk(1, 1) += p.anti_roll_n_m_per_rad;
  const Eigen::Matrix3d cc = corner_matrix(p, c[0], c[1], c_rear_l, c_rear_r);
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
  a.topRightCorner<3, 3>() = Eigen::Matrix3d::Identity();
  a.bottomLeftCorner<3, 3>() = -m.inverse() * kk;
  a.bottomRightCorner<3, 3>() = -m.inverse() * cc;
  Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>> es(a);
  std::vector<std::complex<double>> out;
  for (int i = 0; i < 6; ++i) {
    const auto l = es.eigenvalues()[i];
    if (l.imag() >= -1e-9) out.push_back(l);
  }
  return out;
}

void compare(const std::vector<cp::Mode>& got, const std::vector<std::complex<double>>& want,
             const char* label) {
  std::size_t mech = 0;
  for (const cp::Mode& m : got) {
    if (m.name.rfind("current_lag", 0) == 0) continue;
    ++mech;
    // Closest hand eigenvalue.
    double best = 1e300;
    std::complex<double> w;
    for (const auto& l : want) {
      if (std::abs(l - m.lambda) < best) {
        best = std::abs(l - m.lambda);
        w = l;
      }
    }
    const double f = std::abs(w) / (2 * M_PI), zeta = -w.real() / std::abs(w);
    print_message("%s: mode=%s f_hz=%.6f (hand %.6f) zeta=%.6f (hand %.6f)\n", label,
                  m.name.c_str(), m.f_hz, f, m.zeta, zeta);
    ASSERT_REL(m.f_hz, f, 1e-3);
    ASSERT_REL(m.zeta, zeta, 1e-3);
  }
  assert_int_equal(mech, want.size());
}

}  // namespace

static void modes_match_hand_matrices_for_the_three_sets(void** state) {
  (void)state;
  for (const char* name : {"table-3.2", "nominal", "lab-3.5hz"}) {
    const cp::Params p = plant_test::params(name);
    const cp::Model model(p, cp::DamperKind::stock, true);
    compare(cp::modes(model), hand_eigenvalues(p, p.c_n_s_per_m[2], p.c_n_s_per_m[3]), name);
  }
}

// The MR damper linearised at v = 0: c_eq = F_y(I)/v0 + c(I) (docs/design.md §7 numbers typed here),
// plus the two current-lag modes at 1/(2 pi tau).
static void mr_modes_use_the_linearised_damper(void** state) {
  (void)state;
  const cp::Params p = plant_test::params("table-3.2");
  for (double i : {0.0, 0.3, 1.0}) {
    const double c_eq = (30.0 + 1650.0 * std::tanh(0.72 * i)) / 0.015 + 350.0 + 550.0 * i;
    const cp::Model model(p, cp::DamperKind::mr, true);
    const auto got = cp::modes(model, {i, i});
    compare(got, hand_eigenvalues(p, c_eq, c_eq), "mr");
    int lags = 0;
    for (const auto& m : got) {
      if (m.name.rfind("current_lag", 0) == 0) {
        ++lags;
        ASSERT_REL(m.f_hz, 1.0 / (2 * M_PI * 0.008), 1e-12);
        ASSERT_NEAR(m.zeta, 1.0, 1e-12);
      }
    }
    assert_int_equal(lags, 2);
  }
}

// The roll mode against an undamped one-degree-of-freedom roll oscillator of the same numbers:
// Jx theta'' + (sum_c k_c y_c^2 + k_bar) theta = 0, corners at y = +-wf, +-wr. The sets are
// (nearly: table-3.2's rear k differ by 10 N/m, its rear c by 342 N s/m) left/right
// symmetric, so roll decouples from heave and pitch; |lambda| of a damped 1-DOF mode is its
// undamped natural frequency.
static void roll_mode_matches_one_dof_oscillator(void** state) {
  (void)state;
  for (const char* name : {"table-3.2", "nominal", "lab-3.5hz"}) {
    const cp::Params p = plant_test::params(name);
    const auto& k = p.k_n_per_m;
    const double wf = p.w_front_m, wr = p.w_rear_m;
    const double k_roll = (k[0] + k[1]) * wf * wf + (k[2] + k[3]) * wr * wr + p.anti_roll_n_m_per_rad;
    const double f_hand = std::sqrt(k_roll / p.jx_kg_m2) / (2 * M_PI);
    double f_roll = 0.0;
    for (const auto& m : cp::modes(cp::Model(p, cp::DamperKind::stock, true))) {
      if (m.name == "roll") f_roll = m.f_hz;
    }
    print_message("%s: roll %.6f Hz, 1-DOF %.6f Hz (K_roll %.1f N m/rad)\n", name, f_roll, f_hand,
                  k_roll);
    ASSERT_REL(f_roll, f_hand, 1e-4);
  }
}

// Names and the data-set facts docs/design.md §7 states; roll at 1.5 Hz with the front anti-roll
// bar (the value plant/MODEL.md chose it for, clear of the tractor frame's roll at 1.02 Hz;
// 0.44 Hz on the springs alone).
static void mode_names_and_data_set_facts(void** state) {
  (void)state;
  const auto t32 = cp::modes(cp::Model(plant_test::params("table-3.2"), cp::DamperKind::stock, true));
  assert_int_equal(t32.size(), 3);
  int rolls = 0;
  for (const auto& m : t32) {
    if (m.name == "roll") {
      ++rolls;
      assert_true(m.f_hz > 1.45 && m.f_hz < 1.55);  // "roll at 1.5 Hz"
    } else {
      assert_true(m.f_hz > 1.1 && m.f_hz < 1.5);  // heave and pitch 1.2-1.4 Hz
    }
  }
  assert_int_equal(rolls, 1);
  const auto lab = cp::modes(cp::Model(plant_test::params("lab-3.5hz"), cp::DamperKind::stock, true));
  double first_vertical = 1e9;
  for (const auto& m : lab) {
    if (m.name == "heave" || m.name == "pitch") first_vertical = std::min(first_vertical, m.f_hz);
  }
  print_message("lab-3.5hz first vertical mode %.4f Hz\n", first_vertical);
  assert_true(first_vertical >= 3.5 && first_vertical <= 4.0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(modes_match_hand_matrices_for_the_three_sets),
      cmocka_unit_test(mr_modes_use_the_linearised_damper),
      cmocka_unit_test(roll_mode_matches_one_dof_oscillator),
      cmocka_unit_test(mode_names_and_data_set_facts),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
