// SPDX-License-Identifier: Apache-2.0
// modal.cpp — see modal.hpp.
#include "cabsusp/plant/modal.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include <Eigen/Eigenvalues>

#include "plant_math.hpp"

namespace cabsusp::plant {

namespace {
const std::array<const char*, 3> kDof = {"heave", "roll", "pitch"};

Mode make_mode(std::complex<double> lambda) {
  Mode m;
  m.lambda = lambda;
  const double mag = std::abs(lambda);
  m.f_hz = mag / (2.0 * kPi);
  m.zeta = mag > 0.0 ? -lambda.real() / mag : 0.0;
  m.energy_share = 0.0;
  return m;
}
}  // namespace

std::vector<Mode> modes(const Model& model, const Eigen::Vector2d& current_a) {
  const Model::Vec x0 = model.equilibrium(current_a);
  ModelInputs u;
  u.current_cmd_a = current_a;
  Eigen::MatrixXd jac(Model::kNumStates, Model::kNumStates);
  model.jacobian(x0, u, jac);

  // Mechanical block: momenta and deflections (the current states only drive it, the
  // frozen leveling trim is left out).
  const int nm = 7;
  const Eigen::MatrixXd a = jac.topLeftCorner(nm, nm);
  Eigen::EigenSolver<Eigen::MatrixXd> es(a);
  const Eigen::VectorXcd lam = es.eigenvalues();
  const Eigen::MatrixXcd vec = es.eigenvectors();
  const double scale = lam.cwiseAbs().maxCoeff();

  struct Cand {
    Mode mode;
    std::array<double, 3> share;
  };
  std::vector<Cand> cands;
  const Eigen::Matrix3cd minv = model.mass_matrix().inverse().cast<std::complex<double>>();
  for (Eigen::Index k = 0; k < lam.size(); ++k) {
    const std::complex<double> l = lam[k];
    if (std::abs(l) < 1e-8 * scale) continue;          // structural zero
    if (l.imag() < -1e-12 * std::abs(l)) continue;     // keep one of each conjugate pair
    Cand c{make_mode(std::abs(l.imag()) <= 1e-12 * std::abs(l) ? std::complex<double>(l.real(), 0.0) : l), {}};
    const Eigen::Vector3cd v = minv * vec.col(k).head<3>();
    double total = 0.0;
    for (int j = 0; j < 3; ++j) {
      c.share[static_cast<std::size_t>(j)] = std::norm(v[j]) * model.mass_matrix()(j, j);
      total += c.share[static_cast<std::size_t>(j)];
    }
    for (double& s : c.share) s = total > 0.0 ? s / total : 0.0;
    cands.push_back(c);
  }

  std::stable_sort(cands.begin(), cands.end(),
                   [](const Cand& x, const Cand& y) { return x.mode.f_hz < y.mode.f_hz; });
  std::vector<Mode> out;
  if (cands.size() == 3) {
    // One mode per coordinate: the assignment with the largest total energy share.
    std::array<int, 3> perm = {0, 1, 2}, best = perm;
    double best_sum = -1.0;
    do {
      double sum = 0.0;
      for (std::size_t i = 0; i < 3; ++i) sum += cands[i].share[static_cast<std::size_t>(perm[i])];
      if (sum > best_sum) {
        best_sum = sum;
        best = perm;
      }
    } while (std::next_permutation(perm.begin(), perm.end()));
    for (std::size_t i = 0; i < 3; ++i) {
      Mode m = cands[i].mode;
      m.name = kDof[static_cast<std::size_t>(best[i])];
      m.energy_share = cands[i].share[static_cast<std::size_t>(best[i])];
      out.push_back(m);
    }
  } else {
    // Overdamped modes present (e.g. MR linearised at v = 0): name by the largest share.
    std::map<std::string, int> seen;
    for (const Cand& c : cands) {
      const auto j = static_cast<std::size_t>(
          std::max_element(c.share.begin(), c.share.end()) - c.share.begin());
      Mode m = c.mode;
      m.name = kDof[j];
      if (m.zeta >= 1.0 - 1e-12) m.name += "_overdamped";
      const int n = ++seen[m.name];
      if (n > 1) m.name += "_" + std::to_string(n);
      m.energy_share = c.share[j];
      out.push_back(m);
    }
  }
  if (model.damper() == DamperKind::mr) {
    const char* names[2] = {"current_lag_L", "current_lag_R"};
    for (int s = 0; s < 2; ++s) {
      Mode m = make_mode(std::complex<double>(jac(Model::I_L + s, Model::I_L + s), 0.0));
      m.name = names[s];
      m.energy_share = 0.0;
      out.push_back(m);
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const Mode& x, const Mode& y) { return x.f_hz < y.f_hz; });
  return out;
}

}  // namespace cabsusp::plant
