// SPDX-License-Identifier: Apache-2.0
// test_freqresp.cpp — steady heave sine through the plant vs the linear transfer function
// built here by hand: (K + j w C - w^2 M) r = sum_rear a_i (k_i + j w c_i) U,
// d_RL = a_RL^T r - U, a_RL = -w^2 a_RL^T r. K includes the front anti-roll bar, k_bar on
// the roll entry (front on ground: its twist is theta_x); table-3.2's small left/right
// asymmetry lets the heave input reach roll.
#include <complex>

#include "cabsusp/plant/model.hpp"
#include "cabsusp/plant/simulation.hpp"

#include "plant_test.hpp"  // last: cmocka.h

namespace cp = cabsusp::plant;
using cd = std::complex<double>;

static void heave_sine_amplitude_ratio_matches_transfer_function(void** state) {
  (void)state;
  const cp::Params p = plant_test::params("table-3.2");
  const double lf = p.l_front_m, lr = p.l_rear_m, wf = p.w_front_m, wr = p.w_rear_m;
  // Corner lever vectors for z + y theta_x - x theta_y.
  const Eigen::Vector3d a[4] = {{1, wf, -lf}, {1, -wf, -lf}, {1, wr, lr}, {1, -wr, lr}};
  const Eigen::Matrix3d m = Eigen::Vector3d(p.mass_kg, p.jx_kg_m2, p.jy_kg_m2).asDiagonal();

  for (double f : {1.0, 2.5, 6.0}) {
    const double w = 2 * M_PI * f, amp = 0.001;
    Eigen::Matrix3cd dyn = (-w * w * m).cast<cd>();
    Eigen::Vector3cd rhs = Eigen::Vector3cd::Zero();
    for (int i = 0; i < 4; ++i) {
      const cd z(p.k_n_per_m[i], w * p.c_n_s_per_m[i]);
      dyn += z * (a[i] * a[i].transpose()).cast<cd>();
      if (i >= 2) rhs += z * a[i].cast<cd>();  // heave: both rear seats move with U
    }
    dyn(1, 1) += p.anti_roll_n_m_per_rad;
    const Eigen::Vector3cd r = dyn.lu().solve(rhs);
    const double h_d = std::abs(a[2].cast<cd>().dot(r) - 1.0);
    const double h_a = w * w * std::abs(a[2].cast<cd>().dot(r));

    cp::Scenario s = plant_test::still(0.0, false);
    s.kind = cp::Scenario::Kind::sine;
    s.pattern = cp::Scenario::Pattern::heave;
    s.frequency_hz = f;
    s.amplitude_m = amp;
    const int settle = 10000, cycles = static_cast<int>(4 * f), n = static_cast<int>(cycles / f * 1000);
    s.duration_s = (settle + n) * 1e-3;
    cp::Simulation sim(p, s, cp::DamperKind::stock);
    for (int k = 0; k < settle; ++k) sim.step();
    cd fd = 0.0, fa = 0.0;
    for (int k = 0; k < n; ++k) {
      sim.step();
      const cd e = std::exp(cd(0.0, -w * sim.t()));
      fd += sim.sample().phys.d_m[0] * e;
      fa += sim.sample().phys.acc_mps2[0] * e;
    }
    const double got_d = 2.0 * std::abs(fd) / n / amp, got_a = 2.0 * std::abs(fa) / n / amp;
    print_message("f=%.1f Hz: |d/U| %.6f (TF %.6f), |a/U| %.4f 1/s^2 (TF %.4f)\n", f, got_d, h_d,
                  got_a, h_a);
    ASSERT_REL(got_d, h_d, 0.01);
    ASSERT_REL(got_a, h_a, 0.01);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(heave_sine_amplitude_ratio_matches_transfer_function),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
