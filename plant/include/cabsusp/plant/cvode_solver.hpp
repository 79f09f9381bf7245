// SPDX-License-Identifier: Apache-2.0
// cvode_solver.hpp — the one owner of SUNDIALS in the plant.
//
// CvodeSolver owns the SUNContext, the integrator's memory (CVODE or ARKODE ERKStep), for
// CVODE the dense matrix and linear solver, and the N_Vectors (which wrap the solver's own
// Eigen storage, no copies). The constructor creates everything, the destructor frees it; no
// copies, no moves (SUNDIALS keeps a pointer to this object as user data). Methods:
//   bdf  CVODE: BDF, Newton iteration with a dense direct solver and the caller's analytic
//        Jacobian (or CVODE's difference quotient if none is given); adaptive order and step.
//   erk  ARKODE ERKStep, explicit Runge-Kutta: ERKStep's default fourth-order method, the
//        Zonneveld 5-3-4 embedded pair, adaptive step under rtol/atol. Same root finding.
//
// advance(tout) sets tout as the stop time, so the solver never steps past it: the state is
// exactly at tout on return (not interpolated), or at a root of the root functions.
// advance(tout, tstop) lets it step past tout up to tstop (never past: an input kink or the
// end of the inputs there) and returns the state at tout from its dense output (erk: one
// ERKStep step per ERKStepEvolve call in ARK_ONE_STEP mode, the samples inside a step from
// ERKStepGetDky; a root found past tout is held and reported by the call that reaches it).
// reinit() restarts the method (bdf: order 1, fresh history; erk: the step size estimate)
// after an input discontinuity. A one-step method carries no history across a step's end,
// so erk needs no restart where an input jumps exactly at the end of a step.
//
// Every negative flag becomes a CvodeError naming the call, the flag and the simulated time.
// Exceptions thrown by the callbacks are caught at the C boundary and rethrown from the call
// that ran them. A non-finite derivative is reported to CVODE as a recoverable failure (it
// retries with a smaller step); a non-finite state after a step is an error. SUNDIALS 6.x
// (Debian 12 ships 6.4.1) and 7.x differences are kept inside cvode_solver.cpp.
#ifndef CABSUSP_PLANT_CVODE_SOLVER_HPP
#define CABSUSP_PLANT_CVODE_SOLVER_HPP

#include <Eigen/Dense>
#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

namespace cabsusp::plant {

class CvodeSolver {
 public:
  using VecRef = Eigen::Ref<Eigen::VectorXd>;
  using ConstVecRef = Eigen::Ref<const Eigen::VectorXd>;
  using MatRef = Eigen::Ref<Eigen::MatrixXd>;
  // xdot = f(t, x)
  using RhsFn = std::function<void(double t, ConstVecRef x, VecRef xdot)>;
  // J = df/dx (n x n, column-major, zeroed before the call)
  using JacFn = std::function<void(double t, ConstVecRef x, MatRef jac)>;
  // g(t, x), one value per root function
  using RootFn = std::function<void(double t, ConstVecRef x, VecRef g)>;

  enum class Method { bdf, erk };

  struct Options {
    Method method = Method::bdf;
    double rtol = 1e-8;
    Eigen::VectorXd atol;  // one per state (required, all > 0)
    long max_steps = 100000;  // per advance() call
  };

  enum class Stop { reached, root };

  CvodeSolver(double t0, const Eigen::VectorXd& x0, RhsFn rhs, JacFn jac, int num_roots,
              RootFn roots, const Options& options);
  ~CvodeSolver();
  CvodeSolver(const CvodeSolver&) = delete;
  CvodeSolver& operator=(const CvodeSolver&) = delete;
  CvodeSolver(CvodeSolver&&) = delete;
  CvodeSolver& operator=(CvodeSolver&&) = delete;

  // Integrate to tout (> t()); returns at tout exactly, or earlier at a root.
  Stop advance(double tout) { return advance(tout, tout); }
  // The same, stepping freely up to tstop (>= tout, and not behind integrator_t()): the state
  // at tout is interpolated if a step went past it.
  Stop advance(double tout, double tstop);
  // Where the integrator's last step ended (>= t(); > t() after a step past tout).
  double integrator_t() const;
  // Restart at (t, x) with fresh history.
  void reinit(double t, const Eigen::VectorXd& x);
  // After Stop::root: per root function 0, +1 (g rising) or -1 (g falling).
  std::vector<int> roots_found() const;

  double t() const noexcept { return t_; }
  const Eigen::VectorXd& x() const noexcept { return y_; }
  long num_steps() const;
  long num_rhs_evals() const;
  long num_jac_evals() const;
  Method method() const noexcept { return method_; }

  // Puts the compiled scale, linear sum, linear combination, WRMS norm, abs and inverse in a
  // serial vector's operation table (its clones inherit them); each gives the library's
  // result bit for bit (cvode_solver.cpp; tests/plant/test_vector_kernels.cpp).
  static void use_compiled_kernels(N_Vector v);

 private:
  void check(int flag, const char* call);

  friend struct CvodeCallbacks;

  struct ContextDeleter { void operator()(SUNContext c) const noexcept; };
  struct VectorDeleter { void operator()(N_Vector v) const noexcept; };
  struct MatrixDeleter { void operator()(SUNMatrix m) const noexcept; };
  struct SolverDeleter { void operator()(SUNLinearSolver s) const noexcept; };
  struct MemoryDeleter { void operator()(void* mem) const noexcept; };
  struct ErkDeleter { void operator()(void* mem) const noexcept; };

  void create_cvode(double t0, const Options& options);
  void create_erk(double t0, const Options& options);
  Stop advance_erk(double tout, double tstop);

  Method method_;
  Eigen::Index n_;
  int num_roots_;
  RhsFn rhs_;
  JacFn jac_;
  RootFn roots_;
  Eigen::VectorXd y_;
  Eigen::VectorXd atol_;
  double rtol_;
  double t_;
  std::exception_ptr pending_;
  // erk: the state at the end of the last step (or at a root found in it) and that step's
  // end; a root found after the tout of the call that found it, reported by a later call.
  Eigen::VectorXd step_y_;
  double step_t_ = 0.0;
  long max_steps_ = 0;
  bool root_pending_ = false;
  bool after_root_ = false;
  double root_t_ = 0.0;
  Eigen::VectorXd root_y_;
  std::vector<int> root_info_;
  std::string last_message_;

  // Declared in creation order; destroyed in reverse (CVODE memory first, context last).
  std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter> ctx_;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> nv_y_;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> nv_atol_;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> nv_step_;  // wraps step_y_
  std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter> mat_;
  std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, SolverDeleter> ls_;
  std::unique_ptr<void, MemoryDeleter> mem_;  // CVODE
  std::unique_ptr<void, ErkDeleter> erk_;      // ARKODE ERKStep
};

}  // namespace cabsusp::plant

#endif
