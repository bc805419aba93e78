// EventResilientEstimator (chapter 4, (4.4)-(4.22)): the right-hand side
// against hand-computed values, the integration against the analytic
// solution, the event trigger (4.7)-(4.8), the switch to the fixed interval
// sigma after an unacknowledged transmission, (4.13), and the ablations.
#include <gtest/gtest.h>

#include <cmath>

#include "chapters/ch4/event_resilient_estimator.hpp"
#include "tests/support/agent_test_setup.hpp"
#include "resbed/errors.hpp"

namespace resbed {
namespace {

// n_x = n_d = 1, m = 1:  x' = -x + d + f,  d' = 0,  y = x + 0.5 d.
LinearExosystemSpec scalar_plant() {
  LinearExosystemSpec p;
  p.A = Eigen::MatrixXd::Constant(1, 1, -1.0);
  p.B = Eigen::MatrixXd::Constant(1, 1, 1.0);
  p.S = Eigen::MatrixXd::Zero(1, 1);
  p.F = Eigen::MatrixXd::Constant(1, 1, 1.0);
  p.x0 = Eigen::VectorXd::Zero(1);
  p.d0 = Eigen::VectorXd::Zero(1);
  p.sensors = {SensorSpec{1, {ChannelSpec{Eigen::MatrixXd::Constant(1, 1, 1.0), Eigen::MatrixXd::Constant(1, 1, 0.5)}}}};
  return p;
}

Eigen::MatrixXd one(double v) { return Eigen::MatrixXd::Constant(1, 1, v); }
Eigen::VectorXd vec1(double v) { return Eigen::VectorXd::Constant(1, v); }

// K = 2, G = 1, M = -1, J = 0, W = 1, xhat(0) = 1, dhat(0) = 0.5, epshat(0) = 1,
// phi = 1, eps = 0.25, rho = 1.1, q = 0.2, varsigma = 0.005, varpi(0) = 0.01.
EventResilientSpec scalar_spec() {
  EventResilientSpec s;
  s.K = one(2.0);
  s.G = one(1.0);
  s.M = one(-1.0);
  s.J = one(0.0);
  s.W = one(1.0);
  s.x0 = vec1(1.0);
  s.d0 = vec1(0.5);
  s.eps_hat0 = 1.0;
  s.phi = "1";
  s.epsilon = 0.25;
  s.sigma = 0.05;
  return s;
}

constexpr double kH = 0.01;

TEST(EventResilientEstimator, DerivativeByHand) {
  EventResilientEstimator est(scalar_plant(), scalar_spec(), test_support::agent_setup(scalar_plant(), 1, {{2, 1.0}}, kH));
  est.update(StepInputs{}.measure(0, vec1(3.0)).from(2, vec1(0.5)));
  // s = xhat + B dhat = 1.5 = s*_own (nothing sent yet); xi* = 1 * (1.5 - 0.5) = 1.
  EXPECT_DOUBLE_EQ(est.xi_star()(0), 1.0);
  // delta = 3 - 1 - 0.5 * 0.5 = 1.75 = W delta;
  // v = -(1 * 1) / sqrt(1.75^2 * 1 + 0.25) * 1.75 = -1.75 / sqrt(3.3125) = -0.961523947640823.
  EXPECT_NEAR(est.compensation(0.0), -0.961523947640823, 1e-14);
  const Eigen::VectorXd w = est.derivative(0.0, est.ode_state());
  // xhat' = -1 + 2 * 1.75 + (-1) * 1 + 0.5 + v = 2 + v
  EXPECT_NEAR(w(0), 2.0 - 0.961523947640823, 1e-14);
  // dhat' = 0 + 1 * 1.75 + 0 = 1.75
  EXPECT_NEAR(w(1), 1.75, 1e-15);
  // epshat' = -0.03 * 1 + 2 * 0.25 * 1 * 1.75 = 0.845
  EXPECT_NEAR(w(2), 0.845, 1e-15);
  // varpi' = -1.1 * 0.01 - 0.2 * 0 + 0.005 = -0.006  (mu = 0: sbar = s(t_0))
  EXPECT_NEAR(w(3), -0.006, 1e-15);
}

// CVODE calls the right-hand side through derivative_into(), which keeps its
// temporaries between calls: a call must not depend on the one before.
TEST(EventResilientEstimator, DerivativeIntoCarriesNothingFromTheCallBefore) {
  EventResilientEstimator est(scalar_plant(), scalar_spec(), test_support::agent_setup(scalar_plant(), 1, {{2, 1.0}}, kH));
  // Before any measurement delta = 0: xhat' = -1 + 0 + (-1) * 0 + 0.5 + 0 (v = 0 at delta = 0), no neighbour yet.
  Eigen::VectorXd out;
  est.derivative_into(0.0, est.ode_state(), est.xi_star(), out);
  ASSERT_EQ(out.size(), 4);
  EXPECT_NEAR(out(0), -0.5, 1e-15);
  EXPECT_NEAR(out(2), -0.03, 1e-15);  // epshat' = -a1 epshat
  est.update(StepInputs{}.measure(0, vec1(3.0)).from(2, vec1(0.5)));
  const Eigen::VectorXd w = est.ode_state();
  const Eigen::VectorXd other = 2.0 * w + Eigen::VectorXd::Constant(4, 0.3);
  est.derivative_into(0.2, other, est.xi_star(), out);
  est.derivative_into(0.0, w, est.xi_star(), out);
  const Eigen::VectorXd fresh = est.derivative(0.0, w);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(out(i), fresh(i)) << i;  // bit for bit
  EXPECT_NEAR(out(0), 2.0 - 0.961523947640823, 1e-14);  // DerivativeByHand
}

TEST(EventResilientEstimator, SignAsProofNeedsFlipsCompensation) {
  EventResilientSpec spec = scalar_spec();
  spec.compensation_sign = 1.0;
  EventResilientEstimator est(scalar_plant(), spec, test_support::agent_setup(scalar_plant(), 1, {}, kH));
  est.update(StepInputs{}.measure(0, vec1(3.0)));
  EXPECT_NEAR(est.compensation(0.0), 0.961523947640823, 1e-14);
}

TEST(EventResilientEstimator, AdvanceMatchesAnalyticSolution) {
  // No measurement, no neighbours, no compensation: xhat' = -xhat + dhat,
  // dhat' = 0  =>  xhat(t) = dhat0 + (x0 - dhat0) e^-t;  varpi' = -rho varpi - q mu^2 + varsigma.
  EventResilientSpec spec = scalar_spec();
  spec.compensation = Compensation::kNone;
  spec.trigger = Trigger::kPeriodic;  // sbar follows s in every step: mu(t_k) = 0 at every sample
  spec.integrator.rtol = 1e-11;  // 100 restarts of CVODE: the global error is ~100 local ones
  spec.integrator.atol = 1e-13;
  EventResilientEstimator est(scalar_plant(), spec, test_support::agent_setup(scalar_plant(), 1, {}, kH));
  for (uint32_t k = 0; k < 100; ++k) {
    est.advance(k);
    ASSERT_TRUE(est.transmission(k).has_value());
  }
  EXPECT_NEAR(est.estimate()(0), 0.5 + 0.5 * std::exp(-1.0), 1e-7);
  EXPECT_NEAR(est.estimate()(1), 0.5, 1e-12);
  EXPECT_NEAR(est.eps_hat(), 1.0, 1e-15);  // no adaptation without compensation
}

TEST(EventResilientEstimator, EventTriggerFiresWhenMuReachesThreshold) {
  // A measurement far from the estimate makes s move quickly: the first
  // transmission is unconditional (t_i,0), later ones need ||mu||^2 >= varpi.
  EventResilientSpec spec = scalar_spec();
  spec.compensation = Compensation::kNone;
  EventResilientEstimator est(scalar_plant(), spec, test_support::agent_setup(scalar_plant(), 1, {}, kH));
  est.update(StepInputs{}.measure(0, vec1(1.25)));  // delta = 0: s moves only through -xhat + dhat
  est.advance(0);
  ASSERT_TRUE(est.transmission(0).has_value());
  int events = 0, steps_to_next = -1;
  for (uint32_t k = 1; k < 200; ++k) {
    est.advance(k);
    const double mu_sq = est.mu().squaredNorm(), varpi = est.varpi();
    const auto tx = est.transmission(k);
    EXPECT_EQ(tx.has_value(), mu_sq >= varpi) << "step " << k;
    if (tx) {
      ++events;
      if (steps_to_next < 0) steps_to_next = static_cast<int>(k);
      EXPECT_NEAR(est.mu().norm(), 0.0, 1e-15);  // sbar := s at the event (4.5)
    }
  }
  EXPECT_GT(events, 0);
  EXPECT_LT(events, 199);   // not every step
  EXPECT_GT(steps_to_next, 1);
}

TEST(EventResilientEstimator, UnacknowledgedTransmissionSwitchesToFixedInterval) {
  EventResilientSpec spec = scalar_spec();
  spec.compensation = Compensation::kNone;
  spec.varpi0 = 1e3;    // the event condition alone would not fire for a long time
  spec.varsigma = 1e3;  // (keeps varpi large)
  EventResilientEstimator est(scalar_plant(), spec, test_support::agent_setup(scalar_plant(), 1, {{2, 1.0}}, kH));
  est.update(StepInputs{}.from(2, vec1(0.0)));
  est.advance(0);
  const auto first = est.transmission(0);  // instant t_1
  ASSERT_TRUE(first.has_value());
  const double s_sent = (*first)(0);
  est.advance(1);
  EXPECT_FALSE(est.transmission(1).has_value());
  est.update(StepInputs{}.at(2, 2 * kH).outcome(0, false));  // acks missing in step 2
  EXPECT_TRUE(est.dos_mode());
  // (4.13): nothing of ours was ever delivered, so s*_own reverts to the
  // initial s(t_0) = 1 + 0.5 = 1.5, not the value sent.
  EXPECT_NE(s_sent, 1.5);
  EXPECT_DOUBLE_EQ(est.xi_star()(0), 1.5);
  // sigma = 0.05 s = 5 steps after the event at t_1: the next one at t_6 (after advance(5)).
  for (uint32_t k = 2; k < 5; ++k) {
    est.advance(k);
    EXPECT_FALSE(est.transmission(k).has_value()) << k;
  }
  est.advance(5);
  const auto second = est.transmission(5);
  ASSERT_TRUE(second.has_value());
  est.advance(6);
  EXPECT_FALSE(est.transmission(6).has_value());
  est.update(StepInputs{}.at(7, 7 * kH).outcome(5, true));
  EXPECT_FALSE(est.dos_mode());
  // Delivered: xi* = a (s*_own - s_2) = s_sent_at_t6 - 0.
  EXPECT_DOUBLE_EQ(est.xi_star()(0), (*second)(0));
  const nlohmann::json stats = est.final_stats();
  EXPECT_EQ(stats["events_in_dos_mode"], 1);
  EXPECT_EQ(stats["dos_mode_entries"], 1);
}

TEST(EventResilientEstimator, AblationsAndOracle) {
  EventResilientSpec spec = scalar_spec();
  spec.disturbance_observer = false;
  EventResilientEstimator no_dob(scalar_plant(), spec, test_support::agent_setup(scalar_plant(), 1, {}, kH));
  no_dob.update(StepInputs{}.measure(0, vec1(3.0)));
  EXPECT_EQ(no_dob.estimate()(1), 0.0);  // dhat = 0 from the start
  no_dob.advance(0);
  EXPECT_EQ(no_dob.estimate()(1), 0.0);

  spec = scalar_spec();
  spec.compensation = Compensation::kOracle;
  spec.oracle_signal = "2 + sin(pi*t + 0.2)";
  spec.oracle_from = 0.5;
  EventResilientEstimator oracle(scalar_plant(), spec, test_support::agent_setup(scalar_plant(), 1, {}, kH));
  EXPECT_EQ(oracle.compensation(0.25), 0.0);
  EXPECT_NEAR(oracle.compensation(0.75), 2.0 + std::sin(M_PI * 0.75 + 0.2), 1e-14);
}

TEST(EventResilientEstimator, RejectsWrongShapes) {
  EventResilientSpec spec = scalar_spec();
  spec.W = Eigen::MatrixXd::Ones(1, 2);
  EXPECT_THROW(EventResilientEstimator(scalar_plant(), spec, test_support::agent_setup(scalar_plant(), 1, {}, kH)), Error);
  LinearExosystemSpec plant = scalar_plant();
  plant.F = Eigen::MatrixXd::Zero(1, 0);
  EXPECT_THROW(EventResilientEstimator(plant, scalar_spec(), test_support::agent_setup(plant, 1, {}, kH)), Error);
}

}  // namespace
}  // namespace resbed
