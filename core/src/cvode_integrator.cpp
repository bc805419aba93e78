/// @file cvode_integrator.cpp
/// CVODE (SUNDIALS 6.4) adapter. All SUNDIALS types stay in this file.
#include "resbed/cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <cstdlib>
#include <exception>
#include <string>
#include <utility>

#include "resbed/errors.hpp"

namespace resbed {

namespace {

std::string cvode_flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);  // malloc'd by CVODE
  std::string out = name != nullptr ? name : "UNKNOWN";
  std::free(name);
  return out;
}

}  // namespace

struct CvodeIntegrator::Impl {
  int n = 0;
  IntegratorSpec spec;
  SUNContext sunctx = nullptr;
  N_Vector y = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  void* cvode_mem = nullptr;

  double t = 0.0;
  Eigen::VectorXd x;
  bool failed = false;

  bool jacobian_set = false;
  int roots_initialised = 0;
  long roots_located = 0, resets = 0, recoverable = 0;
  /// CVODE's own counters restart at CVodeReInit: what the earlier runs counted.
  IntegratorStatistics before_reset;
  N_Vector dky = nullptr;
  Eigen::VectorXd g_scratch;
  Eigen::MatrixXd J_scratch;

  // Valid only during advance_to():
  const OdeSystem* sys = nullptr;
  std::exception_ptr pending;
  Eigen::VectorXd x_scratch, xdot_scratch;
  std::string last_message;  ///< last CVODE diagnostic text
  std::string last_recoverable;  ///< what the last recoverable rhs failure said

  ~Impl() {
    if (cvode_mem != nullptr) CVodeFree(&cvode_mem);
    if (dky != nullptr) N_VDestroy(dky);
    if (LS != nullptr) SUNLinSolFree(LS);
    if (A != nullptr) SUNMatDestroy(A);
    if (y != nullptr) N_VDestroy(y);
    if (sunctx != nullptr) SUNContext_Free(&sunctx);
  }

  [[noreturn]] void fail(const std::string& function, int flag) {
    failed = true;
    std::string what = "CVODE: " + function + " returned " + std::to_string(flag) + " (" +
                       cvode_flag_name(flag) + ")";
    if (!last_message.empty()) what += ": " + last_message;
    if (!last_recoverable.empty()) what += "; last recoverable right-hand-side failure: " + last_recoverable;
    throw SolverError(what);
  }

  void check(int flag, const char* function) {
    if (flag < 0) fail(function, flag);
  }

  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
    auto* self = static_cast<Impl*>(user_data);
    try {
      const sunrealtype* yd = N_VGetArrayPointer(y);
      for (int i = 0; i < self->n; ++i) self->x_scratch[i] = yd[i];
      if (!self->x_scratch.allFinite()) {
        ++self->recoverable;
        self->last_recoverable =
            "non-finite trial state at t = " + std::to_string(t) + " (" + first_non_finite(*self->sys, self->x_scratch) + ")";
        return 1;  // recoverable: CVODE cuts the step and retries
      }
      self->xdot_scratch.setZero();
      self->sys->rhs(t, self->x_scratch, self->xdot_scratch);
      if (self->xdot_scratch.size() != self->n)
        throw SolverError("CVODE: OdeSystem::rhs resized xdot to " +
                          std::to_string(self->xdot_scratch.size()) + ", expected " +
                          std::to_string(self->n));
      if (!self->xdot_scratch.allFinite()) {
        ++self->recoverable;
        self->last_recoverable = "non-finite right-hand side at t = " + std::to_string(t) + " (" +
                                 first_non_finite(*self->sys, self->xdot_scratch, true) + ")";
        return 1;
      }
      sunrealtype* yp = N_VGetArrayPointer(ydot);
      for (int i = 0; i < self->n; ++i) yp[i] = self->xdot_scratch[i];
      return 0;
    } catch (const NonFiniteError& e) {
      ++self->recoverable;
      self->last_recoverable = e.what();
      return 1;
    } catch (...) {
      self->pending = std::current_exception();
      return -1;  // unrecoverable: CVode returns CV_RHSFUNC_FAIL
    }
  }

  static int jacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix Jac, void* user_data, N_Vector, N_Vector,
                      N_Vector) {
    auto* self = static_cast<Impl*>(user_data);
    try {
      const sunrealtype* yd = N_VGetArrayPointer(y);
      const sunrealtype* f = N_VGetArrayPointer(fy);
      for (int i = 0; i < self->n; ++i) {
        self->x_scratch[i] = yd[i];
        self->xdot_scratch[i] = f[i];
      }
      self->J_scratch.setZero(self->n, self->n);
      self->sys->jacobian(t, self->x_scratch, self->xdot_scratch, self->J_scratch);
      if (self->J_scratch.rows() != self->n || self->J_scratch.cols() != self->n)
        throw SolverError("CVODE: OdeSystem::jacobian resized J");
      if (!self->J_scratch.allFinite()) {
        ++self->recoverable;
        self->last_recoverable = "non-finite Jacobian at t = " + std::to_string(t);
        return 1;
      }
      sunrealtype* data = SUNDenseMatrix_Data(Jac);  // column-major, like Eigen's default
      for (int c = 0; c < self->n; ++c)
        for (int r = 0; r < self->n; ++r) data[c * self->n + r] = self->J_scratch(r, c);
      return 0;
    } catch (const NonFiniteError& e) {
      ++self->recoverable;
      self->last_recoverable = e.what();
      return 1;
    } catch (...) {
      self->pending = std::current_exception();
      return -1;
    }
  }

  static int roots(sunrealtype t, N_Vector y, sunrealtype* gout, void* user_data) {
    auto* self = static_cast<Impl*>(user_data);
    try {
      const sunrealtype* yd = N_VGetArrayPointer(y);
      for (int i = 0; i < self->n; ++i) self->x_scratch[i] = yd[i];
      self->sys->roots(t, self->x_scratch, self->g_scratch);
      for (Eigen::Index i = 0; i < self->g_scratch.size(); ++i) gout[i] = self->g_scratch[i];
      return 0;
    } catch (...) {
      self->pending = std::current_exception();
      return -1;
    }
  }

  /// Binds sys for one CVODE call: its Jacobian and (with_roots) its root functions.
  void bind(const OdeSystem& s, bool with_roots, const char* who) {
    if (failed) throw SolverError(std::string("CvodeIntegrator::") + who + ": a previous failure requires reset()");
    if (s.size() != n)
      throw SolverError(std::string("CvodeIntegrator::") + who + ": system size " + std::to_string(s.size()) +
                        " != integrator size " + std::to_string(n));
    const bool want_jacobian = s.has_jacobian();
    if (want_jacobian != jacobian_set) {
      check(CVodeSetJacFn(cvode_mem, want_jacobian ? &Impl::jacobian : nullptr), "CVodeSetJacFn");
      jacobian_set = want_jacobian;
    }
    const int count = with_roots ? s.root_count() : 0;
    if (count != roots_initialised) {
      check(CVodeRootInit(cvode_mem, count, count > 0 ? &Impl::roots : nullptr), "CVodeRootInit");
      if (count > 0) check(CVodeSetNoInactiveRootWarn(cvode_mem), "CVodeSetNoInactiveRootWarn");
      roots_initialised = count;
      g_scratch.resize(count);
    }
    sys = &s;
    pending = nullptr;
    last_message.clear();
    last_recoverable.clear();
  }

  void unbind(int flag, const char* function) {
    sys = nullptr;
    if (pending) {
      failed = true;
      std::exception_ptr e = std::move(pending);
      pending = nullptr;
      std::rethrow_exception(e);
    }
    if (flag < 0) fail(function, flag);
  }

  static void error_handler(int /*error_code*/, const char* module, const char* function,
                            char* msg, void* user_data) {
    auto* self = static_cast<Impl*>(user_data);
    try {
      self->last_message = std::string(module != nullptr ? module : "") + "::" +
                           (function != nullptr ? function : "") + ": " + (msg != nullptr ? msg : "");
    } catch (...) {
      // Never let an exception (bad_alloc) cross the C frames.
    }
  }
};

CvodeIntegrator::CvodeIntegrator(int n, const IntegratorSpec& spec) : CvodeIntegrator(n, spec, CvodeOptions{}) {}

CvodeIntegrator::CvodeIntegrator(int n, const IntegratorSpec& spec, const CvodeOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (n < 1) throw SolverError("CvodeIntegrator: state size must be >= 1, got " + std::to_string(n));
  if (!(spec.rtol >= 0.0) || !(spec.atol >= 0.0) || (spec.rtol == 0.0 && spec.atol == 0.0))
    throw SolverError("CvodeIntegrator: tolerances must be >= 0 and not both 0");
  if (spec.max_num_steps < 1)
    throw SolverError("CvodeIntegrator: max_num_steps must be >= 1, got " +
                      std::to_string(spec.max_num_steps));
  if (!(spec.max_internal_step >= 0.0))
    throw SolverError("CvodeIntegrator: max_internal_step must be >= 0");
  m.n = n;
  m.spec = spec;
  m.x = Eigen::VectorXd::Zero(n);
  m.x_scratch = Eigen::VectorXd::Zero(n);
  m.xdot_scratch = Eigen::VectorXd::Zero(n);

  m.check(SUNContext_Create(nullptr, &m.sunctx), "SUNContext_Create");
  m.y = N_VNew_Serial(n, m.sunctx);
  if (m.y == nullptr) m.fail("N_VNew_Serial", CV_MEM_NULL);
  N_VConst(0.0, m.y);
  m.A = SUNDenseMatrix(n, n, m.sunctx);
  if (m.A == nullptr) m.fail("SUNDenseMatrix", CV_MEM_NULL);
  m.LS = SUNLinSol_Dense(m.y, m.A, m.sunctx);
  if (m.LS == nullptr) m.fail("SUNLinSol_Dense", CV_MEM_NULL);
  m.cvode_mem = CVodeCreate(CV_BDF, m.sunctx);
  if (m.cvode_mem == nullptr) m.fail("CVodeCreate", CV_MEM_NULL);
  m.check(CVodeSetErrHandlerFn(m.cvode_mem, &Impl::error_handler, &m), "CVodeSetErrHandlerFn");
  m.check(CVodeInit(m.cvode_mem, &Impl::rhs, 0.0, m.y), "CVodeInit");
  m.check(CVodeSetUserData(m.cvode_mem, &m), "CVodeSetUserData");
  m.check(CVodeSStolerances(m.cvode_mem, spec.rtol, spec.atol), "CVodeSStolerances");
  m.check(CVodeSetLinearSolver(m.cvode_mem, m.LS, m.A), "CVodeSetLinearSolver");
  m.check(CVodeSetMaxNumSteps(m.cvode_mem, spec.max_num_steps), "CVodeSetMaxNumSteps");
  if (spec.max_internal_step > 0.0)
    m.check(CVodeSetMaxStep(m.cvode_mem, spec.max_internal_step), "CVodeSetMaxStep");
  const CvodeOptions defaults;
  if (options.max_order < 1 || options.max_order > 5)
    throw SolverError("CvodeIntegrator: max_order must be in 1..5, got " + std::to_string(options.max_order));
  if (options.max_order != defaults.max_order) m.check(CVodeSetMaxOrd(m.cvode_mem, options.max_order), "CVodeSetMaxOrd");
  if (options.stability_limit_detection) m.check(CVodeSetStabLimDet(m.cvode_mem, SUNTRUE), "CVodeSetStabLimDet");
  if (options.max_nonlinear_iterations != defaults.max_nonlinear_iterations)
    m.check(CVodeSetMaxNonlinIters(m.cvode_mem, options.max_nonlinear_iterations), "CVodeSetMaxNonlinIters");
  if (options.max_error_test_failures != defaults.max_error_test_failures)
    m.check(CVodeSetMaxErrTestFails(m.cvode_mem, options.max_error_test_failures), "CVodeSetMaxErrTestFails");
  if (options.max_convergence_failures != defaults.max_convergence_failures)
    m.check(CVodeSetMaxConvFails(m.cvode_mem, options.max_convergence_failures), "CVodeSetMaxConvFails");
  m.dky = N_VClone(m.y);
  if (m.dky == nullptr) m.fail("N_VClone", CV_MEM_NULL);
}

CvodeIntegrator::~CvodeIntegrator() = default;
CvodeIntegrator::CvodeIntegrator(CvodeIntegrator&&) noexcept = default;
CvodeIntegrator& CvodeIntegrator::operator=(CvodeIntegrator&&) noexcept = default;

void CvodeIntegrator::reset(double t0, const Eigen::VectorXd& x0) {
  Impl& m = *impl_;
  if (x0.size() != m.n)
    throw SolverError("CvodeIntegrator::reset: x0 has size " + std::to_string(x0.size()) +
                      ", expected " + std::to_string(m.n));
  if (!x0.allFinite() || !std::isfinite(t0))
    throw SolverError("CvodeIntegrator::reset: non-finite t0 or x0");
  sunrealtype* yd = N_VGetArrayPointer(m.y);
  for (int i = 0; i < m.n; ++i) yd[i] = x0[i];
  m.last_message.clear();
  m.before_reset = statistics();
  m.failed = true;  // until CVodeReInit succeeded
  m.check(CVodeReInit(m.cvode_mem, t0, m.y), "CVodeReInit");
  m.failed = false;
  m.t = t0;
  m.x = x0;
  ++m.resets;
}

void CvodeIntegrator::reset(double t0, const Eigen::VectorXd& x0, double first_step) {
  if (!(first_step >= 0.0)) throw SolverError("CvodeIntegrator::reset: first_step must be >= 0");
  reset(t0, x0);
  impl_->check(CVodeSetInitStep(impl_->cvode_mem, first_step), "CVodeSetInitStep");
}

IntegrationStep CvodeIntegrator::step(const OdeSystem& sys, double t_stop) {
  Impl& m = *impl_;
  if (!std::isfinite(t_stop) || !(t_stop > m.t))
    throw SolverError("CvodeIntegrator::step: t_stop " + std::to_string(t_stop) + " is not after the current time " +
                      std::to_string(m.t));
  m.bind(sys, true, "step");
  int flag = CVodeSetStopTime(m.cvode_mem, t_stop);
  if (flag < 0) {
    m.sys = nullptr;
    m.fail("CVodeSetStopTime", flag);
  }
  sunrealtype tret = m.t;
  flag = CVode(m.cvode_mem, t_stop, m.y, &tret, CV_ONE_STEP);
  m.unbind(flag, "CVode");
  IntegrationStep out;
  m.t = flag == CV_TSTOP_RETURN ? t_stop : tret;
  out.t = m.t;
  out.reached_stop = flag == CV_TSTOP_RETURN || m.t >= t_stop;
  const sunrealtype* yd = N_VGetArrayPointer(m.y);
  for (int i = 0; i < m.n; ++i) m.x[i] = yd[i];
  if (!m.x.allFinite()) {
    m.failed = true;
    throw SolverError("CvodeIntegrator::step: non-finite state at t = " + std::to_string(m.t));
  }
  if (flag == CV_ROOT_RETURN) {
    std::vector<int> found(static_cast<std::size_t>(m.roots_initialised), 0);
    m.check(CVodeGetRootInfo(m.cvode_mem, found.data()), "CVodeGetRootInfo");
    out.roots = std::move(found);
    ++m.roots_located;
  }
  return out;
}

void CvodeIntegrator::interpolate(const OdeSystem& sys, double t, Eigen::VectorXd& x_out) {
  Impl& m = *impl_;
  (void)sys;  // the Nordsieck history alone gives the interpolant
  const int flag = CVodeGetDky(m.cvode_mem, t, 0, m.dky);
  if (flag < 0) m.fail("CVodeGetDky", flag);
  const sunrealtype* d = N_VGetArrayPointer(m.dky);
  x_out.resize(m.n);
  for (int i = 0; i < m.n; ++i) x_out[i] = d[i];
}

double CvodeIntegrator::last_step() const {
  sunrealtype h = 0.0;
  if (CVodeGetLastStep(impl_->cvode_mem, &h) < 0) return 0.0;
  return h;
}

IntegratorStatistics CvodeIntegrator::statistics() const {
  const Impl& m = *impl_;
  IntegratorStatistics s;
  CVodeGetNumSteps(m.cvode_mem, &s.steps);
  CVodeGetNumRhsEvals(m.cvode_mem, &s.rhs_evaluations);
  CVodeGetNumJacEvals(m.cvode_mem, &s.jacobian_evaluations);
  CVodeGetNumNonlinSolvIters(m.cvode_mem, &s.nonlinear_iterations);
  CVodeGetNumErrTestFails(m.cvode_mem, &s.error_test_failures);
  CVodeGetNumNonlinSolvConvFails(m.cvode_mem, &s.convergence_failures);
  s.steps += m.before_reset.steps;
  s.rhs_evaluations += m.before_reset.rhs_evaluations;
  s.jacobian_evaluations += m.before_reset.jacobian_evaluations;
  s.nonlinear_iterations += m.before_reset.nonlinear_iterations;
  s.error_test_failures += m.before_reset.error_test_failures;
  s.convergence_failures += m.before_reset.convergence_failures;
  s.recoverable_rhs_failures = m.recoverable;
  s.roots_located = m.roots_located;
  s.resets = m.resets;
  return s;
}

void CvodeIntegrator::advance_to(const OdeSystem& sys, double t_end, Eigen::VectorXd& x_out) {
  Impl& m = *impl_;
  if (m.failed)
    throw SolverError("CvodeIntegrator::advance_to: a previous failure requires reset()");
  if (sys.size() != m.n)
    throw SolverError("CvodeIntegrator::advance_to: system size " + std::to_string(sys.size()) +
                      " != integrator size " + std::to_string(m.n));
  if (!std::isfinite(t_end) || t_end < m.t)
    throw SolverError("CvodeIntegrator::advance_to: t_end " + std::to_string(t_end) +
                      " is before the current time " + std::to_string(m.t));
  if (t_end == m.t) {
    x_out = m.x;
    return;
  }
  m.bind(sys, false, "advance_to");
  const int stop_flag = CVodeSetStopTime(m.cvode_mem, t_end);
  if (stop_flag < 0) {
    m.sys = nullptr;
    m.fail("CVodeSetStopTime", stop_flag);
  }
  sunrealtype tret = m.t;
  const int flag = CVode(m.cvode_mem, t_end, m.y, &tret, CV_NORMAL);
  m.unbind(flag, "CVode");
  if (flag != CV_SUCCESS && flag != CV_TSTOP_RETURN) m.fail("CVode", flag);

  const sunrealtype* yd = N_VGetArrayPointer(m.y);
  for (int i = 0; i < m.n; ++i) m.x[i] = yd[i];
  m.t = t_end;  // CVODE returns exactly tstop (tret == t_end)
  if (!m.x.allFinite()) {
    m.failed = true;
    throw SolverError("CvodeIntegrator::advance_to: non-finite state at t = " + std::to_string(t_end));
  }
  x_out = m.x;
}

double CvodeIntegrator::time() const { return impl_->t; }
const Eigen::VectorXd& CvodeIntegrator::state() const { return impl_->x; }
int CvodeIntegrator::size() const { return impl_->n; }

long CvodeIntegrator::num_steps() const {
  long v = 0;
  impl_->check(CVodeGetNumSteps(impl_->cvode_mem, &v), "CVodeGetNumSteps");
  return v;
}

long CvodeIntegrator::num_rhs_evals() const {
  long v = 0;
  impl_->check(CVodeGetNumRhsEvals(impl_->cvode_mem, &v), "CVodeGetNumRhsEvals");
  return v;
}

}  // namespace resbed
