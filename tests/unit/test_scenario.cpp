/// @file test_scenario.cpp
/// Scenario loader: a good fixture, one bad fixture per validation error
/// (tests/fixtures/bad/*.yaml, every file must be listed in kBadCases),
/// overrides, the resolved (canonical) YAML round trip and the flagship.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "agents/luenberger/luenberger_spec.hpp"
#include "plant/linear_exosystem/linear_exosystem_spec.hpp"
#include "resbed/errors.hpp"
#include "resbed/scenario.hpp"
#include "tests/support/scenario_test_support.hpp"

namespace fs = std::filesystem;
using resbed::LinearExosystemSpec;
using resbed::LinkId;
using resbed::LinkKind;
using resbed::LuenbergerSpec;
using resbed::ScenarioError;
using resbed::test_support::expect_error;
using resbed::test_support::write_temp;

namespace {

const std::string kFixtures = RESBED_FIXTURE_DIR;
const std::string kGood = kFixtures + "/good/grid_minimal.yaml";
const std::string kFlagship = std::string(RESBED_SOURCE_DIR) + "/scenarios/grid_luenberger.yaml";

}  // namespace

// ------------------------------------------------------------- good fixture

TEST(Scenario, GoodFixtureLoads) {
  const resbed::Scenario sc = resbed::load_scenario(kGood);
  EXPECT_EQ(sc.name, "grid_minimal");
  EXPECT_EQ(sc.source_file, kGood);
  EXPECT_DOUBLE_EQ(sc.duration, 1.0);
  EXPECT_DOUBLE_EQ(sc.step, 0.1);
  EXPECT_EQ(sc.steps(), 11u);
  EXPECT_EQ(sc.seed, 42u);
  ASSERT_EQ(sc.agent_count(), 3);

  const auto& lin = sc.plant.as<LinearExosystemSpec>();
  EXPECT_EQ(sc.plant.model, "linear_exosystem");
  EXPECT_EQ(lin.state_size(), 2);
  EXPECT_EQ(lin.disturbance_size(), 1);
  EXPECT_EQ(sc.plant.descriptor.input_size(), 1);
  EXPECT_DOUBLE_EQ(lin.A(0, 1), 0.5);
  EXPECT_EQ(lin.x0, Eigen::Vector2d(1, 2));
  EXPECT_EQ(lin.d0.size(), 1);
  EXPECT_DOUBLE_EQ(lin.d0(0), 0.5);  // scalar shorthand
  EXPECT_EQ(lin.noise.kind, "none");
  EXPECT_DOUBLE_EQ(sc.plant.integrator.rtol, 1e-8);  // default

  ASSERT_EQ(lin.sensors.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(lin.sensors[i].agent, i + 1);
  EXPECT_EQ(lin.sensors[0].channels.size(), 1u);
  ASSERT_EQ(lin.sensors[1].channels.size(), 2u);
  EXPECT_EQ(lin.sensors[1].output_size(), 2);
  EXPECT_EQ(lin.sensors[0].channels[0].D, Eigen::MatrixXd::Zero(1, 1));  // D default
  EXPECT_DOUBLE_EQ(lin.sensors[1].channels[0].D(0, 0), 0.1);

  // Agents are sorted by id; agent_defaults merged, agent keys win.
  for (int i = 0; i < 3; ++i) EXPECT_EQ(sc.agents[i].id, i + 1);
  const auto& a1 = sc.agents[0].as<LuenbergerSpec>();
  EXPECT_FALSE(a1.augmented);
  EXPECT_EQ(a1.K.rows(), 2);
  EXPECT_EQ(a1.K.cols(), 1);
  EXPECT_EQ(a1.L, -0.5 * Eigen::MatrixXd::Identity(2, 2));
  EXPECT_EQ(a1.z0, Eigen::Vector2d(0.5, 0.5));
  const auto& a2 = sc.agents[1].as<LuenbergerSpec>();
  EXPECT_TRUE(a2.augmented);
  EXPECT_EQ(sc.record_size(2), 3);
  EXPECT_EQ(a2.K.rows(), 3);
  EXPECT_EQ(a2.K.cols(), 2);
  EXPECT_EQ(a2.L, -Eigen::MatrixXd::Identity(3, 3));
  ASSERT_EQ(a2.L_per_neighbour.count(3), 1u);
  EXPECT_EQ(a2.L_per_neighbour.at(3), -2 * Eigen::MatrixXd::Identity(3, 3));
  EXPECT_EQ(a2.z0, Eigen::VectorXd::Zero(3));
  ASSERT_EQ(sc.agents[2].actuations.size(), 1u);
  EXPECT_EQ(sc.agents[2].actuations[0].channel, 0);
  EXPECT_DOUBLE_EQ(sc.agents[2].actuations[0].nominal(0), 0.25);

  // Links: measurement plant->i, estimate j->i for a_ij > 0, actuation.
  const std::vector<LinkId> expected = {
      {LinkKind::kMeasurement, 0, 1, -1}, {LinkKind::kMeasurement, 0, 2, -1}, {LinkKind::kMeasurement, 0, 3, -1},
      {LinkKind::kEstimate, 1, 2, -1},    {LinkKind::kEstimate, 2, 1, -1},    {LinkKind::kEstimate, 2, 3, -1},
      {LinkKind::kEstimate, 3, 2, -1},    {LinkKind::kActuation, 3, 0, 0}};
  EXPECT_EQ(sc.links(), expected);
  std::vector<std::string> names;
  for (const auto& l : sc.links()) names.push_back(resbed::to_string(l));
  EXPECT_EQ(names[3], "estimate:1->2");
  EXPECT_EQ(names[0], "measurement:plant->1");
  EXPECT_EQ(names[7], "actuation:3->plant#0");

  ASSERT_EQ(sc.attacks.size(), 1u);
  const auto& at = sc.attacks[0];
  EXPECT_EQ(at.name, "cut");
  EXPECT_EQ(at.kind, "dos");
  const std::vector<LinkId> attacked = {
      {LinkKind::kMeasurement, 0, 3, -1}, {LinkKind::kEstimate, 1, 2, -1}, {LinkKind::kActuation, 3, 0, 0}};
  EXPECT_EQ(at.links, attacked);
  ASSERT_EQ(at.dos.intervals.size(), 2u);
  EXPECT_EQ(at.dos.intervals[1], std::make_pair(0.5, 2.0));  // end beyond duration is accepted
  EXPECT_EQ(sc.recording.every, 2);
  EXPECT_DOUBLE_EQ(sc.lockstep.step_timeout_s, 10.0);
  ASSERT_EQ(sc.metric_windows.size(), 2u);
  EXPECT_EQ(sc.metric_windows[1].name, "during");
  EXPECT_DOUBLE_EQ(sc.metric_windows[1].start, 0.2);
}

TEST(Scenario, WildcardSelectorsAndTopologyForms) {
  const std::string yaml = R"(name: t
duration: 2
step: 0.5
seed: 18446744073709551615
plant:
  model: linear_exosystem
  A: {eye: 1, scale: -1}
  B: []
  S: []
  x0: 1
  sensors: [{agent: 1, C: [[1]]}, {agent: 2, C: [[1]]}, {agent: 3, C: [[1]]}, {agent: 4, C: [[1]]}]
topology: {ring: 4}
agent_defaults: {luenberger: {K: [[1]], L: [[-1]]}}
agents: [{id: 4}, {id: 2}, {id: 3}, {id: 1}]
attacks:
  - {name: all, kind: dos, links: ["estimate:*", "measurement:*", "estimate:1->2"], intervals: [[0, 1], [1, 3]]}
)";
  const auto sc = resbed::load_scenario(write_temp("wild.yaml", yaml));
  EXPECT_EQ(sc.seed, 18446744073709551615ull);
  EXPECT_EQ(sc.plant.as<LinearExosystemSpec>().disturbance_size(), 0);
  EXPECT_EQ(sc.plant.as<LinearExosystemSpec>().B.rows(), 1);
  EXPECT_EQ(sc.plant.as<LinearExosystemSpec>().B.cols(), 0);
  EXPECT_EQ(sc.steps(), 5u);
  Eigen::MatrixXd ring(4, 4);
  ring << 0, 1, 0, 1, 1, 0, 1, 0, 0, 1, 0, 1, 1, 0, 1, 0;
  EXPECT_EQ(sc.topology.adjacency, ring);
  EXPECT_EQ(sc.links().size(), 4u + 8u);
  EXPECT_EQ(sc.attacks[0].links.size(), 12u);  // deduplicated, every link
  EXPECT_EQ(sc.attacks[0].links, sc.links());
}

TEST(Scenario, LaplacianIsConvertedToAdjacency) {
  const auto sc = resbed::load_scenario(kFlagship);
  Eigen::MatrixXd expected(4, 4);
  expected << 0, 1, 0, 1, 1, 0, 1, 0, 0, 1, 0, 1, 1, 0, 1, 0;
  EXPECT_EQ(sc.topology.adjacency, expected);
}

// ---------------------------------------------------------- bad fixtures

namespace {
// file (in tests/fixtures/bad) -> expected "file:line: key" and reason part.
// Chapters list their own fixtures (chapters/chN/tests/fixtures/bad).
const std::map<std::string, resbed::test_support::ExpectedError> kBadCases = {
    {"unknown_top_key.yaml", {22, "recordng", "unknown key (did you mean 'recording'?)"}},
    {"extends_missing.yaml", {1, "extends", "no such scenario file"}},
    {"extends_self.yaml", {2, "extends", "cyclic extends"}},
    {"unknown_nested_key.yaml", {19, "agents[0].luenberger.zo", "unknown key (did you mean 'z0'?)"}},
    {"wrong_matrix_size.yaml", {8, "plant.B", "expected 2x1 (n_x x n_d with n_x = 2, n_d = 1), got 1x2"}},
    {"non_square_A.yaml", {7, "plant.A", "expected a square n_x x n_x matrix with n_x >= 1, got 2x3"}},
    {"graph_size_mismatch.yaml", {12, "plant.sensors", "expected one sensor per agent (N = 3 from topology), got 2"}},
    {"laplacian_row_sum.yaml", {16, "topology.laplacian[1]", "Laplacian rows must sum to 0, row 2 sums to 1"}},
    {"negative_duration.yaml", {2, "duration", "must be > 0, got -1"}},
    {"zero_step.yaml", {3, "step", "must be > 0, got 0"}},
    {"design_unknown_kind.yaml", {22, "design.kind", "unknown design kind 'luenberger_riccati'"}},
    {"design_bound_not_above_one.yaml", {24, "design.bound", "must be > 1 (I <= P_i <= bound I), got 0.5"}},
    {"design_key_not_for_kind.yaml", {25, "design.W", "unknown key; allowed here: kind, decay, margin, bound, design_L"}},
    {"duration_not_multiple.yaml", {2, "duration", "duration 1.05 is not a whole multiple of step 0.1"}},
    {"missing_plant.yaml", {1, "plant", "missing required key 'plant'"}},
    {"duplicate_agent_id.yaml", {20, "agents[1].id", "duplicate agent id 1 (also agents[0])"}},
    {"K_wrong_shape.yaml",
     {19, "agents[0].luenberger.K", "expected 3x1 (n x m_i with n = n_x + n_d = 3, m_i = 1 sensor rows), got 1x3"}},
    {"unknown_link_selector.yaml", {25, "attacks[0].links[0]", "unknown link selector 'estimat:1->2'"}},
    {"non_edge_estimate_link.yaml",
     {25, "attacks[0].links[1]", "'estimate:1->2' is not a link: agent 2 does not receive from agent 1 (a_21 = 0)"}},
    {"overlapping_dos_intervals.yaml", {26, "attacks[0].intervals[1]", "overlaps the previous one [0.1, 0.5]"}},
    {"unsorted_dos_intervals.yaml", {26, "attacks[0].intervals[1]", "intervals must be sorted by start"}},
    {"negative_dos_start.yaml", {26, "attacks[0].intervals[0][0]", "start must be >= 0, got -0.1"}},
    {"dos_start_after_end.yaml", {26, "attacks[0].intervals[0]", "start must be < end, got [0.3, 0.2]"}},
    {"duplicate_attack_name.yaml", {27, "attacks[1].name", "duplicate attack name 'a' (also attacks[0])"}},
    {"unknown_attack_kind.yaml", {24, "attacks[0].kind", "unknown attack kind 'jam' (supported: dos, fdi, sparse, replay, actuator_fault, delay)"}},
    {"actuation_not_declared.yaml", {25, "attacks[0].links[0]", "agent 1 declares no actuation of input channel 0"}},
    {"attack_agent_missing.yaml", {25, "attacks[0].links[0]", "'measurement:plant->9': agent 9 does not exist"}},
    {"attack_channel_out_of_range.yaml",
     {26, "attacks[0].channels[1]", "channel 2 out of range: the sensor of agent 1 has channels 0..0"}},
    {"attack_bad_expression.yaml", {26, "attacks[0].signal", "expression '2 + sin(pi*t + 0.2' does not parse"}},
    {"attack_unknown_variable.yaml", {27, "attacks[0].signal", "expression '2 * x' does not parse"}},
    {"fdi_overlapping_windows.yaml", {26, "attacks[0].intervals[1]", "overlaps the previous one [0.1, 0.5]"}},
    {"replay_play_overlaps_record.yaml",
     {27, "attacks[0].play_at", "overlaps the recording window [0.2, 0.6); play_at must be >= 0.6"}},
    {"actuator_fault_zero_delta.yaml", {29, "attacks[0].delta", "must be non-zero"}},
    {"actuator_fault_element_out_of_range.yaml",
     {30, "attacks[0].elements[0]", "element 1 out of range: input channel 0 has entries 0..0"}},
    {"actuator_fault_not_actuation.yaml",
     {27, "attacks[0].links[1]", "an actuator fault targets actuation links only, got 'estimate:1->2'"}},
    {"actuator_fault_without_from.yaml", {25, "attacks[0].from", "missing required key 'from'"}},
    {"sparse_without_channels.yaml", {23, "attacks[0].channels", "missing required key 'channels'"}},
    {"fdi_two_modes.yaml", {23, "attacks[0]", "exactly one of bias, signal, scale, value (got 2)"}},
    {"dos_probability_out_of_range.yaml", {26, "attacks[0].probability", "must be in (0, 1], got 1.5"}},
    {"dos_periodic_on_too_long.yaml", {26, "attacks[0].periodic.on_time", "must be < period 0.2"}},
    {"dos_random_bad_bounds.yaml", {26, "attacks[0].random.max_duration", "must be >= min_duration 0.2"}},
    {"dos_two_schedules.yaml", {23, "attacks[0]", "give at most one of intervals, from, random, periodic (got 2)"}},
    {"delay_zero_steps.yaml", {26, "attacks[0].steps", "must be in 1..1000000, got 0"}},
    {"attack_key_not_for_kind.yaml", {26, "attacks[0].delta", "unknown key; allowed here: name, kind, links, channels"}},
    {"yaml_syntax_error.yaml", {9, "yaml", "syntax error"}},
    {"non_numeric_matrix_entry.yaml", {7, "plant.A[0][1]", "expected a number, got 'x'"}},
    {"quoted_number.yaml", {2, "duration", "expected a number, got the string \"1\""}},
    {"duplicate_yaml_key.yaml", {5, "seed", "duplicate key (first defined at line 4)"}},
    {"missing_sensor_C.yaml", {14, "plant.sensors[1].channels", "missing required key 'channels'"}},
    {"sensor_count_mismatch.yaml", {12, "plant.sensors", "expected one sensor per agent (N = 2 from topology), got 1"}},
    {"agent_count_mismatch.yaml", {17, "agents", "expected 2 agents (N from topology), got 1"}},
    {"agent_id_out_of_range.yaml", {20, "agents[1].id", "agent id must be in 1..2"}},
    {"adjacency_negative.yaml", {16, "topology.adjacency[1][0]", "adjacency entries must be >= 0, got a_21 = -1"}},
    {"adjacency_self_loop.yaml", {16, "topology.adjacency[0][0]", "adjacency diagonal must be 0"}},
    {"two_topologies.yaml", {15, "topology", "give exactly one of adjacency, laplacian, ring (got 2)"}},
    {"z0_wrong_size.yaml", {21, "agents[1].luenberger.z0", "expected 3 entries (n = n_x + n_d = 3), got 2"}},
    {"L_per_neighbour_not_neighbour.yaml",
     {21, "agents[1].luenberger.L_per_neighbour.1", "agent 1 is not a neighbour of agent 2 (a_21 = 0)"}},
    {"actuation_without_inputs.yaml", {22, "agents[1].actuations[0].channel", "the plant has no inputs"}},
    {"D_wrong_shape.yaml",
     {13, "plant.sensors[0].D", "expected 1x1 (m x n_d with m = 1 (rows of C), n_d = 1), got 1x2"}},
    {"unknown_plant_model.yaml", {6, "plant.model", "unknown plant model 'nonlinear' (supported: linear_exosystem, ch3_multi_disturbance"}},
    {"negative_seed.yaml", {4, "seed", "expected a non-negative integer"}},
    {"unknown_noise_kind.yaml", {12, "plant.noise.kind", "unknown noise kind 'gaussian'"}},
    {"ragged_matrix.yaml", {9, "plant.A[1]", "ragged matrix: row 1 has 1 entries, row 0 has 2"}},
    {"bool_not_bool.yaml", {19, "agents[0].luenberger.augmented", "expected true or false, got 'maybe'"}},
    {"agent_defaults_id.yaml", {22, "agent_defaults.id", "an agent id cannot have a default"}},
    {"empty_file.yaml", {1, "(root)", "a scenario must be a YAML map"}},
};
}  // namespace

TEST(Scenario, EveryBadFixtureIsRejectedPrecisely) {
  resbed::test_support::expect_bad_fixtures(kFixtures + "/bad", kBadCases);
  EXPECT_GE(kBadCases.size(), 15u);
}

TEST(Scenario, MissingFileIsAScenarioError) {
  const auto e = expect_error([] { resbed::load_scenario(kFixtures + "/does_not_exist.yaml"); });
  EXPECT_EQ(e.key(), "file");
}

// -------------------------------------------------------------- overrides

TEST(ScenarioOverrides, ValidOverridesChangeValues) {
  const auto sc = resbed::load_scenario(
      kGood, {"duration=600", "seed=7", "plant.noise.kind=uniform_ball", "plant.noise.bound_sq=0.25",
              "agents[2].luenberger.z0=[1,2,3]", "attacks[0].intervals=[[1,2]]", "recording.every=5",
              "lockstep.step_timeout=2.5", "metrics.windows.late=[500, 600]",
              "agents.0.luenberger.K=[[2],[3]]", "agent_defaults.luenberger.L={eye: 2, scale: -3}"});
  EXPECT_DOUBLE_EQ(sc.duration, 600.0);
  EXPECT_EQ(sc.steps(), 6001u);
  EXPECT_EQ(sc.seed, 7u);
  EXPECT_EQ(sc.plant.as<LinearExosystemSpec>().noise.kind, "uniform_ball");
  EXPECT_DOUBLE_EQ(sc.plant.as<LinearExosystemSpec>().noise.bound_sq, 0.25);
  // agents[k] is the k-th list entry (the file lists ids 3, 1, 2), not agent id k.
  EXPECT_EQ(sc.agents[0].as<LuenbergerSpec>().z0, Eigen::Vector2d(0.5, 0.5));
  EXPECT_EQ(sc.agents[0].as<LuenbergerSpec>().K, Eigen::Vector2d(1, 0));
  EXPECT_EQ(sc.agents[0].as<LuenbergerSpec>().L, -3 * Eigen::MatrixXd::Identity(2, 2));  // defaults override
  EXPECT_EQ(sc.agents[1].as<LuenbergerSpec>().z0, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(sc.agents[2].as<LuenbergerSpec>().K, Eigen::Vector2d(2, 3));                 // list entry 0 is id 3
  ASSERT_EQ(sc.attacks[0].dos.intervals.size(), 1u);
  EXPECT_EQ(sc.attacks[0].dos.intervals[0], std::make_pair(1.0, 2.0));
  EXPECT_EQ(sc.recording.every, 5);
  EXPECT_DOUBLE_EQ(sc.lockstep.step_timeout_s, 2.5);
  ASSERT_EQ(sc.metric_windows.size(), 3u);
  EXPECT_EQ(sc.metric_windows[2].name, "late");
}

TEST(ScenarioOverrides, OverrideCanAppendAnAttack) {
  const auto sc = resbed::load_scenario(
      kGood, {"attacks[1]={name: more, kind: dos, links: ['measurement:*'], intervals: [[0, 1]]}"});
  ASSERT_EQ(sc.attacks.size(), 2u);
  EXPECT_EQ(sc.attacks[1].links.size(), 3u);
}

TEST(ScenarioOverrides, InvalidOverridesNameTheirOrigin) {
  struct Case {
    std::string set, key, reason;
  };
  const std::vector<Case> cases = {
      {"duration=-5", "duration", "must be > 0, got -5"},
      {"duration=abc", "duration", "expected a number, got 'abc'"},
      {"seed=-1", "seed", "expected a non-negative integer"},
      {"agents[2].luenberger.z0=[1,2]", "agents[2].luenberger.z0", "expected 3 entries"},
      {"agents[1].luenberger.Kk=[[1]]", "agents[1].luenberger.Kk", "unknown key (did you mean 'K'?)"},
      {"attacks[0].intervals=[[2,1]]", "attacks[0].intervals[0]", "start must be < end"},
      {"plant.noise.bound_sq=0.5", "plant.noise.bound_sq", "has no effect with kind: none"},
      {"plant.A=[[1,2,3]]", "plant.A", "expected a square"},
      {"durration=5", "durration", "unknown key (did you mean 'duration'?)"},
      {"agents[7].id=1", "agents[7]", "list index out of range"},
      {"name.sub=1", "name", "not a map"},
      {"duration", "duration", "override must read key.path=value"},
      {"=5", "=5", "override must read key.path=value"},
      {"agents[x].id=1", "agents[x].id", "malformed key path"},
      {"duration=[1, 2", "duration", "syntax error"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.set);
    const auto e = expect_error([&] { resbed::load_scenario(kGood, {c.set}); });
    EXPECT_EQ(e.file(), "--set") << e.what();
    EXPECT_EQ(e.line(), 1) << e.what();
    EXPECT_EQ(e.key(), c.key) << e.what();
    EXPECT_NE(e.reason().find(c.reason), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("--set:1: " + c.key + ": ", 0), 0u) << e.what();
  }
}

TEST(ScenarioOverrides, NotMultipleAfterOverrideIsReportedAtTheOverride) {
  const auto e = expect_error([] { resbed::load_scenario(kGood, {"step=0.3"}); });
  // duration (from the file) is not a multiple of step (from --set): the
  // error is reported at duration, in the file.
  EXPECT_EQ(e.file(), kGood);
  EXPECT_EQ(e.key(), "duration");
  EXPECT_NE(e.reason().find("not a whole multiple of step 0.3"), std::string::npos);
}

// -------------------------------------------------- resolved YAML round trip

TEST(ScenarioResolved, RoundTripIsExact) {
  for (const std::string& src : {kGood, kFlagship}) {
    SCOPED_TRACE(src);
    const std::vector<std::string> sets = {"seed=9", "plant.x0=[0.1, 0.2, 0.30000000000000004, 1e-300]"};
    const bool flagship = src == kFlagship;
    const auto overrides = flagship ? sets : std::vector<std::string>{"seed=9"};
    const std::string resolved = resbed::resolved_scenario_yaml(src, overrides);
    EXPECT_NE(resolved.find("# source: " + src), std::string::npos);
    const std::string again_path = write_temp("resolved.yaml", resolved);
    const auto a = resbed::load_scenario(src, overrides);
    const auto b = resbed::load_scenario(again_path);
    EXPECT_EQ(resbed::scenario_to_yaml(a), resbed::scenario_to_yaml(b));
    EXPECT_EQ(b.seed, 9u);
    EXPECT_EQ(a.plant.as<LinearExosystemSpec>().x0, b.plant.as<LinearExosystemSpec>().x0);  // bit-exact doubles
    EXPECT_EQ(a.plant.as<LinearExosystemSpec>().A, b.plant.as<LinearExosystemSpec>().A);
    EXPECT_EQ(a.topology.adjacency, b.topology.adjacency);
    EXPECT_EQ(a.links(), b.links());
    ASSERT_EQ(a.attacks.size(), b.attacks.size());
    for (size_t i = 0; i < a.attacks.size(); ++i) {
      EXPECT_EQ(a.attacks[i].links, b.attacks[i].links);
      EXPECT_EQ(a.attacks[i].dos.intervals, b.attacks[i].dos.intervals);
    }
    for (size_t i = 0; i < a.agents.size(); ++i) {
      EXPECT_EQ(a.agents[i].as<LuenbergerSpec>().K, b.agents[i].as<LuenbergerSpec>().K);
      EXPECT_EQ(a.agents[i].as<LuenbergerSpec>().L, b.agents[i].as<LuenbergerSpec>().L);
      EXPECT_EQ(a.agents[i].as<LuenbergerSpec>().z0, b.agents[i].as<LuenbergerSpec>().z0);
      EXPECT_EQ(a.agents[i].as<LuenbergerSpec>().L_per_neighbour.size(), b.agents[i].as<LuenbergerSpec>().L_per_neighbour.size());
    }
    // Resolving the resolved file is a fixed point.
    EXPECT_EQ(resbed::scenario_to_yaml(resbed::load_scenario(write_temp("resolved2.yaml", resbed::scenario_to_yaml(b)))),
              resbed::scenario_to_yaml(b));
  }
}

// ---------------------------------------------------------------- flagship

TEST(Scenario, FlagshipGridLoads) {
  const auto sc = resbed::load_scenario(kFlagship);
  EXPECT_EQ(sc.name, "grid_luenberger");
  EXPECT_FALSE(sc.description.empty());
  EXPECT_DOUBLE_EQ(sc.duration, 30.0);
  EXPECT_DOUBLE_EQ(sc.step, 0.001);
  EXPECT_EQ(sc.steps(), 30001u);
  EXPECT_EQ(sc.seed, 1u);
  const auto& lin = sc.plant.as<LinearExosystemSpec>();
  EXPECT_EQ(lin.state_size(), 4);
  EXPECT_EQ(lin.disturbance_size(), 4);
  EXPECT_EQ(sc.plant.descriptor.input_size(), 0);
  EXPECT_DOUBLE_EQ(lin.A(0, 1), 0.5427);
  EXPECT_DOUBLE_EQ(lin.A(3, 3), -0.9556);
  EXPECT_EQ(lin.B, Eigen::MatrixXd::Identity(4, 4));
  EXPECT_DOUBLE_EQ(lin.S(3, 2), 1.5);
  EXPECT_EQ(lin.x0, Eigen::Vector4d::Constant(5));
  EXPECT_EQ(lin.d0, Eigen::Vector4d::Constant(0.3));
  EXPECT_EQ(lin.noise.kind, "uniform_ball");
  EXPECT_DOUBLE_EQ(lin.noise.bound_sq, 0.1);
  Eigen::MatrixXd C4(2, 4), Dt(2, 4);
  C4 << 0, 0, 0, 1, 1, 0, 0, 0;
  Dt << 0.24, 0.42, 0.16, 0.18, 0.22, 0.4, 0.16, 0.16;
  ASSERT_EQ(lin.sensors.size(), 4u);
  EXPECT_EQ(lin.sensors[3].channels[0].C, C4);
  for (const auto& s : lin.sensors) {
    ASSERT_EQ(s.channels.size(), 1u);
    EXPECT_EQ(s.channels[0].D, Dt);
    EXPECT_EQ(s.output_size(), 2);
    // Sensor i measures coordinates i and i+1 (mod 4).
    EXPECT_EQ(s.channels[0].C(0, s.agent - 1), 1.0);
    EXPECT_EQ(s.channels[0].C(1, s.agent % 4), 1.0);
    EXPECT_EQ(s.channels[0].C.sum(), 2.0);
  }
  for (const auto& a : sc.agents) {
    EXPECT_TRUE(a.as<LuenbergerSpec>().augmented);
    EXPECT_EQ(a.as<LuenbergerSpec>().K.rows(), 8);
    EXPECT_EQ(a.as<LuenbergerSpec>().K.cols(), 2);
    EXPECT_EQ(a.as<LuenbergerSpec>().L, -6.0 * Eigen::MatrixXd::Identity(8, 8));  // designed consensus gain
    EXPECT_EQ(a.as<LuenbergerSpec>().z0, Eigen::VectorXd::Zero(8));
    EXPECT_TRUE(a.actuations.empty());
  }
  EXPECT_EQ(sc.links().size(), 4u + 8u);
  ASSERT_EQ(sc.attacks.size(), 1u);
  EXPECT_EQ(sc.attacks[0].links, (std::vector<LinkId>{{LinkKind::kEstimate, 1, 2, -1}}));
  EXPECT_EQ(sc.attacks[0].dos.intervals, (std::vector<std::pair<double, double>>{{10.0, 15.0}}));
  EXPECT_EQ(sc.recording.every, 10);
  EXPECT_TRUE(sc.metric_windows.empty());
}
