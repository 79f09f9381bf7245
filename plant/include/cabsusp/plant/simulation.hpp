// SPDX-License-Identifier: Apache-2.0
// simulation.hpp — the plant advanced in 1 ms samples, with the sensor chain on the output.
//
// Starts at static equilibrium (leveling settled if enabled, damper currents settled at the
// initial command). step() advances to the next sample: cvode integrates exactly to it, erk
// interpolates it from its step (dense output, below). Both stop exactly at every scenario
// breakpoint and find bump-stop contact (root finding, to count the impact).
// The damper currents are not integrated: their first-order lag is solved exactly between
// commands (Model::coil_current), so a command change leaves every integrated derivative
// continuous and restarts nothing.
// Integrators (SimulationOptions::integrator; plant/README.md "Integrators"):
//   cvode  CVODE BDF at rtol (the reference, the default): restarted at every breakpoint
//          and contact (its multistep history spans the kink there).
//   erk    ARKODE ERKStep, explicit adaptive Runge-Kutta (fourth order, embedded third-order
//          error estimate) at erk_rtol (the fast path): a one-step method, so a kink at a
//          step's end (a breakpoint, a contact) needs no restart. It does not stop at every
//          sample: it steps as its error control allows, up to the next breakpoint, the next
//          command time (SimulationOptions::command_period_s) or the run's end, and the
//          samples between are its dense output. A command at another time restarts it
//          there (it has already integrated past it under the old command).
#ifndef CABSUSP_PLANT_SIMULATION_HPP
#define CABSUSP_PLANT_SIMULATION_HPP

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "cabsusp/plant/cvode_solver.hpp"
#include "cabsusp/plant/model.hpp"
#include "cabsusp/plant/params.hpp"
#include "cabsusp/plant/scenario.hpp"
#include "cabsusp/plant/scenario_inputs.hpp"
#include "cabsusp/plant/sensor_chain.hpp"

namespace cabsusp::plant {

enum class Integrator { cvode, erk };
std::optional<Integrator> integrator_from_name(const std::string& name);  // "cvode", "erk"
const char* integrator_name(Integrator i);

// erk's default relative tolerance for a damper: 3e-7 with the MR damper (at 1e-6 the
// interpolated samples reached half an ADC count of cvode's at 1e-10 in its tanh
// transitions), 3e-6 with the stock one (linear: the same bound holds with four in ten of the
// steps). Both keep the traces, dense output included, within a third of a count
// (plant/MODEL.md "Integration").
double erk_default_rtol(DamperKind damper);

struct SimulationOptions {
  double sample_s = 1e-3;
  Integrator integrator = Integrator::cvode;
  // Relative tolerance, cvode's and erk's. Absolute tolerances are the relative one times
  // these scales (velocity 1 m/s on the inertias, deflection 1 mm, preload 1 N), so atol
  // stays well below resolution. erk_rtol 0: the damper's default, erk_default_rtol().
  double rtol = 1e-8;
  double erk_rtol = 0.0;
  bool analytic_jacobian = true;  // cvode
  // erk: current commands come at multiples of this (the ECU's control period; 0: only the
  // initial one), where the integrator stops exactly; between them it steps freely.
  // 0 or a whole multiple of sample_s (the constructor throws RunError otherwise).
  double command_period_s = 0.0;
  // The run's end, s (< 0: the scenario's duration_s; else at most that): the inputs are
  // tabulated up to it (ScenarioInputs), and step() goes no further.
  double duration_s = -1.0;
};

struct PlantSample {
  long index = 0;
  double t_s = 0.0;
  ModelOutputs phys;
  Eigen::Vector2d frame_velocity_mps{0.0, 0.0};
  SensorSample adc;
};

struct BumpStopStats {
  std::array<long, 2> impacts{0, 0};
  std::array<double, 2> peak_force_n{0.0, 0.0};
};

// The integrator's work since the start, summed over every restart (a restart zeroes its
// counters); Jacobian evaluations are CVODE's (0 for erk).
struct SolverStats {
  long steps = 0;
  long rhs_evals = 0;
  long jac_evals = 0;
};

class Simulation {
 public:
  Simulation(const Params& p, const Scenario& s, DamperKind damper,
             const Eigen::Vector2d& initial_current_a = {0.0, 0.0},
             const SimulationOptions& options = {});

  // New current command (A); applies from the present time.
  void set_current_command(const Eigen::Vector2d& current_a);
  // Advance one sample period and compute the sample there. RunError past the run's end
  // (SimulationOptions::duration_s; the inputs end there; a program checks its --duration
  // against the scenario first).
  void step();
  // Replace the state at the present time (tests, HIL resets); the integrator restarts from it.
  void set_state(const Eigen::VectorXd& x);

  const PlantSample& sample() const { return sample_; }
  double t() const { return sample_.t_s; }
  // The model's state (Model::Index, currents included) at the present sample.
  const Eigen::VectorXd& state() const { return state_; }
  const Model& model() const { return model_; }
  const ScenarioInputs& inputs() const { return inputs_; }
  const SimulationOptions& options() const { return options_; }
  const BumpStopStats& bump_stops() const { return bump_; }
  const std::array<long, kNumChannels>& clipped_samples() const { return clipped_; }
  SolverStats solver_stats() const;
  long restarts() const { return restarts_; }

 private:
  ModelInputs inputs_at(double t) const;
  // The model's state at t from the integrated states x and the currents' closed form.
  Model::Vec full_state(double t, const Eigen::Ref<const Eigen::VectorXd>& x) const;
  void reinit(double t);
  void take_sample();
  double free_stop(double tout_s) const;  // erk: how far the integrator may step

  Model model_;
  ScenarioInputs inputs_;
  SimulationOptions options_;
  SensorChain sensors_;
  Eigen::Vector2d current_cmd_;
  Eigen::Vector2d coil_i0_a_{0.0, 0.0};  // the currents at coil_t0_s_, when current_cmd_ came
  double coil_t0_s_ = 0.0;
  std::unique_ptr<CvodeSolver> solver_;
  Eigen::VectorXd state_;  // state() at the sample
  PlantSample sample_;
  std::size_t next_breakpoint_ = 0;
  BumpStopStats bump_;
  std::array<long, kNumChannels> clipped_{};
  void keep_counts();          // before a restart: the counters it would zero
  SolverStats before_reinit_;  // cvode's counters at the restarts so far, summed
  long restarts_ = 0;
};

}  // namespace cabsusp::plant

#endif
