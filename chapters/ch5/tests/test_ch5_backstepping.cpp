// The backstepping law (5.32)-(5.36): hand-computed terms at one point, and
// V2' <= -c1 z1^2 - c2 z2^2 + 2 x~2^2 <= -2 min(c1, c2) V2 + 2 x~2^2 on sampled
// states in the attack-free mode (y_eta = x1), with V2' taken along the exact
// vector field by Eigen's AutoDiff (independently of the controller's algebra).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
// After Eigen/Dense: AutoDiff needs Eigen/Core first.
#include <unsupported/Eigen/AutoDiff>

#include "chapters/ch5/backstepping_controller.hpp"
#include "chapters/ch5/high_gain_kfilters.hpp"
#include "chapters/ch5/robot_arm_model.hpp"
#include "resbed/errors.hpp"
#include "resbed/rng.hpp"

namespace resbed::ch5 {
namespace {

using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;

struct ArmFixture {
  RobotArmParameters p;
  ChainFormSystem sys = robot_arm_chain_form(p);
  KFilterDesign design{sys, Eigen::Vector2d(2, 1), 50};
  HighGainKFilters filters{sys, design, 1e-4};
  Sinusoid x1d{0.0, 0.5, 1.0, 0.0};
};

/// V2 = (z1^2 + z2^2) / 2 with z1 = x1 - x1d(t), omega = -(c1 + 1/4) z1 + x1d'(t),
/// z2 = xhat2 - omega; variables v = [t, x1, x2, xi1, xi2, xi3].
AD lyapunov_v2(const Eigen::Matrix<AD, Eigen::Dynamic, 1>& v, double c1) {
  using std::cos;
  using std::sin;
  const AD t = v(0);
  const AD z1 = v(1) - 0.5 * sin(t);
  const AD omega = -(c1 + 0.25) * z1 + 0.5 * cos(t);
  const AD xhat2 = v(4) + v(6) + v(8);
  const AD z2 = xhat2 - omega;
  return 0.5 * (z1 * z1 + z2 * z2);
}

/// V2' along (5.4) and (5.7)-(5.9) with y_eta = x1, the given u and noise w.
double v2_dot(const ArmFixture& s, const Eigen::VectorXd& state, double u, double w, double c1) {
  const int n = static_cast<int>(state.size());
  Eigen::Matrix<AD, Eigen::Dynamic, 1> v(n);
  for (int i = 0; i < n; ++i) v(i) = AD(state(i), n, i);
  const Eigen::VectorXd grad = lyapunov_v2(v, c1).derivatives();
  RobotArmModel model(s.p);
  Eigen::VectorXd xd;
  model.derivatives(state(0), state.segment(1, 2), Eigen::VectorXd::Constant(1, u), Eigen::VectorXd::Constant(1, w),
                    xd);
  Eigen::VectorXd flow(n);
  flow(0) = 1.0;
  flow.segment(1, 2) = xd;
  flow.tail(6) = s.filters.derivative(state.tail(6), state(1), u);
  return grad.dot(flow);
}

TEST(Backstepping, TermsAtOnePoint) {
  ArmFixture s;
  BacksteppingController c(s.sys, s.design, BacksteppingGains{}, s.x1d);
  const Eigen::Vector2d xi1(0.4, 1.0), xi2(-0.1, -2.0), xi3(0.05, 0.5);
  const double t = 0.7, y = 0.36;
  const BacksteppingController::Terms r = c.evaluate(t, xi1, xi2, xi3, y);
  const double x1d = 0.5 * std::sin(0.7), dx1d = 0.5 * std::cos(0.7), ddx1d = -0.5 * std::sin(0.7);
  const double z1 = y - x1d;                   // z1 from y_eta (attack-free: x1)
  const double omega = -2.25 * z1 + dx1d;      // -c1 z1 + x1d' - z1/4
  const double z2 = (1.0 - 2.0 + 0.5) - omega;  // xhat2 - omega
  const double g = 0.04312 / 8.5e-5;
  const double sigma = -2500 * 0.4 + 2500 * y - 2500 * (-0.1) - g * std::sin(y) - 2500 * 0.05 +
                       2.25 * ((1.0 - 2.0 + 0.5) - dx1d) - ddx1d;
  const double u = 8.5e-5 * (-2 * z2 - sigma - 0.25 * 2.25 * 2.25 * z2 - z1);
  EXPECT_NEAR(r.z1, z1, 1e-15);
  EXPECT_NEAR(r.omega, omega, 1e-14);
  EXPECT_NEAR(r.z2, z2, 1e-14);
  EXPECT_NEAR(r.sigma, sigma, 1e-10);
  EXPECT_NEAR(r.u, u, 1e-14);
  BacksteppingGains e;
  e.z1_source = Z1Source::kEstimate;
  EXPECT_NEAR(BacksteppingController(s.sys, s.design, e, s.x1d).evaluate(t, xi1, xi2, xi3, y).z1,
              (0.4 - 0.1 + 0.05) - x1d, 1e-15);
}

TEST(Backstepping, LyapunovInequality536OnSampledStates) {
  ArmFixture s;
  Rng rng(536);
  for (const auto& [c1, c2] : {std::pair{2.0, 2.0}, std::pair{0.5, 3.0}, std::pair{4.0, 1.0}}) {
    BacksteppingGains gains;
    gains.c1 = c1;
    gains.c2 = c2;
    BacksteppingController c(s.sys, s.design, gains, s.x1d);
    for (int i = 0; i < 400; ++i) {
      Eigen::VectorXd state(9);
      state(0) = rng.uniform(0, 20);
      state(1) = rng.uniform(-3, 3);
      state(2) = rng.uniform(-10, 10);
      for (int j = 3; j < 9; ++j) state(j) = rng.uniform(-4, 4);
      const Eigen::VectorXd xi = state.tail(6);
      const BacksteppingController::Terms r =
          c.evaluate(state(0), xi.segment(0, 2), xi.segment(2, 2), xi.segment(4, 2), state(1));
      const double w = rng.uniform(-0.1, 0.1);
      const double vdot = v2_dot(s, state, r.u, w, c1);
      const double x2t = state(2) - (xi(1) + xi(3) + xi(5));
      const double V2 = 0.5 * (r.z1 * r.z1 + r.z2 * r.z2);
      const double tol = 1e-9 * (1 + std::abs(vdot) + x2t * x2t);
      EXPECT_LE(vdot, -c1 * r.z1 * r.z1 - c2 * r.z2 * r.z2 + 2 * x2t * x2t + tol) << i;
      EXPECT_LE(vdot, -2 * std::min(c1, c2) * V2 + 2 * x2t * x2t + tol) << i;
    }
  }
}

TEST(Backstepping, PrintedGravitySignViolates536) {
  // The OCR prints sigma's gravity term as "+ (BG Omega / J) sin(y_eta)". With
  // that sign u differs by -2 (m g phi) sin(y_eta) and (5.36) fails on some
  // sampled states: the inequality test above can tell the two readings apart.
  ArmFixture s;
  BacksteppingController c(s.sys, s.design, BacksteppingGains{}, s.x1d);
  Rng rng(37);
  int violations = 0;
  for (int i = 0; i < 200; ++i) {
    Eigen::VectorXd state(9);
    state(0) = rng.uniform(0, 20);
    state(1) = rng.uniform(-3, 3);
    state(2) = rng.uniform(-10, 10);
    for (int j = 3; j < 9; ++j) state(j) = rng.uniform(-4, 4);
    const Eigen::VectorXd xi = state.tail(6);
    const auto r = c.evaluate(state(0), xi.segment(0, 2), xi.segment(2, 2), xi.segment(4, 2), state(1));
    const double u_printed = r.u - 2.0 * 8.5e-5 * (0.04312 / 8.5e-5) * std::sin(state(1));
    const double x2t = state(2) - (xi(1) + xi(3) + xi(5));
    const double V2 = 0.5 * (r.z1 * r.z1 + r.z2 * r.z2);
    if (v2_dot(s, state, u_printed, 0.0, 2.0) > -4.0 * V2 + 2 * x2t * x2t + 1e-9) ++violations;
  }
  EXPECT_GT(violations, 20);
}

TEST(Backstepping, Preconditions) {
  ArmFixture s;
  BacksteppingGains g;
  g.c1 = 0.0;
  EXPECT_THROW(BacksteppingController(s.sys, s.design, g, s.x1d), Error);
  EXPECT_EQ(kZ1Sources.value("estimate"), Z1Source::kEstimate);
  EXPECT_THROW(kZ1Sources.value("x1"), Error);
}

}  // namespace
}  // namespace resbed::ch5
