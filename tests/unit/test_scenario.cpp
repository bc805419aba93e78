/// @file test_scenario.cpp
/// Scenario loader: a good fixture, one bad fixture per validation error
/// (tests/fixtures/bad/*.yaml, every file must be listed in kBadCases),
/// overrides, the resolved (canonical) YAML round trip and the flagship.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "agents/luenberger/luenberger_spec.hpp"
#include "plant/linear_exosystem/linear_exosystem_spec.hpp"
#include "resbed/errors.hpp"
#include "resbed/scenario.hpp"
#include "resbed/warning_log.hpp"
#include "tests/support/scenario_test_support.hpp"

namespace fs = std::filesystem;
using resbed::LinearExosystemSpec;
using resbed::LinkId;
using resbed::LinkKind;
using resbed::LuenbergerSpec;
using resbed::NoiseSpec;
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
  EXPECT_EQ(lin.noise.kind, NoiseSpec::Kind::kNone);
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
  ASSERT_EQ(at.activation.intervals.size(), 2u);
  EXPECT_EQ(at.activation.intervals[1], std::make_pair(0.5, 2.0));  // end beyond duration is accepted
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

TEST(Scenario, DeprecatedEstimatorKeyIsReadWithAWarningPrintedOncePerFileLine) {
  const std::string path = std::string(RESBED_FIXTURE_DIR) + "/good/deprecated_estimator_key.yaml";
  const auto sc = resbed::load_scenario(path);
  ASSERT_EQ(sc.warnings.size(), 3u);  // every agent merges the line of agent_defaults
  for (const resbed::ScenarioWarning& w : sc.warnings) {
    EXPECT_EQ(w.file, path);
    EXPECT_EQ(w.line, 6);
    EXPECT_EQ(w.reason, "'estimator' is the deprecated spelling of 'algorithm'; write algorithm: luenberger");
  }
  EXPECT_EQ(sc.warnings[0].key, "agents[0].estimator");
  // The same scenario as with `algorithm:` (here: the default kind of grid_minimal).
  const auto plain = resbed::load_scenario(std::string(RESBED_FIXTURE_DIR) + "/good/grid_minimal.yaml");
  EXPECT_TRUE(plain.warnings.empty());
  EXPECT_EQ(resbed::scenario_differences(sc, plain), std::vector<std::string>{});
  // The launcher's log prints a file:line once, however often it is loaded.
  resbed::WarningLog log;
  std::ostringstream out;
  EXPECT_EQ(log.print(sc.warnings, out), 1);
  EXPECT_EQ(log.print(resbed::load_scenario(path).warnings, out), 0);
  EXPECT_EQ(out.str(), "resbed: warning: " + path + ":6: agents[0].estimator: 'estimator' is the deprecated spelling of "
                       "'algorithm'; write algorithm: luenberger\n");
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
    {"network_peer_not_address.yaml", {25, "network.peers[1]", "'host-b' is not an IPv4 address"}},
    {"network_multicast_unknown.yaml", {24, "network.multicast", "unknown multicast mode 'sometimes' (supported: auto, on, off)"}},
    {"security_mode_unknown.yaml", {24, "security.mode", "unknown security mode 'encrypted' (supported: none, sign, encrypt)"}},
    {"security_mixed_vendors_unknown.yaml", {25, "security.mixed_vendors", "unknown mixed_vendors policy 'yes' (supported: refuse, attempt)"}},
    {"security_unknown_key.yaml", {25, "security.level", "unknown key; allowed here: mode, mixed_vendors, authentication_attempts"}},
    {"security_authentication_attempts_zero.yaml", {25, "security.authentication_attempts", "must be in 1..10, got 0"}},
    {"hosts_unknown_process.yaml", {27, "hosts.A.processes[1]", "unknown process 'agent-3' (processes are plant, attacker, agent-1..agent-2)"}},
    {"hosts_process_placed_twice.yaml", {31, "hosts.B.processes[1]", "process 'plant' is already placed on host A"}},
    {"hosts_spawn_without_cmd.yaml", {26, "hosts.A.spawn", "'ssh {host}' has no {cmd}"}},
    {"hosts_spawn_unknown_placeholder.yaml", {26, "hosts.A.spawn", "unknown placeholder {hots} in 'ssh {hots} {cmd}' (known: {cmd}, {host}, {address})"}},
    {"hosts_copy_without_out_dir.yaml", {27, "hosts.A.copy", "copy and out_dir go together"}},
    {"hosts_bin_dir_relative.yaml", {27, "hosts.A.bin_dir", "'opt/resbed/bin' is not an absolute path"}},
    {"hosts_out_dir_root.yaml", {28, "hosts.A.out_dir", "'/tmp/..' is the root directory; give the host a directory of its own"}},
    {"hosts_address_not_ipv4.yaml", {25, "hosts.A.address", "'host-a.lab' is not an IPv4 address"}},
    {"hosts_address_twice.yaml", {29, "hosts.B.address", "address 10.77.0.1 is given to two hosts"}},
    {"deployment_agents_per_process_zero.yaml", {24, "deployment.agents_per_process", "must be in 1..4096, got 0"}},
    {"deployment_agents_per_process_not_integer.yaml", {24, "deployment.agents_per_process", "expected an integer, got '1.5'"}},
    {"deployment_unknown_key.yaml", {25, "deployment.middlebox", "unknown key (did you mean 'middleboxes'?)"}},
    {"deployment_middleboxes_too_many.yaml", {24, "deployment.middleboxes", "must be in 1..64, got 65"}},
    {"deployment_discovery_unknown.yaml", {24, "deployment.discovery", "unknown discovery mode 'ring' (supported: star, mesh)"}},
    {"hosts_group_split.yaml", {29, "hosts.A.processes[2]", "agent-1 is hosted by process agents-1-2 (deployment.agents_per_process: 2), whose agent-2 is placed on host B: a group's agents run on one host"}},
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
    {"unknown_attack_kind.yaml", {24, "attacks[0].kind", "unknown attack kind 'jam' (supported: dos, fdi, sparse, replay, actuator_fault, delay"}},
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
    {"rogue_identity_unknown.yaml", {7, "attacks[0].identity", "unknown rogue identity 'stolen' (supported: foreign_ca, none, run_ca_unpermitted)"}},
    {"rogue_detected_but_secured.yaml", {11, "attacks[0].expect", "'detected' is the outcome with security off (security.mode is sign: expect rejected)"}},
    {"rogue_rejected_unsecured.yaml", {10, "attacks[0].expect", "'rejected' needs a secured run"}},
    {"rogue_detected_without_forge.yaml", {10, "attacks[0].expect", "'detected' needs the action forge"}},
    {"rogue_at_after_end.yaml", {9, "attacks[0].at", "time 1.5 is not inside the run [0, 1)"}},
    {"rogue_estimate_link.yaml", {6, "attacks[0].links[0]", "a rogue participant forges measurement frames (plant -> agent) only, got 'estimate:1->2'"}},
    {"rogue_action_twice.yaml", {8, "attacks[0].actions[1]", "duplicate action 'forge'"}},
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
    {"local_luenberger_L_wrong_shape.yaml",
     {20, "agents[0].local_luenberger.L", "expected 1x1 (n_b x m_i with n_b = n_x / N = 1, m_i = 1 sensor rows), got 1x2"}},
    {"local_luenberger_z0_wrong_size.yaml", {20, "agents[0].local_luenberger.z0", "expected 1 entries (n_b = n_x / N = 1), got 2"}},
    {"local_luenberger_uneven_blocks.yaml", {20, "agents[0].local_luenberger", "n_x = 3 is not a multiple of N = 2 agents"}},
    {"local_luenberger_with_disturbance.yaml",
     {21, "agents[0].local_luenberger", "the local scheme has no disturbance model; the plant has n_d = 1"}},
    {"local_luenberger_sensor_outside_block.yaml",
     {20, "agents[0].local_luenberger", "agent 1's sensor reads states outside its own block 1..1"}},
    {"local_luenberger_coupling_not_neighbour.yaml",
     {20, "agents[0].local_luenberger", "plant.A couples agent 1's block to agent 2's, which is not a neighbour (a_12 = 0)"}},
    {"L_per_neighbour_not_neighbour.yaml",
     {21, "agents[1].luenberger.L_per_neighbour.1", "agent 1 is not a neighbour of agent 2 (a_21 = 0)"}},
    {"actuation_without_inputs.yaml", {22, "agents[1].actuations[0].channel", "the plant has no inputs"}},
    {"D_wrong_shape.yaml",
     {13, "plant.sensors[0].D", "expected 1x1 (m x n_d with m = 1 (rows of C), n_d = 1), got 1x2"}},
    {"algorithm_and_estimator.yaml",
     {4, "agents[0].estimator", "give either algorithm (line 5) or its deprecated spelling estimator, not both"}},
    {"unknown_plant_model.yaml", {6, "plant.model", "unknown plant model 'nonlinear' (supported: linear_exosystem, ch3_multi_disturbance"}},
    {"negative_seed.yaml", {4, "seed", "expected a non-negative integer"}},
    {"unknown_noise_kind.yaml", {12, "plant.noise.kind", "unknown noise kind 'gaussian'"}},
    {"ragged_matrix.yaml", {9, "plant.A[1]", "ragged matrix: row 1 has 1 entries, row 0 has 2"}},
    {"bool_not_bool.yaml", {19, "agents[0].luenberger.augmented", "expected true or false, got 'maybe'"}},
    {"agent_defaults_id.yaml", {22, "agent_defaults.id", "an agent id cannot have a default"}},
    {"empty_file.yaml", {1, "(root)", "a scenario must be a YAML map"}},
    // The input limits (docs/scenarios.md, "Limits"; issue 15).
    {"self_alias.yaml", {3, "description", "alias *s refers to its own anchor"}},
    {"alias_bomb.yaml", {7, "a4", "alias expansion exceeds 100000 nodes (alias *a3 of 11111 nodes)"}},
    {"nested_too_deep.yaml", {3, "description", "nested deeper than 64 levels"}},
    {"tagged_number.yaml", {3, "duration", "expected a plain (untagged) number, got a tagged scalar (!!str '0.5')"}},
    {"extends_nul_byte.yaml", {2, "extends", "path contains a NUL byte"}},
    {"extends_long_name.yaml", {2, "extends", "file name too long (305 bytes, at most 255)"}},
    {"extends_list_base.yaml", {2, "extends", "is not a scenario map (its top level is a list)"}},
    {"not_a_map.yaml", {2, "(root)", "a scenario must be a YAML map of top-level keys, got a list"}},
    {"name_not_identifier.yaml",
     {3, "name", "a name may hold only letters, digits, '_', '.' and '-', got '../escape'"}},
    {"attack_name_invalid_utf8.yaml", {4, "attacks[0].name", "not valid UTF-8: 'dos_\\xff\\xfe'"}},
    {"description_invalid_utf8.yaml", {3, "description", "not valid UTF-8: the string \"caf\\xe9\""}},
    {"string_too_long.yaml", {3, "description", "string of 5000 bytes, more than the limit of 4096"}},
    {"agent_defaults_section_scalar.yaml", {4, "agent_defaults.luenberger", "expected a map, got '5'"}},
    {"step_timeout_too_large.yaml", {3, "lockstep.step_timeout", "must be in (0, 3600] s, got 1e+10"}},
    {"discovery_timeout_zero.yaml", {3, "lockstep.discovery_timeout", "must be in (0, 600] s, got 0"}},
    {"matrix_too_large.yaml",
     {4, "plant.A", "2000x2000 matrix: 4000000 entries, more than the limit of 1000000 (and at most 4096 rows or columns)"}},
    {"too_many_agents.yaml", {7, "topology.ring", "ring size must be in 2..256, got 300"}},
    {"too_many_attacks.yaml", {3, "attacks", "257 attacks, more than the limit of 256"}},
    {"integer_out_of_range.yaml",
     {3, "recording.every", "integer out of range: '99999999999999999999' does not fit in 64 bits"}},
    {"number_out_of_range.yaml", {3, "duration", "not a finite number: '1e400' is out of the range of a double"}},
    {"link_selector_too_long.yaml", {6, "attacks[0].links[0]", "link selector longer than 256 characters (312)"}},
    {"link_selector_channel_overflow.yaml",
     {6, "attacks[0].links[0]",
      "'actuation:3->plant#2147483648': channel 2147483648 out of range (the plant has 1 input channel)"}},
    {"design_number_too_large.yaml",
     {3, "design.decay", "must be at most 1e+100 in magnitude (the design's LMI data must stay finite), got 1e+200"}},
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

// ------------------------------------------------------- limits (issue 15)

namespace {

/// A fresh private folder for files that cannot be fixtures (FIFOs, folders, big files).
std::string temp_folder() {
  std::string pattern = (fs::temp_directory_path() / "resbed_limits_XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) ADD_FAILURE() << "mkdtemp failed";
  return pattern;
}

void expect_message(const ScenarioError& e, const std::string& file, int line, const std::string& key,
                    const std::string& reason) {
  EXPECT_EQ(e.file(), file) << e.what();
  EXPECT_EQ(e.line(), line) << e.what();
  EXPECT_EQ(e.key(), key) << e.what();
  EXPECT_EQ(e.reason(), reason) << e.what();
}

}  // namespace

TEST(ScenarioLimits, OnlyRegularFilesAreRead) {
  const std::string dir = temp_folder();
  const std::string fifo = dir + "/fifo.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  fs::create_directory(dir + "/folder.yaml");
  // Never opened for reading, so a FIFO cannot block and /dev/zero cannot be read without end.
  expect_message(expect_error([&] { resbed::load_scenario(fifo); }), fifo, 0, "file",
                 "is not a regular file (a FIFO)");
  expect_message(expect_error([&] { resbed::load_scenario(dir + "/folder.yaml"); }), dir + "/folder.yaml", 0, "file",
                 "is a directory, not a scenario file");
  expect_message(expect_error([&] { resbed::load_scenario("/dev/zero"); }), "/dev/zero", 0, "file",
                 "is not a regular file (a character device)");
  const std::string gains = dir + "/gains.yaml";
  std::ofstream(gains) << "extends: " << kGood << "\ngains_file: fifo.yaml\n";
  expect_message(expect_error([&] { resbed::load_scenario(gains); }), gains, 2, "gains_file",
                 "'" + fifo + "' is not a regular file (a FIFO)");
  const std::string zero = dir + "/zero.yaml";
  std::ofstream(zero) << "extends: /dev/zero\n";
  expect_message(expect_error([&] { resbed::load_scenario(zero); }), zero, 1, "extends",
                 "'/dev/zero' is not a regular file (a character device)");
  const std::string folder = dir + "/extends_folder.yaml";
  std::ofstream(folder) << "extends: folder.yaml\n";
  expect_message(expect_error([&] { resbed::load_scenario(folder); }), folder, 1, "extends",
                 "'" + dir + "/folder.yaml' is a directory, not a scenario file");
  fs::remove_all(dir);
}

TEST(ScenarioLimits, FileSizeAndNodeCount) {
  const std::string dir = temp_folder();
  const std::string big = dir + "/big.yaml";
  { std::ofstream(big) << "name: big\n"; }
  fs::resize_file(big, 17u << 20);  // sparse: nothing is written
  expect_message(expect_error([&] { resbed::load_scenario(big); }), big, 0, "file",
                 "has 17825792 bytes, more than the limit of 16777216");
  // 100 000 nodes of plain YAML (no alias) are the most one document may hold.
  const std::string many = dir + "/many.yaml";
  {
    std::ofstream out(many);
    out << "extends: " << kGood << "\ndescription: [x";
    for (int i = 0; i < 100000; ++i) out << ",x";
    out << "]\n";
  }
  expect_message(expect_error([&] { resbed::load_scenario(many); }), many, 2, "description",
                 "more than 100000 YAML nodes in one document");
  fs::remove_all(dir);
}

TEST(ScenarioLimits, ExtendsChainAndPaths) {
  const std::string dir = temp_folder();
  // 17 files, each extending the next: the chain is cut at 16.
  for (int i = 0; i < 17; ++i) {
    std::ofstream out(dir + "/c" + std::to_string(i) + ".yaml");
    if (i < 16) out << "extends: c" << i + 1 << ".yaml\n";
    else out << "extends: " << kGood << "\n";
  }
  expect_message(expect_error([&] { resbed::load_scenario(dir + "/c0.yaml"); }), dir + "/c15.yaml", 1, "extends",
                 "extends chain longer than 16 files");
  // A path longer than PATH_MAX is rejected before any file system call.
  const std::string deep = dir + "/deep.yaml";
  std::string dots;
  for (int i = 0; i < 2000; ++i) dots += "../";
  std::ofstream(deep) << "extends: " << kGood << "\ngains_file: \"" << dots << "x.yaml\"\n";
  expect_message(expect_error([&] { resbed::load_scenario(deep); }), deep, 2, "gains_file",
                 "path too long (6006 bytes, at most 4096)");
  fs::remove_all(dir);
}

TEST(ScenarioLimits, OverridesWithinLimits) {
  struct Case {
    std::string set, key, reason;
  };
  const std::vector<Case> cases = {
      {"agents[99999999999999999999].id=1", "agents[99999999999999999999]",
       "list index out of range (the list has 3 entries; use [3] to append)"},
      {"description=&s [1, *s]", "description", "alias *s refers to its own anchor"},
      {"plant.A={eye: 100000}", "plant.A",
       "100000x100000 matrix: 10000000000 entries, more than the limit of 1000000 (and at most 4096 rows or columns)"},
      {"plant.A={zeros: [1, 4294967297]}", "plant.A",
       "1x4294967297 matrix: 4294967297 entries, more than the limit of 1000000 (and at most 4096 rows or columns)"},
      {"lockstep.step_timeout=1e308", "lockstep.step_timeout", "must be in (0, 3600] s, got 1e+308"},
      {"attacks[0].links=['actuation:3->plant#99999999999999999999']", "attacks[0].links[0]",
       "'actuation:3->plant#99999999999999999999': channel 99999999999999999999 out of range (the plant has 1 input "
       "channel)"},
      {"attacks[0].links=['estimate:99999999999999999999->2']", "attacks[0].links[0]",
       "'estimate:99999999999999999999->2': agent 99999999999999999999 does not exist (agents are 1..3)"},
      {"duration=!!float 1", "duration", "expected a plain (untagged) number, got a tagged scalar (!!float '1')"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.set);
    expect_message(expect_error([&] { resbed::load_scenario(kGood, {c.set}); }), "--set", 1, c.key, c.reason);
  }
}

TEST(ScenarioLimits, MessagesAreBoundedAndPrintable) {
  // A 30 000-character selector and a NUL byte: the message quotes at most
  // 200 bytes, escaped, and is never cut at the NUL.
  const auto e = expect_error([] {
    resbed::load_scenario(kGood, {"attacks[0].links=['estimat:" + std::string(30000, '7') + "']"});
  });
  EXPECT_LT(std::string(e.what()).size(), 700u) << e.what();
  const auto n = expect_error([] { resbed::load_scenario(kGood, {"name=\"a\\0b\""}); });
  EXPECT_EQ(n.reason(), "a name may hold only letters, digits, '_', '.' and '-', got 'a\\0b'");
  EXPECT_EQ(std::string(n.what()).find('\0'), std::string::npos);
}

TEST(ScenarioLimits, CommittedScenariosAreFarWithinTheLimits) {
  // Every committed scenario loads (with its gains files): the limits never bite them.
  for (const auto& entry : fs::directory_iterator(std::string(RESBED_SOURCE_DIR) + "/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW(resbed::load_scenario(entry.path().string()));
  }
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
  EXPECT_EQ(sc.plant.as<LinearExosystemSpec>().noise.kind, NoiseSpec::Kind::kUniformBall);
  EXPECT_DOUBLE_EQ(sc.plant.as<LinearExosystemSpec>().noise.bound_sq, 0.25);
  // agents[k] is the k-th list entry (the file lists ids 3, 1, 2), not agent id k.
  EXPECT_EQ(sc.agents[0].as<LuenbergerSpec>().z0, Eigen::Vector2d(0.5, 0.5));
  EXPECT_EQ(sc.agents[0].as<LuenbergerSpec>().K, Eigen::Vector2d(1, 0));
  EXPECT_EQ(sc.agents[0].as<LuenbergerSpec>().L, -3 * Eigen::MatrixXd::Identity(2, 2));  // defaults override
  EXPECT_EQ(sc.agents[1].as<LuenbergerSpec>().z0, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(sc.agents[2].as<LuenbergerSpec>().K, Eigen::Vector2d(2, 3));                 // list entry 0 is id 3
  ASSERT_EQ(sc.attacks[0].activation.intervals.size(), 1u);
  EXPECT_EQ(sc.attacks[0].activation.intervals[0], std::make_pair(1.0, 2.0));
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
      EXPECT_EQ(a.attacks[i].activation.intervals, b.attacks[i].activation.intervals);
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

// ------------------------------------------------------ security

TEST(ScenarioSecurity, DefaultIsNoneAndIsNotWritten) {
  const auto sc = resbed::load_scenario(kGood);
  EXPECT_EQ(sc.security.mode, resbed::SecurityMode::kNone);
  EXPECT_EQ(resbed::scenario_to_yaml(sc).find("security:"), std::string::npos);
}

TEST(ScenarioSecurity, ModeAndMixedPolicyRoundTrip) {
  const auto sc = resbed::load_scenario(kGood, {"security.mode=encrypt", "security.mixed_vendors=attempt"});
  EXPECT_EQ(sc.security.mode, resbed::SecurityMode::kEncrypt);
  EXPECT_TRUE(sc.security.attempt_mixed_vendors);
  const auto again = resbed::load_scenario(write_temp("security_resolved.yaml", resbed::scenario_to_yaml(sc)));
  EXPECT_EQ(again.security.mode, resbed::SecurityMode::kEncrypt);
  EXPECT_TRUE(again.security.attempt_mixed_vendors);
  EXPECT_TRUE(resbed::scenario_differences(sc, again).empty());
  const auto plain = resbed::load_scenario(kGood, {"security.mode=sign"});
  EXPECT_FALSE(resbed::scenario_differences(sc, plain).empty());
}

// ------------------------------------------------------ network and hosts

TEST(ScenarioDeployment, DefaultIsLoopbackOnOneHostAndIsNotWritten) {
  const auto sc = resbed::load_scenario(kGood);
  EXPECT_TRUE(sc.deployment.is_default());
  EXPECT_EQ(sc.deployment.network.interface, "lo");
  EXPECT_EQ(sc.deployment.host_of("plant"), nullptr);
  EXPECT_EQ(resbed::scenario_to_yaml(sc).find("hosts:"), std::string::npos);
  EXPECT_EQ(resbed::scenario_to_yaml(sc).find("network:"), std::string::npos);
}

TEST(ScenarioDeployment, ThreeHostsPlaceEveryProcessAndPeerWithEachOther) {
  const std::string path = kFixtures + "/hosts/grid_three_hosts.yaml";
  const auto sc = resbed::load_scenario(path);
  ASSERT_EQ(sc.deployment.hosts.size(), 3u);
  EXPECT_EQ(sc.deployment.host_of("plant")->name, "A");
  EXPECT_EQ(sc.deployment.host_of("attacker")->name, "A");
  EXPECT_EQ(sc.deployment.host_of("agent-2")->name, "B");
  EXPECT_EQ(sc.deployment.host_of("agent-4")->name, "C");
  const resbed::NetworkOptions agent3 = sc.deployment.network_of("agent-3");
  EXPECT_EQ(agent3.interface, "10.77.0.3");
  EXPECT_EQ(agent3.peers, (std::vector<std::string>{"10.77.0.1", "10.77.0.2", "10.77.0.3", "10.77.0.254"}));
  const resbed::NetworkOptions launcher = sc.deployment.network_of("coordinator");
  EXPECT_EQ(launcher.interface, "10.77.0.254");
  EXPECT_EQ(launcher.peers, agent3.peers);
  // The canonical YAML keeps the deployment, and reloading it is exact.
  const auto again = resbed::load_scenario(write_temp("hosts_resolved.yaml", resbed::scenario_to_yaml(sc)));
  EXPECT_EQ(resbed::scenario_to_yaml(again), resbed::scenario_to_yaml(sc));
  EXPECT_EQ(again.deployment.hosts[1].spawn, "ip netns exec resbed-B {cmd}");
  EXPECT_TRUE(again.deployment.hosts[2].bin_dir.empty());
}

TEST(ScenarioDeployment, AHostsBinDirIsKeptAndWritten) {
  // Host C keeps its executables elsewhere; the others use the launcher's folder.
  const std::string base = std::filesystem::absolute(kFixtures + "/hosts/grid_three_hosts.yaml").string();
  const auto sc = resbed::load_scenario(
      write_temp("hosts_bin_dir.yaml", "extends: " + base + "\nhosts:\n  C:\n    bin_dir: /opt/resbed/bin\n"));
  EXPECT_EQ(sc.deployment.host_of("agent-3")->bin_dir, "/opt/resbed/bin");
  EXPECT_TRUE(sc.deployment.host_of("agent-1")->bin_dir.empty());
  const auto again = resbed::load_scenario(write_temp("hosts_bin_dir_resolved.yaml", resbed::scenario_to_yaml(sc)));
  EXPECT_EQ(again.deployment.host_of("agent-4")->bin_dir, "/opt/resbed/bin");
  EXPECT_EQ(resbed::scenario_to_yaml(again), resbed::scenario_to_yaml(sc));
}

TEST(ScenarioDeployment, TemplatesExpandAndQuote) {
  EXPECT_EQ(resbed::expand_template("ssh {host} {cmd} {{x}}", {{"host", "b1"}, {"cmd", "'a' 'b'"}}),
            "ssh b1 'a' 'b' {x}");
  EXPECT_EQ(resbed::shell_line({"resbed-agent", "--out", "/tmp/it's here"}), "resbed-agent --out '/tmp/it'\\''s here'");
  EXPECT_EQ(resbed::shell_word("seed=2"), "seed=2");
  EXPECT_EQ(resbed::shell_word("/a/b-c_d.yaml"), "/a/b-c_d.yaml");
  EXPECT_EQ(resbed::shell_word("a b"), "'a b'");
  EXPECT_EQ(resbed::shell_word("attacks[0].bias=5"), "'attacks[0].bias=5'");
  EXPECT_EQ(resbed::shell_word(""), "''");
  EXPECT_EQ(resbed::shell_line({"resbed", "run", "x y.yaml"}), "resbed run 'x y.yaml'");
  EXPECT_THROW(resbed::expand_template("ssh {host", {{"host", "b"}}), std::invalid_argument);
  EXPECT_THROW(resbed::expand_template("ssh host}", {}), std::invalid_argument);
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
  EXPECT_EQ(lin.noise.kind, NoiseSpec::Kind::kUniformBall);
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
  EXPECT_EQ(sc.attacks[0].activation.intervals, (std::vector<std::pair<double, double>>{{10.0, 15.0}}));
  EXPECT_EQ(sc.recording.every, 10);
  EXPECT_TRUE(sc.metric_windows.empty());
}
