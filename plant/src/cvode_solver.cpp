// SPDX-License-Identifier: Apache-2.0
// cvode_solver.cpp — SUNDIALS CVODE behind one RAII class (see the header).
#include "cabsusp/plant/cvode_solver.hpp"

#include <cmath>
#include <sstream>
#include <utility>

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <sundials/sundials_config.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "cabsusp/plant/errors.hpp"

namespace cabsusp::plant {

namespace {

// Own table rather than CVodeGetReturnFlagName (whose ownership of the returned string
// differs between SUNDIALS versions). The constants are the same in 6.x and 7.x.
std::string flag_name(int flag) {
  switch (flag) {
    case CV_SUCCESS: return "CV_SUCCESS";
    case CV_TSTOP_RETURN: return "CV_TSTOP_RETURN";
    case CV_ROOT_RETURN: return "CV_ROOT_RETURN";
    case CV_TOO_MUCH_WORK: return "CV_TOO_MUCH_WORK";
    case CV_TOO_MUCH_ACC: return "CV_TOO_MUCH_ACC";
    case CV_ERR_FAILURE: return "CV_ERR_FAILURE";
    case CV_CONV_FAILURE: return "CV_CONV_FAILURE";
    case CV_LINIT_FAIL: return "CV_LINIT_FAIL";
    case CV_LSETUP_FAIL: return "CV_LSETUP_FAIL";
    case CV_LSOLVE_FAIL: return "CV_LSOLVE_FAIL";
    case CV_RHSFUNC_FAIL: return "CV_RHSFUNC_FAIL";
    case CV_FIRST_RHSFUNC_ERR: return "CV_FIRST_RHSFUNC_ERR";
    case CV_REPTD_RHSFUNC_ERR: return "CV_REPTD_RHSFUNC_ERR";
    case CV_UNREC_RHSFUNC_ERR: return "CV_UNREC_RHSFUNC_ERR";
    case CV_RTFUNC_FAIL: return "CV_RTFUNC_FAIL";
    case CV_NLS_INIT_FAIL: return "CV_NLS_INIT_FAIL";
    case CV_NLS_SETUP_FAIL: return "CV_NLS_SETUP_FAIL";
    case CV_MEM_FAIL: return "CV_MEM_FAIL";
    case CV_MEM_NULL: return "CV_MEM_NULL";
    case CV_ILL_INPUT: return "CV_ILL_INPUT";
    case CV_NO_MALLOC: return "CV_NO_MALLOC";
    case CV_TOO_CLOSE: return "CV_TOO_CLOSE";
    default: return "flag " + std::to_string(flag);
  }
}

// ARKODE's flags where they differ from CVODE's (the common ones have the same values).
std::string ark_flag_name(int flag) {
  switch (flag) {
    case ARK_SUCCESS: return "ARK_SUCCESS";
    case ARK_TSTOP_RETURN: return "ARK_TSTOP_RETURN";
    case ARK_ROOT_RETURN: return "ARK_ROOT_RETURN";
    case ARK_TOO_MUCH_WORK: return "ARK_TOO_MUCH_WORK";
    case ARK_TOO_MUCH_ACC: return "ARK_TOO_MUCH_ACC";
    case ARK_ERR_FAILURE: return "ARK_ERR_FAILURE";
    case ARK_RHSFUNC_FAIL: return "ARK_RHSFUNC_FAIL";
    case ARK_FIRST_RHSFUNC_ERR: return "ARK_FIRST_RHSFUNC_ERR";
    case ARK_REPTD_RHSFUNC_ERR: return "ARK_REPTD_RHSFUNC_ERR";
    case ARK_UNREC_RHSFUNC_ERR: return "ARK_UNREC_RHSFUNC_ERR";
    case ARK_RTFUNC_FAIL: return "ARK_RTFUNC_FAIL";
    case ARK_MEM_FAIL: return "ARK_MEM_FAIL";
    case ARK_MEM_NULL: return "ARK_MEM_NULL";
    case ARK_ILL_INPUT: return "ARK_ILL_INPUT";
    case ARK_NO_MALLOC: return "ARK_NO_MALLOC";
    case ARK_TOO_CLOSE: return "ARK_TOO_CLOSE";
    case ARK_VECTOROP_ERR: return "ARK_VECTOROP_ERR";
    default: return "flag " + std::to_string(flag);
  }
}

std::string describe(const std::string& call, int flag, double t_s, const std::string& detail) {
  std::ostringstream os;
  os.precision(9);
  const bool ark = call.rfind("ERKStep", 0) == 0 || call.rfind("ARKode", 0) == 0;
  os << call << " failed: flag " << flag << " (" << (ark ? ark_flag_name(flag) : flag_name(flag))
     << ") at t=" << t_s << " s";
  if (!detail.empty()) os << ": " << detail;
  return os.str();
}

// Debian's SUNDIALS is built without optimisation: its serial vector kernels keep every
// loop variable on the stack, ~20 instructions per element, and on an 8-state vector the
// stage combinations of ERKStep cost more than the model. The hot kernels are compiled here
// and put in the vectors' operation tables (SUNDIALS' own extension point; clones inherit
// the table). Each gives the library's result bit for bit: the same operations in the same
// order (a linear combination z_j = c_0 x_0j, then + c_i x_ij for i = 1, 2, ...; a linear
// sum a x + b y, or a (x + y) and a (x - y) where the library takes those for a = b and
// a = -b, a not +-1; the weighted sum of squares in index order; |x| and 1/x). Its other
// special cases (copies, negation, axpy) are exact in IEEE arithmetic: 1 x = x, -1 x = -x,
// x + y = y + x.
// Four elements as two SSE2 packets (the compiler leaves the loop scalar): each element the
// same product.
using Four = Eigen::Array4d;

void scale(sunrealtype c, N_Vector x, N_Vector z) {
  const sunindextype n = NV_LENGTH_S(z);
  const sunrealtype* const xd = NV_DATA_S(x);
  sunrealtype* const zd = NV_DATA_S(z);
  sunindextype j = 0;
  for (; j + 4 <= n; j += 4) Eigen::Map<Four>(zd + j) = c * Eigen::Map<const Four>(xd + j);
  for (; j < n; ++j) zd[j] = c * xd[j];
}

void linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
  const sunindextype n = NV_LENGTH_S(z);
  const sunrealtype* const xd = NV_DATA_S(x);
  const sunrealtype* const yd = NV_DATA_S(y);
  sunrealtype* const zd = NV_DATA_S(z);
  const bool unit = a == 1.0 || a == -1.0 || b == 1.0 || b == -1.0;
  if (!unit && a == b) {
    for (sunindextype j = 0; j < n; ++j) zd[j] = a * (xd[j] + yd[j]);
  } else if (!unit && a == -b) {
    for (sunindextype j = 0; j < n; ++j) zd[j] = a * (xd[j] - yd[j]);
  } else {
    for (sunindextype j = 0; j < n; ++j) zd[j] = a * xd[j] + b * yd[j];
  }
}

int linear_combination(int nvec, sunrealtype* c, N_Vector* x, N_Vector z) {
  if (nvec < 1) return -1;
  if (nvec == 1) {
    scale(c[0], x[0], z);
    return 0;
  }
  if (nvec == 2) {
    linear_sum(c[0], x[0], c[1], x[1], z);
    return 0;
  }
  for (int i = 1; i < nvec; ++i) {
    // The library combines vector by vector: an output that is a later input reads its
    // partial sum. Not how ARKODE or CVODE call it; handed on to keep its result anyway.
    if (x[i] == z) return N_VLinearCombination_Serial(nvec, c, x, z);
  }
  // Four elements at a time, their partial sums kept in registers (z_j is written once; the
  // library stores and reloads it after every vector, the same sums in the same order).
  const sunindextype n = NV_LENGTH_S(z);
  sunrealtype* const zd = NV_DATA_S(z);
  const sunrealtype* const x0 = NV_DATA_S(x[0]);
  sunindextype j = 0;
  for (; j + 4 <= n; j += 4) {
    sunrealtype a0 = c[0] * x0[j], a1 = c[0] * x0[j + 1], a2 = c[0] * x0[j + 2], a3 = c[0] * x0[j + 3];
    for (int i = 1; i < nvec; ++i) {
      const sunrealtype ci = c[i];
      const sunrealtype* const xi = NV_DATA_S(x[i]) + j;
      a0 += ci * xi[0];
      a1 += ci * xi[1];
      a2 += ci * xi[2];
      a3 += ci * xi[3];
    }
    zd[j] = a0;
    zd[j + 1] = a1;
    zd[j + 2] = a2;
    zd[j + 3] = a3;
  }
  for (; j < n; ++j) {
    sunrealtype a = c[0] * x0[j];
    for (int i = 1; i < nvec; ++i) a += c[i] * NV_DATA_S(x[i])[j];
    zd[j] = a;
  }
  return 0;
}

// |x| and 1/x, exact in IEEE arithmetic (the error weights, every step).
void abs_value(N_Vector x, N_Vector z) {
  const sunindextype n = NV_LENGTH_S(z);
  const sunrealtype* const xd = NV_DATA_S(x);
  sunrealtype* const zd = NV_DATA_S(z);
  for (sunindextype j = 0; j < n; ++j) zd[j] = std::fabs(xd[j]);
}

void inverse(N_Vector x, N_Vector z) {
  const sunindextype n = NV_LENGTH_S(z);
  const sunrealtype* const xd = NV_DATA_S(x);
  sunrealtype* const zd = NV_DATA_S(z);
  for (sunindextype j = 0; j < n; ++j) zd[j] = 1.0 / xd[j];
}

sunrealtype wrms_norm(N_Vector x, N_Vector w) {
  const sunindextype n = NV_LENGTH_S(x);
  const sunrealtype* const xd = NV_DATA_S(x);
  const sunrealtype* const wd = NV_DATA_S(w);
  sunrealtype sum = 0.0;
  for (sunindextype j = 0; j < n; ++j) {
    const sunrealtype p = xd[j] * wd[j];
    sum += p * p;
  }
  const sunrealtype mean = sum / static_cast<sunrealtype>(n);
  return mean <= 0.0 ? 0.0 : std::sqrt(mean);
}

// A plain loop: Eigen's allFinite on a dynamic-size vector costs more than the model here.
bool all_finite(const Eigen::VectorXd& v) {
  for (Eigen::Index k = 0; k < v.size(); ++k) {
    if (!std::isfinite(v[k])) return false;
  }
  return true;
}

}  // namespace

CvodeError::CvodeError(std::string call, int flag, double t_s, const std::string& detail)
    : RunError(describe(call, flag, t_s, detail)), call_(std::move(call)), flag_(flag), t_s_(t_s) {}

// C trampolines. They never let an exception cross into C: it is kept and rethrown by the
// CvodeSolver method that called CVODE.
struct CvodeCallbacks {
  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* s = static_cast<CvodeSolver*>(user);
    try {
      // NV_DATA_S: every vector here is serial (ours and the integrators' clones of them);
      // N_VGetArrayPointer is a call into the library per vector and per evaluation.
      Eigen::Map<const Eigen::VectorXd> x(NV_DATA_S(y), s->n_);
      double* const d = NV_DATA_S(ydot);
      Eigen::Map<Eigen::VectorXd> xd(d, s->n_);
      s->rhs_(t, x, xd);
      // A plain loop: Eigen's allFinite on a dynamic-size map costs more than the model here.
      for (Eigen::Index k = 0; k < s->n_; ++k) {
        if (!std::isfinite(d[k])) return 1;  // 1: recoverable, CVODE retries with a smaller step
      }
      return 0;
    } catch (...) {
      s->pending_ = std::current_exception();
      return -1;
    }
  }

  // ERKStep's error weights 1 / (rtol |y| + atol), in one compiled loop: the library's
  // (ERKStepSVtolerances) are the same operations through four vector calls, every step.
  static int error_weights(N_Vector y, N_Vector ewt, void* user) {
    const auto* s = static_cast<const CvodeSolver*>(user);
    const sunrealtype* const yd = NV_DATA_S(y);
    const sunrealtype* const ad = s->atol_.data();
    sunrealtype* const wd = NV_DATA_S(ewt);
    for (Eigen::Index k = 0; k < s->n_; ++k) {
      const sunrealtype w = s->rtol_ * std::fabs(yd[k]) + ad[k];
      if (!(w > 0.0)) return -1;  // as the library: a weight must be positive
      wd[k] = 1.0 / w;
    }
    return 0;
  }

  static int jac(sunrealtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix J, void* user,
                 N_Vector, N_Vector, N_Vector) {
    auto* s = static_cast<CvodeSolver*>(user);
    try {
      Eigen::Map<const Eigen::VectorXd> x(N_VGetArrayPointer(y), s->n_);
      Eigen::Map<Eigen::MatrixXd> m(SUNDenseMatrix_Data(J), s->n_, s->n_);  // column-major
      m.setZero();
      s->jac_(t, x, m);
      return m.allFinite() ? 0 : 1;
    } catch (...) {
      s->pending_ = std::current_exception();
      return -1;
    }
  }

  static int roots(sunrealtype t, N_Vector y, sunrealtype* gout, void* user) {
    auto* s = static_cast<CvodeSolver*>(user);
    try {
      Eigen::Map<const Eigen::VectorXd> x(NV_DATA_S(y), s->n_);
      Eigen::Map<Eigen::VectorXd> g(gout, s->num_roots_);
      s->roots_(t, x, g);
      return 0;
    } catch (...) {
      s->pending_ = std::current_exception();
      return -1;
    }
  }

#if SUNDIALS_VERSION_MAJOR < 7
  static void error(int /*code*/, const char* module, const char* function, char* msg,
                    void* user) {
    auto* s = static_cast<CvodeSolver*>(user);
    s->last_message_ = std::string(module ? module : "") + "::" + (function ? function : "") +
                       ": " + (msg ? msg : "");
  }
#endif
};

void CvodeSolver::ContextDeleter::operator()(SUNContext c) const noexcept { SUNContext_Free(&c); }
void CvodeSolver::VectorDeleter::operator()(N_Vector v) const noexcept { N_VDestroy(v); }
void CvodeSolver::MatrixDeleter::operator()(SUNMatrix m) const noexcept { SUNMatDestroy(m); }
void CvodeSolver::SolverDeleter::operator()(SUNLinearSolver s) const noexcept { SUNLinSolFree(s); }
void CvodeSolver::MemoryDeleter::operator()(void* mem) const noexcept { CVodeFree(&mem); }
void CvodeSolver::ErkDeleter::operator()(void* mem) const noexcept { ERKStepFree(&mem); }

void CvodeSolver::use_compiled_kernels(N_Vector v) {
  v->ops->nvscale = &scale;
  v->ops->nvlinearsum = &linear_sum;
  v->ops->nvlinearcombination = &linear_combination;
  v->ops->nvwrmsnorm = &wrms_norm;
  v->ops->nvabs = &abs_value;
  v->ops->nvinv = &inverse;
}

void CvodeSolver::check(int flag, const char* call) {
  if (flag >= 0) return;
  std::string detail = last_message_;
  if (pending_) {
    std::exception_ptr p = std::exchange(pending_, nullptr);
    try {
      std::rethrow_exception(p);
    } catch (const std::exception& e) {
      detail = std::string("callback threw: ") + e.what();
    } catch (...) {
      detail = "callback threw a non-standard exception";
    }
  }
  throw CvodeError(call, flag, t_, detail);
}

CvodeSolver::CvodeSolver(double t0, const Eigen::VectorXd& x0, RhsFn rhs, JacFn jac,
                         int num_roots, RootFn roots, const Options& options)
    : method_(options.method),
      n_(x0.size()),
      num_roots_(num_roots),
      rhs_(std::move(rhs)),
      jac_(std::move(jac)),
      roots_(std::move(roots)),
      y_(x0),
      atol_(options.atol),
      rtol_(options.rtol),
      t_(t0) {
  if (n_ <= 0 || atol_.size() != n_ || !(atol_.array() > 0.0).all() || !(options.rtol > 0.0) ||
      !y_.allFinite() || !rhs_ || (num_roots_ > 0 && !roots_)) {
    throw CvodeError("CvodeSolver", CV_ILL_INPUT, t0,
                     "bad problem definition (size, tolerances, initial state or callbacks)");
  }

  SUNContext ctx = nullptr;
#if SUNDIALS_VERSION_MAJOR >= 7
  int flag = SUNContext_Create(SUN_COMM_NULL, &ctx);
#else
  int flag = SUNContext_Create(nullptr, &ctx);
#endif
  if (flag < 0 || ctx == nullptr) throw CvodeError("SUNContext_Create", flag, t0, "");
  ctx_.reset(ctx);

  const auto n = static_cast<sunindextype>(n_);
  nv_y_.reset(N_VMake_Serial(n, y_.data(), ctx));  // wraps y_'s storage, no copy
  nv_atol_.reset(N_VMake_Serial(n, atol_.data(), ctx));
  if (!nv_y_ || !nv_atol_) throw CvodeError("N_VMake_Serial", CV_MEM_FAIL, t0, "");
  // The fused vector operations (one loop for a linear combination of the stages, instead
  // of a chain of pairwise sums); the integrator's vectors are clones of this one.
  check(N_VEnableFusedOps_Serial(nv_y_.get(), SUNTRUE), "N_VEnableFusedOps_Serial");
  use_compiled_kernels(nv_y_.get());

  if (method_ == Method::erk) {
    create_erk(t0, options);
  } else {
    create_cvode(t0, options);
  }
}

void CvodeSolver::create_cvode(double t0, const Options& options) {
  SUNContext ctx = ctx_.get();
  const auto n = static_cast<sunindextype>(n_);
  mem_.reset(CVodeCreate(CV_BDF, ctx));
  if (!mem_) throw CvodeError("CVodeCreate", CV_MEM_FAIL, t0, "");
  void* mem = mem_.get();
#if SUNDIALS_VERSION_MAJOR < 7
  check(CVodeSetErrHandlerFn(mem, &CvodeCallbacks::error, this), "CVodeSetErrHandlerFn");
#endif
  check(CVodeInit(mem, &CvodeCallbacks::rhs, t0, nv_y_.get()), "CVodeInit");
  check(CVodeSetUserData(mem, this), "CVodeSetUserData");
  check(CVodeSVtolerances(mem, options.rtol, nv_atol_.get()), "CVodeSVtolerances");
  check(CVodeSetMaxNumSteps(mem, options.max_steps), "CVodeSetMaxNumSteps");

  mat_.reset(SUNDenseMatrix(n, n, ctx));
  if (!mat_) throw CvodeError("SUNDenseMatrix", CV_MEM_FAIL, t0, "");
  ls_.reset(SUNLinSol_Dense(nv_y_.get(), mat_.get(), ctx));
  if (!ls_) throw CvodeError("SUNLinSol_Dense", CV_MEM_FAIL, t0, "");
  check(CVodeSetLinearSolver(mem, ls_.get(), mat_.get()), "CVodeSetLinearSolver");
  if (jac_) check(CVodeSetJacFn(mem, &CvodeCallbacks::jac), "CVodeSetJacFn");
  if (num_roots_ > 0) check(CVodeRootInit(mem, num_roots_, &CvodeCallbacks::roots), "CVodeRootInit");
}

void CvodeSolver::create_erk(double t0, const Options& options) {
  step_y_ = y_;
  nv_step_.reset(N_VMake_Serial(static_cast<sunindextype>(n_), step_y_.data(), ctx_.get()));
  if (!nv_step_) throw CvodeError("N_VMake_Serial", CV_MEM_FAIL, t0, "");
  // ERKStep works in the output vector it is given (its stages combine into it).
  check(N_VEnableFusedOps_Serial(nv_step_.get(), SUNTRUE), "N_VEnableFusedOps_Serial");
  use_compiled_kernels(nv_step_.get());
  root_info_.assign(static_cast<std::size_t>(num_roots_), 0);
  max_steps_ = options.max_steps;
  step_t_ = t0;
  erk_.reset(ERKStepCreate(&CvodeCallbacks::rhs, t0, nv_y_.get(), ctx_.get()));
  if (!erk_) throw CvodeError("ERKStepCreate", ARK_MEM_FAIL, t0, "");
  void* mem = erk_.get();
#if SUNDIALS_VERSION_MAJOR < 7
  check(ERKStepSetErrHandlerFn(mem, &CvodeCallbacks::error, this), "ERKStepSetErrHandlerFn");
#endif
  check(ERKStepSetUserData(mem, this), "ERKStepSetUserData");
  check(ERKStepWFtolerances(mem, &CvodeCallbacks::error_weights), "ERKStepWFtolerances");
  check(ERKStepSetMaxNumSteps(mem, options.max_steps), "ERKStepSetMaxNumSteps");
  if (num_roots_ > 0) {
    check(ERKStepRootInit(mem, num_roots_, &CvodeCallbacks::roots), "ERKStepRootInit");
    check(ERKStepSetNoInactiveRootWarn(mem), "ERKStepSetNoInactiveRootWarn");
  }
}

CvodeSolver::~CvodeSolver() = default;

CvodeSolver::Stop CvodeSolver::advance(double tout, double tstop) {
  if (!(tout > t_) || !(tstop >= tout)) {
    throw CvodeError(method_ == Method::erk ? "ERKStepEvolve" : "CVode", CV_ILL_INPUT, t_,
                     "tout not after t, or tstop before tout");
  }
  last_message_.clear();
  if (method_ == Method::erk) return advance_erk(tout, tstop);
  sunrealtype tret = t_;
  check(CVodeSetStopTime(mem_.get(), tstop), "CVodeSetStopTime");
  const int flag = CVode(mem_.get(), tout, nv_y_.get(), &tret, CV_NORMAL);
  t_ = tret;
  check(flag, "CVode");
  if (!y_.allFinite()) throw CvodeError("CVode", flag, t_, "non-finite state after the step");
  if (flag == CV_ROOT_RETURN) return Stop::root;
  t_ = tout;  // CV_TSTOP_RETURN: tret == tout; CV_SUCCESS: interpolated at tout
  return Stop::reached;
}

CvodeSolver::Stop CvodeSolver::advance_erk(double tout, double tstop) {
  // One step per ERKStepEvolve call (ARK_ONE_STEP), the state at tout from ERKStepGetDky
  // once a step has reached it: the same dense output ARK_NORMAL returns, without its
  // per-call cost (a root check at tout, i.e. one more interpolation, at every sample).
  void* mem = erk_.get();
  check(ERKStepSetStopTime(mem, tstop), "ERKStepSetStopTime");
  for (long steps = 0;; ++steps) {
    if (root_pending_ && root_t_ <= tout) {
      // A root found in the step that ends at or after tout: reported when the samples
      // before it have been.
      root_pending_ = false;
      y_ = root_y_;
      t_ = root_t_;
      return Stop::root;
    }
    // After a root return, one more call looks for another root in the rest of that step
    // (ERKStep returns at the step's end without stepping if there is none).
    if (!root_pending_ && (after_root_ || step_t_ < tout)) {
      if (steps >= max_steps_) {
        throw CvodeError("ERKStepEvolve", ARK_TOO_MUCH_WORK, t_,
                         "more than " + std::to_string(max_steps_) + " steps before tout");
      }
      sunrealtype tret = t_;
      const int flag = ERKStepEvolve(mem, tstop, nv_step_.get(), &tret, ARK_ONE_STEP);
      check(flag, "ERKStepEvolve");
      if (!all_finite(step_y_)) throw CvodeError("ERKStepEvolve", flag, tret, "non-finite state after the step");
      step_t_ = integrator_t();
      after_root_ = flag == ARK_ROOT_RETURN;
      if (after_root_) {
        root_pending_ = true;
        root_t_ = tret;
        root_y_ = step_y_;
        check(ERKStepGetRootInfo(mem, root_info_.data()), "ERKStepGetRootInfo");
      }
      continue;
    }
    check(ERKStepGetDky(mem, tout, 0, nv_y_.get()), "ERKStepGetDky");
    if (!all_finite(y_)) throw CvodeError("ERKStepGetDky", 0, tout, "non-finite interpolated state");
    t_ = tout;
    return Stop::reached;
  }
}

double CvodeSolver::integrator_t() const {
  sunrealtype t = t_;
  const int flag = method_ == Method::erk ? ERKStepGetCurrentTime(erk_.get(), &t)
                                          : CVodeGetCurrentTime(mem_.get(), &t);
  if (flag < 0) {
    throw CvodeError(method_ == Method::erk ? "ERKStepGetCurrentTime" : "CVodeGetCurrentTime",
                     flag, t_, "");
  }
  return t;
}

void CvodeSolver::reinit(double t, const Eigen::VectorXd& x) {
  const char* call = method_ == Method::erk ? "ERKStepReset" : "CVodeReInit";
  if (x.size() != n_ || !x.allFinite()) {
    throw CvodeError(call, CV_ILL_INPUT, t, "bad state");
  }
  y_ = x;  // same storage the N_Vector wraps
  t_ = t;
  if (method_ == Method::erk) {
    // The step size carries over: a reset would otherwise estimate a first step afresh
    // (several RHS evaluations, then small steps growing back) at every restart, i.e. at
    // every command off the command grid.
    sunrealtype h = 0.0;
    check(ERKStepGetCurrentStep(erk_.get(), &h), "ERKStepGetCurrentStep");
    check(ERKStepReset(erk_.get(), t, nv_y_.get()), call);
    if (h > 0.0) check(ERKStepSetInitStep(erk_.get(), h), "ERKStepSetInitStep");
    step_t_ = t;
    root_pending_ = false;
    after_root_ = false;
  } else {
    check(CVodeReInit(mem_.get(), t, nv_y_.get()), call);
  }
}

std::vector<int> CvodeSolver::roots_found() const {
  if (method_ == Method::erk) return root_info_;  // kept when the root was found
  std::vector<int> found(static_cast<std::size_t>(num_roots_), 0);
  if (num_roots_ > 0) {
    const int flag = CVodeGetRootInfo(mem_.get(), found.data());
    if (flag < 0) throw CvodeError("CVodeGetRootInfo", flag, t_, "");
  }
  return found;
}

long CvodeSolver::num_steps() const {
  long v = 0;
  if (method_ == Method::erk) {
    ERKStepGetNumSteps(erk_.get(), &v);
  } else {
    CVodeGetNumSteps(mem_.get(), &v);
  }
  return v;
}

long CvodeSolver::num_rhs_evals() const {
  long v = 0;
  if (method_ == Method::erk) {
    ERKStepGetNumRhsEvals(erk_.get(), &v);
  } else {
    CVodeGetNumRhsEvals(mem_.get(), &v);
  }
  return v;
}

long CvodeSolver::num_jac_evals() const {
  long v = 0;
  if (method_ == Method::bdf) CVodeGetNumJacEvals(mem_.get(), &v);
  return v;
}

}  // namespace cabsusp::plant
