// The monitoring function (5.21)-(5.22) and the switching law (5.23):
// hand-computed psi, its jump at each switch, and the switching sequence of
// the secure estimator on a resting arm under a = [0 5 0 5].
#include <gtest/gtest.h>

#include <cmath>

#include "chapters/ch5/monitoring_function.hpp"
#include "chapters/ch5/robot_arm_model.hpp"
#include "chapters/ch5/secure_estimator.hpp"
#include "resbed/errors.hpp"

namespace resbed::ch5 {
namespace {

const double kLmax = 2 + std::sqrt(2.0), kLmin = 2 - std::sqrt(2.0);
const double kRate = 99.0 / kLmax;                // (2 mu - 1) / lambda_max at mu = 50
const double kFloor = kLmax * kLmax * kLmax * 0.01 / 99.0;  // lmax f / (2 mu - 1)

struct ArmFixture {
  ChainFormSystem sys = robot_arm_chain_form(RobotArmParameters{});
  KFilterDesign design{sys, Eigen::Vector2d(2, 1), 50};
};

TEST(Monitoring, PrintedPsiAndItsJump) {
  ArmFixture s;
  MonitoringParameters p;
  p.quantity = MonitoringQuantity::kOutputResidualPrintedFloor;
  MonitoringFunction m(s.sys, s.design, p);
  m.anchor(1, 0.0, 0.6, Eigen::Vector2d(0, 0));
  // (5.21), q = 1: mu^2 e^{-rate t} lmax [0.36 + 0 + alpha(0) = 1] + floor.
  auto psi1 = [&](double t) { return 2500.0 * std::exp(-kRate * t) * kLmax * 1.36 + kFloor; };
  for (double t : {0.0, 0.05, 0.3}) EXPECT_NEAR(m.psi(t), psi1(t), 1e-10 * psi1(t)) << t;
  EXPECT_DOUBLE_EQ(m.floor(), kFloor);
  EXPECT_DOUBLE_EQ(m.varpi(-2.5), kLmin * 6.25);  // (5.22)
  // Switch at t1 = 0.3 with r(t1) = -2.5, xhat(t1) = [3.1, 4]: alpha(1) = 2.
  const double before = m.psi(0.3);
  m.anchor(2, 0.3, -2.5, Eigen::Vector2d(3.1, 4.0));
  const double after = 2500.0 * kLmax * (6.25 + 2.0 * 16.0 / 2500.0 + 2.0) + kFloor;
  EXPECT_NEAR(m.psi(0.3), after, 1e-10 * after);
  EXPECT_NEAR(m.psi(0.3) - before, after - psi1(0.3), 1e-9 * after);
  EXPECT_GT(m.psi(0.3), m.varpi(-2.5));
  EXPECT_EQ(m.q(), 2);
  EXPECT_DOUBLE_EQ(m.alpha(0), 1.0);
  EXPECT_DOUBLE_EQ(m.alpha(5), 6.0);  // alpha(j) = j + 1
}

TEST(Monitoring, ModelResidualFloor) {
  // rho = G_2 bbar dbar + h xbar2 (G_K + G_2 L_2), G_2 = 1/2500, G_K = 1 + 2 e^{-2},
  // L_2 = m g phi / J; psi = (sqrt(T) + sqrt(lmin) rho)^2.
  ArmFixture s;
  MonitoringParameters p;  // model residual, h = 1e-4, xbar2 = 20
  MonitoringFunction m(s.sys, s.design, p);
  const double L = 0.04312 / 8.5e-5;
  const double rho = 0.1 / 2500.0 + 1e-4 * 20.0 * (1.0 + 2.0 * std::exp(-2.0) + L / 2500.0);
  EXPECT_NEAR(m.residual_floor(), rho, 1e-9);
  EXPECT_NEAR(rho, 2.987e-3, 1e-6);
  m.anchor(1, 1.0, 0.2, Eigen::Vector2d(0.1, -5.0));
  const double T = 2500.0 * std::exp(-kRate * 0.5) * kLmax * (0.04 + 2.0 * 25.0 / 2500.0 + 1.0);
  EXPECT_NEAR(m.transient(1.5), T, 1e-10 * T);
  const double psi = std::pow(std::sqrt(T) + std::sqrt(kLmin) * rho, 2);
  EXPECT_NEAR(m.psi(1.5), psi, 1e-8 * psi);  // rho carries the quadrature error of G (< 1e-8)
  EXPECT_NEAR(m.floor(), kLmin * rho * rho, 2e-8 * kLmin * rho * rho);
}

/// The arm at rest at x1 = 0 (u = 0, no disturbance): y = [0 5 0 5] at every sample.
void run_resting(SecureEstimator& e, double duration, double h) {
  const Eigen::Vector4d y(0, 5, 0, 5);
  for (int k = 0; k * h <= duration; ++k) {
    const double before = k > 0 ? e.psi() : 0.0;  // psi(t_{k-1}) of the running interval
    e.update(k * h, y, 0.0);
    if (e.switched()) {
      const int q = e.switch_count() + 1;
      const double alpha = q - 1 + 1.0;  // alpha(q-1) = q
      // The jump: psi(t_q) >= mu^2 lmax alpha(q-1) while psi(t_q^-) <= varpi before the switch.
      EXPECT_GE(e.psi(), 2500.0 * kLmax * alpha) << "switch " << q - 1;
      EXPECT_GT(e.psi(), e.psi_before_switch());
      EXPECT_LT(e.psi_before_switch(), before + 1e-12);  // psi decays between switches
      EXPECT_GT(e.psi(), e.varpi());                     // no second switch at t_q
    }
    e.advance(0.0);
  }
}

TEST(Monitoring, SwitchingSequenceOnARestingArm) {
  for (MonitoringQuantity q : {MonitoringQuantity::kModelResidual, MonitoringQuantity::kOutputResidualPrintedFloor,
                               MonitoringQuantity::kTrueStateDiagnostic}) {
    ArmFixture s;
    SecureEstimatorConfig c;
    c.monitoring.quantity = q;
    SecureEstimator e(s.sys, c);
    run_resting(e, 6.0, 1e-4);
    // Lexicographic modes: {1,2}, {1,3}, {1,4}, {2,3} are wrong, {2,4} is eta = 5.
    EXPECT_EQ(e.switch_count(), 4) << kMonitoringQuantities.name(q);
    EXPECT_EQ(e.mode(), 5) << kMonitoringQuantities.name(q);
    EXPECT_EQ(e.excluded_sensors(), (std::vector<int>{2, 4})) << kMonitoringQuantities.name(q);
    ASSERT_EQ(e.switch_times().size(), 4u);
    EXPECT_LT(e.switch_times().back(), 4.0) << kMonitoringQuantities.name(q);
    EXPECT_NEAR(e.estimate()(0), 0.0, 1e-6);
    EXPECT_NEAR(e.y_eta(), 0.0, 0.0);
  }
}

TEST(Monitoring, SwitchingDisabledAndDiagnosticNeedsTruth) {
  ArmFixture s;
  SecureEstimatorConfig c;
  c.switching_enabled = false;
  SecureEstimator e(s.sys, c);
  run_resting(e, 2.0, 1e-4);
  EXPECT_EQ(e.switch_count(), 0);
  EXPECT_EQ(e.mode(), 1);
  SecureEstimatorConfig d;
  d.monitoring.quantity = MonitoringQuantity::kTrueStateDiagnostic;
  SecureEstimator diag(s.sys, d);
  EXPECT_THROW(diag.update(0.0, Eigen::Vector4d(0, 5, 0, 5)), Error);
  EXPECT_EQ(kMonitoringQuantities.value("model_residual"), MonitoringQuantity::kModelResidual);
  EXPECT_THROW(kMonitoringQuantities.value("varpi"), Error);
}

}  // namespace
}  // namespace resbed::ch5

namespace resbed::ch5 {
namespace {

/// The arm at rest at x1* = (pi - 2.5)/2, held there by u = m g phi sin x1*:
/// the first mode's y_eta = x1* + 2.5 satisfies sin(y_eta) = sin(x1*), so its
/// model residual vanishes. Only the kept encoders' disagreement exposes it.
SecureEstimator run_gravity_consistent_rest(bool consistency) {
  const RobotArmParameters arm;
  const ChainFormSystem sys = robot_arm_chain_form(arm);
  SecureEstimatorConfig c;
  c.monitoring.kept_set_consistency = consistency;
  SecureEstimator e(sys, c);
  const double x1 = (3.141592653589793 - 2.5) / 2.0;
  const double u = arm.m * arm.g * arm.phi * std::sin(x1);
  const Eigen::Vector4d y(x1, x1 + 5, x1, x1 + 5);
  const double h = 1e-4;
  for (int k = 0; k * h <= 6.0; ++k) {
    e.update(k * h, y);
    e.advance(u);
  }
  return e;
}

TEST(Monitoring, GravityConsistentWrongModeNeedsKeptSetConsistency) {
  const SecureEstimator without = run_gravity_consistent_rest(false);
  EXPECT_EQ(without.switch_count(), 0);  // the residual alone is blind here
  EXPECT_EQ(without.mode(), 1);
  EXPECT_LT(std::abs(without.residual()), 1e-6);
  EXPECT_NEAR(without.estimate()(0), (3.141592653589793 + 2.5) / 2.0, 1e-5);  // off by 2.5 rad
  const SecureEstimator with = run_gravity_consistent_rest(true);
  EXPECT_EQ(with.switch_count(), 4);
  EXPECT_EQ(with.excluded_sensors(), (std::vector<int>{2, 4}));
  EXPECT_NEAR(with.estimate()(0), (3.141592653589793 - 2.5) / 2.0, 1e-6);
}

TEST(Monitoring, KeptSetConsistencyIsSilentInTheAttackFreeMode) {
  ArmFixture s;
  MonitoringParameters p;
  MonitoringFunction m(s.sys, s.design, p);
  EXPECT_DOUBLE_EQ(m.monitored(-0.01, 0.0), 0.01);
  EXPECT_DOUBLE_EQ(m.monitored(0.01, 5.0), 5.0);
  p.encoder_noise_bound = 1e-3;  // spread <= 2 nu is noise, not evidence
  MonitoringFunction noisy(s.sys, s.design, p);
  EXPECT_DOUBLE_EQ(noisy.monitored(1e-4, 1.5e-3), 1e-4);
  EXPECT_NEAR(noisy.monitored(1e-4, 1.0), 0.998, 1e-15);
  p.quantity = MonitoringQuantity::kOutputResidualPrintedFloor;  // the ablation ignores it
  EXPECT_DOUBLE_EQ(MonitoringFunction(s.sys, s.design, p).monitored(0.01, 5.0), 0.01);
}

}  // namespace
}  // namespace resbed::ch5
