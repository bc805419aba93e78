/// @file stepping_integrator.hpp
/// An integrator driven one internal step at a time, for hybrid systems
/// (the sample-free reference, reference_loop.hpp): it locates the zero
/// crossings of the system's root functions, interpolates inside its last
/// step (dense output), uses the system's exact Jacobian when it has one, and
/// is restarted at every event. Two implementations, both SUNDIALS:
///
///   ArkodeIntegrator  ARKODE's L-stable diagonally implicit Runge-Kutta tables
///                     (one-step: a restart costs nothing);
///   CvodeIntegrator   CVODE's BDF, here with its order capped (orders 1-2 are
///                     A-stable; 3-5 are not and need stability-limit detection).
///
/// make_stepping_integrator() picks one by the method's name.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "resbed/ode_system.hpp"

namespace resbed {

/// What one step() did.
struct IntegrationStep {
  double t = 0.0;             ///< the end of the step, t_stop, or the located root
  bool reached_stop = false;
  /// Per root function: +1 rising zero crossing located at t, -1 falling, 0
  /// none. Empty unless a root was located.
  std::vector<int> roots;
};

/// Counters since construction (cumulative over restarts).
struct IntegratorStatistics {
  long steps = 0, rhs_evaluations = 0, jacobian_evaluations = 0, nonlinear_iterations = 0;
  long error_test_failures = 0, convergence_failures = 0, recoverable_rhs_failures = 0, roots_located = 0;
  long resets = 0;
};

class SteppingIntegrator {
 public:
  virtual ~SteppingIntegrator() = default;
  /// Restarts at (t0, x0) (an event happened, or the right-hand side jumps at
  /// t0). @param first_step the first internal step to try [s] (0: the integrator's estimate).
  virtual void reset(double t0, const Eigen::VectorXd& x0, double first_step) = 0;
  /// One internal step of sys from time(), never beyond t_stop; returns at the
  /// step's end, at t_stop, or at the first root located inside the step (the
  /// state is then the interpolant at the root). @pre t_stop > time().
  virtual IntegrationStep step(const OdeSystem& sys, double t_stop) = 0;
  /// The dense output of the last step at t (within it), x_out resized.
  virtual void interpolate(const OdeSystem& sys, double t, Eigen::VectorXd& x_out) = 0;
  virtual double time() const = 0;
  virtual const Eigen::VectorXd& state() const = 0;
  /// The last internal step taken [s] (0 before the first).
  virtual double last_step() const = 0;
  virtual IntegratorStatistics statistics() const = 0;
};

/// The settings of a stepping integrator (`resbed reference --method ...`).
struct SteppingIntegratorSpec {
  /// An L-stable ARKODE DIRK table (arkode_l_stable_methods()), or
  /// "CVODE_BDF_<q>" for CVODE's BDF capped at order q (1 or 2: A-stable;
  /// 3..5 with stability-limit detection).
  std::string method = "CVODE_BDF_2";
  double rtol = 1e-6;
  double atol = 1e-9;
  long max_num_steps = 1000000;    ///< internal steps per call
  double max_internal_step = 0.0;  ///< [s]; 0: unbounded
  int max_error_test_failures = 50;
  int max_convergence_failures = 50;
  int max_nonlinear_iterations = 10;  ///< Newton iterations per stage or step (SUNDIALS' default: 3)
  int predictor = 1;                  ///< ARKODE stage predictor (1: maximum order)
};

/// Every method name make_stepping_integrator() accepts.
std::vector<std::string> stepping_integrator_methods();

/// @throws SolverError for an unknown method or bad settings.
std::unique_ptr<SteppingIntegrator> make_stepping_integrator(int n, const SteppingIntegratorSpec& spec);

}  // namespace resbed
