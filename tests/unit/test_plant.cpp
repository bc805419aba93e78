// LinearExosystemModel, NoiseSource and PlantSimulator.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <unsupported/Eigen/MatrixFunctions>

#include "plant/linear_exosystem/linear_exosystem_model.hpp"
#include "plant/noise_source.hpp"
#include "plant/plant_simulator.hpp"
#include "resbed/errors.hpp"
#include "resbed/rng.hpp"

namespace resbed {
namespace {

// n_x = 2, n_d = 2, n_u = 1; agent 1 with two channels, agent 2 with one.
LinearExosystemSpec small_spec() {
  LinearExosystemSpec s;
  s.A.resize(2, 2);
  s.A << -0.5, 1.0, -1.0, -0.5;
  s.B.resize(2, 2);
  s.B << 1.0, 0.0, 0.5, 1.0;
  s.S.resize(2, 2);
  s.S << 0.0, 2.0, -2.0, 0.0;  // harmonic disturbance
  s.F.resize(2, 1);
  s.F << 0.0, 1.0;
  s.x0.resize(2);
  s.x0 << 1.0, -2.0;
  s.d0.resize(2);
  s.d0 << 0.3, 0.1;
  ChannelSpec c1{Eigen::MatrixXd(1, 2), Eigen::MatrixXd(1, 2)};
  c1.C << 1.0, 0.0;
  c1.D << 0.2, 0.0;
  ChannelSpec c2{Eigen::MatrixXd(2, 2), Eigen::MatrixXd(2, 2)};
  c2.C << 0.0, 1.0, 1.0, 1.0;
  c2.D << 0.0, 0.4, 0.1, 0.1;
  ChannelSpec c3{Eigen::MatrixXd(1, 2), Eigen::MatrixXd(1, 2)};
  c3.C << 0.0, 2.0;
  c3.D << 1.0, -1.0;
  s.sensors = {SensorSpec{1, {c1, c2}}, SensorSpec{2, {c3}}};
  return s;
}

IntegratorSpec tight() {
  IntegratorSpec s;
  s.rtol = 1e-10;
  s.atol = 1e-12;
  return s;
}

TEST(LinearExosystemModel, ShapesNamesAndDerivatives) {
  const LinearExosystemSpec spec = small_spec();
  const LinearExosystemModel m(spec);
  EXPECT_EQ(m.state_size(), 4);
  EXPECT_EQ(m.input_size(), 1);
  EXPECT_EQ(m.noise_size(), 2);
  EXPECT_EQ(m.state_names(), (std::vector<std::string>{"x1", "x2", "d1", "d2"}));
  EXPECT_EQ(m.sensor_ids(), (std::vector<int>{1, 2}));
  EXPECT_EQ(m.channel_sizes(1), (std::vector<int>{1, 2}));
  EXPECT_EQ(m.channel_sizes(2), (std::vector<int>{1}));
  Eigen::VectorXd z0(4);
  z0 << 1.0, -2.0, 0.3, 0.1;
  EXPECT_EQ(m.initial_state(), z0);

  Eigen::VectorXd u(1), w(2), zdot;
  u << 0.7;
  w << 0.05, -0.02;
  m.derivatives(0.0, z0, u, w, zdot);
  // By hand: x' = A x + B d + F u
  //   x1' = -0.5*1 + 1*(-2) + 1*0.3 + 0*0.1 + 0      = -2.2
  //   x2' = -1*1 - 0.5*(-2) + 0.5*0.3 + 1*0.1 + 0.7  =  0.95
  //   d1' = 2*0.1 + 0.05 = 0.25,   d2' = -2*0.3 - 0.02 = -0.62
  Eigen::VectorXd expect(4);
  expect << -2.2, 0.95, 0.25, -0.62;
  EXPECT_LT((zdot - expect).norm(), 1e-15);
}

TEST(LinearExosystemModel, MeasurementIsCxPlusDd) {
  const LinearExosystemModel m(small_spec());
  Eigen::VectorXd z(4);
  z << 1.5, -0.5, 2.0, -1.0;
  // channel (1,0): 1*1.5 + 0.2*2 = 1.9
  EXPECT_NEAR(m.measure(0.0, z, 1, 0)[0], 1.9, 1e-15);
  // channel (1,1): [-0.5 + 0.4*(-1); 1.5 - 0.5 + 0.1*2 + 0.1*(-1)] = [-0.9; 1.1]
  const Eigen::VectorXd y = m.measure(0.0, z, 1, 1);
  ASSERT_EQ(y.size(), 2);
  EXPECT_NEAR(y[0], -0.9, 1e-15);
  EXPECT_NEAR(y[1], 1.1, 1e-15);
  // channel (2,0): 2*(-0.5) + 2 - (-1) = 2
  EXPECT_NEAR(m.measure(0.0, z, 2, 0)[0], 2.0, 1e-15);
  EXPECT_LT((m.measure(0.0, z, 1, 1) - m.augmented_output(1, 1) * z).norm(), 1e-15);
  EXPECT_THROW(m.measure(0.0, z, 3, 0), Error);
  EXPECT_THROW(m.measure(0.0, z, 1, 2), Error);
}

TEST(LinearExosystemModel, RejectsInconsistentShapes) {
  LinearExosystemSpec s = small_spec();
  s.B.resize(2, 3);
  s.B.setZero();
  EXPECT_THROW(LinearExosystemModel{s}, Error);
  s = small_spec();
  s.sensors[0].channels[0].D.resize(1, 3);
  EXPECT_THROW(LinearExosystemModel{s}, Error);
  s = small_spec();
  s.sensors[1].agent = 1;
  EXPECT_THROW(LinearExosystemModel{s}, Error);
}

TEST(LinearExosystemModel, NoDisturbanceNoInput) {
  LinearExosystemSpec s;
  s.A = Eigen::MatrixXd::Constant(1, 1, -1.0);
  s.x0 = Eigen::VectorXd::Constant(1, 2.0);
  s.sensors = {SensorSpec{1, {ChannelSpec{Eigen::MatrixXd::Constant(1, 1, 3.0), Eigen::MatrixXd()}}}};
  const LinearExosystemModel m(s);
  EXPECT_EQ(m.state_size(), 1);
  EXPECT_EQ(m.noise_size(), 0);
  EXPECT_EQ(m.input_size(), 0);
  EXPECT_NEAR(m.measure(0.0, m.initial_state(), 1, 0)[0], 6.0, 1e-15);
}

// Over each step z(t+h) = e^{A_z h} z + (int_0^h e^{A_z s} ds) [F 0; 0 I] [u; w].
TEST(PlantSimulator, StepsMatchMatrixExponentialWithPiecewiseConstantInputs) {
  const auto model = std::make_shared<const LinearExosystemModel>(small_spec());
  PlantSimulator sim(model, tight());
  const int n = model->state_size();
  Eigen::MatrixXd G(n, 3);
  G << model->augmented_input(), model->augmented_noise();
  Eigen::MatrixXd blk = Eigen::MatrixXd::Zero(n + 3, n + 3);
  const double h = 0.01;
  blk.topLeftCorner(n, n) = model->augmented_A() * h;
  blk.topRightCorner(n, 3) = G * h;
  const Eigen::MatrixXd E = blk.exp();
  const Eigen::MatrixXd Phi = E.topLeftCorner(n, n), Gam = E.topRightCorner(n, 3);

  Rng rng(5);
  Eigen::VectorXd z = model->initial_state();
  for (int k = 0; k < 300; ++k) {
    Eigen::VectorXd u(1), w(2), uw(3);
    u << rng.uniform(-1, 1);  // inputs jump at every sample instant
    w << rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3);
    uw << u, w;
    const Eigen::VectorXd one_step = Phi * sim.state() + Gam * uw;  // from the simulated state
    sim.advance((k + 1) * h, u, w);
    z = Phi * z + Gam * uw;                                           // exact trajectory
    ASSERT_EQ(sim.time(), (k + 1) * h);
    // Local error of one interval (rtol 1e-10) and global error after k steps.
    ASSERT_LT((sim.state() - one_step).norm(), 1e-9 * (1.0 + z.norm())) << "step " << k;
    ASSERT_LT((sim.state() - z).norm(), 1e-7 * (1.0 + z.norm())) << "step " << k;
  }
  EXPECT_LT((sim.measure(1, 1) - model->augmented_output(1, 1) * sim.state()).norm(), 1e-14);
}

TEST(PlantSimulator, RejectsWrongInputSizes) {
  const auto model = std::make_shared<const LinearExosystemModel>(small_spec());
  PlantSimulator sim(model, tight());
  EXPECT_THROW(sim.advance(0.1, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(2)), Error);
  EXPECT_THROW(sim.advance(0.1, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1)), Error);
  sim.advance(0.1, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(2));
  EXPECT_THROW(sim.advance(0.05, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(2)), Error);
}

bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0;
}

// The input of step k of a run whose u is held for a stretch, then jumps:
// the pattern of an actuation that a deception attack switches on.
Eigen::VectorXd input_of(int k) {
  Eigen::VectorXd u(1);
  // ... and at the end a +0 -> -0 switch: equal as numbers, not as bits.
  u << (k < 40 ? 0.0 : k < 80 ? std::sin(0.3 * k) : k < 120 ? 1.5 : k < 140 ? 0.0 : -0.0);
  return u;
}

// Speculating on every interval (right on held stretches, wrong at every
// jump) leaves every state bit for bit that of a run that never speculates.
TEST(PlantSimulator, SpeculationLeavesEveryStateBitForBitUnchanged) {
  const auto model = std::make_shared<const LinearExosystemModel>(small_spec());
  PlantSimulator plain(model, tight()), guessing(model, tight());
  Rng rng(11);
  const double h = 0.01;
  int speculated = 0;
  for (int k = 0; k < 160; ++k) {
    Eigen::VectorXd w(2);
    w << rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3);
    if (k > 0) {
      const double before = guessing.time();
      const Eigen::VectorXd x_before = guessing.state();
      if (guessing.speculate((k + 1) * h, w)) ++speculated;
      ASSERT_TRUE(guessing.speculating());
      ASSERT_EQ(guessing.time(), before) << "speculation must not show";
      ASSERT_TRUE(same_bits(guessing.state(), x_before));
    }
    plain.advance((k + 1) * h, input_of(k), w);
    guessing.advance((k + 1) * h, input_of(k), w);
    ASSERT_FALSE(guessing.speculating());
    ASSERT_EQ(guessing.time(), plain.time());
    ASSERT_TRUE(same_bits(guessing.state(), plain.state())) << "step " << k;
  }
  EXPECT_EQ(speculated, 159);  // every interval after the first: the noise changes at each
}

// Without noise the next interval would continue CVODE's history, which a
// speculation would overwrite: it does not speculate then, nor before the
// first interval (no u to keep).
TEST(PlantSimulator, SpeculatesOnlyWhereTheIntervalRestartsAnyway) {
  const auto model = std::make_shared<const LinearExosystemModel>(small_spec());
  PlantSimulator sim(model, tight());
  const Eigen::VectorXd u = Eigen::VectorXd::Ones(1), w = Eigen::VectorXd::Zero(2);
  EXPECT_FALSE(sim.speculate(0.01, w));
  sim.advance(0.01, u, w);
  EXPECT_FALSE(sim.speculate(0.02, w));  // same w: no restart to rely on
  EXPECT_FALSE(sim.speculating());
  EXPECT_THROW(sim.speculate(0.01, Eigen::VectorXd::Ones(2)), Error);  // not after time()
  EXPECT_THROW(sim.speculate(0.02, Eigen::VectorXd::Ones(3)), Error);  // wrong size
  ASSERT_TRUE(sim.speculate(0.02, Eigen::VectorXd::Ones(2)));
  EXPECT_THROW(sim.speculate(0.02, Eigen::VectorXd::Ones(2)), Error);  // one at a time
}

// An advance() with the last interval's u and w after a speculation with
// another w would have continued the history the speculation overwrote:
// refused, not silently different.
TEST(PlantSimulator, AnIntervalThatCannotBeReproducedIsRefused) {
  const auto model = std::make_shared<const LinearExosystemModel>(small_spec());
  PlantSimulator sim(model, tight());
  const Eigen::VectorXd u = Eigen::VectorXd::Ones(1), w = Eigen::VectorXd::Zero(2);
  sim.advance(0.01, u, w);
  ASSERT_TRUE(sim.speculate(0.02, Eigen::VectorXd::Ones(2)));
  EXPECT_THROW(sim.advance(0.02, u, w), Error);
}

// A model whose right-hand side fails for u + w > 2: a speculation that
// holds u = 1 into an interval with w = 1.5 fails quietly; the advance() of
// that interval reports the failure, and one with another u integrates.
class FailsAboveTwo final : public PlantModel {
 public:
  int state_size() const override { return 1; }
  int input_size() const override { return 1; }
  int noise_size() const override { return 1; }
  std::vector<std::string> state_names() const override { return {"x"}; }
  Eigen::VectorXd initial_state() const override { return Eigen::VectorXd::Ones(1); }
  void derivatives(double, const Eigen::VectorXd& x, const Eigen::VectorXd& u, const Eigen::VectorXd& w,
                   Eigen::VectorXd& xdot) const override {
    if (u(0) + w(0) > 2.0) throw Error("u + w above two");
    xdot.resize(1);
    xdot(0) = -x(0) + u(0) + w(0);
  }
  std::vector<int> sensor_ids() const override { return {}; }
  std::vector<int> channel_sizes(int) const override { return {}; }
  Eigen::VectorXd measure(double, const Eigen::VectorXd&, int, int) const override { return {}; }
};

TEST(PlantSimulator, AFailedSpeculationSurfacesOnlyInTheAdvanceItGuessed) {
  const auto model = std::make_shared<const FailsAboveTwo>();
  const auto v = [](double x) { return Eigen::VectorXd::Constant(1, x); };
  PlantSimulator failing(model, tight());
  failing.advance(0.1, v(1.0), v(0.1));
  ASSERT_TRUE(failing.speculate(0.2, v(1.5)));  // fails inside, quietly
  EXPECT_THROW(failing.advance(0.2, v(1.0), v(1.5)), Error);

  PlantSimulator plain(model, tight()), guessing(model, tight());
  plain.advance(0.1, v(1.0), v(0.1));
  guessing.advance(0.1, v(1.0), v(0.1));
  ASSERT_TRUE(guessing.speculate(0.2, v(1.5)));
  plain.advance(0.2, v(0.2), v(1.5));
  guessing.advance(0.2, v(0.2), v(1.5));  // wrong guess: integrates the actual interval
  EXPECT_TRUE(same_bits(guessing.state(), plain.state()));
  EXPECT_EQ(guessing.time(), 0.2);
}

// The measurements of a speculated interval (what the plant sends in an
// early frame) are those of the advance() that takes it, bit for bit; none
// without a speculation, or after one that failed.
TEST(PlantSimulator, ASpeculatedIntervalIsMeasuredAsItsAdvanceWillBe) {
  const auto model = std::make_shared<const LinearExosystemModel>(small_spec());
  PlantSimulator sim(model, tight());
  EXPECT_THROW(sim.measure_speculated(1, 0), Error);
  Rng rng(5);
  int compared = 0;
  for (int k = 0; k < 60; ++k) {
    Eigen::VectorXd w(2);
    w << rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3);
    std::vector<Eigen::VectorXd> early;
    if (k > 0 && sim.speculate((k + 1) * 0.01, w) && sim.speculation_ready())
      for (int channel : {0, 1}) early.push_back(sim.measure_speculated(1, channel));
    const bool guessed_right = k > 0 && same_bits(input_of(k), input_of(k - 1));
    sim.advance((k + 1) * 0.01, input_of(k), w);
    if (!guessed_right || early.empty()) continue;
    for (int channel : {0, 1}) ASSERT_TRUE(same_bits(early[static_cast<size_t>(channel)], sim.measure(1, channel)));
    ++compared;
  }
  EXPECT_EQ(compared, 39);  // the held stretch k = 1..39; from 40 on u = sin(0.3 k) changes every step
  EXPECT_FALSE(sim.speculation_ready());
  EXPECT_THROW(sim.measure_speculated(1, 0), Error);

  const auto failing_model = std::make_shared<const FailsAboveTwo>();
  PlantSimulator failing(failing_model, tight());
  failing.advance(0.1, Eigen::VectorXd::Ones(1), Eigen::VectorXd::Constant(1, 0.1));
  ASSERT_TRUE(failing.speculate(0.2, Eigen::VectorXd::Constant(1, 1.5)));
  EXPECT_TRUE(failing.speculating());
  EXPECT_FALSE(failing.speculation_ready());
  EXPECT_THROW(failing.measure_speculated(1, 0), Error);
}

TEST(NoiseSource, NoneIsZero) {
  NoiseSource src(NoiseSpec{NoiseSpec::Kind::kNone, 1.0}, 3, 1);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(src.draw(), Eigen::VectorXd::Zero(3));
}

TEST(NoiseSource, UniformBallRespectsBoundAndFillsTheBall) {
  const NoiseSpec spec{NoiseSpec::Kind::kUniformBall, 0.1};  // gamma_m of section 4.6
  const int n = 4, draws = 10000;
  NoiseSource src(spec, n, derive_seed(1, "plant.noise"));
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(n);
  int inner = 0;  // inside the ball of half the radius: probability 2^-n
  double max_sq = 0.0;
  for (int i = 0; i < draws; ++i) {
    const Eigen::VectorXd w = src.draw();
    ASSERT_EQ(w.size(), n);
    const double sq = w.squaredNorm();
    ASSERT_LE(sq, spec.bound_sq * (1.0 + 1e-12));
    max_sq = std::max(max_sq, sq);
    if (sq <= spec.bound_sq / 4.0) ++inner;
    mean += w;
  }
  mean /= draws;
  EXPECT_LT(mean.norm(), 0.01);               // centred (radius 0.316)
  EXPECT_GT(max_sq, 0.99 * spec.bound_sq);     // reaches the boundary
  EXPECT_NEAR(inner / double(draws), 1.0 / 16.0, 0.01);
}

TEST(NoiseSource, ReproducibleFromSeed) {
  const NoiseSpec spec{NoiseSpec::Kind::kUniformBall, 0.1};
  NoiseSource a(spec, 4, 77), b(spec, 4, 77), c(spec, 4, 78);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const Eigen::VectorXd wa = a.draw(), wc = c.draw();
    ASSERT_EQ(wa, b.draw());
    differs = differs || wa != wc;
  }
  EXPECT_TRUE(differs);
}

TEST(NoiseSource, RejectsANegativeBound) {
  EXPECT_THROW(NoiseSource(NoiseSpec{NoiseSpec::Kind::kUniformBall, -1.0}, 2, 0), Error);
}

}  // namespace
}  // namespace resbed
