// SPDX-License-Identifier: Apache-2.0
// modal.hpp — modes of the plant linearised about static equilibrium.
//
// The Jacobian of the model (analytic, the one CVODE uses) at equilibrium with the frame
// still; the leveling valve is frozen (its preload trim is held: a 5 s integral loop, not a
// vibration mode). The mechanical block (3 momenta + 4 deflections) gives three vibration
// modes plus one structural zero eigenvalue (four springs on three rigid-body coordinates:
// one combination of deflections is fixed by the kinematics), which is dropped. With MR
// dampers the current lags add one real mode per side. f_hz = |lambda|/2pi,
// zeta = -Re(lambda)/|lambda|.
#ifndef CABSUSP_PLANT_MODAL_HPP
#define CABSUSP_PLANT_MODAL_HPP

#include <complex>
#include <string>
#include <vector>

#include "cabsusp/plant/model.hpp"

namespace cabsusp::plant {

struct Mode {
  std::string name;  // heave, roll, pitch (largest share of kinetic energy), current_lag_L/R
  std::complex<double> lambda;
  double f_hz;
  double zeta;
  double energy_share;  // share of the named coordinate in the mode's kinetic energy
};

// Sorted by f_hz.
std::vector<Mode> modes(const Model& model, const Eigen::Vector2d& current_a = {0.0, 0.0});

}  // namespace cabsusp::plant

#endif
