// The K-filter constants of section 5.3: P0, (5.13), f, (5.24), (5.25), L1 gains.
#include <gtest/gtest.h>

#include <cmath>

#include "chapters/ch5/kfilter_design.hpp"
#include "chapters/ch5/robot_arm_model.hpp"
#include "resbed/errors.hpp"

namespace resbed::ch5 {
namespace {

const double kSqrt2 = std::sqrt(2.0);

ChainFormSystem arm() { return robot_arm_chain_form(RobotArmParameters{}); }

TEST(KFilterDesign, P0ForSection55Gains) {
  // A0 = [[-2, 1], [-1, 0]]; A0^T P + P A0 = -2 I by hand:
  // -4 p11 - 2 p12 = -2, p11 - 2 p12 - p22 = 0, 2 p12 = -2  =>  P0 = [[1, -1], [-1, 3]].
  const KFilterDesign d(arm(), Eigen::Vector2d(2, 1), 50);
  Eigen::Matrix2d P;
  P << 1, -1, -1, 3;
  EXPECT_LT((d.P0() - P).norm(), 1e-13);
  EXPECT_NEAR(d.lambda_min(), 2 - kSqrt2, 1e-13);
  EXPECT_NEAR(d.lambda_max(), 2 + kSqrt2, 1e-13);
  EXPECT_NEAR(d.P0_norm(), 2 + kSqrt2, 1e-13);
  const Eigen::MatrixXd res = d.A0().transpose() * d.P0() + d.P0() * d.A0() + 2 * Eigen::MatrixXd::Identity(2, 2);
  EXPECT_LT(res.norm(), 1e-13);
}

TEST(KFilterDesign, LyapunovThirdOrder) {
  // (s+1)(s+2)(s+3) = s^3 + 6 s^2 + 11 s + 6: K0 = [6, 11, 6].
  ChainFormSystem s;
  s.n = 3;
  s.bbar = 2.0;
  s.dbar = 0.5;
  s.varphi = [](double x) { return Eigen::Vector3d(0, std::sin(x), 0).eval(); };
  s.varphi_lipschitz = Eigen::Vector3d(0, 1, 0);
  const KFilterDesign d(s, Eigen::Vector3d(6, 11, 6), 3.0);
  const Eigen::MatrixXd res = d.A0().transpose() * d.P0() + d.P0() * d.A0() + 2 * Eigen::MatrixXd::Identity(3, 3);
  EXPECT_LT(res.norm(), 1e-12);
  EXPECT_GT(d.lambda_min(), 0.0);
  EXPECT_LT((d.P0() - d.P0().transpose()).norm(), 1e-15);
  // K_mu = [mu k1, mu^2 k2, mu^3 k3] and (5.13): W A_mu W^-1 = mu A0.
  EXPECT_LT((d.Kmu() - Eigen::Vector3d(18, 99, 162)).norm(), 1e-12);
  EXPECT_LT((d.W() * d.Amu() * d.W().inverse() - 3.0 * d.A0()).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(d.f(), d.P0_norm() * d.P0_norm() * 4.0 * 0.25);
}

TEST(KFilterDesign, ScaledErrorDynamicsSection55) {
  const KFilterDesign d(arm(), Eigen::Vector2d(2, 1), 50);
  Eigen::Matrix2d Amu;
  Amu << -100, 1, -2500, 0;  // A - K_mu E^T, K_mu = [50 * 2, 50^2 * 1]
  EXPECT_LT((d.Amu() - Amu).norm(), 1e-12);
  EXPECT_LT((d.W() * d.Amu() * d.W().inverse() - 50.0 * d.A0()).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(d.decay_rate(), 99.0 / (2 + kSqrt2));
}

TEST(KFilterDesign, BoundsAndMuCondition) {
  // bbar dbar = 0.1 rad/s^2 (per unit inertia): f = (2 + sqrt 2)^2 0.01.
  const KFilterDesign d(arm(), Eigen::Vector2d(2, 1), 50);
  const double lmax = 2 + kSqrt2, lmin = 2 - kSqrt2;
  EXPECT_NEAR(d.f(), lmax * lmax * 0.01, 1e-13);
  const double bound = std::sqrt(lmax * lmax * lmax * 0.01 / (99.0 * lmin));  // (5.25)
  EXPECT_NEAR(d.asymptotic_error_bound(), bound, 1e-14);
  EXPECT_NEAR(bound, 0.0828417, 1e-6);
  EXPECT_NEAR(d.printed_floor(), lmax * lmax * lmax * 0.01 / 99.0, 1e-15);
  // (5.24) with beta = 0.1: mu >= ((2+sqrt2)^3 / (2-sqrt2) + 1) / 2 = 34.47.
  const double mu_min = (lmax * lmax * lmax / lmin + 1.0) / 2.0;
  EXPECT_NEAR(d.minimal_mu(0.1), mu_min, 1e-12);
  EXPECT_NEAR(mu_min, 34.4706, 1e-4);
  EXPECT_TRUE(d.satisfies_mu_condition(0.1));
  EXPECT_FALSE(KFilterDesign(arm(), Eigen::Vector2d(2, 1), 5).satisfies_mu_condition(0.1));
  EXPECT_TRUE(KFilterDesign(arm(), Eigen::Vector2d(2, 1), mu_min * (1 + 1e-12)).satisfies_mu_condition(0.1));
  EXPECT_FALSE(KFilterDesign(arm(), Eigen::Vector2d(2, 1), mu_min * (1 - 1e-9)).satisfies_mu_condition(0.1));
  // The torque reading: bbar dbar = 0.1 / J and (5.25) is 975 rad.
  RobotArmParameters p;
  p.disturbance_scale = DisturbanceScale::kTorque;
  const KFilterDesign t(robot_arm_chain_form(p), Eigen::Vector2d(2, 1), 50);
  EXPECT_NEAR(t.asymptotic_error_bound(), bound / 8.5e-5, 1e-8 * bound / 8.5e-5);
}

TEST(KFilterDesign, LemmaBound) {
  const KFilterDesign d(arm(), Eigen::Vector2d(2, 1), 50);
  const Eigen::Vector2d xt(0.6, -3.0);
  // eps = W x~ = [0.6, -0.06]; V0 = eps^T P0 eps = 0.36 + 0.072 + 0.0108.
  EXPECT_NEAR(d.V0(xt), 0.36 + 2 * 0.036 + 3 * 0.0036, 1e-14);
  const double v0 = d.V0(xt);
  EXPECT_NEAR(d.lemma_bound_sq(0.1, v0),
              (2500.0 * std::exp(-d.decay_rate() * 0.1) * v0 + d.printed_floor()) / d.lambda_min(), 1e-12);
}

TEST(KFilterDesign, ImpulseResponseL1Gains) {
  // k1 = 2, k2 = 1: A_mu has a double pole at -mu. E^T (sI - A_mu)^{-1}:
  //   e_2:    1 / (s + mu)^2                   -> t e^{-mu t} >= 0, L1 = 1 / mu^2,
  //   e_1:    s / (s + mu)^2                   -> (1 - mu t) e^{-mu t},  L1 = 2 / (e mu),
  //   K_mu:   (2 mu s + mu^2) / (s + mu)^2     -> (2 mu - mu^2 t) e^{-mu t}, L1 = 1 + 2 e^{-2}.
  for (double mu : {5.0, 50.0}) {
    const KFilterDesign d(arm(), Eigen::Vector2d(2, 1), mu);
    EXPECT_NEAR(d.output_l1_gains()(1), 1.0 / (mu * mu), 1e-8 / (mu * mu)) << mu;
    EXPECT_NEAR(d.output_l1_gains()(0), 2.0 / (std::exp(1.0) * mu), 1e-8 / mu) << mu;
    EXPECT_NEAR(d.output_l1_gain_Kmu(), 1.0 + 2.0 * std::exp(-2.0), 1e-8) << mu;
  }
  // Underdamped k1 = 1, k2 = 1 at mu = 1: the L1 norm exceeds the DC gain 1 / (mu^2 k2).
  const KFilterDesign u(arm(), Eigen::Vector2d(1, 1), 1.0);
  EXPECT_GT(u.output_l1_gains()(1), 1.0);
}

TEST(KFilterDesign, Preconditions) {
  EXPECT_THROW(KFilterDesign(arm(), Eigen::Vector2d(-2, 1), 50), Error);  // A0 not Hurwitz
  EXPECT_THROW(KFilterDesign(arm(), Eigen::Vector2d(2, 1), 0.5), Error);  // mu < 1
  EXPECT_THROW(KFilterDesign(arm(), Eigen::Vector3d(2, 1, 1), 50), Error);
  EXPECT_THROW(solve_lyapunov(Eigen::Matrix2d::Identity(), Eigen::Matrix2d::Identity()), Error);
}

}  // namespace
}  // namespace resbed::ch5
