/// @file test_ch6_scenario.cpp
/// Chapter 6's scenario sections: the plant double_pendulum_group and the
/// agents containment_nussbaum / containment_leader load with the §6.5
/// defaults, round-trip through the canonical YAML, describe the plant
/// (sensors, input channel sizes, no derived seeds), and every bad fixture
/// (chapters/ch6/tests/fixtures/bad) is rejected with its file:line: key: reason.
#include <gtest/gtest.h>

#include <numbers>

#include "chapters/ch6/ch6_specs.hpp"
#include "resbed/scenario.hpp"
#include "tests/support/scenario_test_support.hpp"

namespace resbed {
namespace {

using test_support::write_temp;

const std::string kFixtures = std::string(RESBED_SOURCE_DIR) + "/chapters/ch6/tests/fixtures";

const std::map<std::string, test_support::ExpectedError> kBadCases = {
    {"ch6_Xi_not_spd.yaml", {29, "agents[0].containment_nussbaum.Xi", "must be symmetric positive definite"}},
    {"ch6_bad_kbar.yaml", {30, "agents[1].containment_nussbaum.kbar", "needs k̄_1 > 0 and k̄_2 > 0 (A_c of (6.30) Hurwitz), got [2, -1]"}},
    {"ch6_body_twice.yaml", {14, "plant.bodies[1].agent", "agent 1 already has a body"}},
    {"ch6_body_unknown_key.yaml", {15, "plant.bodies[2].mass", "unknown key; allowed here: agent, M1, M2, M3, x0"}},
    {"ch6_body_x0_size.yaml", {15, "plant.bodies[2].x0", "expected 4 entries"}},
    {"ch6_fault_element_out_of_range.yaml", {48, "attacks[4].elements[0]", "element 2 out of range: input channel 2 has entries 0..1"}},
    {"ch6_fixed_sign_not_unit.yaml", {29, "agents[0].containment_nussbaum.fixed_sign", "entries must be +1 or -1, got 0.5"}},
    {"ch6_fixed_sign_without_fixed_gain.yaml", {29, "agents[0].containment_nussbaum.fixed_sign", "is only used with gain: fixed"}},
    {"ch6_leader_missing_amplitude.yaml", {41, "agents[5].containment_leader.amplitude", "missing required key 'amplitude'"}},
    {"ch6_leader_phase_size.yaml", {38, "agents[4].containment_leader.phase_pi", "expected 2 entries"}},
    {"ch6_leader_unknown_start.yaml", {35, "agents[3].containment_leader.start", "unknown start 'rest' (supported: zero, steady_state)"}},
    {"ch6_leader_with_sensor_kind.yaml", {35, "agents[3].containment_leader", "does not belong to algorithm 'containment_nussbaum'"}},
    {"ch6_negative_sigma.yaml", {31, "agents[2].containment_nussbaum.sigma", "must be > 0, got -1"}},
    {"ch6_unknown_gain.yaml", {31, "agents[2].containment_nussbaum.gain", "unknown gain 'adaptive' (supported: nussbaum, fixed)"}},
    {"ch6_zero_M2.yaml", {14, "plant.bodies[1].M2", "must be nonzero (the input gain of (6.77))"}},
};

TEST(Ch6Scenario, EveryBadFixtureIsRejectedPrecisely) { test_support::expect_bad_fixtures(kFixtures + "/bad", kBadCases); }

TEST(Ch6Scenario, LoadsWithTheSection65Defaults) {
  const Scenario sc = load_scenario(kFixtures + "/good/ch6_minimal.yaml");
  ASSERT_EQ(sc.agents.size(), 6u);
  const auto& plant = sc.plant.as<ch6::PendulumGroupSpec>();
  ASSERT_EQ(plant.bodies.size(), 3u);
  EXPECT_EQ(plant.bodies[1].m3, 0.5);
  EXPECT_EQ(plant.bodies[1].x0, Eigen::Vector4d(0.6, 0.3, 0, 0));
  EXPECT_EQ(sc.plant.descriptor.input_channel_sizes, (std::vector<int>{2, 2, 2}));
  ASSERT_EQ(sc.plant.descriptor.sensors.size(), 3u);
  EXPECT_EQ(sc.plant.descriptor.sensors[2].agent, 3);
  EXPECT_EQ(sc.plant.descriptor.sensors[2].channel_sizes, std::vector<int>{2});
  EXPECT_TRUE(sc.plant.descriptor.derived_seeds.empty());  // nothing random
  EXPECT_EQ(sc.plant.descriptor.state_names.front(), "f1.y1");
  const auto& f = sc.agents[0].as<ch6::ContainmentFollowerSpec>().params;
  const auto thesis = ch6::ContainmentNussbaumParams::thesis_section_6_5();
  EXPECT_EQ(f.sigma, 1.0);
  EXPECT_EQ(f.lambda, 0.05);
  EXPECT_EQ(f.kbar, thesis.kbar);
  EXPECT_EQ(f.c1, 5.0);
  EXPECT_EQ(f.g, 5.0);
  EXPECT_EQ(f.Gamma.front()(0, 0), 2.0);
  EXPECT_EQ(f.Xi.front(), Eigen::MatrixXd::Identity(6, 6));
  EXPECT_EQ(f.gain_mode, ch6::GainMode::kNussbaum);
  const auto& l5 = sc.agents[4].as<ch6::ContainmentLeaderSpec>();
  EXPECT_EQ(l5.reference.amplitude, (std::vector<double>{1.4, 1.0}));
  EXPECT_EQ(l5.reference.phase[1], 0.65 * std::numbers::pi);
  // The leaders of the scenario are the in-process harness's leaders, bit for bit.
  for (int j = 4; j <= 6; ++j) {
    const auto& l = sc.agents[static_cast<size_t>(j - 1)].as<ch6::ContainmentLeaderSpec>();
    const auto ref = ch6::thesis_leader_reference(j);
    EXPECT_EQ(l.reference.amplitude, ref.amplitude) << j;
    EXPECT_EQ(l.reference.frequency, ref.frequency) << j;
    EXPECT_EQ(l.reference.phase, ref.phase) << j;
  }
}

TEST(Ch6Scenario, RoundTripsThroughTheResolvedYaml) {
  const std::string src = kFixtures + "/good/ch6_minimal.yaml";
  for (const auto& sets : {std::vector<std::string>{},
                           std::vector<std::string>{"agents[1].containment_nussbaum.gain=fixed",
                                                    "agents[1].containment_nussbaum.fixed_sign=[-1, 1]",
                                                    "agents[4].containment_leader.start=steady_state",
                                                    "agents[0].containment_nussbaum.communication=continuous"}}) {
    const Scenario a = load_scenario(src, sets);
    const Scenario b = load_scenario(write_temp("ch6_resolved.yaml", resolved_scenario_yaml(src, sets)));
    EXPECT_EQ(scenario_to_yaml(a), scenario_to_yaml(b));
    EXPECT_EQ(a.agents[1].as<ch6::ContainmentFollowerSpec>().params.fixed_sign,
              b.agents[1].as<ch6::ContainmentFollowerSpec>().params.fixed_sign);
    EXPECT_EQ(a.agents[4].as<ch6::ContainmentLeaderSpec>().reference.phase,
              b.agents[4].as<ch6::ContainmentLeaderSpec>().reference.phase);
  }
  const Scenario v = load_scenario(src, {"agents[1].containment_nussbaum.gain=fixed",
                                         "agents[1].containment_nussbaum.fixed_sign=[-1, 1]"});
  EXPECT_EQ(v.agents[1].as<ch6::ContainmentFollowerSpec>().params.gain_mode, ch6::GainMode::kFixedSign);
  EXPECT_EQ(v.agents[1].as<ch6::ContainmentFollowerSpec>().params.fixed_sign, Eigen::Vector2d(-1, 1));
}

TEST(Ch6Scenario, EveryCommittedCh6ScenarioLoads) {
  for (const char* name : {"ch6_containment", "ch6_no_faults", "ch6_sigma5", "ch6_sigma5_no_faults", "ch6_no_reversals",
                           "ch6_continuous", "ch6_continuous_no_faults", "ch6_fixed_sign", "ch6_fixed_minus",
                           "ch6_fixed_minus_no_faults", "ch6_double_reversal"}) {
    SCOPED_TRACE(name);
    const Scenario sc = load_scenario(std::string(RESBED_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
    EXPECT_EQ(sc.agents.size(), 6u);
    EXPECT_EQ(sc.duration, 60.0);
  }
}

}  // namespace
}  // namespace resbed
