/// @file shells_vs_harness.cpp
/// Chapter 6 through the real process shells on the inproc bus (plant,
/// middlebox, three containment_nussbaum followers, three containment_leader
/// leaders: `resbed run --transport inproc`) against the in-process harness
/// (containment_harness.hpp), which implements the same lockstep rules by
/// itself: the followers' records (η_{i,1}, z_{i,1}, ū_i, β_i, ψ_i, event)
/// and the plant state must agree on a shortened run that contains a fault
/// (δ̄_{1,1} = −1 from 0.1 s, moved forward by --set), and summary.json must
/// carry the chapter-6 fields.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "chapters/ch6/containment_harness.hpp"
#include "run_command.hpp"

namespace resbed::ch6 {
namespace {

std::vector<std::vector<double>> read_csv(const std::string& path) {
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

TEST(Ch6Shells, InprocShellsEqualTheHarness) {
  const double duration = 0.4, fault_at = 0.1;
  RunOptions options;
  options.scenario_path = std::string(RESBED_SOURCE_DIR) + "/scenarios/ch6_containment.yaml";
  options.overrides = {"duration=" + std::to_string(duration), "attacks[0].from=" + std::to_string(fault_at)};
  options.transport = "inproc";
  options.out_dir = ::testing::TempDir() + "/resbed_ch6_shells";
  std::filesystem::remove_all(options.out_dir);  // a fresh run directory: resbed refuses a foreign one
  options.progress = false;
  ASSERT_EQ(run_scenario(options), 0);

  HarnessConfig config;
  config.duration = duration;
  config.trace_every = 1;
  std::vector<ActuatorFault> faults = ActuatorFaultSchedule::thesis_section_6_5().faults();
  for (ActuatorFault& f : faults)
    if (f.agent == 1 && f.element == 1) f.time = fault_at;  // attacks[0] of the scenario
  config.faults = ActuatorFaultSchedule(faults);
  const HarnessResult ref = run_containment(config);
  ASSERT_TRUE(ref.completed) << ref.failure;
  const auto truth = read_csv(options.out_dir + "/traces/true_state.csv");
  ASSERT_EQ(truth.size(), ref.trace.size());
  double worst_y = 0.0, worst_u = 0.0, worst_beta = 0.0;
  long event_mismatch = 0;
  for (int i = 1; i <= 3; ++i) {
    const auto rec = read_csv(options.out_dir + "/traces/estimate_agent_" + std::to_string(i) + ".csv");
    ASSERT_EQ(rec.size(), ref.trace.size());
    const std::size_t base = 1 + static_cast<std::size_t>(i - 1) * 13;  // harness columns of follower i
    for (std::size_t k = 0; k < rec.size(); ++k) {
      const auto& h = ref.trace[k];
      worst_y = std::max(worst_y, std::abs(truth[k][2 + 4 * (i - 1)] - h[base + 0]));
      worst_y = std::max(worst_y, std::abs(truth[k][3 + 4 * (i - 1)] - h[base + 1]));
      worst_u = std::max(worst_u, std::abs(rec[k][2 + 4] - h[base + 6]) + std::abs(rec[k][2 + 5] - h[base + 7]));
      worst_beta = std::max(worst_beta, std::abs(rec[k][2 + 6] - h[base + 8]) + std::abs(rec[k][2 + 7] - h[base + 9]));
      if (rec[k][2 + 10] != h[base + 10]) ++event_mismatch;
    }
  }
  // Bit-identical: the shells and the harness make the same calls in the same order.
  EXPECT_EQ(worst_y, 0.0);
  EXPECT_EQ(worst_u, 0.0);
  EXPECT_EQ(worst_beta, 0.0);
  EXPECT_EQ(event_mismatch, 0);

  std::ifstream in(options.out_dir + "/summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  ASSERT_TRUE(summary.contains("ch6"));
  EXPECT_EQ(summary["ch6"]["followers"], nlohmann::json({1, 2, 3}));
  EXPECT_EQ(summary["ch6"]["faults"].size(), 5u);
  for (const auto& agent : summary["agents"]) {
    const int id = agent["id"];
    EXPECT_TRUE(agent["transmissions"].is_number()) << id;
    EXPECT_EQ(agent["continuous_equivalent"].get<long>(), std::lround(duration / 1e-3) + 1) << id;
    if (id <= 3) {
      const FollowerStats& st = ref.followers[static_cast<std::size_t>(id - 1)];
      EXPECT_EQ(agent["transmissions"].get<long>(), st.events.transmissions) << id;
      EXPECT_EQ(agent["max_abs_u"].get<double>(), st.max_abs_u) << id;
      EXPECT_EQ(agent["beta_max"].get<double>(), st.beta_max) << id;
      EXPECT_NEAR(agent["containment_error_tail"].get<double>(), st.containment_error_tail, 1e-12) << id;
      EXPECT_EQ(agent["in_hull_fraction_tail"].get<double>(), st.in_hull_fraction_tail) << id;
    } else {
      EXPECT_EQ(agent["transmissions"].get<long>(), ref.leaders[static_cast<std::size_t>(id - 4)].transmissions) << id;
    }
  }
}

}  // namespace
}  // namespace resbed::ch6
