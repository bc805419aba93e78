/// @file interval_integrator.hpp
/// Integrates an OdeSystem over sample intervals [t_k, t_{k+1}] whose inputs
/// are held (so the right-hand side jumps at every t_k and every interval
/// starts afresh), as a sampled-data agent does between its samples:
///
///   1. an explicit embedded Runge-Kutta method (ARKODE ERKStep,
///      Dormand-Prince 5(4)), started with the last interval's step, which
///      for a smooth, non-stiff interval of a few milliseconds takes one or
///      two steps and no linear algebra at all;
///   2. if it needs more than `explicit_step_limit` steps for the interval
///      (its step is then limited by stability, not accuracy: the interval
///      is stiff), or fails, the interval again from its start with CVODE's
///      BDF at the A-stable orders 1-2 (difference-quotient or the system's
///      exact Jacobian), which the run keeps using while intervals stay stiff
///      and leaves after `explicit_retry_after` intervals to try again.
///
/// Both restart at t_k (the held inputs jump), which costs a one-step method
/// nothing; the result of an interval depends only on (t_k, x_k, the system)
/// and the integrator's deterministic choice, so runs are bit-identical.
/// Tolerances and the limit on internal steps per interval are the
/// IntegratorSpec's (the scenario's `integrator:`). Failures throw
/// SolverError (the message of the implicit attempt, which names the last
/// recoverable right-hand-side failure); a NonFiniteError of the system is
/// recoverable in both.
///
/// Not copyable, movable; not thread-safe.
#pragma once

#include <Eigen/Dense>
#include <memory>

#include "resbed/integrator_spec.hpp"
#include "resbed/ode_system.hpp"

namespace resbed {

class IntervalIntegrator {
 public:
  struct Statistics {
    long intervals = 0, explicit_intervals = 0, implicit_intervals = 0;
    long explicit_steps = 0, explicit_rhs_evaluations = 0;
  };

  /// @pre n >= 1, spec valid as for CvodeIntegrator, explicit_step_limit >= 1.
  IntervalIntegrator(int n, const IntegratorSpec& spec, int explicit_step_limit = 100, int explicit_retry_after = 50);
  ~IntervalIntegrator();
  IntervalIntegrator(IntervalIntegrator&&) noexcept;
  IntervalIntegrator& operator=(IntervalIntegrator&&) noexcept;

  /// x(t1) of sys from x(t0) = x0. @pre t1 > t0, x0 finite of size n.
  void advance(const OdeSystem& sys, double t0, const Eigen::VectorXd& x0, double t1, Eigen::VectorXd& x1);

  const Statistics& statistics() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace resbed
