// IntervalIntegrator: explicit Runge-Kutta on non-stiff sample intervals,
// CVODE's BDF (orders 1-2) on stiff ones, against closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "resbed/errors.hpp"
#include "resbed/interval_integrator.hpp"

namespace resbed {
namespace {

IntegratorSpec tight() {
  IntegratorSpec s;
  s.rtol = 1e-10;
  s.atol = 1e-12;
  return s;
}

// x' = -a (x - u): relaxation to a held input u.
class Relax final : public OdeSystem {
 public:
  Relax(double a, double u) : a_(a), u_(u) {}
  int size() const override { return 1; }
  void rhs(double, const Eigen::VectorXd& x, Eigen::VectorXd& xdot) const override { xdot[0] = -a_ * (x[0] - u_); }

 private:
  double a_, u_;
};

TEST(IntervalIntegrator, NonStiffIntervalsAreExplicitAndExact) {
  IntervalIntegrator integ(1, tight());
  Eigen::VectorXd x = Eigen::VectorXd::Ones(1);
  const double h = 1e-3;
  double expected = 1.0;
  for (int k = 0; k < 1000; ++k) {
    const double u = std::sin(0.01 * k);  // held over [t_k, t_{k+1})
    Eigen::VectorXd next;
    integ.advance(Relax(2.0, u), k * h, x, (k + 1) * h, next);
    expected = u + (expected - u) * std::exp(-2.0 * h);
    x = next;
  }
  EXPECT_NEAR(x[0], expected, 1e-11);
  const auto& st = integ.statistics();
  EXPECT_EQ(st.intervals, 1000);
  EXPECT_EQ(st.explicit_intervals, 1000);
  EXPECT_EQ(st.implicit_intervals, 0);
  EXPECT_LE(st.explicit_steps, 3000);  // one to three steps per interval
}

TEST(IntervalIntegrator, AStiffIntervalIsLeftToTheImplicitMethod) {
  IntervalIntegrator integ(1, tight(), 100, 5);
  Eigen::VectorXd x = Eigen::VectorXd::Ones(1), next;
  // a = 1e7 with h = 1e-3: an explicit method would need ~1e4 steps (stability).
  integ.advance(Relax(1e7, 0.5), 0.0, x, 1e-3, next);
  EXPECT_NEAR(next[0], 0.5, 1e-10);
  EXPECT_EQ(integ.statistics().implicit_intervals, 1);
  // The next intervals stay implicit (retry after 5), then the explicit one is tried again.
  for (int k = 1; k <= 5; ++k) {
    integ.advance(Relax(1.0, 0.0), k * 1e-3, x, (k + 1) * 1e-3, next);
    EXPECT_NEAR(next[0], std::exp(-1e-3), 1e-9);  // BDF2 over one interval: ~1.4e-10 at rtol 1e-10
  }
  EXPECT_EQ(integ.statistics().implicit_intervals, 5);
  EXPECT_EQ(integ.statistics().explicit_intervals, 1);
}

// Overflows (NonFiniteError) for any trial state above 2.
class Overflow final : public OdeSystem {
 public:
  int size() const override { return 1; }
  void rhs(double, const Eigen::VectorXd& x, Eigen::VectorXd& xdot) const override {
    if (x[0] > 2.0) throw NonFiniteError("overflow");
    xdot[0] = 1.0;
  }
};

TEST(IntervalIntegrator, APersistentOverflowEndsAsASolverError) {
  IntervalIntegrator integ(1, tight());
  Eigen::VectorXd next;
  EXPECT_NO_THROW(integ.advance(Overflow(), 0.0, Eigen::VectorXd::Ones(1), 0.5, next));
  EXPECT_NEAR(next[0], 1.5, 1e-12);
  EXPECT_THROW(integ.advance(Overflow(), 0.5, next, 2.0, next), SolverError);  // x would pass 2 at t = 1.5
}

TEST(IntervalIntegrator, PreconditionsAreChecked) {
  EXPECT_THROW(IntervalIntegrator(1, tight(), 0), SolverError);
  IntervalIntegrator integ(1, tight());
  Eigen::VectorXd next;
  EXPECT_THROW(integ.advance(Relax(1, 0), 1.0, Eigen::VectorXd::Ones(1), 1.0, next), SolverError);
  EXPECT_THROW(integ.advance(Relax(1, 0), 0.0, Eigen::VectorXd::Ones(2), 1.0, next), SolverError);
  EXPECT_THROW(integ.advance(Relax(1, 0), 0.0, Eigen::VectorXd::Constant(1, NAN), 1.0, next), SolverError);
}

}  // namespace
}  // namespace resbed
