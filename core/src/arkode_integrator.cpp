/// @file arkode_integrator.cpp
/// ARKODE (SUNDIALS 6.4, ARKStep) adapter. All SUNDIALS types stay in this file.
#include "resbed/arkode_integrator.hpp"

#include <arkode/arkode.h>
#include <arkode/arkode_arkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <string>
#include <utility>

#include "resbed/errors.hpp"

namespace resbed {

const std::vector<std::string>& arkode_l_stable_methods() {
  // ARKODE's documentation of the DIRK tables ("Butcher tables", SUNDIALS 6.4):
  // the ones marked L-stable (all *L2SA tables are L-stable and stiffly accurate).
  static const std::vector<std::string> methods{
      "ARKODE_ESDIRK324L2SA_4_2_3",  "ARKODE_ESDIRK325L2SA_5_2_3",  "ARKODE_ESDIRK32I5L2SA_5_2_3",
      "ARKODE_ESDIRK436L2SA_6_3_4",  "ARKODE_ESDIRK43I6L2SA_6_3_4", "ARKODE_QESDIRK436L2SA_6_3_4",
      "ARKODE_ESDIRK437L2SA_7_3_4",  "ARKODE_ESDIRK547L2SA_7_4_5",  "ARKODE_ESDIRK547L2SA2_7_4_5",
      "ARKODE_ARK324L2SA_DIRK_4_2_3", "ARKODE_ARK436L2SA_DIRK_6_3_4", "ARKODE_ARK437L2SA_DIRK_7_3_4",
      "ARKODE_ARK548L2SA_DIRK_8_4_5", "ARKODE_ARK548L2SAb_DIRK_8_4_5", "ARKODE_SDIRK_5_3_4",
      "ARKODE_KVAERNO_4_2_3",        "ARKODE_KVAERNO_5_3_4",        "ARKODE_KVAERNO_7_4_5",
      "ARKODE_CASH_5_2_4",           "ARKODE_CASH_5_3_4",           "ARKODE_TRBDF2_3_3_2"};
  return methods;
}

namespace {

std::string arkode_flag_name(int flag) {
  char* name = ARKStepGetReturnFlagName(flag);  // malloc'd by ARKODE
  std::string out = name != nullptr ? name : "UNKNOWN";
  std::free(name);
  return out;
}

}  // namespace

struct ArkodeIntegrator::Impl {
  int n = 0;
  ArkodeSpec spec;
  SUNContext sunctx = nullptr;
  N_Vector y = nullptr;
  N_Vector dky = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  void* mem = nullptr;

  double t = 0.0;
  Eigen::VectorXd x;
  bool failed = false;
  bool jacobian_set = false;
  int roots_initialised = -1;
  long recoverable = 0, roots_located = 0, resets = 0;

  // Valid only while ARKODE runs:
  const OdeSystem* sys = nullptr;
  std::exception_ptr pending;
  Eigen::VectorXd x_scratch, xdot_scratch, g_scratch;
  Eigen::MatrixXd J_scratch;
  std::string last_message;      ///< last ARKODE diagnostic text
  std::string last_recoverable;  ///< what the last recoverable rhs failure said

  ~Impl() {
    if (mem != nullptr) ARKStepFree(&mem);
    if (LS != nullptr) SUNLinSolFree(LS);
    if (A != nullptr) SUNMatDestroy(A);
    if (dky != nullptr) N_VDestroy(dky);
    if (y != nullptr) N_VDestroy(y);
    if (sunctx != nullptr) SUNContext_Free(&sunctx);
  }

  [[noreturn]] void fail(const std::string& function, int flag) {
    failed = true;
    std::string what = "ARKODE: " + function + " returned " + std::to_string(flag) + " (" + arkode_flag_name(flag) + ")";
    if (!last_message.empty()) what += ": " + last_message;
    if (!last_recoverable.empty()) what += "; last recoverable right-hand-side failure: " + last_recoverable;
    throw SolverError(what);
  }
  void check(int flag, const char* function) {
    if (flag < 0) fail(function, flag);
  }

  void load(N_Vector v) {
    const sunrealtype* d = N_VGetArrayPointer(v);
    for (int i = 0; i < n; ++i) x_scratch[i] = d[i];
  }

  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
    auto* self = static_cast<Impl*>(user_data);
    try {
      self->load(y);
      if (!self->x_scratch.allFinite()) {
        ++self->recoverable;
        self->last_recoverable =
            "non-finite trial state at t = " + std::to_string(t) + " (" + first_non_finite(*self->sys, self->x_scratch) + ")";
        return 1;
      }
      self->xdot_scratch.setZero();
      self->sys->rhs(t, self->x_scratch, self->xdot_scratch);
      if (self->xdot_scratch.size() != self->n)
        throw SolverError("ARKODE: OdeSystem::rhs resized xdot to " + std::to_string(self->xdot_scratch.size()) +
                          ", expected " + std::to_string(self->n));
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
      return -1;
    }
  }

  static int jacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix Jac, void* user_data, N_Vector, N_Vector,
                      N_Vector) {
    auto* self = static_cast<Impl*>(user_data);
    try {
      self->load(y);
      const sunrealtype* f = N_VGetArrayPointer(fy);
      for (int i = 0; i < self->n; ++i) self->xdot_scratch[i] = f[i];
      self->J_scratch.setZero();
      self->sys->jacobian(t, self->x_scratch, self->xdot_scratch, self->J_scratch);
      if (self->J_scratch.rows() != self->n || self->J_scratch.cols() != self->n)
        throw SolverError("ARKODE: OdeSystem::jacobian resized J");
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
      self->load(y);
      self->sys->roots(t, self->x_scratch, self->g_scratch);
      for (Eigen::Index i = 0; i < self->g_scratch.size(); ++i) gout[i] = self->g_scratch[i];
      return 0;
    } catch (...) {
      self->pending = std::current_exception();
      return -1;
    }
  }

  static void error_handler(int, const char* module, const char* function, char* msg, void* user_data) {
    auto* self = static_cast<Impl*>(user_data);
    try {
      self->last_message = std::string(module != nullptr ? module : "") + "::" + (function != nullptr ? function : "") +
                           ": " + (msg != nullptr ? msg : "");
    } catch (...) {
      // Never let an exception (bad_alloc) cross the C frames.
    }
  }

  /// Binds sys for one ARKODE call: its Jacobian and its root functions.
  void bind(const OdeSystem& s, bool with_roots) {
    if (failed) throw SolverError("ArkodeIntegrator: a previous failure requires reset()");
    if (s.size() != n)
      throw SolverError("ArkodeIntegrator: system size " + std::to_string(s.size()) + " != integrator size " +
                        std::to_string(n));
    const bool want_jacobian = s.has_jacobian();
    if (want_jacobian != jacobian_set) {
      check(ARKStepSetJacFn(mem, want_jacobian ? &Impl::jacobian : nullptr), "ARKStepSetJacFn");
      jacobian_set = want_jacobian;
    }
    const int count = with_roots ? s.root_count() : 0;
    if (count != roots_initialised) {
      check(ARKStepRootInit(mem, count, count > 0 ? &Impl::roots : nullptr), "ARKStepRootInit");
      if (count > 0) check(ARKStepSetNoInactiveRootWarn(mem), "ARKStepSetNoInactiveRootWarn");
      roots_initialised = count;
      g_scratch.resize(count);
    }
    sys = &s;
    pending = nullptr;
    last_message.clear();
    last_recoverable.clear();
  }

  /// After an ARKODE call: rethrows what a callback threw, checks the flag.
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

  void store() {
    const sunrealtype* d = N_VGetArrayPointer(y);
    for (int i = 0; i < n; ++i) x[i] = d[i];
    if (!x.allFinite()) {
      failed = true;
      throw SolverError("ArkodeIntegrator: non-finite state at t = " + std::to_string(t));
    }
  }
};

ArkodeIntegrator::ArkodeIntegrator(int n, const ArkodeSpec& spec) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (n < 1) throw SolverError("ArkodeIntegrator: state size must be >= 1, got " + std::to_string(n));
  const auto& methods = arkode_l_stable_methods();
  if (std::find(methods.begin(), methods.end(), spec.method) == methods.end()) {
    std::string list;
    for (const auto& name : methods) list += (list.empty() ? "" : ", ") + name;
    throw SolverError("ArkodeIntegrator: method '" + spec.method + "' is not one of ARKODE's L-stable DIRK tables (" +
                      list + ")");
  }
  if (!(spec.rtol >= 0.0) || !(spec.atol >= 0.0) || (spec.rtol == 0.0 && spec.atol == 0.0))
    throw SolverError("ArkodeIntegrator: tolerances must be >= 0 and not both 0");
  if (spec.max_num_steps < 1) throw SolverError("ArkodeIntegrator: max_num_steps must be >= 1");
  if (!(spec.max_internal_step >= 0.0)) throw SolverError("ArkodeIntegrator: max_internal_step must be >= 0");
  m.n = n;
  m.spec = spec;
  m.x = Eigen::VectorXd::Zero(n);
  m.x_scratch = Eigen::VectorXd::Zero(n);
  m.xdot_scratch = Eigen::VectorXd::Zero(n);
  m.J_scratch = Eigen::MatrixXd::Zero(n, n);

  m.check(SUNContext_Create(nullptr, &m.sunctx), "SUNContext_Create");
  m.y = N_VNew_Serial(n, m.sunctx);
  if (m.y == nullptr) m.fail("N_VNew_Serial", ARK_MEM_NULL);
  N_VConst(0.0, m.y);
  m.dky = N_VClone(m.y);
  if (m.dky == nullptr) m.fail("N_VClone", ARK_MEM_NULL);
  m.A = SUNDenseMatrix(n, n, m.sunctx);
  if (m.A == nullptr) m.fail("SUNDenseMatrix", ARK_MEM_NULL);
  m.LS = SUNLinSol_Dense(m.y, m.A, m.sunctx);
  if (m.LS == nullptr) m.fail("SUNLinSol_Dense", ARK_MEM_NULL);
  m.mem = ARKStepCreate(nullptr, &Impl::rhs, 0.0, m.y, m.sunctx);  // fully implicit: no explicit part
  if (m.mem == nullptr) m.fail("ARKStepCreate", ARK_MEM_NULL);
  m.check(ARKStepSetErrHandlerFn(m.mem, &Impl::error_handler, &m), "ARKStepSetErrHandlerFn");
  m.check(ARKStepSetUserData(m.mem, &m), "ARKStepSetUserData");
  m.check(ARKStepSStolerances(m.mem, spec.rtol, spec.atol), "ARKStepSStolerances");
  m.check(ARKStepSetLinearSolver(m.mem, m.LS, m.A), "ARKStepSetLinearSolver");
  m.check(ARKStepSetTableName(m.mem, spec.method.c_str(), "ARKODE_ERK_NONE"), "ARKStepSetTableName");
  // The Newton matrix I - γ h J is formed anew at every step (the Jacobian
  // itself is still reused): with ARKODE's default reuse over 20 steps, a step
  // shortened to land on a stop time accepted a Newton iterate 6e-7 away from
  // the solution at rtol 1e-10 (test_arkode: StopTimesKeepTheTolerance).
  m.check(ARKStepSetLSetupFrequency(m.mem, 1), "ARKStepSetLSetupFrequency");
  m.check(ARKStepSetMaxNumSteps(m.mem, spec.max_num_steps), "ARKStepSetMaxNumSteps");
  m.check(ARKStepSetMaxErrTestFails(m.mem, spec.max_error_test_failures), "ARKStepSetMaxErrTestFails");
  m.check(ARKStepSetMaxConvFails(m.mem, spec.max_convergence_failures), "ARKStepSetMaxConvFails");
  m.check(ARKStepSetMaxNonlinIters(m.mem, spec.max_nonlinear_iterations), "ARKStepSetMaxNonlinIters");
  m.check(ARKStepSetPredictorMethod(m.mem, spec.predictor), "ARKStepSetPredictorMethod");
  if (spec.max_internal_step > 0.0) m.check(ARKStepSetMaxStep(m.mem, spec.max_internal_step), "ARKStepSetMaxStep");
}

ArkodeIntegrator::~ArkodeIntegrator() = default;
ArkodeIntegrator::ArkodeIntegrator(ArkodeIntegrator&&) noexcept = default;
ArkodeIntegrator& ArkodeIntegrator::operator=(ArkodeIntegrator&&) noexcept = default;

void ArkodeIntegrator::reset(double t0, const Eigen::VectorXd& x0, double first_step) {
  Impl& m = *impl_;
  if (x0.size() != m.n)
    throw SolverError("ArkodeIntegrator::reset: x0 has size " + std::to_string(x0.size()) + ", expected " +
                      std::to_string(m.n));
  if (!x0.allFinite() || !std::isfinite(t0)) throw SolverError("ArkodeIntegrator::reset: non-finite t0 or x0");
  if (!(first_step >= 0.0)) throw SolverError("ArkodeIntegrator::reset: first_step must be >= 0");
  sunrealtype* d = N_VGetArrayPointer(m.y);
  for (int i = 0; i < m.n; ++i) d[i] = x0[i];
  m.last_message.clear();
  m.failed = true;  // until the reset succeeded
  m.check(ARKStepReset(m.mem, t0, m.y), "ARKStepReset");
  m.check(ARKStepSetInitStep(m.mem, first_step), "ARKStepSetInitStep");
  m.failed = false;
  m.t = t0;
  m.x = x0;
  ++m.resets;
}

IntegrationStep ArkodeIntegrator::step(const OdeSystem& sys, double t_stop) {
  Impl& m = *impl_;
  if (!std::isfinite(t_stop) || !(t_stop > m.t))
    throw SolverError("ArkodeIntegrator::step: t_stop " + std::to_string(t_stop) + " is not after the current time " +
                      std::to_string(m.t));
  m.bind(sys, true);
  int flag = ARKStepSetStopTime(m.mem, t_stop);
  if (flag < 0) {
    m.sys = nullptr;
    m.fail("ARKStepSetStopTime", flag);
  }
  sunrealtype tret = m.t;
  flag = ARKStepEvolve(m.mem, t_stop, m.y, &tret, ARK_ONE_STEP);
  m.unbind(flag, "ARKStepEvolve");
  IntegrationStep out;
  m.t = flag == ARK_TSTOP_RETURN ? t_stop : tret;
  out.t = m.t;
  out.reached_stop = flag == ARK_TSTOP_RETURN || m.t >= t_stop;
  m.store();
  if (flag == ARK_ROOT_RETURN) {
    std::vector<int> found(static_cast<std::size_t>(m.roots_initialised), 0);
    m.check(ARKStepGetRootInfo(m.mem, found.data()), "ARKStepGetRootInfo");
    out.roots = std::move(found);
    ++m.roots_located;
  }
  return out;
}

void ArkodeIntegrator::advance_to(const OdeSystem& sys, double t_end, Eigen::VectorXd& x_out) {
  Impl& m = *impl_;
  if (!std::isfinite(t_end) || t_end < m.t)
    throw SolverError("ArkodeIntegrator::advance_to: t_end " + std::to_string(t_end) +
                      " is before the current time " + std::to_string(m.t));
  if (t_end == m.t) {
    x_out = m.x;
    return;
  }
  m.bind(sys, false);
  int flag = ARKStepSetStopTime(m.mem, t_end);
  if (flag < 0) {
    m.sys = nullptr;
    m.fail("ARKStepSetStopTime", flag);
  }
  sunrealtype tret = m.t;
  flag = ARKStepEvolve(m.mem, t_end, m.y, &tret, ARK_NORMAL);
  m.unbind(flag, "ARKStepEvolve");
  if (flag != ARK_SUCCESS && flag != ARK_TSTOP_RETURN) m.fail("ARKStepEvolve", flag);
  m.t = t_end;
  m.store();
  x_out = m.x;
}

void ArkodeIntegrator::interpolate(const OdeSystem& sys, double t, Eigen::VectorXd& x_out) {
  Impl& m = *impl_;
  m.bind(sys, m.roots_initialised > 0);
  const int flag = ARKStepGetDky(m.mem, t, 0, m.dky);
  m.unbind(flag, "ARKStepGetDky");
  const sunrealtype* d = N_VGetArrayPointer(m.dky);
  x_out.resize(m.n);
  for (int i = 0; i < m.n; ++i) x_out[i] = d[i];
}

double ArkodeIntegrator::time() const { return impl_->t; }
const Eigen::VectorXd& ArkodeIntegrator::state() const { return impl_->x; }
int ArkodeIntegrator::size() const { return impl_->n; }

double ArkodeIntegrator::last_step() const {
  sunrealtype h = 0.0;
  if (ARKStepGetLastStep(impl_->mem, &h) < 0) return 0.0;
  return h;
}

IntegratorStatistics ArkodeIntegrator::statistics() const {
  const Impl& m = *impl_;
  IntegratorStatistics s;
  long fe = 0, fi = 0;
  ARKStepGetNumSteps(m.mem, &s.steps);
  ARKStepGetNumRhsEvals(m.mem, &fe, &fi);
  s.rhs_evaluations = fe + fi;
  ARKStepGetNumJacEvals(m.mem, &s.jacobian_evaluations);
  ARKStepGetNumNonlinSolvIters(m.mem, &s.nonlinear_iterations);
  ARKStepGetNumErrTestFails(m.mem, &s.error_test_failures);
  ARKStepGetNumNonlinSolvConvFails(m.mem, &s.convergence_failures);
  s.recoverable_rhs_failures = m.recoverable;
  s.roots_located = m.roots_located;
  s.resets = m.resets;
  return s;
}

}  // namespace resbed
