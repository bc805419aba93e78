// Chapter 6 through the real process shells on the inproc bus (plant,
// middlebox, three containment_nussbaum followers, three containment_leader
// leaders: `resbed run --transport inproc`) and through the sample-free
// reference (`resbed reference`), on shortened runs of scenarios/ch6_*.yaml.
// They pin what the former in-process harness checked, against the shells:
// events instead of continuous communication, continuous communication every
// step, bit-identical repetitions, the as-printed faults ending the sampled
// run with a named numeric failure; and that the reference agrees with the
// sampled run where both are smooth, and is refused for what it cannot do.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "reference_command.hpp"
#include "run_command.hpp"

namespace resbed::ch6 {
namespace {

const std::string kScenarios = std::string(RESBED_SOURCE_DIR) + "/scenarios/";

nlohmann::json summary_of(const std::string& dir) {
  std::ifstream in(dir + "/summary.json");
  return nlohmann::json::parse(in);
}

int sampled(const std::string& scenario, const std::vector<std::string>& overrides, const std::string& out) {
  RunOptions o;
  o.scenario_path = kScenarios + scenario;
  o.overrides = overrides;
  o.transport = "inproc";
  o.out_dir = ::testing::TempDir() + "/" + out;
  std::filesystem::remove_all(o.out_dir);  // a fresh run directory: resbed refuses a foreign one
  o.progress = false;
  return run_scenario(o);
}

int reference(const std::string& scenario, const std::vector<std::string>& overrides, const std::string& out) {
  ReferenceOptions o;
  o.scenario_path = kScenarios + scenario;
  o.overrides = overrides;
  o.out_dir = ::testing::TempDir() + "/" + out;
  std::filesystem::remove_all(o.out_dir);  // a fresh run directory: resbed refuses a foreign one
  o.progress = false;
  return reference_scenario(o);
}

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

TEST(Ch6Runs, NoFaultsEventsInsteadOfContinuousCommunication) {
  ASSERT_EQ(sampled("ch6_no_faults.yaml", {"duration=4"}, "ch6_no_faults_4"), 0);
  const nlohmann::json s = summary_of(::testing::TempDir() + "/ch6_no_faults_4");
  ASSERT_EQ(s["agents"].size(), 6u);
  for (const auto& a : s["agents"]) {
    const int id = a["id"];
    EXPECT_EQ(a["continuous_equivalent"].get<long>(), 4001) << id;
    const long tx = a["transmissions"];
    EXPECT_GT(tx, 1) << id;
    EXPECT_LT(tx, 4001 / 20) << id;  // < 5 % of continuous communication
    const double gap = a["min_inter_event_s"];
    EXPECT_GT(gap, 10 * 1e-3) << id;  // no Zeno at the sample resolution
    EXPECT_GE(gap, a["inter_event_bound_estimated_s"].get<double>()) << id;  // Lemma 6.3.1, ι estimated at t_k
    if (id <= 3) {
      EXPECT_LT(a["max_abs_u"].get<double>(), 100.0) << id;  // bounded signals
      EXPECT_LT(a["beta_max"].get<double>(), 2.0) << id;
      ASSERT_TRUE(a.contains("max_abs_z1")) << id;
      ASSERT_TRUE(a.contains("beta_final_j")) << id;
    }
  }
}

TEST(Ch6Runs, ContinuousCommunicationSendsEveryStep) {
  ASSERT_EQ(sampled("ch6_continuous_no_faults.yaml", {"duration=0.5"}, "ch6_continuous"), 0);
  for (const auto& a : summary_of(::testing::TempDir() + "/ch6_continuous")["agents"])
    EXPECT_EQ(a["transmissions"].get<long>(), 501) << a["id"];
}

TEST(Ch6Runs, RepeatedRunsAreBitIdentical) {
  ASSERT_EQ(sampled("ch6_containment.yaml", {"duration=0.6"}, "ch6_repeat_a"), 0);
  ASSERT_EQ(sampled("ch6_containment.yaml", {"duration=0.6"}, "ch6_repeat_b"), 0);
  const nlohmann::json a = summary_of(::testing::TempDir() + "/ch6_repeat_a");
  const nlohmann::json b = summary_of(::testing::TempDir() + "/ch6_repeat_b");
  EXPECT_EQ(a["trace_digest"], b["trace_digest"]);
  EXPECT_EQ(a["true_state_digest"], b["true_state_digest"]);
  ASSERT_EQ(reference("ch6_containment.yaml", {"duration=0.6"}, "ch6_ref_repeat_a"), 0);
  ASSERT_EQ(reference("ch6_containment.yaml", {"duration=0.6"}, "ch6_ref_repeat_b"), 0);
  EXPECT_EQ(summary_of(::testing::TempDir() + "/ch6_ref_repeat_a")["trace_digest"],
            summary_of(::testing::TempDir() + "/ch6_ref_repeat_b")["trace_digest"]);
}

TEST(Ch6Runs, TheSampledRunOfThePrintedFaultsEndsWithANamedNumericFailure) {
  // δ̄_{1,1} = −1 at 1 s: with the 1 ms hold, follower 1 blows up near 2.94 s
  // (the continuous-time loop survives it: see the reference below and
  // chapters/ch6/RESULTS.md). The run must end with an error naming the agent
  // and the quantity, with finite traces up to the last completed step.
  EXPECT_EQ(sampled("ch6_containment.yaml", {"duration=3.5"}, "ch6_printed"), 1);
  const std::string dir = ::testing::TempDir() + "/ch6_printed";
  const nlohmann::json s = summary_of(dir);
  EXPECT_FALSE(s["success"].get<bool>());
  const std::string failure = s["failure"];
  EXPECT_NE(failure.find("agent-1"), std::string::npos) << failure;
  EXPECT_NE(failure.find("containment_nussbaum"), std::string::npos) << failure;
  const double t_end = s["sim_time_s"];
  EXPECT_GT(t_end, 2.0);
  EXPECT_LT(t_end, 3.5);
  for (const auto& row : read_csv(dir + "/traces/estimate_agent_1.csv"))
    for (double v : row) EXPECT_TRUE(std::isfinite(v));
}

TEST(Ch6Runs, TheReferenceAgreesWithTheSampledRunWhereBothAreSmooth) {
  // No faults, 4 s: the sampled run differs from the continuous-time loop by
  // the 1 ms hold and the one-step delivery delay, i.e. by O(h).
  ASSERT_EQ(reference("ch6_no_faults.yaml", {"duration=4"}, "ch6_ref_no_faults_4"), 0);
  const std::string rdir = ::testing::TempDir() + "/ch6_ref_no_faults_4";
  ASSERT_EQ(sampled("ch6_no_faults.yaml", {"duration=4"}, "ch6_no_faults_4_against_reference"), 0);
  const std::string pdir = ::testing::TempDir() + "/ch6_no_faults_4_against_reference";
  const nlohmann::json r = summary_of(rdir), p = summary_of(pdir);
  EXPECT_EQ(r["mode"], "reference");
  EXPECT_EQ(p["mode"], "sampled");
  EXPECT_EQ(r["steps_completed"], p["steps_completed"]);
  const auto truth_r = read_csv(rdir + "/traces/true_state.csv");
  const auto truth_p = read_csv(pdir + "/traces/true_state.csv");
  ASSERT_EQ(truth_r.size(), truth_p.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < truth_r.size(); ++k)
    for (std::size_t c = 2; c < truth_r[k].size(); ++c) worst = std::max(worst, std::abs(truth_r[k][c] - truth_p[k][c]));
  EXPECT_LT(worst, 0.05);   // O(h) on angles and rates of order 1
  EXPECT_GT(worst, 1e-6);   // and not the same run
  for (std::size_t i = 0; i < 6; ++i) {
    const long tr = r["agents"][i]["transmissions"], tp = p["agents"][i]["transmissions"];
    EXPECT_NEAR(static_cast<double>(tr), static_cast<double>(tp), 0.1 * static_cast<double>(tp) + 2) << i + 1;
    const double gap = r["agents"][i]["min_inter_event_s"];
    EXPECT_GT(gap, 0.01) << i + 1;  // exact event times, not multiples of h
  }
}

/// The one check of Theorem 6.4.1 through the reversal: the invariant (6.28)
/// for δ = −1, γ̄ = M̃₂ = 1 puts the end of β_{1,1} at −π and the peak of
/// |z_{1,1,1}| at 117.44 rad (where H_1 = 0 at β = −2.9843).
struct ReversalVerdict {
  bool completed = false;
  double peak = 0.0, beta_end = 0.0;
  bool survived() const {
    return completed && std::abs(peak / 117.44 - 1.0) < 0.01 && std::abs(beta_end + std::acos(-1.0)) < 1e-3;
  }
};

ReversalVerdict reversal_verdict(const nlohmann::json& summary) {
  ReversalVerdict v;
  v.completed = summary["success"].get<bool>();
  for (const auto& a : summary["agents"])
    if (a["id"] == 1 && a.contains("max_abs_z1") && a.contains("beta_final_j")) {
      v.peak = a["max_abs_z1"][0];
      v.beta_end = a["beta_final_j"][0];
    }
  return v;
}

TEST(Ch6Runs, InContinuousTimeTheReversalIsSurvivedAndSampledItIsNot) {
  // δ̄_{1,1} = −1 at 1 s alone, 3.2 s: past the transient at 2.94 s.
  const std::vector<std::string> one_fault = {
      "duration=3.2",
      "attacks=[{name: reversal, kind: actuator_fault, links: [\"actuation:1->plant#0\"], elements: [0], from: 1, "
      "delta: -1}]"};
  ASSERT_EQ(reference("ch6_containment.yaml", one_fault, "ch6_ref_reversal"), 0);
  const nlohmann::json r = summary_of(::testing::TempDir() + "/ch6_ref_reversal");
  const ReversalVerdict continuous = reversal_verdict(r);
  EXPECT_TRUE(continuous.survived()) << "peak " << continuous.peak << ", beta " << continuous.beta_end;
  EXPECT_GT(r["agents"][0]["max_abs_u"].get<double>(), 1e12);  // the transient is real, not smoothed away
  // The same check on the sampled run (h = 1 ms) fails: a named numeric failure of agent 1 in the transient.
  EXPECT_EQ(sampled("ch6_containment.yaml", one_fault, "ch6_sampled_reversal"), 1);
  const nlohmann::json p = summary_of(::testing::TempDir() + "/ch6_sampled_reversal");
  EXPECT_FALSE(reversal_verdict(p).survived());
  const std::string failure = p["failure"];
  EXPECT_NE(failure.find("agent 1 (containment_nussbaum) while integrating [2.938"), std::string::npos) << failure;
}

TEST(Ch6Runs, TheReferenceRefusesAKindWithoutAContinuousLawAndAReplayAttack) {
  // grid_luenberger's agents are sampled-data estimators without a continuous-time law.
  ReferenceOptions o;
  o.scenario_path = kScenarios + "grid_luenberger.yaml";
  o.out_dir = ::testing::TempDir() + "/ref_refused";
  std::filesystem::remove_all(o.out_dir);  // a fresh run directory: resbed refuses a foreign one
  o.progress = false;
  testing::internal::CaptureStderr();
  EXPECT_EQ(reference_scenario(o), 2);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("grid_luenberger.yaml:"), std::string::npos) << err;
  EXPECT_NE(err.find("agents["), std::string::npos) << err;
  EXPECT_NE(err.find("has no continuous-time law"), std::string::npos) << err;
  EXPECT_FALSE(std::ifstream(o.out_dir + "/summary.json"));  // nothing was written

  testing::internal::CaptureStderr();
  EXPECT_EQ(reference("ch6_containment.yaml",
                      {"attacks=[{name: echo, kind: replay, links: [\"measurement:plant->1\"], record: [0, 0.1], play_at: 0.2}]"},
                      "ref_replay"),
            2);
  const std::string replay = testing::internal::GetCapturedStderr();
  EXPECT_NE(replay.find("attacks[0].kind"), std::string::npos) << replay;
  EXPECT_NE(replay.find("no continuous-time form"), std::string::npos) << replay;

  testing::internal::CaptureStderr();
  EXPECT_EQ(reference("ch6_containment.yaml",
                      {"attacks=[{name: cut, kind: dos, links: [\"actuation:1->plant#0\"], intervals: [[0.1, 0.2]]}]"},
                      "ref_dos_actuation"),
            2);
  const std::string dos = testing::internal::GetCapturedStderr();
  EXPECT_NE(dos.find("sampled-data notion"), std::string::npos) << dos;
}

}  // namespace
}  // namespace resbed::ch6
