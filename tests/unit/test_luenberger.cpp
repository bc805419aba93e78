// LuenbergerEstimator: the right-hand side of (1.3), its exact ZOH step, and
// convergence of a two-agent network that needs the consensus term.
#include <gtest/gtest.h>

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "agents/luenberger/luenberger_estimator.hpp"
#include "tests/support/agent_test_setup.hpp"
#include "resbed/errors.hpp"

namespace resbed {
namespace {

using test_support::agent_setup;

// n_x = 1, n_d = 1:  x' = -x + d,  d' = 0,  agent 1: y = x + 0.5 d.
// Estimator model A_e = [[-1, 1], [0, 0]], C_e = [1, 0.5].
LinearExosystemSpec tiny_plant() {
  LinearExosystemSpec p;
  p.A = Eigen::MatrixXd::Constant(1, 1, -1.0);
  p.B = Eigen::MatrixXd::Constant(1, 1, 1.0);
  p.S = Eigen::MatrixXd::Zero(1, 1);
  p.x0 = Eigen::VectorXd::Zero(1);
  p.d0 = Eigen::VectorXd::Zero(1);
  p.sensors = {SensorSpec{1, {ChannelSpec{Eigen::MatrixXd::Constant(1, 1, 1.0), Eigen::MatrixXd::Constant(1, 1, 0.5)}}}};
  return p;
}

LuenbergerSpec tiny_gains() {
  LuenbergerSpec g;
  g.augmented = true;
  g.K.resize(2, 1);
  g.K << 2.0, 1.0;
  g.L = -3.0 * Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd L3(2, 2);
  L3 << -1.0, 0.0, 0.0, -2.0;
  g.L_per_neighbour[3] = L3;
  g.z0.resize(2);
  g.z0 << 1.0, 2.0;
  return g;
}

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

TEST(LuenbergerEstimator, DerivativeByHand) {
  LuenbergerEstimator est(tiny_plant(), tiny_gains(), agent_setup(tiny_plant(), 1, {{2, 1.0}, {3, 0.5}}, 1e-3));
  Eigen::MatrixXd Ae(2, 2), Ce(1, 2);
  Ae << -1, 1, 0, 0;
  Ce << 1, 0.5;
  EXPECT_EQ(est.A(), Ae);
  EXPECT_EQ(est.C(), Ce);
  EXPECT_EQ(est.neighbour_ids(), (std::vector<int>{2, 3}));

  // Nothing delivered: zhat' = A_e zhat = [-1 + 2, 0] = [1, 0].
  EXPECT_LT((est.derivative() - vec({1.0, 0.0})).norm(), 1e-15);

  // Only neighbour 2 (a = 1, L = -3 I), zhat_2 = [0, 1]:
  //   [1, 0] + 1 * (-3) * ([1, 2] - [0, 1]) = [1 - 3, 0 - 3] = [-2, -3].
  est.update(StepInputs{}.from(2, vec({0.0, 1.0})));
  EXPECT_LT((est.derivative() - vec({-2.0, -3.0})).norm(), 1e-15);

  // Everything: y = 3, zhat_3 = [2, 0] (a = 0.5, L = diag(-1, -2)):
  //   A_e zhat                         = [ 1,    0  ]
  //   K (y - C zhat) = [2; 1] * (3 - 2) = [ 2,    1  ]
  //   a_12 L (zhat - zhat_2)            = [-3,   -3  ]
  //   a_13 L_13 (zhat - zhat_3) = 0.5 * diag(-1, -2) * [-1, 2] = [0.5, -2]
  //   sum                               = [ 0.5, -4  ]
  est.update(StepInputs{}.measure(0, vec({3.0})).from(3, vec({2.0, 0.0})));
  EXPECT_LT((est.derivative() - vec({0.5, -4.0})).norm(), 1e-15);
}

TEST(LuenbergerEstimator, ScalarStepIsTheExactZohSolution) {
  // Non-augmented scalar: x' = a x, y = c x; gains k, l; one neighbour, weight w.
  const double a = 0.4, c = 2.0, k = 1.5, l = -2.5, w = 0.8, h = 0.05;
  LinearExosystemSpec p;
  p.A = Eigen::MatrixXd::Constant(1, 1, a);
  p.sensors = {SensorSpec{2, {ChannelSpec{Eigen::MatrixXd::Constant(1, 1, c), Eigen::MatrixXd()}}}};
  LuenbergerSpec g;
  g.augmented = false;
  g.K = Eigen::MatrixXd::Constant(1, 1, k);
  g.L = Eigen::MatrixXd::Constant(1, 1, l);
  g.z0 = Eigen::VectorXd::Constant(1, 1.0);
  LuenbergerEstimator est(p, g, agent_setup(p, 2, {{1, w}}, h));

  // Nothing delivered: z' = a z.
  est.step();
  double z = std::exp(a * h);
  EXPECT_NEAR(est.estimate()[0], z, 1e-14);

  // y and z_1 held: z' = m z + (k y - w l z1), m = a - k c + w l,
  // z(h) = e^{m h} z + (e^{m h} - 1) / m (k y - w l z1).
  const double y = 0.7, z1 = -0.3;
  est.update(StepInputs{}.measure(0, Eigen::VectorXd::Constant(1, y)).from(1, Eigen::VectorXd::Constant(1, z1)));
  const double m = a - k * c + w * l;
  for (int i = 0; i < 5; ++i) {
    est.step();
    z = std::exp(m * h) * z + std::expm1(m * h) / m * (k * y - w * l * z1);
    EXPECT_NEAR(est.estimate()[0], z, 1e-13);
  }
  EXPECT_EQ(est.cached_discretisations(), 2u);
}

// x' = 0 (four constant states) measured x1,x2 by agent 1 and x3,x4 by agent 2:
// neither agent sees the other's half, only consensus brings it. With a
// constant plant the held samples are exact, so the error must go to zero.
TEST(LuenbergerEstimator, TwoAgentsNeedConsensusAndConverge) {
  LinearExosystemSpec p;
  p.A = Eigen::MatrixXd::Zero(4, 4);
  Eigen::MatrixXd C1 = Eigen::MatrixXd::Zero(2, 4), C2 = Eigen::MatrixXd::Zero(2, 4);
  C1(0, 0) = C1(1, 1) = 1.0;
  C2(0, 2) = C2(1, 3) = 1.0;
  p.sensors = {SensorSpec{1, {ChannelSpec{C1, Eigen::MatrixXd()}}}, SensorSpec{2, {ChannelSpec{C2, Eigen::MatrixXd()}}}};
  const Eigen::VectorXd x = vec({1.0, -2.0, 3.0, 0.5});

  auto gains = [](const Eigen::MatrixXd& C) {
    LuenbergerSpec g;
    g.augmented = false;
    g.K = 4.0 * C.transpose();
    g.L = -3.0 * Eigen::MatrixXd::Identity(4, 4);
    return g;
  };
  const double h = 1e-3;
  LuenbergerEstimator e1(p, gains(C1), agent_setup(p, 1, {{2, 1.0}}, h)), e2(p, gains(C2), agent_setup(p, 2, {{1, 1.0}}, h));
  const double e0 = x.norm();
  for (int k = 0; k < 20000; ++k) {
    const Eigen::VectorXd z1 = e1.estimate(), z2 = e2.estimate();
    e1.update(StepInputs{}.measure(0, C1 * x).from(2, z2));
    e2.update(StepInputs{}.measure(0, C2 * x).from(1, z1));
    e1.step();
    e2.step();
  }
  EXPECT_LT((e1.estimate() - x).norm(), 1e-8 * e0);
  EXPECT_LT((e2.estimate() - x).norm(), 1e-8 * e0);

  // Without the consensus term, agent 1 never learns x3, x4.
  LuenbergerEstimator alone(p, gains(C1), agent_setup(p, 1, {}, h));
  for (int k = 0; k < 20000; ++k) {
    alone.update(StepInputs{}.measure(0, C1 * x));
    alone.step();
  }
  EXPECT_NEAR(alone.estimate()[2], 0.0, 1e-12);
  EXPECT_LT(std::abs(alone.estimate()[0] - x[0]), 1e-8);
}

// Oscillating plant (two harmonic oscillators), each agent sees one:
// converges up to the O(h) bias of sampled measurements.
TEST(LuenbergerEstimator, TwoAgentsTrackOscillators) {
  LinearExosystemSpec p;
  p.A = Eigen::MatrixXd::Zero(4, 4);
  p.A(0, 1) = 1.0;
  p.A(1, 0) = -1.0;
  p.A(2, 3) = 2.0;
  p.A(3, 2) = -2.0;
  Eigen::MatrixXd C1 = Eigen::MatrixXd::Zero(1, 4), C2 = Eigen::MatrixXd::Zero(1, 4);
  C1(0, 0) = 1.0;
  C2(0, 2) = 1.0;
  p.sensors = {SensorSpec{1, {ChannelSpec{C1, Eigen::MatrixXd()}}}, SensorSpec{2, {ChannelSpec{C2, Eigen::MatrixXd()}}}};
  auto gains = [](const Eigen::MatrixXd& C) {
    LuenbergerSpec g;
    g.augmented = false;
    g.K = 3.0 * C.transpose();
    g.L = -4.0 * Eigen::MatrixXd::Identity(4, 4);
    return g;
  };
  const double h = 1e-3;
  LuenbergerEstimator e1(p, gains(C1), agent_setup(p, 1, {{2, 1.0}}, h)), e2(p, gains(C2), agent_setup(p, 2, {{1, 1.0}}, h));
  const Eigen::MatrixXd Phi = (p.A * h).exp();
  Eigen::VectorXd x = vec({1.0, 0.0, 0.0, 1.0});
  double early = 0.0;
  for (int k = 0; k < 30000; ++k) {
    const Eigen::VectorXd z1 = e1.estimate(), z2 = e2.estimate();
    e1.update(StepInputs{}.measure(0, C1 * x).from(2, z2));
    e2.update(StepInputs{}.measure(0, C2 * x).from(1, z1));
    e1.step();
    e2.step();
    x = Phi * x;
    if (k == 100) early = (e1.estimate() - x).norm();
  }
  EXPECT_GT(early, 0.5);
  EXPECT_LT((e1.estimate() - x).norm(), 2e-2);
  EXPECT_LT((e2.estimate() - x).norm(), 2e-2);
}

TEST(LuenbergerEstimator, RejectsBadShapesAndStrangers) {
  LuenbergerSpec g = tiny_gains();
  EXPECT_THROW(LuenbergerEstimator(tiny_plant(), g, agent_setup(tiny_plant(), 2, {}, 1e-3)), Error);  // no sensor
  g.K.resize(1, 1);
  EXPECT_THROW(LuenbergerEstimator(tiny_plant(), g, agent_setup(tiny_plant(), 1, {{3, 1.0}}, 1e-3)), Error);
  g = tiny_gains();
  EXPECT_THROW(LuenbergerEstimator(tiny_plant(), g, agent_setup(tiny_plant(), 1, {{2, 1.0}}, 1e-3)), Error);  // L override for non-neighbour 3
  LuenbergerEstimator est(tiny_plant(), g, agent_setup(tiny_plant(), 1, {{3, 1.0}}, 1e-3));
  EXPECT_THROW(est.update(StepInputs{}.from(2, vec({0, 0}))), Error);  // not an in-neighbour
  EXPECT_THROW(est.update(StepInputs{}.from(3, vec({0}))), Error);     // wrong size
  EXPECT_THROW(est.update(StepInputs{}.measure(0, vec({0, 0}))), Error);
}

}  // namespace
}  // namespace resbed
