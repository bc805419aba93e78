// Chapter 3: the plant model (3.1)-(3.5), the three-stage estimator (3.6)-(3.7),
// (3.23)-(3.26) and the H-infinity baseline, against hand-derived values.
#include <gtest/gtest.h>

#include <cmath>

#include "chapters/ch3/ch3_agent_model.hpp"
#include "chapters/ch3/ch3_multi_disturbance_model.hpp"
#include "chapters/ch3/hinf_baseline_estimator.hpp"
#include "chapters/ch3/three_stage_estimator.hpp"
#include "resbed/errors.hpp"
#include "resbed/scenario.hpp"
#include "tests/support/agent_test_setup.hpp"

using namespace resbed;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

const Scenario& fdi() {
  static const Scenario sc = [] {
    return load_scenario(std::string(RESBED_SOURCE_DIR) + "/scenarios/ch3_fdi.yaml");
  }();
  return sc;
}

MatrixXd M1(double v) { return MatrixXd::Constant(1, 1, v); }

/// A small agent model: A, C given, G = I, no nonlinearity unless asked.
Ch3AgentModel toy(double g = 0.0, double hg = 0.0) {
  Ch3AgentModel m;
  m.agent = 1;
  m.A.resize(2, 2);
  m.A << -1.0, 0.5, 0.0, -2.0;
  m.G = MatrixXd::Identity(2, 2);
  m.g_gain = g;
  m.h_gain = hg;
  m.omega = 3.0;
  m.C.resize(1, 2);
  m.C << 1.0, 2.0;
  m.H = MatrixXd::Ones(1, 2);
  m.D1.resize(1, 2);
  m.D1 << 0.5, -0.25;
  m.S.resize(2, 2);
  m.S << 0, -1, 1, 0;
  m.D2 = M1(0.5);
  return m;
}

ThreeStageSpec toy_spec() {
  ThreeStageSpec s;
  s.K = (MatrixXd(2, 1) << 1.0, 0.5).finished();
  s.M = -2.0 * MatrixXd::Identity(2, 2);
  s.L = (MatrixXd(2, 1) << 0.3, -0.2).finished();
  s.Kn = (MatrixXd(2, 1) << 0.7, 0.1).finished();
  s.Mn = -1.0 * MatrixXd::Identity(2, 2);
  s.J = M1(4.0);
  s.threshold = 1.0;
  s.switch_window = 1.0;
  s.switch_level = 0.01;
  s.switch_min_time = 2.0;
  s.substeps = 2;
  return s;
}

}  // namespace

TEST(Ch3Plant, DerivativeAndMeasurementAsInEquations31To32) {
  const Scenario& sc = fdi();
  Ch3MultiDisturbanceModel m(sc.plant.as<Ch3PlantSpec>(), sc.step, 1234);
  ASSERT_EQ(m.state_size(), 2 + 8);
  EXPECT_EQ(m.noise_size(), 1);
  VectorXd z(10);
  z << 1.0, -2.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8;
  const double t = 0.03;  // sin(10 pi t) = sin(0.3 pi)
  const double s = std::sin(0.3 * M_PI);
  VectorXd dz;
  m.derivatives(t, z, VectorXd(0), VectorXd::Constant(1, 0.5), dz);
  // x' = A x + sin(10 pi t) x + [0.16; 0.18] w
  EXPECT_NEAR(dz(0), -0.98 * 1.0 + 0.40 * -2.0 + s * 1.0 + 0.16 * 0.5, 1e-14);
  EXPECT_NEAR(dz(1), 0.15 * 1.0 - 0.75 * -2.0 + s * -2.0 + 0.18 * 0.5, 1e-14);
  // d_3' = S_3 d_3 with S_3 = [[0, -1], [1, 0]]: d_3 = z(6..7)
  EXPECT_NEAR(dz(6), -0.6, 1e-15);
  EXPECT_NEAR(dz(7), 0.5, 1e-15);
  // d_1' = S_1 d_1, S_1 = [[0, -0.1], [0.1, 0]]
  EXPECT_NEAR(dz(2), -0.1 * 0.2, 1e-15);
  // y_3 = C_3 x + 0.5 sin(10 pi t) H x + D_3 v_3 + D1_3 d_3 with v_3 at sample k = 3
  const double v3 = m.measurement_noise(3, 3)(0);
  EXPECT_LE(std::abs(v3), 1.0);
  const double y3 = 0.74 * 1.0 + 0.75 * -2.0 + 0.5 * s * (1.0 - 2.0) + 0.16 * v3 + 0.10 * 0.5 + 0.10 * 0.6;
  EXPECT_NEAR(m.measure(t, z, 3, 0)(0), y3, 1e-14);
}

TEST(Ch3Plant, MeasurementNoiseIsBoundedDeterministicAndIndependentPerSample) {
  const Scenario& sc = fdi();
  const Ch3PlantSpec& ps = sc.plant.as<Ch3PlantSpec>();
  Ch3MultiDisturbanceModel a(ps, sc.step, 99), b(ps, sc.step, 99), c(ps, sc.step, 100);
  double mean = 0.0, max = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double v = a.measurement_noise(1, k)(0);
    EXPECT_EQ(v, b.measurement_noise(1, k)(0));
    mean += v / 2000;
    max = std::max(max, std::abs(v));
  }
  EXPECT_LE(max, 1.0);
  EXPECT_GT(max, 0.99);            // uniform on [-1, 1]: the extremes are reached
  EXPECT_LT(std::abs(mean), 0.05);  // 3 sigma of the mean: 3 / sqrt(3 * 2000) = 0.039
  EXPECT_NE(a.measurement_noise(1, 5)(0), c.measurement_noise(1, 5)(0));
  EXPECT_NE(a.measurement_noise(1, 5)(0), a.measurement_noise(2, 5)(0));
}

TEST(Ch3Scenario, LoadsTheSection36ParametersAndRoundTrips) {
  const Scenario& sc = fdi();
  ASSERT_EQ(sc.agent_count(), 4);
  const Ch3PlantSpec& ps = sc.plant.as<Ch3PlantSpec>();
  EXPECT_EQ(ps.disturbance_size(), 8);
  EXPECT_EQ(ps.sensor(3).D1(0, 0), 0.10);
  EXPECT_EQ(sc.plant.descriptor.noise.kind, NoiseSpec::Kind::kUniformBall);
  EXPECT_EQ(sc.plant.descriptor.derived_seeds, std::vector<std::string>{"plant.measurement_noise"});
  EXPECT_EQ(sc.agents[0].algorithm, "three_stage");
  EXPECT_EQ(sc.record_size(1), 2 + 2 + 1);
  EXPECT_EQ(sc.topology.adjacency(2, 0), 1.0);  // L_31 = -1
  EXPECT_EQ(sc.topology.adjacency(0, 2), 0.0);  // L_13 = 0
  EXPECT_EQ(scenario_to_yaml(load_scenario(sc.source_file)), scenario_to_yaml(sc));
}

TEST(ThreeStage, Stage1DerivativeIsEquation36) {
  const Ch3AgentModel md = toy(0.7, 0.3);
  ThreeStageSpec sp = toy_spec();
  sp.x0 = (VectorXd(2) << 0.2, -0.1).finished();
  sp.d0 = (VectorXd(2) << 0.05, 0.4).finished();
  ThreeStageEstimator e(md, sp, test_support::agent_setup(1, 0.1, {{2, 1.5}}, {1}));
  const VectorXd xj = (VectorXd(2) << 1.0, 1.0).finished();
  e.update(StepInputs{}.measure(0, VectorXd::Constant(1, 0.9)).from(2, xj));
  VectorXd s(5);
  s << 0.3, -0.2, 0.1, 0.6, 0.0;
  const double t = 0.4, tk = 0.3;
  const VectorXd x = s.head(2), d = s.segment(2, 2);
  const double delta = 0.9 - (md.C * x)(0) - (md.D1 * d)(0) - 0.3 * std::sin(3.0 * tk) * (x(0) + x(1));
  const VectorXd dx = md.A * x + sp.K * delta + sp.M * (1.5 * (x - xj)) + 0.7 * std::sin(3.0 * t) * x;
  const VectorXd dd = md.S * d + sp.L * delta;
  const VectorXd got = e.derivative(t, s, tk);
  EXPECT_LT((got.head(2) - dx).norm(), 1e-14);
  EXPECT_LT((got.segment(2, 2) - dd).norm(), 1e-14);
  EXPECT_EQ(got(4), 0.0);  // no attack observer in stage 1
}

TEST(ThreeStage, SwitchesOnTheObservableCriterionThenDetectsAndTracksABias) {
  // Truth x = 0, d = 0 and the estimator starting there: delta = 0 exactly
  // until a bias b enters the measurement. Window 1 s at h = 0.1 is full at
  // t = 0.9; switch_min_time 2 => switch at t = 2.0.
  const Ch3AgentModel md = toy();
  ThreeStageSpec sp = toy_spec();
  sp.alarm_hold = 0.0;
  ThreeStageEstimator e(md, sp, test_support::agent_setup(1, 0.1, {}, {1}));
  uint32_t k = 0;
  for (; k < 30; ++k) {
    e.update(StepInputs{}.at(k, 0.1 * k).measure(0, VectorXd::Zero(1)));
    e.advance(k);
  }
  ASSERT_TRUE(e.switch_time().has_value());
  EXPECT_NEAR(*e.switch_time(), 2.0, 1e-12);
  EXPECT_EQ(e.stage(), 2);
  EXPECT_TRUE(e.alarm_onsets().empty());
  // Bias b = 3 > threshold 1 from t = 3.0: alarm at that very sample.
  double f_prev = 0.0;
  for (; k < 400; ++k) {
    e.update(StepInputs{}.at(k, 0.1 * k).measure(0, VectorXd::Constant(1, 3.0)));
    const Eigen::VectorXd in = e.internals();  // at t_k, before advance(k)
    if (k == 30) {
      EXPECT_NEAR(in(0), 3.0, 1e-12);  // residue
      EXPECT_EQ(in(2), 1.0);           // alarm
      EXPECT_EQ(in(3), 3.0);           // stage 3
    }
    const bool alarm = e.alarm();
    e.advance(k);
    const double f = e.estimate()(4);
    if (!alarm) {
      EXPECT_EQ(f, f_prev);  // fhat frozen without an alarm (3.25)
    }
    f_prev = f;
  }
  ASSERT_FALSE(e.alarm_onsets().empty());
  EXPECT_NEAR(e.alarm_onsets().front(), 3.0, 1e-12);
  // As written (no hold) the observer stops once rho <= beta: the residue
  // left over is at most the threshold.
  e.update(StepInputs{}.at(k, 0.1 * k).measure(0, VectorXd::Constant(1, 3.0)));
  EXPECT_LE(e.internals()(0), sp.threshold + 1e-9);
  EXPECT_GT(e.estimate()(4), 0.0);
}

TEST(ThreeStage, AlarmHoldKeepsTheAttackObserverRunningToTheExactBias) {
  // Variant alarm_hold: with the observer running, the equilibrium has
  // delta = 0 and A e_chi = 0, so D2 fhat equals the bias exactly.
  const Ch3AgentModel md = toy();
  ThreeStageSpec sp = toy_spec();
  sp.alarm_hold = 1000.0;
  ThreeStageEstimator e(md, sp, test_support::agent_setup(1, 0.1, {}, {1}));
  for (uint32_t k = 0; k < 3000; ++k) {
    e.update(StepInputs{}.at(k, 0.1 * k).measure(0, VectorXd::Constant(1, k >= 30 ? 3.0 : 0.0)));
    e.advance(k);
  }
  EXPECT_NEAR(0.5 * e.estimate()(4), 3.0, 1e-6);  // D2 fhat = bias
  EXPECT_LT(e.estimate().head(2).norm(), 1e-6);   // chi back at the truth x = 0
  EXPECT_EQ(e.alarm_onsets().size(), 1u);
}

TEST(ThreeStage, RefusesToRunWithoutDesignedGains) {
  ThreeStageSpec sp = toy_spec();
  sp.threshold = 0.0;
  EXPECT_THROW(ThreeStageEstimator(toy(), sp, test_support::agent_setup(1, 0.1, {}, {1})), Error);
  sp = toy_spec();
  sp.J = MatrixXd::Zero(2, 1);
  EXPECT_THROW(ThreeStageEstimator(toy(), sp, test_support::agent_setup(1, 0.1, {}, {1})), Error);
}

TEST(HinfBaseline, DerivativeHasNoDisturbanceOrAttackTerm) {
  const Ch3AgentModel md = toy(0.7, 0.3);
  HinfBaselineSpec sp;
  sp.K = (MatrixXd(2, 1) << 1.0, 0.5).finished();
  sp.M = -2.0 * MatrixXd::Identity(2, 2);
  HinfBaselineEstimator e(md, sp, test_support::agent_setup(1, 0.1, {{3, 0.5}}, {1}));
  const VectorXd xj = (VectorXd(2) << -1.0, 2.0).finished();
  e.update(StepInputs{}.measure(0, VectorXd::Constant(1, 0.9)).from(3, xj));
  const VectorXd x = (VectorXd(2) << 0.3, -0.2).finished();
  const double delta = 0.9 - (md.C * x)(0) - 0.3 * std::sin(3.0 * 0.3) * (x(0) + x(1));
  const VectorXd want = md.A * x + sp.K * delta + sp.M * (0.5 * (x - xj)) + 0.7 * std::sin(3.0 * 0.4) * x;
  EXPECT_LT((e.derivative(0.4, x, 0.3) - want).norm(), 1e-14);
}

TEST(Ch3AgentModel, Rk4IsExactToItsOrderOnALinearSystem) {
  // x' = -x over h = 1 with 10 substeps: error of RK4 ~ (h/10)^4 / 120 per step.
  const VectorXd x = rk4([](double, const VectorXd& s) { return VectorXd(-s); }, 0.0, VectorXd::Ones(1), 1.0, 10);
  EXPECT_NEAR(x(0), std::exp(-1.0), 1e-6);
}
