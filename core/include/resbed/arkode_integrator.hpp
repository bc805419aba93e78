/// @file arkode_integrator.hpp
/// RAII wrapper of SUNDIALS 6.4 ARKODE (ARKStep) as a fully implicit,
/// L-stable diagonally implicit Runge-Kutta integrator for stiff OdeSystems
/// whose solutions have violent transients: Newton iteration with a dense
/// direct linear solver and the system's exact Jacobian (OdeSystem::jacobian;
/// difference quotients only when it provides none), root finding on the
/// system's root functions, and recoverable right-hand-side failures.
///
/// Why this integrator next to CvodeIntegrator: CVODE's BDF methods of order
/// 3-5 are not A-stable, and near eigenvalues of ~-1e12 that sweep across
/// the complex plane within microseconds (chapter 6's Nussbaum transient)
/// BDF stalls; an L-stable one-step method damps the stiff modes at any step
/// size, and restarts (after an event or at every sample instant) cost it
/// nothing, since it keeps no history.
///
/// Methods: the L-stable, stiffly accurate DIRK tables of ARKODE, by their
/// ARKODE name (kLStableMethods); anything else is refused, because an
/// A-stable-only table does not damp the stiff modes. Tolerances: scalar
/// relative rtol and absolute atol; at most max_num_steps internal steps per
/// step()/advance_to() call; internal steps at most max_internal_step
/// (0: unbounded).
///
/// Failures: every SUNDIALS return code is checked and turned into a
/// SolverError naming the function, the flag and ARKODE's own diagnostic.
/// A right-hand side that throws NonFiniteError, or returns non-finite
/// entries, or is asked for a non-finite trial state, is reported to ARKODE
/// as recoverable (it cuts the step and tries again); the message of the last
/// such failure is appended when the integration finally fails. Any other
/// exception of the right-hand side, the Jacobian or a root function is
/// caught inside the C callback, reported as unrecoverable and rethrown from
/// the call that integrated. After any failure the integrator must be reset().
///
/// Not copyable, movable; not thread-safe (one instance per thread).
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "resbed/ode_system.hpp"
#include "resbed/stepping_integrator.hpp"

namespace resbed {

struct ArkodeSpec {
  /// An ARKODE DIRK table name from kLStableMethods.
  std::string method = "ARKODE_ESDIRK547L2SA2_7_4_5";
  double rtol = 1e-6;
  double atol = 1e-9;
  long max_num_steps = 1000000;    ///< internal steps per call (>= 1)
  double max_internal_step = 0.0;  ///< [s]; 0: unbounded
  int max_error_test_failures = 50;
  int max_convergence_failures = 50;
  /// Newton iterations per stage before a convergence failure cuts the step
  /// (ARKODE's default is 3).
  int max_nonlinear_iterations = 3;
  /// ARKODE's stage predictor (ARKStepSetPredictorMethod): 0 trivial, 1 maximum order, ...
  int predictor = 0;
};

/// The L-stable DIRK tables ARKODE 5.4 (SUNDIALS 6.4) ships, by name.
const std::vector<std::string>& arkode_l_stable_methods();

class ArkodeIntegrator final : public SteppingIntegrator {
 public:
  /// Creates the SUNDIALS context, vectors, matrix, linear solver and ARKStep
  /// memory for an n-dimensional ODE, at t = 0, x = 0.
  /// @pre n >= 1, spec.method in arkode_l_stable_methods(), rtol, atol >= 0
  ///      (not both 0), max_num_steps >= 1, max_internal_step >= 0; else SolverError.
  ArkodeIntegrator(int n, const ArkodeSpec& spec);
  ~ArkodeIntegrator();
  ArkodeIntegrator(const ArkodeIntegrator&) = delete;
  ArkodeIntegrator& operator=(const ArkodeIntegrator&) = delete;
  ArkodeIntegrator(ArkodeIntegrator&& other) noexcept;
  ArkodeIntegrator& operator=(ArkodeIntegrator&& other) noexcept;

  /// Restarts at (t0, x0) (ARKStepReset): the next step starts afresh (an
  /// event or a jump of the right-hand side happened at t0). Clears any failure.
  /// @param first_step the first internal step to try [s] (0: ARKODE's estimate).
  /// @pre x0.size() == size(), x0 and t0 finite.
  void reset(double t0, const Eigen::VectorXd& x0, double first_step = 0.0) override;

  using StepOutcome = IntegrationStep;
  using Statistics = IntegratorStatistics;

  /// One internal step (ARK_ONE_STEP with tstop); see SteppingIntegrator::step().
  /// @throws SolverError on an ARKODE failure; rethrows what sys threw.
  IntegrationStep step(const OdeSystem& sys, double t_stop) override;

  /// Integrates sys to exactly t_end (no roots are located) and writes x(t_end).
  /// t_end == time() returns the current state.
  void advance_to(const OdeSystem& sys, double t_end, Eigen::VectorXd& x_out);

  /// The dense-output interpolant of the last step at t (ARKStepGetDky,
  /// k = 0). ARKODE's Hermite interpolant may evaluate the right-hand side at
  /// the step's end, hence sys (the system of that step).
  /// @pre t within the last internal step [time() − last_step(), time()].
  void interpolate(const OdeSystem& sys, double t, Eigen::VectorXd& x_out) override;

  double time() const override;
  const Eigen::VectorXd& state() const override;
  int size() const;
  double last_step() const override;
  IntegratorStatistics statistics() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace resbed
