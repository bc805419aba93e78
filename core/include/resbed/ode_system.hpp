/// @file ode_system.hpp
/// The right-hand side of an explicit first-order ODE  x'(t) = f(t, x),
/// as consumed by CvodeIntegrator. Pure interface: no state, no I/O.
#pragma once

#include <Eigen/Dense>

namespace resbed {

/// An explicit ODE  x'(t) = f(t, x(t)),  x in R^n.
///
/// Implementations must be deterministic functions of (t, x): the integrator
/// may evaluate rhs() at any t inside the current interval, in any order,
/// and more than once at the same point (difference-quotient Jacobians).
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;

  /// State dimension n (>= 1), constant for the lifetime of the object.
  virtual int size() const = 0;

  /// Evaluates xdot = f(t, x).
  /// @param t     time [s]
  /// @param x     state, size() entries
  /// @param xdot  output, already sized size(); must be fully overwritten
  /// May throw; the integrator propagates the exception to its caller.
  virtual void rhs(double t, const Eigen::VectorXd& x, Eigen::VectorXd& xdot) const = 0;
};

}  // namespace resbed
