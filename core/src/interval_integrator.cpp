/// @file interval_integrator.cpp
/// ERKStep (SUNDIALS ARKODE) for the non-stiff intervals, CvodeIntegrator (BDF 1-2)
/// for the stiff ones. All SUNDIALS types stay in this file.
#include "resbed/interval_integrator.hpp"

#include <arkode/arkode.h>
#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cmath>
#include <cstdlib>
#include <exception>
#include <string>

#include "resbed/cvode_integrator.hpp"
#include "resbed/errors.hpp"

namespace resbed {

struct IntervalIntegrator::Impl {
  int n = 0;
  IntegratorSpec spec;
  int explicit_step_limit = 100, explicit_retry_after = 50;
  SUNContext sunctx = nullptr;
  N_Vector y = nullptr;
  void* erk = nullptr;
  bool erk_started = false;
  double last_explicit_step = 0.0;
  int stiff_intervals_left = 0;  ///< intervals to integrate implicitly before the explicit method is tried again
  std::unique_ptr<CvodeIntegrator> implicit;
  Statistics stats;

  // During an ERKStep call:
  const OdeSystem* sys = nullptr;
  std::exception_ptr pending;
  Eigen::VectorXd x_scratch, xdot_scratch;

  ~Impl() {
    if (erk != nullptr) ERKStepFree(&erk);
    if (y != nullptr) N_VDestroy(y);
    if (sunctx != nullptr) SUNContext_Free(&sunctx);
  }

  static int rhs(sunrealtype t, N_Vector yv, N_Vector ydot, void* user_data) {
    auto* self = static_cast<Impl*>(user_data);
    try {
      const sunrealtype* d = N_VGetArrayPointer(yv);
      for (int i = 0; i < self->n; ++i) self->x_scratch[i] = d[i];
      if (!self->x_scratch.allFinite()) return 1;
      self->xdot_scratch.setZero();
      self->sys->rhs(t, self->x_scratch, self->xdot_scratch);
      if (self->xdot_scratch.size() != self->n) throw SolverError("IntervalIntegrator: OdeSystem::rhs resized xdot");
      if (!self->xdot_scratch.allFinite()) return 1;
      sunrealtype* out = N_VGetArrayPointer(ydot);
      for (int i = 0; i < self->n; ++i) out[i] = self->xdot_scratch[i];
      return 0;
    } catch (const NonFiniteError&) {
      return 1;  // recoverable; the implicit method reports it if it persists
    } catch (...) {
      self->pending = std::current_exception();
      return -1;
    }
  }

  static void quiet(int, const char*, const char*, char*, void*) {}  // an explicit failure is not an error: the implicit method follows

  void check(int flag, const char* function) {
    if (flag < 0) throw SolverError(std::string("IntervalIntegrator: ") + function + " returned " + std::to_string(flag));
  }

  /// The explicit attempt; false if the interval is stiff (too many steps) or the method failed.
  bool try_explicit(const OdeSystem& s, double t0, const Eigen::VectorXd& x0, double t1, Eigen::VectorXd& x1) {
    sunrealtype* d = N_VGetArrayPointer(y);
    for (int i = 0; i < n; ++i) d[i] = x0[i];
    check(ERKStepReset(erk, t0, y), "ERKStepReset");
    check(ERKStepSetInitStep(erk, last_explicit_step > 0.0 ? std::min(last_explicit_step, t1 - t0) : 0.0),
          "ERKStepSetInitStep");
    check(ERKStepSetStopTime(erk, t1), "ERKStepSetStopTime");
    long steps_before = 0, rhs_before = 0;
    ERKStepGetNumSteps(erk, &steps_before);
    ERKStepGetNumRhsEvals(erk, &rhs_before);
    sys = &s;
    pending = nullptr;
    sunrealtype tret = t0;
    const int flag = ERKStepEvolve(erk, t1, y, &tret, ARK_NORMAL);
    sys = nullptr;
    long steps_after = 0, rhs_after = 0;
    ERKStepGetNumSteps(erk, &steps_after);
    ERKStepGetNumRhsEvals(erk, &rhs_after);
    stats.explicit_steps += steps_after - steps_before;
    stats.explicit_rhs_evaluations += rhs_after - rhs_before;
    if (pending) {
      std::exception_ptr e = std::move(pending);
      pending = nullptr;
      std::rethrow_exception(e);
    }
    if (flag < 0) return false;  // ARK_TOO_MUCH_WORK (stiff) or a failure: the implicit method takes the interval
    x1.resize(n);
    for (int i = 0; i < n; ++i) x1[i] = d[i];
    if (!x1.allFinite()) return false;
    sunrealtype h = 0.0;
    if (ERKStepGetLastStep(erk, &h) >= 0 && h > 0.0) last_explicit_step = h;
    return true;
  }
};

IntervalIntegrator::IntervalIntegrator(int n, const IntegratorSpec& spec, int explicit_step_limit,
                                       int explicit_retry_after)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (explicit_step_limit < 1 || explicit_retry_after < 1)
    throw SolverError("IntervalIntegrator: explicit_step_limit and explicit_retry_after must be >= 1");
  m.implicit = std::make_unique<CvodeIntegrator>(n, spec, CvodeOptions{2, false, 3, 7, 10});  // checks n and spec
  m.n = n;
  m.spec = spec;
  m.explicit_step_limit = explicit_step_limit;
  m.explicit_retry_after = explicit_retry_after;
  m.x_scratch = Eigen::VectorXd::Zero(n);
  m.xdot_scratch = Eigen::VectorXd::Zero(n);
  m.check(SUNContext_Create(nullptr, &m.sunctx), "SUNContext_Create");
  m.y = N_VNew_Serial(n, m.sunctx);
  if (m.y == nullptr) throw SolverError("IntervalIntegrator: N_VNew_Serial failed");
  N_VConst(0.0, m.y);
  m.erk = ERKStepCreate(&Impl::rhs, 0.0, m.y, m.sunctx);
  if (m.erk == nullptr) throw SolverError("IntervalIntegrator: ERKStepCreate failed");
  m.check(ERKStepSetErrHandlerFn(m.erk, &Impl::quiet, &m), "ERKStepSetErrHandlerFn");
  m.check(ERKStepSetUserData(m.erk, &m), "ERKStepSetUserData");
  m.check(ERKStepSetTableName(m.erk, "ARKODE_DORMAND_PRINCE_7_4_5"), "ERKStepSetTableName");
  m.check(ERKStepSStolerances(m.erk, spec.rtol, spec.atol), "ERKStepSStolerances");
  m.check(ERKStepSetMaxNumSteps(m.erk, explicit_step_limit), "ERKStepSetMaxNumSteps");
  if (spec.max_internal_step > 0.0) m.check(ERKStepSetMaxStep(m.erk, spec.max_internal_step), "ERKStepSetMaxStep");
}

IntervalIntegrator::~IntervalIntegrator() = default;
IntervalIntegrator::IntervalIntegrator(IntervalIntegrator&&) noexcept = default;
IntervalIntegrator& IntervalIntegrator::operator=(IntervalIntegrator&&) noexcept = default;

void IntervalIntegrator::advance(const OdeSystem& sys, double t0, const Eigen::VectorXd& x0, double t1,
                                 Eigen::VectorXd& x1) {
  Impl& m = *impl_;
  if (sys.size() != m.n || x0.size() != m.n) throw SolverError("IntervalIntegrator::advance: wrong sizes");
  if (!(t1 > t0) || !std::isfinite(t0) || !std::isfinite(t1))
    throw SolverError("IntervalIntegrator::advance: need finite t1 > t0");
  if (!x0.allFinite()) throw SolverError("IntervalIntegrator::advance: non-finite x0");
  ++m.stats.intervals;
  if (m.stiff_intervals_left == 0) {
    if (m.try_explicit(sys, t0, x0, t1, x1)) {
      ++m.stats.explicit_intervals;
      return;
    }
    m.stiff_intervals_left = m.explicit_retry_after;
  }
  --m.stiff_intervals_left;
  ++m.stats.implicit_intervals;
  m.implicit->reset(t0, x0);
  m.implicit->advance_to(sys, t1, x1);
}

const IntervalIntegrator::Statistics& IntervalIntegrator::statistics() const { return impl_->stats; }

}  // namespace resbed
