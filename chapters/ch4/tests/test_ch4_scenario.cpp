/// @file test_ch4_scenario.cpp
/// Chapter 4's scenario sections: the event_resilient agent section and
/// design kind load, round-trip through the canonical YAML, extend a base,
/// and reject every bad fixture (chapters/ch4/tests/fixtures/bad) with its error.
#include <gtest/gtest.h>

#include <fstream>

#include "chapters/ch4/event_resilient_design_kind.hpp"
#include "chapters/ch4/event_resilient_spec.hpp"
#include "plant/linear_exosystem/linear_exosystem_spec.hpp"
#include "resbed/scenario.hpp"
#include "tests/support/scenario_test_support.hpp"

namespace resbed {
namespace {

using test_support::write_temp;

const std::string kFixtures = std::string(RESBED_SOURCE_DIR) + "/chapters/ch4/tests/fixtures";

const std::map<std::string, test_support::ExpectedError> kBadCases = {
    {"er_missing_G.yaml", {28, "agents[0].event_resilient.G", "missing required key 'G'"}},
    {"er_no_deception_input.yaml", {26, "agents[0].event_resilient", "plant F must be n_x x 1 (got n_u = 0)"}},
    {"er_varpi0_too_small.yaml", {25, "agents[0].event_resilient.varpi0", "(4.8) needs varpi0 > varsigma / rho"}},
    {"er_unknown_trigger.yaml", {30, "agents[1].event_resilient.trigger", "unknown trigger 'sometimes'"}},
    {"er_oracle_without_signal.yaml", {30, "agents[1].event_resilient.compensation", "needs oracle_signal"}},
    {"er_foreign_section.yaml", {30, "agents[1].luenberger", "does not belong to algorithm 'event_resilient'"}},
    {"er_bad_sign.yaml", {25, "agents[0].event_resilient.compensation_sign", "must be -1 (as printed in (4.21)) or 1"}},
    {"er_bad_phi.yaml", {25, "agents[0].event_resilient.phi", "does not parse"}},
    {"design_er_F_not_column.yaml",
     {24, "design.kind", "kind event_resilient needs plant.F of shape n_x x 1 (the deception input matrix of (4.1)), got 2x2"}},
    {"design_er_no_exosystem.yaml", {23, "design.kind", "kind event_resilient needs an exosystem (n_d > 0)"}},
    {"design_er_W_missing.yaml", {23, "design.W", "missing required key 'W' (one row W_i, 1 x m_i, per agent; or design_W: true;"}},
    {"design_er_W_with_design_W.yaml", {26, "design.W", "must be absent with design_W: true"}},
    {"design_er_W_row_count.yaml", {25, "design.W", "expected one row W_i per agent (N = 2), got 1"}},
    {"design_er_W_row_size.yaml", {25, "design.W[1]", "expected 1 entries (m_i = 1 sensor rows of agent 2), got 2"}},
    {"design_er_theta1_max_zero.yaml", {25, "design.theta1_max", "must be > 0, got 0"}},
    {"design_er_q_negative.yaml", {25, "design.q", "must be >= 0, got -0.2"}},
    {"design_er_varrho0_ratio.yaml", {25, "design.varrho0_ratio", "must be in (0, 1) (0 < varrho_0 < varrho_1), got 1.5"}},
    {"design_er_bound_not_above_p_min.yaml", {26, "design.bound", "must be > p_min 2 (p_min I <= P_i <= bound I), got 1.5"}},
    {"design_er_luenberger_key.yaml",
     {25, "design.decay", "unknown key; allowed here: kind, margin, bound, Theta, theta1_max, theta3_min"}},
};

TEST(Ch4Scenario, EveryBadFixtureIsRejectedPrecisely) { test_support::expect_bad_fixtures(kFixtures + "/bad", kBadCases); }

TEST(ScenarioResolved, EventResilientDesignRoundTrips) {
  // The resolved file (what every process of a run reloads) must keep the design section of
  // kind event_resilient, W_i included, and load again.
  const std::string src = kFixtures + "/good/ch4_grid_design.yaml";
  for (const auto& sets : {std::vector<std::string>{"design.q=0.25"},
                           std::vector<std::string>{"design.design_W=true", "design.W=null"}}) {
    const auto a = load_scenario(src, sets);
    const auto b = load_scenario(write_temp("ch4_resolved_ch4.yaml", resolved_scenario_yaml(src, sets)));
    ASSERT_TRUE(a.design && b.design);
    EXPECT_EQ(b.design->kind, "event_resilient");
    EXPECT_EQ(a.design->as<EventResilientDesignSpec>().params.design_W, b.design->as<EventResilientDesignSpec>().params.design_W);
    EXPECT_EQ(a.design->as<EventResilientDesignSpec>().params.q, b.design->as<EventResilientDesignSpec>().params.q);
    EXPECT_EQ(a.design->as<EventResilientDesignSpec>().params.Theta, b.design->as<EventResilientDesignSpec>().params.Theta);
    EXPECT_EQ(a.design->as<EventResilientDesignSpec>().params.bound, b.design->as<EventResilientDesignSpec>().params.bound);
    ASSERT_EQ(a.design->as<EventResilientDesignSpec>().W.size(), b.design->as<EventResilientDesignSpec>().W.size());
    for (size_t i = 0; i < a.design->as<EventResilientDesignSpec>().W.size(); ++i) EXPECT_EQ(a.design->as<EventResilientDesignSpec>().W[i], b.design->as<EventResilientDesignSpec>().W[i]);
    EXPECT_EQ(scenario_to_yaml(a), scenario_to_yaml(b));
  }
  EXPECT_EQ(load_scenario(src, {"design.q=0.25"}).design->as<EventResilientDesignSpec>().W.size(), 4u);
}



TEST(Scenario, EventResilientAgentsLoadWithDefaults) {
  const auto sc = load_scenario(kFixtures + "/good/ch4_minimal.yaml");
  ASSERT_EQ(sc.agents.size(), 2u);
  const auto& e1 = sc.agents[0].as<EventResilientSpec>();
  EXPECT_EQ(sc.agents[0].algorithm, "event_resilient");
  EXPECT_EQ(e1.trigger, Trigger::kEvent);
  EXPECT_EQ(e1.compensation, Compensation::kAdaptive);
  EXPECT_EQ(e1.compensation_sign, -1.0);
  EXPECT_EQ(e1.rho, 1.1);
  EXPECT_EQ(e1.sigma, 0.05);
  EXPECT_EQ(e1.x0, Eigen::VectorXd::Zero(2));
  EXPECT_EQ(sc.agents[1].as<EventResilientSpec>().trigger, Trigger::kPeriodic);
  EXPECT_EQ(sc.agents[1].as<EventResilientSpec>().compensation, Compensation::kNone);
  EXPECT_EQ(sc.record_size(1), 3);  // [xhat; dhat]
  // The canonical form reloads to the same scenario.
  const std::string yaml = scenario_to_yaml(sc);
  const std::string path = ::testing::TempDir() + "/ch4_minimal_resolved.yaml";
  std::ofstream(path) << yaml;
  EXPECT_EQ(scenario_to_yaml(load_scenario(path)), yaml);
}

TEST(Scenario, ExtendsMergesMapsOverTheBase) {
  const auto base = load_scenario(kFixtures + "/good/ch4_minimal.yaml");
  const auto child = load_scenario(kFixtures + "/good/ch4_minimal_child.yaml");
  EXPECT_EQ(child.name, "ch4_minimal_child");
  EXPECT_EQ(base.name, "ch4_minimal");
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(child.agents[i].as<EventResilientSpec>().compensation_sign, 1.0);
    EXPECT_EQ(child.agents[i].as<EventResilientSpec>().K, base.agents[i].as<EventResilientSpec>().K);
  }
  EXPECT_EQ(child.agents[1].as<EventResilientSpec>().trigger, Trigger::kPeriodic);  // inherited agent key
  EXPECT_EQ(child.plant.as<LinearExosystemSpec>().F, base.plant.as<LinearExosystemSpec>().F);
  EXPECT_EQ(child.seed, base.seed);
}

}  // namespace
}  // namespace resbed
