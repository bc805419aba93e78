/// @file test_ch5_scenario.cpp
/// Chapter 5's kinds: the robot_arm plant and secure_kfilter agent sections
/// load and round-trip through the canonical YAML; every bad fixture
/// (chapters/ch5/tests/fixtures/bad) is rejected with its `file:line: key:
/// reason`; the summary section computes its metrics from hand-made traces;
/// the design kind checks (5.24).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "chapters/ch5/ch5_specs.hpp"
#include "chapters/ch5/ch5_summary.hpp"
#include "resbed/registry.hpp"
#include "resbed/rng.hpp"
#include "resbed/scenario.hpp"
#include "tests/support/scenario_test_support.hpp"

namespace resbed::ch5 {
namespace {

using test_support::write_temp;

const std::string kSource = RESBED_SOURCE_DIR;
const std::string kFixtures = kSource + "/chapters/ch5/tests/fixtures";

const std::map<std::string, test_support::ExpectedError> kBadCases = {
    {"arm_negative_J.yaml", {9, "plant.J", "must be > 0, got -8.5e-05"}},
    {"arm_bad_scale.yaml", {9, "plant.disturbance_scale", "newton"}},
    {"arm_x0_size.yaml", {8, "plant.x0", "expected 2 entries"}},
    {"arm_unknown_key.yaml", {9, "plant.encoder", "unknown key (did you mean 'encoders'?)"}},
    {"skf_attacked_too_many.yaml", {14, "agents[0].secure_kfilter.attacked", "must be in 0..3, got 4"}},
    {"skf_unknown_monitoring.yaml", {14, "agents[0].secure_kfilter.monitoring", "encoder_vote"}},
    {"skf_diagnostic_without_channel.yaml",
     {14, "agents[0].secure_kfilter.monitoring", "needs plant.true_angle_channel: true"}},
    {"skf_true_channel_without_diagnostic.yaml",
     {14, "agents[0].algorithm", "plant.true_angle_channel is only for monitoring: true_state_diagnostic"}},
    {"skf_explicit_order_size.yaml",
     {14, "agents[0].secure_kfilter.explicit_order[1]", "a mode excludes s = 2 sensors, got 1"}},
    {"skf_explicit_order_id.yaml", {14, "agents[0].secure_kfilter.explicit_order[0][1]", "must be in 1..4 (an encoder id), got 5"}},
    {"skf_explicit_order_incomplete.yaml", {14, "agents[0].secure_kfilter.explicit_order", "AttackModes"}},
    {"skf_bad_k.yaml", {14, "agents[0].secure_kfilter.k", "k1, k2 must be > 0"}},
    {"skf_mu_below_one.yaml", {14, "agents[0].secure_kfilter.mu", "must be >= 1 (the high-gain K-filters of section 5.3 need mu >= 1), got 0.5"}},
    {"skf_mu_overflows_kfilters.yaml",
     {14, "agents[0].secure_kfilter.mu", "the K-filters cannot be built for mu = 1e+30 at step 1e-04: zoh_discretise"}},
    {"skf_unknown_control.yaml", {14, "agents[0].secure_kfilter.control", "pid"}},
    {"skf_desired_unknown_key.yaml",
     {14, "agents[0].secure_kfilter.desired.amplitud", "unknown key (did you mean 'amplitude'?)"}},
    {"design_kfilter_beta_zero.yaml", {17, "design.beta", "must be > 0, got 0"}},
};

TEST(Ch5Scenario, EveryBadFixtureIsRejectedPrecisely) { test_support::expect_bad_fixtures(kFixtures + "/bad", kBadCases); }

std::vector<std::string> chapter_scenarios() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(kSource + "/scenarios"))
    if (e.path().filename().string().rfind("ch5_", 0) == 0 && e.path().extension() == ".yaml")
      out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Ch5Scenario, EveryChapterScenarioLoadsAndRoundTrips) {
  const auto files = chapter_scenarios();
  ASSERT_GE(files.size(), 4u);
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    const Scenario a = load_scenario(f);
    const std::string text = resolved_scenario_yaml(f, {});
    const std::string copy = write_temp("ch5_roundtrip.yaml", text);
    const Scenario b = load_scenario(copy);
    // The canonical form is a fixed point (up to its "# source:" comment line).
    auto body = [](const std::string& y) { return y.substr(y.find("\nname:")); };
    EXPECT_EQ(body(resolved_scenario_yaml(copy, {})), body(text));
    ASSERT_EQ(b.plant.model, "robot_arm");
    EXPECT_EQ(a.plant.as<RobotArmSpec>().arm.x0, b.plant.as<RobotArmSpec>().arm.x0);
    const SecureArmAgentConfig& ca = a.agents[0].as<SecureKFilterSpec>().config;
    const SecureArmAgentConfig& cb = b.agents[0].as<SecureKFilterSpec>().config;
    EXPECT_EQ(ca.estimator.mu, cb.estimator.mu);
    EXPECT_EQ(ca.estimator.attacked, cb.estimator.attacked);
    EXPECT_EQ(ca.estimator.monitoring.quantity, cb.estimator.monitoring.quantity);
    EXPECT_EQ(ca.estimator.monitoring.step, a.step);
    EXPECT_EQ(ca.law, cb.law);
    EXPECT_EQ(ca.desired.phase, cb.desired.phase);
    EXPECT_EQ(a.attacks.size(), b.attacks.size());
  }
}

TEST(Ch5Scenario, PrintedConstantsAndSetOverrides) {
  const std::string sim = kSource + "/scenarios/ch5_simulation.yaml";
  const Scenario s = load_scenario(sim);
  EXPECT_EQ(s.step, 1e-4);
  EXPECT_EQ(s.steps(), 200001u);  // t_0 .. t_200000 = 20 s
  const RobotArmParameters& arm = s.plant.as<RobotArmSpec>().arm;
  EXPECT_EQ(arm.J, 8.5e-5);
  EXPECT_EQ(arm.x0, Eigen::Vector2d(0.6, 0.0));
  const SecureArmAgentConfig& c = s.agents[0].as<SecureKFilterSpec>().config;
  EXPECT_EQ(c.estimator.K0, Eigen::Vector2d(2.0, 1.0));
  EXPECT_EQ(c.open_loop_input.amplitude, 0.004);
  ASSERT_EQ(s.attacks.size(), 1u);
  EXPECT_EQ(s.attacks[0].channels, (std::vector<int>{1, 3}));
  const Scenario mu5 = load_scenario(sim, {"agents[0].secure_kfilter.mu=5", "agents[0].secure_kfilter.switching=false"});
  EXPECT_EQ(mu5.agents[0].as<SecureKFilterSpec>().config.estimator.mu, 5.0);
  EXPECT_FALSE(mu5.agents[0].as<SecureKFilterSpec>().config.estimator.switching_enabled);
}

TEST(Ch5Summary, MetricsFromHandMadeTraces) {
  const Scenario sc = load_scenario(kSource + "/scenarios/ch5_experiment2_attacked.yaml");
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "resbed_test_ch5_summary";
  std::filesystem::create_directories(dir / "traces");
  {
    std::ofstream t(dir / "traces/true_state.csv"), e(dir / "traces/estimate_agent_1.csv");
    t << "step,time,x1,x2\n";
    e << "step,time,xhat1,xhat2,u,y_eta,x1d\n";
    // t_end = 10: the tail is t >= 8. Errors: ||(0.3, 0.4)|| = 0.5 at t = 4 (outside),
    // ||(0.03, 0.04)|| = 0.05 at t = 9; tracking |x1 - x1d| = 0.2 at t = 9.
    t << "0,0,1,2\n40000,4,1,2\n90000,9,1,-7\n100000,10,0,0\n";
    e << "0,0,1,2,0,1,1\n40000,4,0.7,1.6,0,0,0\n90000,9,0.97,-7.04,0,0,0.8\n100000,10,0,0,0,0,0\n";
  }
  nlohmann::json summary;
  summary["metrics"] = nlohmann::json::object();
  summary["agents"] = {{{"id", 1},
                        {"switch_times_s", {0.3, 0.9, 1.2, 1.47}},
                        {"switch_count", 4},
                        {"final_mode", 5},
                        {"final_excluded_sensors", {2, 4}},
                        {"error_bound_525", 0.0828},
                        {"monitoring_reads_true_state", false}}};
  add_ch5_summary(sc, dir.string(), summary);
  const nlohmann::json& m = summary["metrics"];
  EXPECT_EQ(m["attacked_sensors"], nlohmann::json({2, 4}));
  EXPECT_TRUE(m["final_mode_drops_attacked"].get<bool>());
  EXPECT_DOUBLE_EQ(m["identified_at_s"].get<double>(), 1.47);
  EXPECT_NEAR(m["error_tail"].get<double>(), 0.05, 1e-12);
  EXPECT_TRUE(m["error_within_bound"].get<bool>());
  EXPECT_NEAR(m["tracking_error_tail"].get<double>(), 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(m["max_abs_x2"].get<double>(), 7.0);
  EXPECT_EQ(m["tail_rows"].get<int>(), 2);
  EXPECT_FALSE(m.contains("diagnostic"));
  // A final mode that keeps encoder 4: not identified.
  summary["agents"][0]["final_excluded_sensors"] = {1, 2};
  add_ch5_summary(sc, dir.string(), summary);
  EXPECT_FALSE(summary["metrics"]["final_mode_drops_attacked"].get<bool>());
  EXPECT_TRUE(summary["metrics"]["identified_at_s"].is_null());
  std::filesystem::remove_all(dir);
}

TEST(Ch5Design, KFilterConstantsCheck524) {
  const std::string sim = kSource + "/scenarios/ch5_simulation.yaml";
  const DesignKindEntry* kind = registry().design("kfilter_constants");
  ASSERT_NE(kind, nullptr);
  const Scenario s = load_scenario(sim);
  const DesignOutcome ok = kind->run(s, AnySpec(KFilterConstantsSpec{0.1}));
  EXPECT_TRUE(ok.ok) << ok.failure;
  EXPECT_NEAR(ok.facts["mu_min_524"].get<double>(), 34.47, 0.01);  // NOTES: mu >= 34.47 for beta = 0.1
  const Scenario s5 = load_scenario(sim, {"agents[0].secure_kfilter.mu=5"});
  const DesignOutcome bad = kind->run(s5, AnySpec(KFilterConstantsSpec{0.1}));
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.failure.find("(5.24) violated"), std::string::npos) << bad.failure;
}

}  // namespace
}  // namespace resbed::ch5
