// Chapter 5 through the real process shells on the inproc bus (plant,
// middlebox with the sparse attack, secure_kfilter agent: `resbed run
// --transport inproc`) and through the sample-free reference (`resbed
// reference`), on shortened runs of scenarios/ch5_*.yaml over several
// disturbance seeds. They pin what the former in-process harness checked,
// against the shells: the simulation study ends in the mode that drops
// encoders 2 and 4 with ||x~|| within (5.25); Experiment 2 under the sparse
// attack tracks x1d after identification; the printed-floor ablation never
// switches in closed loop; runs are bit-identical and the seed reaches the
// disturbance; and the reference identifies the attacked encoders as well.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "chapters/ch5/ch5_specs.hpp"
#include "reference_command.hpp"
#include "resbed/registry.hpp"
#include "resbed/rng.hpp"
#include "resbed/scenario.hpp"
#include "run_command.hpp"

namespace resbed::ch5 {
namespace {

const std::string kSource = RESBED_SOURCE_DIR;

std::vector<std::vector<double>> read_rows(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

TEST(Ch5Scenario, TheShellsDriveTheRegisteredAgentWithTheDeliveredSamples) {
  // The real shells on the inproc bus (plant, middlebox with the sparse
  // attack, agent), then the registered agent kind driven directly with the
  // encoder samples the run delivered (traces/measurements_agent_1.csv): its
  // records equal the run's estimate trace bit for bit, over a window that
  // contains the first switching of both studies (0.30 s, 0.29 s).
  for (const std::string file : {"ch5_simulation.yaml", "ch5_experiment2_attacked.yaml"}) {
    SCOPED_TRACE(file);
    const std::string out = ::testing::TempDir() + "/ch5_shells_" + file;
    RunOptions o;
    o.scenario_path = kSource + "/scenarios/" + file;
    o.overrides = {"duration=0.4", "recording.every=1"};  // every step's row
    o.transport = "inproc";
    o.out_dir = out;
    std::filesystem::remove_all(o.out_dir);  // a fresh run directory: resbed refuses a foreign one
    o.progress = false;
    ASSERT_EQ(run_scenario(o), 0);
    const Scenario sc = load_scenario(o.scenario_path, o.overrides);
    auto agent = registry().agent("secure_kfilter")->make(sc.agents[0].spec, AgentSetup::of(sc, 1));
    const auto measurements = read_rows(out + "/traces/measurements_agent_1.csv");
    const auto estimates = read_rows(out + "/traces/estimate_agent_1.csv");
    ASSERT_EQ(measurements.size(), sc.steps());
    ASSERT_EQ(estimates.size(), sc.steps());
    int switches = 0;
    for (uint32_t k = 0; k < sc.steps(); ++k) {
      StepInputs in;
      in.at(k, k * sc.step);
      for (int c = 0; c < 4; ++c) {
        ASSERT_EQ(measurements[k][2 + 2 * c], 1.0);  // delivered
        in.measure(c, Eigen::VectorXd::Constant(1, measurements[k][3 + 2 * c]));
      }
      agent->update(in);
      for (int e = 0; e < 5; ++e) ASSERT_EQ(agent->record()(e), estimates[k][2 + e]) << "step " << k << " entry " << e;
      if (agent->internals()(5) > 0.5) ++switches;
      agent->advance(k);
      EXPECT_FALSE(agent->transmission(k).has_value());
    }
    EXPECT_GE(switches, 1);  // the compared window contains a switching
  }
}

nlohmann::json summary_of(const std::string& dir) {
  std::ifstream in(dir + "/summary.json");
  return nlohmann::json::parse(in);
}

/// The disturbance seeds (not those of the committed scenarios).
uint64_t seed(int i) { return derive_seed(0xC5C5, "ch5.test.seed" + std::to_string(i)); }

/// `resbed run --transport inproc` of scenarios/<file> for 10 s with seed i; its summary.json.
nlohmann::json sampled(const std::string& file, int i, std::vector<std::string> overrides = {}, double duration = 10.0,
                       const std::string& tag = "") {
  RunOptions o;
  o.scenario_path = kSource + "/scenarios/" + file;
  o.overrides = std::move(overrides);
  o.overrides.push_back("duration=" + std::to_string(duration));
  o.overrides.push_back("seed=" + std::to_string(seed(i)));
  o.transport = "inproc";
  o.out_dir = ::testing::TempDir() + "/ch5_" + file + "_" + std::to_string(i) + "_" + std::to_string(duration) + tag;
  std::filesystem::remove_all(o.out_dir);  // a fresh run directory: resbed refuses a foreign one
  o.progress = false;
  EXPECT_EQ(run_scenario(o), 0);
  return summary_of(o.out_dir);
}

constexpr int kSeeds = 3;

TEST(Ch5Runs, SimulationStudyIdentifiesEncoders2And4) {
  for (int i = 1; i <= kSeeds; ++i) {
    const nlohmann::json m = sampled("ch5_simulation.yaml", i)["metrics"];
    EXPECT_EQ(m["final_excluded_sensors"], nlohmann::json({2, 4})) << "seed " << i;
    EXPECT_TRUE(m["final_mode_drops_attacked"].get<bool>()) << "seed " << i;
    EXPECT_EQ(m["switch_count"], 4) << "seed " << i;  // lexicographic order: {2,4} is the fifth mode
    EXPECT_TRUE(m["mu_condition_524"].get<bool>());
    EXPECT_TRUE(m["error_within_bound"].get<bool>()) << "seed " << i;  // (5.25)
    EXPECT_GT(m["error_tail"].get<double>(), 0.0);
  }
}

TEST(Ch5Runs, Experiment2UnderAttackTracksAfterIdentification) {
  for (int i = 1; i <= kSeeds; ++i) {
    const nlohmann::json m = sampled("ch5_experiment2_attacked.yaml", i)["metrics"];
    EXPECT_EQ(m["final_excluded_sensors"], nlohmann::json({2, 4})) << "seed " << i;
    ASSERT_TRUE(m["identified_at_s"].is_number()) << "seed " << i;
    EXPECT_LT(m["identified_at_s"].get<double>(), 5.0);
    ASSERT_TRUE(m["tracking_error_tail"].is_number());
    EXPECT_LE(m["tracking_error_tail"].get<double>(), 0.05) << "seed " << i;  // 10 % of the 0.5 rad amplitude
    EXPECT_TRUE(m["error_within_bound"].get<bool>()) << "seed " << i;
  }
}

TEST(Ch5Runs, PrintedFloorNeverSwitchesInClosedLoop) {
  // The ablation: y_eta - xhat1 against (5.21)'s printed floor: no switch, tracking misses by ~0.7 rad.
  for (int i = 1; i <= 2; ++i) {
    const nlohmann::json m = sampled("ch5_experiment2_attacked_printed_floor.yaml", i)["metrics"];
    EXPECT_EQ(m["switch_count"], 0) << "seed " << i;
    ASSERT_TRUE(m["tracking_error_tail"].is_number());
    EXPECT_GT(m["tracking_error_tail"].get<double>(), 0.3) << "seed " << i;
  }
}

TEST(Ch5Runs, BitIdenticalAndTheSeedReachesTheDisturbance) {
  const nlohmann::json a = sampled("ch5_experiment2_attacked.yaml", 1, {}, 1.0);
  const nlohmann::json b = sampled("ch5_experiment2_attacked.yaml", 1, {}, 1.0, "_again");
  EXPECT_EQ(a["trace_digest"], b["trace_digest"]);
  EXPECT_EQ(a["true_state_digest"], b["true_state_digest"]);
  const nlohmann::json other = sampled("ch5_experiment2_attacked.yaml", 2, {}, 1.0);
  EXPECT_NE(other["true_state_digest"], a["true_state_digest"]);
}

TEST(Ch5Runs, TheReferenceIdentifiesTheAttackedEncodersToo) {
  // The same study without the hold: the K-filters on the live encoder
  // signals, the switching (5.23) located in continuous time. The plant's
  // disturbance is the run's own realisation (held by the plant, as in the
  // sampled run).
  for (const std::string file : {"ch5_simulation.yaml", "ch5_experiment2_attacked.yaml"}) {
    SCOPED_TRACE(file);
    ReferenceOptions o;
    o.scenario_path = kSource + "/scenarios/" + file;
    o.overrides = {"duration=5", "seed=" + std::to_string(seed(1))};
    o.out_dir = ::testing::TempDir() + "/ch5_reference_" + file;
    std::filesystem::remove_all(o.out_dir);  // a fresh run directory: resbed refuses a foreign one
    o.progress = false;
    ASSERT_EQ(reference_scenario(o), 0);
    const nlohmann::json s = summary_of(o.out_dir);
    EXPECT_EQ(s["mode"], "reference");
    const nlohmann::json m = s["metrics"];
    EXPECT_EQ(m["final_excluded_sensors"], nlohmann::json({2, 4}));
    EXPECT_TRUE(m["final_mode_drops_attacked"].get<bool>());
    EXPECT_TRUE(m["error_within_bound"].get<bool>());
    const std::vector<double> times = m["switch_times_s"];
    ASSERT_FALSE(times.empty());
    for (double t : times) EXPECT_GT(std::abs(t / 1e-4 - std::round(t / 1e-4)), 1e-6) << "located, not on the grid";
  }
}

}  // namespace
}  // namespace resbed::ch5
