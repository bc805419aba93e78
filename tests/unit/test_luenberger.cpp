// LuenbergerEstimator: the right-hand side of (1.3), its exact ZOH step, and
// convergence of a two-agent network that needs the consensus term; the
// partitioned LocalLuenbergerEstimator on its own block of the state.
#include <gtest/gtest.h>

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "agents/local_luenberger/local_luenberger_estimator.hpp"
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

// ------------------------------------------------ LocalLuenbergerEstimator

// Three generators on a line 1 - 2 - 3, two states each (n_x = 6, n_b = 2):
// A_ii = [[0, 1], [-2, -3]], A_12 = A_21 = A_23 = A_32 = 0.4 [[0, 0], [1, 0]],
// A_13 = A_31 = 0; agent i measures the first state of its block.
LinearExosystemSpec line_of_generators() {
  LinearExosystemSpec p;
  p.A = Eigen::MatrixXd::Zero(6, 6);
  Eigen::MatrixXd own(2, 2), coupling = Eigen::MatrixXd::Zero(2, 2);
  own << 0, 1, -2, -3;
  coupling(1, 0) = 0.4;
  for (int i = 0; i < 3; ++i) p.A.block(2 * i, 2 * i, 2, 2) = own;
  for (auto [i, j] : {std::pair{0, 1}, {1, 0}, {1, 2}, {2, 1}}) p.A.block(2 * i, 2 * j, 2, 2) = coupling;
  p.B = Eigen::MatrixXd::Zero(6, 0);
  p.S = Eigen::MatrixXd::Zero(0, 0);
  p.x0 = Eigen::VectorXd::Zero(6);
  for (int i = 0; i < 3; ++i) {
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(1, 6);
    C(0, 2 * i) = 1.0;
    p.sensors.push_back(SensorSpec{i + 1, {ChannelSpec{C, Eigen::MatrixXd()}}});
  }
  return p;
}

std::map<int, double> line_neighbours(int id) {
  if (id == 2) return {{1, 1.0}, {3, 1.0}};
  return {{2, 1.0}};
}

LocalLuenbergerSpec local_gain(double l1, double l2) {
  LocalLuenbergerSpec g;
  g.L.resize(2, 1);
  g.L << l1, l2;
  return g;
}

TEST(LocalLuenbergerEstimator, DerivativeByHandUsesTheOwnBlockAndTheNeighboursEstimates) {
  const LinearExosystemSpec p = line_of_generators();
  LocalLuenbergerSpec g = local_gain(4.0, 3.0);
  g.z0 = vec({1.0, 2.0});
  LocalLuenbergerEstimator est(p, g, agent_setup(p, 2, line_neighbours(2), 1e-3));
  EXPECT_EQ(est.block(), 2);
  EXPECT_EQ(est.record().size(), 2);
  EXPECT_EQ(est.A_own(), p.A.block(2, 2, 2, 2));
  EXPECT_EQ(est.A_coupling(1), p.A.block(2, 0, 2, 2));
  // Nothing delivered: A_22 [1, 2] = [2, -2 - 6] = [2, -8].
  EXPECT_LT((est.derivative() - vec({2.0, -8.0})).norm(), 1e-15);
  // y_2 = 3, xhat_1 = [5, 0], xhat_3 = [-1, 7]:
  //   A_22 xhat_2                 = [2, -8]
  //   L (y - C xhat) = [4; 3] * 2  = [8,  6]
  //   A_21 xhat_1 = [0, 0.4 * 5]   = [0,  2]
  //   A_23 xhat_3 = [0, 0.4 * -1]  = [0, -0.4]
  est.update(StepInputs{}.measure(0, vec({3.0})).from(1, vec({5.0, 0.0})).from(3, vec({-1.0, 7.0})));
  EXPECT_LT((est.derivative() - vec({10.0, -0.4})).norm(), 1e-14);
}

TEST(LocalLuenbergerEstimator, ThreeGeneratorsConvergeOnTheirOwnBlocks) {
  const LinearExosystemSpec p = line_of_generators();
  const LocalLuenbergerSpec g = local_gain(4.0, 3.0);
  // The premise: the stacked error matrix A - blockdiag(L C_i) is Hurwitz.
  Eigen::MatrixXd error_matrix = p.A;
  for (int i = 0; i < 3; ++i) error_matrix.block(2 * i, 2 * i, 2, 1) -= g.L;
  ASSERT_LT(error_matrix.eigenvalues().real().maxCoeff(), -0.5);

  const double h = 1e-3;
  std::vector<LocalLuenbergerEstimator> agents;
  for (int i = 1; i <= 3; ++i) agents.emplace_back(p, g, agent_setup(p, i, line_neighbours(i), h));
  const Eigen::MatrixXd Phi = (p.A * h).exp();
  Eigen::VectorXd x = vec({1.0, -2.0, 3.0, 0.5, -1.5, 2.0});
  auto error = [&] {
    double e = 0.0;
    for (int i = 0; i < 3; ++i) e = std::max(e, (agents[i].estimate() - x.segment(2 * i, 2)).norm());
    return e;
  };
  const double e0 = error();
  for (int k = 0; k < 10000; ++k) {
    std::vector<Eigen::VectorXd> sent;
    for (const auto& a : agents) sent.push_back(a.estimate());
    for (int i = 1; i <= 3; ++i) {
      StepInputs in = StepInputs{}.measure(0, p.sensors[i - 1].channels[0].C * x);
      for (const auto& [j, w] : line_neighbours(i)) in.from(j, sent[j - 1]);
      agents[i - 1].update(in);
      agents[i - 1].step();
    }
    x = Phi * x;
  }
  EXPECT_GT(e0, 1.0);
  EXPECT_LT(error(), 1e-6 * e0);

  // Without the neighbours' estimates (no links) the coupling A_21 x_1 + A_23 x_3
  // is unknown to agent 2: the same gain leaves an error while x is nonzero.
  LocalLuenbergerEstimator isolated(p, g, agent_setup(p, 2, line_neighbours(2), h));
  Eigen::VectorXd y = vec({1.0, -2.0, 3.0, 0.5, -1.5, 2.0});
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    isolated.update(StepInputs{}.measure(0, p.sensors[1].channels[0].C * y));
    isolated.step();
    y = Phi * y;
    if (k > 500) worst = std::max(worst, (isolated.estimate() - y.segment(2, 2)).norm());
  }
  EXPECT_GT(worst, 1e-2);
}

TEST(LocalLuenbergerEstimator, RejectsWhatTheLocalSchemeCannotEstimate) {
  const LinearExosystemSpec p = line_of_generators();
  const LocalLuenbergerSpec g = local_gain(4.0, 3.0);
  // A_13 != 0 but 3 is not an in-neighbour of 1.
  LinearExosystemSpec coupled = p;
  coupled.A(0, 4) = 0.1;
  EXPECT_THROW(LocalLuenbergerEstimator(coupled, g, agent_setup(coupled, 1, line_neighbours(1), 1e-3)), Error);
  EXPECT_NO_THROW(LocalLuenbergerEstimator(coupled, g, agent_setup(coupled, 1, {{2, 1.0}, {3, 1.0}}, 1e-3)));
  // Agent 1's sensor reads agent 2's block.
  LinearExosystemSpec peeking = p;
  peeking.sensors[0].channels[0].C(0, 2) = 1.0;
  EXPECT_THROW(LocalLuenbergerEstimator(peeking, g, agent_setup(peeking, 1, line_neighbours(1), 1e-3)), Error);
  // n_x = 6 over 4 agents.
  LinearExosystemSpec uneven = p;
  uneven.sensors.push_back(SensorSpec{4, {ChannelSpec{Eigen::MatrixXd::Zero(1, 6), Eigen::MatrixXd()}}});
  EXPECT_THROW(LocalLuenbergerEstimator::block_size(uneven), Error);
  // L of the wrong shape, z0 of the wrong size.
  LocalLuenbergerSpec bad_L = g;
  bad_L.L = Eigen::MatrixXd::Ones(1, 2);
  EXPECT_THROW(LocalLuenbergerEstimator(p, bad_L, agent_setup(p, 1, line_neighbours(1), 1e-3)), Error);
  LocalLuenbergerSpec bad_z0 = g;
  bad_z0.z0 = vec({1.0});
  EXPECT_THROW(LocalLuenbergerEstimator(p, bad_z0, agent_setup(p, 1, line_neighbours(1), 1e-3)), Error);
  // A neighbour's estimate of another size.
  LocalLuenbergerEstimator est(p, g, agent_setup(p, 1, line_neighbours(1), 1e-3));
  EXPECT_THROW(est.update(StepInputs{}.from(2, vec({0.0, 0.0, 0.0}))), Error);
}

}  // namespace
}  // namespace resbed
