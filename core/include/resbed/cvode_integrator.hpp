/// @file cvode_integrator.hpp
/// RAII wrapper of SUNDIALS 6.4 CVODE (BDF, Newton iteration with a dense
/// direct linear solver and difference-quotient Jacobian) for OdeSystem.
///
/// The integrator owns the solver state only; the ODE is passed to each
/// advance_to() call, so a model can stay const while the piecewise-constant
/// inputs held over a sample interval live in the OdeSystem adapter.
#pragma once

#include <Eigen/Dense>
#include <memory>

#include "resbed/ode_system.hpp"
#include "resbed/integrator_spec.hpp"
#include "resbed/stepping_integrator.hpp"

namespace resbed {

/// Integrates x' = f(t, x) with CVODE over consecutive intervals
/// [t_0, t_1], [t_1, t_2], ... without re-initialisation between them
/// (the BDF history is kept; a discontinuity of f at t_k caused by inputs
/// held piecewise constant is handled by CVODE's local error control).
///
/// Every interval ends exactly at its t_end: CVODE is run in CV_NORMAL mode
/// with tstop = t_end, so no internal step ever crosses a sample instant and
/// f is never evaluated beyond it.
///
/// Tolerances: scalar relative IntegratorSpec::rtol and absolute
/// IntegratorSpec::atol; at most IntegratorSpec::max_num_steps internal steps
/// per advance_to() call; internal step size bounded by
/// IntegratorSpec::max_internal_step (0: unbounded, the CVODE default).
///
/// Every SUNDIALS return code is checked; failures throw SolverError whose
/// message names the SUNDIALS function, its return code, the CVODE flag name
/// and CVODE's own diagnostic text. A right-hand side that throws
/// NonFiniteError, returns non-finite entries or is asked for a non-finite
/// trial state is reported to CVODE as recoverable (it cuts the step and
/// retries); the last such message is appended when CVODE finally fails.
/// Any other exception thrown by OdeSystem::rhs() is caught inside the C
/// callback (it never crosses the C frames), CVODE is told the failure is
/// unrecoverable, and the original exception is rethrown from advance_to().
/// After any failure the integrator must be reset().
///
/// As a SteppingIntegrator (the sample-free reference) it also takes one
/// internal step at a time (CV_ONE_STEP), locates the roots of the system,
/// interpolates from its Nordsieck history, uses the system's exact Jacobian
/// when it has one, and may cap the BDF order (CvodeOptions).
///
/// Not copyable, movable; not thread-safe (one instance per thread).

/// BDF options beyond IntegratorSpec (the plant keeps CVODE's defaults).
struct CvodeOptions {
  int max_order = 5;                       ///< 1..5; 1 and 2 are A-stable
  bool stability_limit_detection = false;  ///< CVodeSetStabLimDet (acts at orders >= 3)
  int max_nonlinear_iterations = 3;        ///< CVodeSetMaxNonlinIters
  int max_error_test_failures = 7;         ///< CVodeSetMaxErrTestFails
  int max_convergence_failures = 10;       ///< CVodeSetMaxConvFails
};

class CvodeIntegrator final : public SteppingIntegrator {
 public:
  /// Creates the SUNDIALS context, vectors, matrix, linear solver and CVODE
  /// memory for an n-dimensional ODE. The integrator starts at t = 0, x = 0.
  /// @pre n >= 1, rtol >= 0, atol >= 0 (not both 0), max_num_steps >= 1,
  ///      max_internal_step >= 0. Violations throw SolverError.
  CvodeIntegrator(int n, const IntegratorSpec& spec);
  /// @pre options.max_order in 1..5 (SolverError otherwise).
  CvodeIntegrator(int n, const IntegratorSpec& spec, const CvodeOptions& options);
  ~CvodeIntegrator() override;

  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;
  CvodeIntegrator(CvodeIntegrator&& other) noexcept;
  CvodeIntegrator& operator=(CvodeIntegrator&& other) noexcept;

  /// Restarts the integration at (t0, x0) (CVodeReInit); clears the BDF
  /// history and any previous failure.
  /// @pre x0.size() == size(), x0 finite.
  void reset(double t0, const Eigen::VectorXd& x0);
  /// The same with a first internal step to try (0: CVODE's estimate).
  void reset(double t0, const Eigen::VectorXd& x0, double first_step) override;

  /// Integrates sys from time() to exactly t_end and writes x(t_end) to
  /// x_out (resized to size()). t_end == time() returns the current state
  /// without calling CVODE.
  /// @pre sys.size() == size(), t_end >= time().
  /// @throws SolverError on any CVODE failure or precondition violation;
  ///         rethrows whatever sys.rhs() threw.
  void advance_to(const OdeSystem& sys, double t_end, Eigen::VectorXd& x_out);

  /// One internal step (CV_ONE_STEP with tstop), locating the roots of sys;
  /// see SteppingIntegrator::step().
  IntegrationStep step(const OdeSystem& sys, double t_stop) override;
  /// CVodeGetDky (k = 0) at t within the last step.
  void interpolate(const OdeSystem& sys, double t, Eigen::VectorXd& x_out) override;
  double last_step() const override;
  IntegratorStatistics statistics() const override;

  /// Current time [s] (the last t_end reached, or t0 after reset()).
  double time() const override;
  /// The state at time().
  const Eigen::VectorXd& state() const override;
  int size() const;

  /// Cumulative number of internal CVODE steps since the last reset().
  long num_steps() const;
  /// Cumulative number of right-hand side evaluations since the last reset().
  long num_rhs_evals() const;

 private:
  struct Impl;  ///< SUNDIALS objects; keeps SUNDIALS headers out of this one
  std::unique_ptr<Impl> impl_;
};

}  // namespace resbed
