// The sample-free reference loop (reference_loop.hpp) on systems with closed
// forms: a continuous controller, an actuator fault, a sensor attack, an
// event-triggered link with a DoS window, the exact Jacobian against
// difference quotients, and the setups it refuses.
#include <gtest/gtest.h>

#include <cmath>

#include "resbed/errors.hpp"
#include "resbed/reference_loop.hpp"

namespace resbed {
namespace {

/// ẋ = a x + u, one sensor (agent 1) y = x, one input channel.
class Scalar final : public PlantModel {
 public:
  explicit Scalar(double a, double x0 = 1.0) : a_(a), x0_(x0) {}
  int state_size() const override { return 1; }
  int input_size() const override { return 1; }
  int noise_size() const override { return 0; }
  std::vector<std::string> state_names() const override { return {"x"}; }
  Eigen::VectorXd initial_state() const override { return Eigen::VectorXd::Constant(1, x0_); }
  void derivatives(double, const Eigen::VectorXd& x, const Eigen::VectorXd& u, const Eigen::VectorXd&,
                   Eigen::VectorXd& xdot) const override {
    xdot.resize(1);
    xdot[0] = a_ * x[0] + u[0];
  }
  std::vector<int> sensor_ids() const override { return {1}; }
  std::vector<int> channel_sizes(int) const override { return {1}; }
  Eigen::VectorXd measure(double, const Eigen::VectorXd& x, int, int) const override { return x; }
  bool has_jacobian() const override { return true; }
  void jacobian(double, const Eigen::VectorXd&, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::MatrixXd& fx,
                Eigen::MatrixXd& fu) const override {
    fx = Eigen::MatrixXd::Constant(1, 1, a_);
    fu = Eigen::MatrixXd::Ones(1, 1);
  }
  Eigen::MatrixXd measurement_jacobian(double, const Eigen::VectorXd&, int, int) const override {
    return Eigen::MatrixXd::Ones(1, 1);
  }

 private:
  double a_, x0_;
};

/// u = −k y on input channel 0; no state of its own.
class Proportional final : public ContinuousLaw {
 public:
  Proportional(double k, bool exact) : k_(k), exact_(exact) {}
  int state_size() const override { return 0; }
  std::vector<std::string> state_names() const override { return {}; }
  Eigen::VectorXd initial_state() const override { return {}; }
  void evaluate(const LawInputs& in, const Eigen::VectorXd&, LawRates& out) const override {
    out.state_rate.resize(0);
    out.actuation = {{0, Eigen::VectorXd::Constant(1, -k_ * (*in.y)[0])}};
  }
  bool has_jacobian() const override { return exact_; }
  void jacobian(const LawInputs&, const Eigen::VectorXd&, LawJacobian& out) const override {
    out.state_rate.resize(0, 1);
    out.actuation = Eigen::MatrixXd::Constant(1, 1, -k_);
  }
  bool on_event(const LawInputs&, Eigen::VectorXd&, const std::vector<int>&, bool) override { return false; }
  void sample(const LawInputs& in, const Eigen::VectorXd&, const SampleContext&) override {
    record_ = Eigen::VectorXd::Constant(1, (*in.y)[0]);
  }
  const Eigen::VectorXd& record() const override { return record_; }

 private:
  double k_;
  bool exact_;
  Eigen::VectorXd record_ = Eigen::VectorXd::Zero(1);
};

/// Records every sample and transmission.
class Recorder final : public ReferenceObserver {
 public:
  void on_sample(long k, double t, const Eigen::VectorXd& x, const std::vector<ReferenceAgentSample>& agents) override {
    ks.push_back(k);
    ts.push_back(t);
    xs.push_back(x);
    std::vector<Eigen::VectorXd> r;
    for (const auto& a : agents) r.push_back(a.law->record());
    records.push_back(r);
  }
  void on_transmission(const ReferenceTransmission& tx) override { transmissions.push_back(tx); }
  void on_attack_switch(double t, const ContinuousAttack& a, bool active) override {
    switches.push_back({t, a.name() + (active ? "+" : "-")});
  }
  std::vector<long> ks;
  std::vector<double> ts;
  std::vector<Eigen::VectorXd> xs;
  std::vector<std::vector<Eigen::VectorXd>> records;
  std::vector<ReferenceTransmission> transmissions;
  std::vector<std::pair<double, std::string>> switches;
};

/// An attack of a test: affine on signals (v -> scale v + offset) in its windows, or dropping transmissions.
class TestAttack final : public ContinuousAttack {
 public:
  TestAttack(std::string name, LinkId link, std::vector<std::pair<double, double>> windows, double scale, double offset,
             bool drops = false)
      : name_(std::move(name)), link_(link), windows_(std::move(windows)), scale_(scale), offset_(offset), drops_(drops) {}
  const std::string& name() const override { return name_; }
  std::string kind() const override { return drops_ ? "dos" : "fdi"; }
  bool targets(const LinkId& link, int) const override { return link == link_; }
  const std::vector<std::pair<double, double>>& windows() const override { return windows_; }
  bool acts_on_signals() const override { return !drops_; }
  void apply_to_signal(double, Eigen::VectorXd& v, Eigen::VectorXd& scale) const override {
    v = scale_ * v.array() + offset_;
    scale = Eigen::VectorXd::Constant(v.size(), scale_);
  }
  bool acts_on_transmissions() const override { return true; }
  bool apply_to_transmission(double, Eigen::VectorXd& v) const override {
    if (drops_) return false;
    v = scale_ * v.array() + offset_;
    return true;
  }

 private:
  std::string name_;
  LinkId link_;
  std::vector<std::pair<double, double>> windows_;
  double scale_, offset_;
  bool drops_;
};

ReferenceSetup proportional_loop(double a, double k, bool exact) {
  ReferenceSetup s;
  s.plant = std::make_shared<Scalar>(a);
  s.input_channel_sizes = {1};
  ReferenceAgent agent;
  agent.id = 1;
  agent.law = std::make_unique<Proportional>(k, exact);
  agent.actuations = {ActuationSpec{0, Eigen::VectorXd::Zero(1)}};
  s.agents.push_back(std::move(agent));
  s.step = 0.01;
  s.steps = 200;  // t = 0..2
  s.integrator.rtol = 1e-10;
  s.integrator.atol = 1e-12;
  return s;
}

TEST(ReferenceLoop, AContinuousControllerMatchesTheClosedForm) {
  // Global errors at rtol 1e-10: BDF2 (local error O(h³), ~4000 steps) about 1.4e-7, the 5th-order ESDIRK below 2e-8.
  for (const auto& [method, tolerance] : {std::pair<const char*, double>{"CVODE_BDF_2", 5e-7},
                                          std::pair<const char*, double>{"ARKODE_ESDIRK547L2SA2_7_4_5", 2e-8}}) {
    ReferenceSetup s = proportional_loop(1.0, 3.0, true);  // ẋ = x − 3x = −2x
    s.integrator.method = method;
    Recorder r;
    const ReferenceOutcome out = run_reference(s, r);
    ASSERT_TRUE(out.completed) << out.failure;
    ASSERT_EQ(r.ts.size(), 201u);
    for (std::size_t k = 0; k < r.ts.size(); ++k) {
      EXPECT_EQ(r.ks[k], static_cast<long>(k));
      EXPECT_NEAR(r.xs[k][0], std::exp(-2.0 * r.ts[k]), tolerance) << method << " t = " << r.ts[k];
      EXPECT_NEAR(r.records[k][0][0], r.xs[k][0], 1e-15);  // the law sees y = x (no attack)
    }
  }
}

TEST(ReferenceLoop, AnActuatorFaultSwitchesAtItsInstantAndASensorAttackIsAffine) {
  // u = −3 y; from t = 1 the actuator applies −u (a reversal): ẋ = x + 3x = 4x.
  ReferenceSetup s = proportional_loop(1.0, 3.0, true);
  s.attacks.push_back(std::make_unique<TestAttack>("reverse", LinkId{LinkKind::kActuation, 1, 0, 0},
                                                   std::vector<std::pair<double, double>>{{1.0, 10.0}}, -1.0, 0.0));
  Recorder r;
  ASSERT_TRUE(run_reference(s, r).completed);
  for (std::size_t k = 0; k < r.ts.size(); ++k) {
    const double t = r.ts[k];
    const double expected = t < 1.0 ? std::exp(-2.0 * t) : std::exp(-2.0) * std::exp(4.0 * (t - 1.0));
    EXPECT_NEAR(r.xs[k][0] / expected, 1.0, 5e-7) << "t = " << t;  // BDF2's global error, as above
  }
  ASSERT_EQ(r.switches.size(), 1u);
  EXPECT_EQ(r.switches[0].first, 1.0);

  // The sensor reads 2 y + 0.5 from t = 0: u = −3 (2x + 0.5), ẋ = −5x − 1.5.
  ReferenceSetup s2 = proportional_loop(1.0, 3.0, true);
  s2.attacks.push_back(std::make_unique<TestAttack>("sensor", LinkId{LinkKind::kMeasurement, 0, 1, -1},
                                                    std::vector<std::pair<double, double>>{{0.0, 10.0}}, 2.0, 0.5));
  Recorder r2;
  ASSERT_TRUE(run_reference(s2, r2).completed);
  for (std::size_t k = 0; k < r2.ts.size(); ++k) {
    const double t = r2.ts[k];
    const double expected = -0.3 + 1.3 * std::exp(-5.0 * t);
    EXPECT_NEAR(r2.xs[k][0], expected, 1e-7) << "t = " << t;
    EXPECT_NEAR(r2.records[k][0][0], 2.0 * r2.xs[k][0] + 0.5, 1e-12);  // what the agent saw
  }
}

TEST(ReferenceLoop, TheExactJacobianAndDifferenceQuotientsAgree) {
  Recorder exact, dq;
  ReferenceSetup a = proportional_loop(-0.5, 2.0, true), b = proportional_loop(-0.5, 2.0, false);
  ASSERT_TRUE(run_reference(a, exact).completed);
  ASSERT_TRUE(run_reference(b, dq).completed);
  ASSERT_EQ(exact.xs.size(), dq.xs.size());
  for (std::size_t k = 0; k < exact.xs.size(); ++k) EXPECT_NEAR(exact.xs[k][0], dq.xs[k][0], 1e-8);
}

/// A sender with s' = 1 (a clock) that transmits s when |s − sent| reaches 0.1.
class Clock final : public ContinuousLaw {
 public:
  int state_size() const override { return 1; }
  std::vector<std::string> state_names() const override { return {"s"}; }
  Eigen::VectorXd initial_state() const override { return Eigen::VectorXd::Zero(1); }
  void evaluate(const LawInputs&, const Eigen::VectorXd&, LawRates& out) const override {
    out.state_rate = Eigen::VectorXd::Ones(1);
    out.actuation.clear();
  }
  LawCommunication communication() const override { return LawCommunication::kEvents; }
  int message_size() const override { return 1; }
  Eigen::VectorXd message(double, const Eigen::VectorXd& s) const override { return s; }
  int root_count() const override { return 1; }
  void roots(const LawInputs&, const Eigen::VectorXd& s, Eigen::Ref<Eigen::VectorXd> g) const override {
    g[0] = std::abs(s[0] - sent_) - 0.1;
  }
  bool on_event(const LawInputs& in, Eigen::VectorXd& s, const std::vector<int>& fired, bool initial) override {
    if (!initial && (fired.empty() || fired[0] <= 0)) return false;
    sent_ = s[0];
    times.push_back(in.t);
    return true;
  }
  void sample(const LawInputs&, const Eigen::VectorXd& s, const SampleContext& c) override {
    record_ = Eigen::Vector2d(s[0], c.transmissions_since_last);
  }
  const Eigen::VectorXd& record() const override { return record_; }
  std::vector<double> times;

 private:
  double sent_ = 0.0;
  Eigen::VectorXd record_ = Eigen::VectorXd::Zero(2);
};

/// A receiver that records the value it holds of agent 1.
class Holder final : public ContinuousLaw {
 public:
  int state_size() const override { return 0; }
  std::vector<std::string> state_names() const override { return {}; }
  Eigen::VectorXd initial_state() const override { return {}; }
  void evaluate(const LawInputs&, const Eigen::VectorXd&, LawRates& out) const override {
    out.state_rate.resize(0);
    out.actuation.clear();
  }
  bool on_event(const LawInputs&, Eigen::VectorXd&, const std::vector<int>&, bool) override { return false; }
  void sample(const LawInputs& in, const Eigen::VectorXd&, const SampleContext&) override {
    const Eigen::VectorXd& v = in.neighbours->front().value;
    record_ = Eigen::VectorXd::Constant(1, v.size() ? v[0] : -1.0);
  }
  const Eigen::VectorXd& record() const override { return record_; }

 private:
  Eigen::VectorXd record_ = Eigen::VectorXd::Zero(1);
};

TEST(ReferenceLoop, EventsAreLocatedAndTransmissionsCrossTheirLinkAttacks) {
  ReferenceSetup s;
  s.plant = std::make_shared<Scalar>(-1.0);  // a sensor of agent 1 the clock does not use
  s.input_channel_sizes = {1};
  ReferenceAgent clock;
  clock.id = 1;
  auto law = std::make_unique<Clock>();
  Clock* clock_law = law.get();
  clock.law = std::move(law);
  clock.out_neighbours = {2};
  ReferenceAgent holder;
  holder.id = 2;
  holder.law = std::make_unique<Holder>();
  holder.in_neighbours = {1};
  s.agents.push_back(std::move(clock));
  s.agents.push_back(std::move(holder));
  s.attacks.push_back(std::make_unique<TestAttack>("jam", LinkId{LinkKind::kEstimate, 1, 2, -1},
                                                   std::vector<std::pair<double, double>>{{0.45, 0.65}}, 1.0, 0.0, true));
  s.step = 0.01;
  s.steps = 105;  // the event at t = 1.0 lies inside the run, not on its end
  Recorder r;
  const ReferenceOutcome out = run_reference(s, r);
  ASSERT_TRUE(out.completed) << out.failure;
  // Events at t = 0, 0.1, ..., 1.0 (to the root finder's precision); the ones at 0.5 and 0.6 are jammed.
  ASSERT_EQ(clock_law->times.size(), 11u);
  for (std::size_t p = 0; p < clock_law->times.size(); ++p)
    EXPECT_NEAR(clock_law->times[p], 0.1 * static_cast<double>(p), 1e-9);
  ASSERT_EQ(r.transmissions.size(), 11u);
  for (const ReferenceTransmission& tx : r.transmissions) {
    const bool jammed = tx.t >= 0.45 && tx.t < 0.65;
    EXPECT_EQ(tx.delivered, !jammed) << tx.t;
    if (jammed) {
      EXPECT_EQ(tx.attack, "jam");
    }
  }
  // What agent 2 holds at t = 0.62: the value of t = 0.4 (0.5 and 0.6 were lost); at 0.75: that of 0.7.
  EXPECT_NEAR(r.records[62][1][0], 0.4, 1e-9);
  EXPECT_NEAR(r.records[75][1][0], 0.7, 1e-9);
  // The sample after an event counts it.
  EXPECT_EQ(r.records[0][0][1], 1.0);
  EXPECT_EQ(r.records[5][0][1], 0.0);
}

TEST(ReferenceLoop, RefusesInconsistentSetups) {
  {
    ReferenceSetup s = proportional_loop(1.0, 1.0, true);
    ReferenceAgent second;
    second.id = 2;
    second.law = std::make_unique<Proportional>(1.0, true);
    second.actuations = {ActuationSpec{0, Eigen::VectorXd::Zero(1)}};  // the same channel
    s.agents.push_back(std::move(second));
    Recorder r;
    EXPECT_THROW(run_reference(s, r), Error);
  }
  {
    ReferenceSetup s = proportional_loop(1.0, 1.0, true);
    s.agents[0].actuations.clear();  // drives a channel it does not declare
    Recorder r;
    const ReferenceOutcome out = run_reference(s, r);
    EXPECT_FALSE(out.completed);
    EXPECT_NE(out.failure.find("does not declare"), std::string::npos) << out.failure;
  }
  {
    ReferenceSetup s = proportional_loop(1.0, 1.0, true);
    s.integrator.method = "RK4";
    Recorder r;
    EXPECT_THROW(run_reference(s, r), SolverError);
  }
}

TEST(ReferenceLoop, ADivergingLoopEndsAsANamedFailureWithTheSamplesBeforeIt) {
  // ẋ = x + u with u = +50 y: x = e^{51 t} overflows long before t = 20.
  ReferenceSetup s = proportional_loop(1.0, -50.0, true);
  s.steps = 2000;
  s.integrator.rtol = 1e-6;
  s.integrator.atol = 1e-9;
  Recorder r;
  const ReferenceOutcome out = run_reference(s, r);
  EXPECT_FALSE(out.completed);
  // x = e^{51 t} reaches 1.8e308 at t = 13.92 s; the step size collapses just before.
  EXPECT_NE(out.failure.find("step size collapsed"), std::string::npos) << out.failure;
  EXPECT_NE(out.failure.find("|x|"), std::string::npos) << out.failure;
  EXPECT_GT(out.t_end, 13.5);
  EXPECT_LT(out.t_end, 13.93);
  EXPECT_GT(r.ts.size(), 100u);  // the samples before the blow-up were observed
  EXPECT_EQ(out.samples_recorded, static_cast<long>(r.ts.size()));
}

}  // namespace
}  // namespace resbed
