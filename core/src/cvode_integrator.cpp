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

std::string flag_name(int flag) {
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

  // Valid only during advance_to():
  const OdeSystem* sys = nullptr;
  std::exception_ptr pending;
  Eigen::VectorXd x_scratch, xdot_scratch;
  std::string last_message;  ///< last CVODE diagnostic text

  ~Impl() {
    if (cvode_mem != nullptr) CVodeFree(&cvode_mem);
    if (LS != nullptr) SUNLinSolFree(LS);
    if (A != nullptr) SUNMatDestroy(A);
    if (y != nullptr) N_VDestroy(y);
    if (sunctx != nullptr) SUNContext_Free(&sunctx);
  }

  [[noreturn]] void fail(const std::string& function, int flag) {
    failed = true;
    std::string what = "CVODE: " + function + " returned " + std::to_string(flag) + " (" +
                       flag_name(flag) + ")";
    if (!last_message.empty()) what += ": " + last_message;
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
      self->xdot_scratch.setZero();
      self->sys->rhs(t, self->x_scratch, self->xdot_scratch);
      if (self->xdot_scratch.size() != self->n)
        throw SolverError("CVODE: OdeSystem::rhs resized xdot to " +
                          std::to_string(self->xdot_scratch.size()) + ", expected " +
                          std::to_string(self->n));
      sunrealtype* yp = N_VGetArrayPointer(ydot);
      for (int i = 0; i < self->n; ++i) yp[i] = self->xdot_scratch[i];
      return 0;
    } catch (...) {
      self->pending = std::current_exception();
      return -1;  // unrecoverable: CVode returns CV_RHSFUNC_FAIL
    }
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

CvodeIntegrator::CvodeIntegrator(int n, const IntegratorSpec& spec) : impl_(std::make_unique<Impl>()) {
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
  m.failed = true;  // until CVodeReInit succeeded
  m.check(CVodeReInit(m.cvode_mem, t0, m.y), "CVodeReInit");
  m.failed = false;
  m.t = t0;
  m.x = x0;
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
  m.last_message.clear();
  m.check(CVodeSetStopTime(m.cvode_mem, t_end), "CVodeSetStopTime");

  m.sys = &sys;
  m.pending = nullptr;
  sunrealtype tret = m.t;
  const int flag = CVode(m.cvode_mem, t_end, m.y, &tret, CV_NORMAL);
  m.sys = nullptr;
  if (m.pending) {
    m.failed = true;
    std::exception_ptr e = std::move(m.pending);
    m.pending = nullptr;
    std::rethrow_exception(e);
  }
  if (flag < 0) m.fail("CVode", flag);
  if (flag != CV_SUCCESS && flag != CV_TSTOP_RETURN) m.fail("CVode", flag);  // e.g. CV_ROOT_RETURN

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
