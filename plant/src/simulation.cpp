// SPDX-License-Identifier: Apache-2.0
// simulation.cpp — see simulation.hpp.
#include "cabsusp/plant/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "cabsusp/plant/errors.hpp"

namespace cabsusp::plant {

std::optional<Integrator> integrator_from_name(const std::string& name) {
  if (name == "cvode") return Integrator::cvode;
  if (name == "erk") return Integrator::erk;
  return std::nullopt;
}

const char* integrator_name(Integrator i) { return i == Integrator::erk ? "erk" : "cvode"; }

double erk_default_rtol(DamperKind damper) { return damper == DamperKind::mr ? 3e-7 : 3e-6; }

namespace {
// The model's check of the sleeper load (positive mass and inertia with the params' cab)
// named as the scenario key or the option that set it.
Model scenario_model(const Params& p, DamperKind damper, const Scenario& s) {
  try {
    return Model(p, damper, s.leveling, s.sleeper);
  } catch (const InputError& e) {
    if (s.source.empty()) throw;
    const std::string with = std::string(e.what()) + " with params " + p.name;
    if (!s.sleeper_mass_origin.empty()) {
      throw InputError("option " + s.sleeper_mass_origin + ": " + with + " (it replaces " + s.source +
                       ":sleeper.mass_kg)");
    }
    throw InputError(s.source + ":sleeper.mass_kg: " + with);
  }
}
}  // namespace

Simulation::Simulation(const Params& p, const Scenario& s, DamperKind damper,
                       const Eigen::Vector2d& initial_current_a, const SimulationOptions& options)
    : model_(scenario_model(p, damper, s)),
      inputs_(s, options.duration_s),
      options_(options),
      sensors_(options.sample_s, s.noise_rms_mv, s.noise_seed),
      current_cmd_(initial_current_a) {
  // erk stops on the command grid in whole samples (free_stop), so it must be one.
  const double cps = options_.command_period_s;
  const double per_sample = cps / options_.sample_s;
  if (!std::isfinite(cps) || cps < 0.0 ||
      (cps > 0.0 && (per_sample < 0.5 || std::fabs(per_sample - std::round(per_sample)) > 1e-9 * per_sample))) {
    throw RunError("SimulationOptions::command_period_s: " + std::to_string(cps) +
                   " s is not 0 or a whole multiple of sample_s (" + std::to_string(options_.sample_s) + " s)");
  }
  const Model::Vec x0 = model_.equilibrium(current_cmd_);
  coil_i0_a_ = x0.tail<2>();
  state_ = x0;

  constexpr int n = Model::kNumIntegrated;
  Eigen::VectorXd atol(n);
  const Eigen::Matrix3d& m = model_.mass_matrix();
  atol << m(0, 0), m(1, 1), m(2, 2), 1e-3, 1e-3, 1e-3, 1e-3, 1.0;
  CvodeSolver::Options so;
  const bool erk = options_.integrator == Integrator::erk;
  so.method = erk ? CvodeSolver::Method::erk : CvodeSolver::Method::bdf;
  so.rtol = options_.rtol;
  if (erk) so.rtol = options_.erk_rtol > 0.0 ? options_.erk_rtol : erk_default_rtol(damper);
  so.atol = so.rtol * atol;

  // The integrated states with the currents of the closed form at t (full_state): the
  // currents depend on t alone, so the Jacobian is the integrated states' block of the
  // model's.
  auto rhs = [this](double t, CvodeSolver::ConstVecRef x, CvodeSolver::VecRef xdot) {
    Model::Vec xdot_full;
    model_.rhs(full_state(t, x), inputs_at(t), xdot_full);
    xdot = xdot_full.head<n>();
  };
  CvodeSolver::JacFn jac;
  if (options_.analytic_jacobian && options_.integrator == Integrator::cvode) {
    jac = [this](double t, CvodeSolver::ConstVecRef x, CvodeSolver::MatRef j) {
      Model::Mat jac_full;
      model_.jacobian(full_state(t, x), inputs_at(t), jac_full);
      j = jac_full.topLeftCorner<n, n>();
    };
  }
  auto roots = [this](double, CvodeSolver::ConstVecRef x, CvodeSolver::VecRef g) {
    model_.roots(x, g);
  };
  solver_ = std::make_unique<CvodeSolver>(0.0, Eigen::VectorXd(x0.head<n>()), rhs, jac,
                                          Model::kNumRoots, roots, so);
  while (next_breakpoint_ < inputs_.breakpoints().size() &&
         inputs_.breakpoints()[next_breakpoint_] <= 1e-12) {
    ++next_breakpoint_;
  }
  sample_.index = 0;
  take_sample();
}

Model::Vec Simulation::full_state(double t, const Eigen::Ref<const Eigen::VectorXd>& x) const {
  Model::Vec full;
  full.head<Model::kNumIntegrated>() = x;
  // Only the MR damper's force depends on the currents: with the stock damper the closed
  // form (an exp) is left out and the currents stay at their initial values.
  full.tail<2>() = (model_.damper() == DamperKind::mr)
                       ? model_.coil_current(coil_i0_a_, current_cmd_, t - coil_t0_s_)
                       : coil_i0_a_;
  return full;
}

ModelInputs Simulation::inputs_at(double t) const {
  ModelInputs u;
  // The front is 0 unless a road scenario.
  inputs_.frame_velocities(t, u.frame_velocity_mps, u.front_frame_velocity_mps);
  u.lateral_mps2 = inputs_.lateral_mps2(t);
  u.braking_mps2 = inputs_.braking_mps2(t);
  u.current_cmd_a = current_cmd_;
  return u;
}

void Simulation::set_current_command(const Eigen::Vector2d& current_a) {
  if (!current_a.allFinite()) throw RunError("set_current_command: non-finite current");
  if (current_a != current_cmd_) {
    // The current is continuous, so is every derivative the integrator sees: no restart,
    // unless erk has stepped past the present under the old command (off its command grid).
    const double t = solver_->t();
    if (solver_->integrator_t() > t) reinit(t);
    coil_i0_a_ = model_.coil_current(coil_i0_a_, current_cmd_, t - coil_t0_s_);
    coil_t0_s_ = t;
    current_cmd_ = current_a;
  }
}

void Simulation::set_state(const Eigen::VectorXd& x) {
  if (x.size() != Model::kNumStates || !x.allFinite()) throw RunError("set_state: bad state vector");
  keep_counts();
  solver_->reinit(solver_->t(), x.head<Model::kNumIntegrated>());
  ++restarts_;
  coil_i0_a_ = x.tail<2>();
  coil_t0_s_ = solver_->t();
  state_ = x;
  // The sample at the present time is recomputed (the sensor filters are not advanced again).
  const ModelInputs u = inputs_at(sample_.t_s);
  sample_.phys = model_.outputs(state_, u);
}

SolverStats Simulation::solver_stats() const {
  SolverStats s = before_reinit_;
  s.steps += solver_->num_steps();
  s.rhs_evals += solver_->num_rhs_evals();
  s.jac_evals += solver_->num_jac_evals();
  return s;
}

void Simulation::keep_counts() {
  // CVodeReInit zeroes CVODE's counters; ERKStepReset keeps ERKStep's.
  if (options_.integrator == Integrator::cvode) before_reinit_ = solver_stats();
}

void Simulation::reinit(double t) {
  keep_counts();
  solver_->reinit(t, solver_->x());
  ++restarts_;
}

void Simulation::step() {
  const double h = options_.sample_s;
  const double target = static_cast<double>(sample_.index + 1) * h;
  // A run is defined up to its end (a road scenario's tables end there): no step goes past
  // it (half a sample of slack for a duration off the 1 ms grid).
  const double end_s = inputs_.end_s();
  if (target > end_s + 0.5 * h + 1e-9) {
    const double dur = inputs_.scenario().duration_s;
    throw RunError("Simulation: a step to t=" + std::to_string(target) + " s is past the end of scenario " +
                   inputs_.scenario().name + " (duration_s = " + std::to_string(dur) + " s" +
                   (end_s < dur ? ", run to " + std::to_string(end_s) + " s" : std::string()) + ")");
  }
  const auto& bps = inputs_.breakpoints();
  while (solver_->t() < target) {
    double stop = target;
    bool at_breakpoint = false;
    if (next_breakpoint_ < bps.size() && bps[next_breakpoint_] <= target + 1e-12) {
      stop = std::min(target, bps[next_breakpoint_]);
      at_breakpoint = true;
    }
    if (stop <= solver_->t()) {  // breakpoint already behind us
      ++next_breakpoint_;
      continue;
    }
    const CvodeSolver::Stop r = options_.integrator == Integrator::erk
                                    ? solver_->advance(stop, free_stop(stop))
                                    : solver_->advance(stop);
    if (r == CvodeSolver::Stop::root) {
      const std::vector<int> found = solver_->roots_found();
      // [d_L - gap, d_L + gap, d_R - gap, d_R + gap]: rising through +gap or falling
      // through -gap is an impact (entering contact).
      for (int s = 0; s < 2; ++s) {
        const auto si = static_cast<std::size_t>(s);
        if (found[2 * si] > 0 || found[2 * si + 1] < 0) ++bump_.impacts[si];
      }
      // The force law has a kink at contact: cvode restarts there; erk's next step starts
      // there anyway.
      if (options_.integrator == Integrator::cvode) reinit(solver_->t());
      continue;
    }
    if (at_breakpoint) {
      ++next_breakpoint_;
      if (options_.integrator == Integrator::cvode) reinit(solver_->t());
    }
  }
  sample_.index += 1;
  take_sample();
}

double Simulation::free_stop(double tout_s) const {
  // The next breakpoint, command time or the run's end, whichever comes first (all >= tout_s).
  const double h = options_.sample_s;
  double stop = std::max(inputs_.end_s(), tout_s);
  const auto& bps = inputs_.breakpoints();
  if (next_breakpoint_ < bps.size()) stop = std::min(stop, std::max(bps[next_breakpoint_], tout_s));
  if (options_.command_period_s > 0.0) {
    // On the samples' own grid (k h, the times step() stops at): the first command sample
    // after the present one (a whole number of samples, checked in the constructor).
    const long every = std::lround(options_.command_period_s / h);
    const long next = (sample_.index / every + 1) * every;
    stop = std::min(stop, std::max(static_cast<double>(next) * h, tout_s));
  }
  return stop;
}

void Simulation::take_sample() {
  const double t = static_cast<double>(sample_.index) * options_.sample_s;
  sample_.t_s = t;
  const ModelInputs u = inputs_at(t);
  sample_.frame_velocity_mps = u.frame_velocity_mps;
  state_ = full_state(t, solver_->x());
  sample_.phys = model_.outputs(state_, u);
  const ModelOutputs& o = sample_.phys;
  bool finite = o.acc_mps2.allFinite() && o.vrel_mps.allFinite() && o.d_m.allFinite();
  if (!finite) {
    throw RunError("Simulation: non-finite plant output at t=" + std::to_string(t) + " s");
  }
  for (int s = 0; s < 2; ++s) {
    const auto si = static_cast<std::size_t>(s);
    bump_.peak_force_n[si] = std::max(bump_.peak_force_n[si], std::fabs(o.bump_force_n[s]));
  }
  sample_.adc = sensors_.sample({o.d_m[0], o.d_m[1], o.vrel_mps[0], o.vrel_mps[1], o.acc_mps2[0],
                                 o.acc_mps2[1]});
  for (std::size_t c = 0; c < kNumChannels; ++c) clipped_[c] += sample_.adc.clipped[c] ? 1 : 0;
}

}  // namespace cabsusp::plant
