// ArkodeIntegrator (L-stable ESDIRK, exact Jacobian, roots, recoverable
// right-hand-side failures) against closed-form solutions and its failure paths.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <unsupported/Eigen/MatrixFunctions>

#include "resbed/arkode_integrator.hpp"
#include "resbed/errors.hpp"

namespace resbed {
namespace {

ArkodeSpec tight() {
  ArkodeSpec s;
  s.rtol = 1e-10;
  s.atol = 1e-12;
  return s;
}

// x' = A x with its exact Jacobian (optional) and a count of Jacobian calls.
class Linear final : public OdeSystem {
 public:
  Linear(Eigen::MatrixXd A, bool exact) : A_(std::move(A)), exact_(exact) {}
  int size() const override { return static_cast<int>(A_.rows()); }
  void rhs(double, const Eigen::VectorXd& x, Eigen::VectorXd& xdot) const override { xdot = A_ * x; }
  bool has_jacobian() const override { return exact_; }
  void jacobian(double, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::MatrixXd& J) const override {
    ++calls;
    J = A_;
  }
  mutable int calls = 0;

 private:
  Eigen::MatrixXd A_;
  bool exact_;
};

TEST(Arkode, StiffLinearSystemMatchesTheMatrixExponential) {
  // Eigenvalues -1 and -1e9: a step of 0.1 s is 1e8 times the fast time
  // constant; an L-stable method damps the fast mode and keeps the slow one.
  Eigen::MatrixXd A(2, 2);
  A << -1.0, 0.0, 1e9 - 1.0, -1e9;
  ArkodeSpec spec;
  spec.rtol = 1e-8;
  spec.atol = 1e-10;
  for (bool exact : {true, false}) {
    Linear sys(A, exact);
    ArkodeIntegrator integ(2, spec);
    const Eigen::Vector2d x0(1.0, 3.0);
    integ.reset(0.0, x0);
    Eigen::VectorXd x;
    integ.advance_to(sys, 2.0, x);
    const Eigen::VectorXd expected = (A * 2.0).exp() * x0;
    EXPECT_NEAR(x[0], expected[0], 1e-6) << "exact Jacobian " << exact;
    EXPECT_NEAR(x[1], expected[1], 1e-6) << "exact Jacobian " << exact;
    EXPECT_EQ(integ.time(), 2.0);
    if (exact) EXPECT_GT(sys.calls, 0);
    // An explicit method would need ~1e9 steps (|λ h| <= O(1) for λ = -1e9 over 2 s).
    EXPECT_LT(integ.statistics().steps, 20000) << "the fast mode must not limit the step size";
  }
}

// x' = -x to stop times that shorten the last step, for every method: the
// result keeps the tolerance (with ARKODE's default Newton-matrix reuse, the
// last step to t = 1 had an error of 6e-7 at rtol 1e-10 with SDIRK_5_3_4, and
// 8e-6 with ESDIRK547L2SA2 after three recoverable failures).
TEST(Arkode, StopTimesKeepTheTolerance) {
  Eigen::MatrixXd A(1, 1);
  A << -1.0;
  for (const std::string& method : arkode_l_stable_methods())
    for (double stop : {0.99, 1.0, 1.01, 2.0}) {
      Linear sys(A, true);
      ArkodeSpec s = tight();
      s.method = method;
      ArkodeIntegrator integ(1, s);
      integ.reset(0.0, Eigen::VectorXd::Ones(1));
      Eigen::VectorXd x;
      integ.advance_to(sys, stop, x);
      EXPECT_NEAR(x[0], std::exp(-stop), 2e-8) << method << " to " << stop;  // global error of ~1e3 steps at rtol 1e-10
    }
}

TEST(Arkode, RefusesMethodsThatAreNotLStable) {
  ArkodeSpec s;
  s.method = "ARKODE_BILLINGTON_3_3_2";  // A-stable, not L-stable
  EXPECT_THROW(ArkodeIntegrator(2, s), SolverError);
  s.method = "no such table";
  EXPECT_THROW(ArkodeIntegrator(2, s), SolverError);
  for (const std::string& name : arkode_l_stable_methods()) {
    ArkodeSpec ok;
    ok.method = name;
    EXPECT_NO_THROW(ArkodeIntegrator(2, ok)) << name;
  }
}

// x' = 1, root g = x - 0.25 - k/2 for the k-th crossing (a moving threshold, like an event trigger).
class Ramp final : public OdeSystem {
 public:
  int size() const override { return 1; }
  void rhs(double, const Eigen::VectorXd&, Eigen::VectorXd& xdot) const override { xdot[0] = 1.0; }
  int root_count() const override { return 1; }
  void roots(double, const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> g) const override {
    g[0] = x[0] - threshold;
  }
  double threshold = 0.25;
};

TEST(Arkode, LocatesRootsAndStopsExactlyAtTheStopTime) {
  Ramp sys;
  ArkodeIntegrator integ(1, tight());
  integ.reset(0.0, Eigen::VectorXd::Zero(1));
  std::vector<double> found;
  while (integ.time() < 1.6) {
    const auto step = integ.step(sys, 1.6);
    if (!step.roots.empty()) {
      ASSERT_EQ(step.roots.size(), 1u);
      EXPECT_EQ(step.roots[0], 1);  // rising
      found.push_back(step.t);
      sys.threshold += 0.5;
      integ.reset(step.t, integ.state());
    }
    if (step.reached_stop) EXPECT_EQ(step.t, 1.6);
  }
  ASSERT_EQ(found.size(), 3u);
  EXPECT_NEAR(found[0], 0.25, 1e-9);
  EXPECT_NEAR(found[1], 0.75, 1e-9);
  EXPECT_NEAR(found[2], 1.25, 1e-9);
  EXPECT_EQ(integ.time(), 1.6);
  EXPECT_NEAR(integ.state()[0], 1.6, 1e-9);
}

TEST(Arkode, InterpolatesInsideTheLastStep) {
  Eigen::MatrixXd A(1, 1);
  A << -2.0;
  Linear sys(A, true);
  ArkodeIntegrator integ(1, tight());
  integ.reset(0.0, Eigen::VectorXd::Ones(1), 0.05);
  const auto step = integ.step(sys, 1.0);
  ASSERT_GT(step.t, 0.0);
  Eigen::VectorXd mid;
  integ.interpolate(sys, 0.5 * step.t, mid);
  EXPECT_NEAR(mid[0], std::exp(-2.0 * 0.5 * step.t), 1e-7);
}

// x' = -x, whose right-hand side "overflows" (NonFiniteError) at the first
// few trial points beyond t = 0.5: the integrator must cut its step and go on.
class OverflowsAtFirst final : public OdeSystem {
 public:
  int size() const override { return 1; }
  void rhs(double t, const Eigen::VectorXd& x, Eigen::VectorXd& xdot) const override {
    if (t > 0.5 && failures_left > 0) {
      --failures_left;
      throw NonFiniteError("overflow at t = " + std::to_string(t));
    }
    xdot[0] = -x[0];
  }
  mutable int failures_left = 3;
};

TEST(Arkode, ANonFiniteTrialPointIsRecoverable) {
  OverflowsAtFirst sys;
  ArkodeIntegrator integ(1, tight());
  integ.reset(0.0, Eigen::VectorXd::Ones(1));
  Eigen::VectorXd x;
  integ.advance_to(sys, 1.0, x);
  EXPECT_EQ(sys.failures_left, 0);
  EXPECT_EQ(integ.statistics().recoverable_rhs_failures, 3);
  EXPECT_NEAR(x[0], std::exp(-1.0), 1e-9);
}

// A right-hand side that fails for good: the error names the last recoverable failure.
class AlwaysNonFinite final : public OdeSystem {
 public:
  int size() const override { return 1; }
  void rhs(double t, const Eigen::VectorXd&, Eigen::VectorXd& xdot) const override {
    if (t > 0.5) throw NonFiniteError("agent 7: e^{beta^2} overflowed");
    xdot[0] = 1.0;
  }
};

TEST(Arkode, AFailureThatPersistsEndsWithTheLastRecoverableMessage) {
  AlwaysNonFinite sys;
  ArkodeSpec s = tight();
  s.max_num_steps = 2000;  // it creeps up to t = 0.5 in ever smaller steps until then
  ArkodeIntegrator integ(1, s);
  integ.reset(0.0, Eigen::VectorXd::Zero(1));
  Eigen::VectorXd x;
  try {
    integ.advance_to(sys, 1.0, x);
    FAIL() << "expected a SolverError";
  } catch (const SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("agent 7: e^{beta^2} overflowed"), std::string::npos) << e.what();
  }
  EXPECT_THROW(integ.advance_to(sys, 1.0, x), SolverError);  // until reset()
  integ.reset(0.0, Eigen::VectorXd::Zero(1));
  integ.advance_to(sys, 0.4, x);
  EXPECT_NEAR(x[0], 0.4, 1e-9);
}

// position' = 1, speed' = 1, whose speed' becomes inf beyond t = 0.5: the
// failure names the entry (OdeSystem::entry_name), not only the time.
class SpeedOverflows final : public OdeSystem {
 public:
  int size() const override { return 2; }
  std::string entry_name(int i) const override { return i == 0 ? "position" : "speed"; }
  void rhs(double t, const Eigen::VectorXd&, Eigen::VectorXd& xdot) const override {
    xdot << 1.0, t > 0.5 ? std::numeric_limits<double>::infinity() : 1.0;
  }
};

TEST(Arkode, ANonFiniteRightHandSideIsNamedByItsEntry) {
  SpeedOverflows sys;
  ArkodeSpec s = tight();
  s.max_num_steps = 2000;
  ArkodeIntegrator integ(2, s);
  integ.reset(0.0, Eigen::VectorXd::Zero(2));
  Eigen::VectorXd x;
  try {
    integ.advance_to(sys, 1.0, x);
    FAIL() << "expected a SolverError";
  } catch (const SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite right-hand side at t = 0.5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(dspeed/dt = inf)"), std::string::npos) << e.what();
  }
}

class Throws final : public OdeSystem {
 public:
  int size() const override { return 1; }
  void rhs(double, const Eigen::VectorXd&, Eigen::VectorXd&) const override { throw std::runtime_error("model bug"); }
};

TEST(Arkode, AnyOtherExceptionIsRethrownUnchanged) {
  Throws sys;
  ArkodeIntegrator integ(1, tight());
  integ.reset(0.0, Eigen::VectorXd::Zero(1));
  Eigen::VectorXd x;
  EXPECT_THROW(integ.advance_to(sys, 1.0, x), std::runtime_error);
}

TEST(Arkode, PreconditionsAreChecked) {
  EXPECT_THROW(ArkodeIntegrator(0, ArkodeSpec{}), SolverError);
  ArkodeSpec s;
  s.rtol = s.atol = 0.0;
  EXPECT_THROW(ArkodeIntegrator(1, s), SolverError);
  ArkodeIntegrator integ(2, ArkodeSpec{});
  EXPECT_THROW(integ.reset(0.0, Eigen::VectorXd::Zero(3)), SolverError);
  EXPECT_THROW(integ.reset(0.0, Eigen::VectorXd::Constant(2, NAN)), SolverError);
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(3, 3);
  Linear wrong(A, true);
  integ.reset(0.0, Eigen::VectorXd::Zero(2));
  Eigen::VectorXd x;
  EXPECT_THROW(integ.advance_to(wrong, 1.0, x), SolverError);
  EXPECT_THROW(integ.step(wrong, -1.0), SolverError);
}

}  // namespace
}  // namespace resbed
