// CvodeIntegrator against closed-form solutions, and its failure paths.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "resbed/cvode_integrator.hpp"
#include "resbed/errors.hpp"

namespace resbed {
namespace {

IntegratorSpec tight() {
  IntegratorSpec s;
  s.rtol = 1e-10;
  s.atol = 1e-12;
  return s;
}

// x' = -a x
class Decay final : public OdeSystem {
 public:
  explicit Decay(double a) : a_(a) {}
  int size() const override { return 1; }
  void rhs(double, const Eigen::VectorXd& x, Eigen::VectorXd& xdot) const override { xdot[0] = -a_ * x[0]; }

 private:
  double a_;
};

// q'' = -w^2 q as [q, p]' = [p, -w^2 q]
class Oscillator final : public OdeSystem {
 public:
  explicit Oscillator(double w) : w_(w) {}
  int size() const override { return 2; }
  void rhs(double, const Eigen::VectorXd& x, Eigen::VectorXd& xdot) const override {
    xdot[0] = x[1];
    xdot[1] = -w_ * w_ * x[0];
  }

 private:
  double w_;
};

// x' = A x + b
class Affine final : public OdeSystem {
 public:
  Affine(Eigen::MatrixXd A, Eigen::VectorXd b) : A_(std::move(A)), b_(std::move(b)) {}
  int size() const override { return static_cast<int>(A_.rows()); }
  void rhs(double, const Eigen::VectorXd& x, Eigen::VectorXd& xdot) const override { xdot = A_ * x + b_; }

 private:
  Eigen::MatrixXd A_;
  Eigen::VectorXd b_;
};

class Throwing final : public OdeSystem {
 public:
  int size() const override { return 1; }
  void rhs(double t, const Eigen::VectorXd&, Eigen::VectorXd& xdot) const override {
    if (t > 0.5) throw std::runtime_error("model blew up");
    xdot[0] = 1.0;
  }
};

// Records the largest t at which rhs was evaluated.
class Probe final : public OdeSystem {
 public:
  int size() const override { return 1; }
  void rhs(double t, const Eigen::VectorXd&, Eigen::VectorXd& xdot) const override {
    if (t > max_t) max_t = t;
    xdot[0] = std::cos(t);
  }
  mutable double max_t = -1.0;
};

TEST(CvodeIntegrator, ExponentialDecay) {
  CvodeIntegrator integ(1, tight());
  integ.reset(0.0, Eigen::VectorXd::Constant(1, 2.0));
  const Decay sys(1.5);
  Eigen::VectorXd x;
  for (int k = 1; k <= 1000; ++k) {
    const double t = k * 1e-3;
    integ.advance_to(sys, t, x);
    ASSERT_EQ(integ.time(), t);
    ASSERT_NEAR(x[0], 2.0 * std::exp(-1.5 * t), 1e-9) << "t = " << t;
  }
  EXPECT_GT(integ.num_steps(), 0);
  EXPECT_GT(integ.num_rhs_evals(), 0);
}

TEST(CvodeIntegrator, HarmonicOscillatorOneLongInterval) {
  CvodeIntegrator integ(2, tight());
  Eigen::VectorXd x0(2);
  x0 << 1.0, 0.0;
  integ.reset(0.0, x0);
  const double w = 2.0, T = 10.0;
  Eigen::VectorXd x;
  integ.advance_to(Oscillator(w), T, x);
  EXPECT_NEAR(x[0], std::cos(w * T), 1e-7);
  EXPECT_NEAR(x[1], -w * std::sin(w * T), 1e-7);
}

TEST(CvodeIntegrator, LinearSystemWithConstantInputMatchesMatrixExponential) {
  Eigen::MatrixXd A(3, 3);
  A << -1.0, 2.0, 0.0,  //
      -2.0, -1.0, 0.5,  //
      0.0, 0.0, -3.0;
  Eigen::VectorXd b(3), x0(3);
  b << 1.0, -0.5, 2.0;
  x0 << 0.3, -1.0, 4.0;
  // Exact: [x; 1](t) = exp([[A, b], [0, 0]] t) [x0; 1].
  Eigen::MatrixXd Ab = Eigen::MatrixXd::Zero(4, 4);
  Ab.topLeftCorner(3, 3) = A;
  Ab.topRightCorner(3, 1) = b;
  Eigen::VectorXd x0a(4);
  x0a << x0, 1.0;

  CvodeIntegrator integ(3, tight());
  integ.reset(0.0, x0);
  const Affine sys(A, b);
  Eigen::VectorXd x;
  for (double t : {0.001, 0.01, 0.25, 1.0, 2.5}) {
    integ.advance_to(sys, t, x);
    const Eigen::VectorXd exact = (Ab * t).exp() * x0a;
    EXPECT_LT((x - exact.head(3)).norm(), 1e-8) << "t = " << t;
  }
}

TEST(CvodeIntegrator, NeverEvaluatesPastTheStopTime) {
  CvodeIntegrator integ(1, tight());
  integ.reset(0.0, Eigen::VectorXd::Zero(1));
  Probe p;
  Eigen::VectorXd x;
  for (int k = 1; k <= 50; ++k) {
    const double t = 0.1 * k;
    integ.advance_to(p, t, x);
    ASSERT_LE(p.max_t, t);
  }
  EXPECT_NEAR(x[0], std::sin(5.0), 1e-8);
}

TEST(CvodeIntegrator, ZeroLengthIntervalReturnsCurrentState) {
  CvodeIntegrator integ(1, tight());
  integ.reset(1.0, Eigen::VectorXd::Constant(1, 3.0));
  Eigen::VectorXd x;
  integ.advance_to(Decay(1.0), 1.0, x);
  EXPECT_EQ(x[0], 3.0);
}

TEST(CvodeIntegrator, ResetRestarts) {
  CvodeIntegrator integ(1, tight());
  const Decay sys(1.0);
  Eigen::VectorXd x;
  integ.reset(0.0, Eigen::VectorXd::Constant(1, 1.0));
  integ.advance_to(sys, 1.0, x);
  integ.reset(5.0, Eigen::VectorXd::Constant(1, 2.0));
  integ.advance_to(sys, 6.0, x);
  EXPECT_NEAR(x[0], 2.0 * std::exp(-1.0), 1e-9);
}

TEST(CvodeIntegrator, TooManyStepsIsSolverError) {
  IntegratorSpec s = tight();
  s.max_num_steps = 1;
  CvodeIntegrator integ(2, s);
  Eigen::VectorXd x0(2);
  x0 << 1.0, 0.0;
  integ.reset(0.0, x0);
  Eigen::VectorXd x;
  try {
    integ.advance_to(Oscillator(10.0), 100.0, x);
    FAIL() << "expected SolverError";
  } catch (const SolverError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("CVode"), std::string::npos) << what;
    EXPECT_NE(what.find("CV_TOO_MUCH_WORK"), std::string::npos) << what;
    EXPECT_NE(what.find("-1"), std::string::npos) << what;
  }
  // A failed integrator refuses to continue until reset.
  EXPECT_THROW(integ.advance_to(Oscillator(10.0), 200.0, x), SolverError);
  // After reset() CVODE runs again (and fails again for the same reason).
  integ.reset(0.0, x0);
  try {
    integ.advance_to(Oscillator(10.0), 100.0, x);
    FAIL() << "expected SolverError";
  } catch (const SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("CV_TOO_MUCH_WORK"), std::string::npos) << e.what();
  }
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

TEST(CvodeIntegrator, ANonFiniteRightHandSideIsNamedByItsEntry) {
  CvodeIntegrator integ(2, tight());
  integ.reset(0.0, Eigen::VectorXd::Zero(2));
  Eigen::VectorXd x;
  try {
    integ.advance_to(SpeedOverflows(), 1.0, x);
    FAIL() << "expected a SolverError";
  } catch (const SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite right-hand side at t = 0.5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(dspeed/dt = inf)"), std::string::npos) << e.what();
  }
}

TEST(CvodeIntegrator, ModelExceptionIsRethrownUnchanged) {
  CvodeIntegrator integ(1, tight());
  integ.reset(0.0, Eigen::VectorXd::Zero(1));
  Eigen::VectorXd x;
  EXPECT_THROW(integ.advance_to(Throwing(), 1.0, x), std::runtime_error);
  EXPECT_THROW(integ.advance_to(Throwing(), 2.0, x), SolverError);
}

TEST(CvodeIntegrator, PreconditionsAreSolverErrors) {
  EXPECT_THROW(CvodeIntegrator(0, tight()), SolverError);
  IntegratorSpec bad = tight();
  bad.max_num_steps = 0;
  EXPECT_THROW(CvodeIntegrator(1, bad), SolverError);
  CvodeIntegrator integ(1, tight());
  EXPECT_THROW(integ.reset(0.0, Eigen::VectorXd::Zero(2)), SolverError);
  integ.reset(1.0, Eigen::VectorXd::Zero(1));
  Eigen::VectorXd x;
  EXPECT_THROW(integ.advance_to(Decay(1.0), 0.5, x), SolverError);
  EXPECT_THROW(integ.advance_to(Oscillator(1.0), 2.0, x), SolverError);
}

TEST(CvodeIntegrator, IsMovable) {
  CvodeIntegrator a(1, tight());
  a.reset(0.0, Eigen::VectorXd::Constant(1, 1.0));
  CvodeIntegrator b(std::move(a));
  Eigen::VectorXd x;
  b.advance_to(Decay(2.0), 0.5, x);
  EXPECT_NEAR(x[0], std::exp(-1.0), 1e-8);
}

}  // namespace
}  // namespace resbed
