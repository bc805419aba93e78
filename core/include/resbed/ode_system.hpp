/// @file ode_system.hpp
/// The right-hand side of an explicit first-order ODE  x'(t) = f(t, x),
/// as consumed by CvodeIntegrator and ArkodeIntegrator, with two optional
/// parts the implicit integrators use: the exact Jacobian ∂f/∂x and root
/// functions g(t, x) whose zero crossings are events to be located.
/// Pure interface: no state, no I/O.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <string>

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
  /// May throw. resbed::NonFiniteError means "f cannot be evaluated at this
  /// trial point" (an overflow): the integrators treat it as recoverable and
  /// retry with a smaller step. Anything else ends the integration and is
  /// rethrown to the integrator's caller.
  virtual void rhs(double t, const Eigen::VectorXd& x, Eigen::VectorXd& xdot) const = 0;

  /// Whether jacobian() is implemented (otherwise the integrators use
  /// difference quotients of rhs()).
  virtual bool has_jacobian() const { return false; }
  /// The exact Jacobian J = ∂f/∂x at (t, x), with xdot = f(t, x) already
  /// evaluated there. @pre has_jacobian(); J is sized n x n and must be
  /// fully overwritten. May throw as rhs() does.
  virtual void jacobian(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& xdot, Eigen::MatrixXd& J) const {
    (void)t;
    (void)x;
    (void)xdot;
    (void)J;
  }

  /// The name of state entry i (0-based) in a failure's message: a plant's
  /// state name, "agent-2.psi". Default "entry <i+1>".
  virtual std::string entry_name(int i) const { return "entry " + std::to_string(i + 1); }

  /// Number of root functions (0: none). Only ArkodeIntegrator::step() locates roots.
  virtual int root_count() const { return 0; }
  /// g(t, x), root_count() entries; a sign change of g_i is an event.
  virtual void roots(double t, const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> g) const {
    (void)t;
    (void)x;
    (void)g;
  }
};

/// "<name> = <value>" of the first entry of v that is not finite, named by
/// sys.entry_name() (prefix: e.g. "d" for a derivative, "d<name>/dt"); ""
/// if every entry is finite. For the integrators' failure messages.
inline std::string first_non_finite(const OdeSystem& sys, const Eigen::VectorXd& v, bool derivative = false) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) {
      const std::string name = sys.entry_name(static_cast<int>(i));
      return (derivative ? "d" + name + "/dt" : name) + " = " + (std::isnan(v[i]) ? "nan" : v[i] > 0 ? "inf" : "-inf");
    }
  return "";
}

}  // namespace resbed
