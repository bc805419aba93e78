// run_summary: the digests of a run's traces, and a missing trace failing the run.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "resbed/csv_trace.hpp"
#include "resbed/errors.hpp"
#include "resbed/registry.hpp"
#include "resbed/run_summary.hpp"
#include "resbed/scenario.hpp"

namespace resbed {
namespace {

std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "traces");
  return dir;
}

TEST(DigestFiles, Fnv1aOfTheBytesInOrder) {
  const auto dir = fresh_dir("resbed-test-digest");
  std::ofstream(dir / "empty.csv");
  std::ofstream(dir / "a.csv") << "a";
  // FNV-1a 64: offset basis 0xcbf29ce484222325; one byte 'a' (0x61):
  // (basis ^ 0x61) * 0x100000001b3 mod 2^64 = 0xaf63dc4c8601ec8c.
  EXPECT_EQ(digest_files({(dir / "empty.csv").string()}), "cbf29ce484222325");
  EXPECT_EQ(digest_files({(dir / "a.csv").string()}), "af63dc4c8601ec8c");
  EXPECT_EQ(digest_files({(dir / "empty.csv").string(), (dir / "a.csv").string()}), "af63dc4c8601ec8c");
  std::filesystem::remove_all(dir);
}

TEST(DigestFiles, AMissingFileFailsTheDigestNamingIt) {
  const auto dir = fresh_dir("resbed-test-digest-missing");
  std::ofstream(dir / "a.csv") << "a";
  try {
    digest_files({(dir / "a.csv").string(), (dir / "gone.csv").string()});
    FAIL() << "a missing file was digested";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("gone.csv"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(BuildSummary, AMissingTraceFailsTheRun) {
  const Scenario scenario = load_scenario(std::string(RESBED_SOURCE_DIR) + "/scenarios/grid_luenberger.yaml");
  const auto dir = fresh_dir("resbed-test-summary-missing");
  RunFacts facts;
  facts.transport = "inproc";
  facts.steps_completed = scenario.steps();
  facts.success = true;  // the processes all ended well, but they left no traces
  const nlohmann::json s = build_summary(scenario, dir.string(), facts);
  EXPECT_FALSE(s["success"].get<bool>());
  EXPECT_TRUE(s["trace_digest"].is_null());
  EXPECT_TRUE(s["true_state_digest"].is_null());
  EXPECT_NE(s["failure"].get<std::string>().find("estimate_agent_1.csv"), std::string::npos) << s["failure"];
  // An earlier failure stays the one reported.
  facts.success = false;
  facts.failure = "agent-2 died";
  const nlohmann::json f = build_summary(scenario, dir.string(), facts);
  EXPECT_EQ(f["failure"], "agent-2 died");
  std::filesystem::remove_all(dir);
}

/// A run directory of the flagship whose traces exist, each with one row at
/// t = 30 s (in the tail window): the true state x1 = `truth`, every
/// agent's estimate z1 = `estimate`.
std::filesystem::path one_row_run(const std::string& name, const Scenario& scenario, double truth, double estimate) {
  const auto dir = fresh_dir(name);
  const auto row = [](double x1) { return "30000,30," + format_double(x1) + ",0,0,0,0,0,0,0\n"; };
  std::ofstream(dir / "traces" / "true_state.csv") << "step,time,x1,x2,x3,x4,d1,d2,d3,d4\n" << row(truth);
  for (int i = 1; i <= scenario.agent_count(); ++i)
    std::ofstream(dir / "traces" / ("estimate_agent_" + std::to_string(i) + ".csv"))
        << "step,time,z1,z2,z3,z4,z5,z6,z7,z8\n" << row(estimate);
  std::ofstream(dir / "traces" / "attack_log.csv") << "step\n";
  return dir;
}

TEST(BuildSummary, AMetricBeyondTheRangeOfADoubleFailsTheRunNamed) {
  const Scenario scenario = load_scenario(std::string(RESBED_SOURCE_DIR) + "/scenarios/grid_luenberger.yaml");
  RunFacts facts;
  facts.transport = "inproc";
  facts.steps_completed = scenario.steps();
  facts.success = true;
  const auto fine = one_row_run("resbed-test-summary-finite", scenario, 1.0, 0.5);
  const nlohmann::json ok = build_summary(scenario, fine.string(), facts);
  EXPECT_TRUE(ok["success"].get<bool>()) << ok.dump();
  EXPECT_DOUBLE_EQ(ok["metrics"]["mse_tail"].get<double>(), 0.25);
  // (1e200 - (-1e200))^2 is inf: finite traces, an error no double holds.
  const auto huge = one_row_run("resbed-test-summary-overflow", scenario, 1e200, -1e200);
  const nlohmann::json s = build_summary(scenario, huge.string(), facts);
  EXPECT_FALSE(s["success"].get<bool>());
  EXPECT_TRUE(s["metrics"]["mse_tail"].is_null());
  EXPECT_EQ(s["failure"], "metrics.mse_tail is not finite (inf): the estimation error exceeds the range of a double");
  std::filesystem::remove_all(fine);
  std::filesystem::remove_all(huge);
}

// A summary section that throws (a chapter's section meeting a failed run's
// nulls, say) is recorded; it never becomes the run's exception.
bool section_throws = false;

TEST(BuildSummary, ASectionThatThrowsIsRecordedAndFailsOnlyASuccessfulRun) {
  static const bool registered = [] {
    registry().add_summary_section({"test_throwing", [](const Scenario&, const std::string&, nlohmann::json&) {
                                      if (section_throws) throw std::runtime_error("[json.exception.type_error.302] boom");
                                    }});
    return true;
  }();
  (void)registered;
  const Scenario scenario = load_scenario(std::string(RESBED_SOURCE_DIR) + "/scenarios/grid_luenberger.yaml");
  const auto dir = one_row_run("resbed-test-summary-section", scenario, 1.0, 0.5);
  RunFacts facts;
  facts.transport = "inproc";
  facts.steps_completed = scenario.steps();
  facts.success = true;
  section_throws = true;
  nlohmann::json s;
  ASSERT_NO_THROW(s = build_summary(scenario, dir.string(), facts));
  EXPECT_FALSE(s["success"].get<bool>());
  EXPECT_NE(s["failure"].get<std::string>().find("summary section test_throwing: [json.exception.type_error.302] boom"),
            std::string::npos)
      << s["failure"];
  EXPECT_EQ(s["summary_errors"].size(), 1u);
  facts.success = false;
  facts.failure = "plant (pid 7) exited with code 1: CVODE failed";
  ASSERT_NO_THROW(s = build_summary(scenario, dir.string(), facts));
  EXPECT_EQ(s["failure"], "plant (pid 7) exited with code 1: CVODE failed");  // the run's own failure stays
  section_throws = false;
  std::filesystem::remove_all(dir);
}

TEST(BuildSummary, ASummaryThatCannotBeBuiltSaysHowTheRunEnded) {
  const Scenario scenario = load_scenario(std::string(RESBED_SOURCE_DIR) + "/scenarios/grid_luenberger.yaml");
  const auto dir = one_row_run("resbed-test-summary-unbuildable", scenario, 1.0, 0.5);
  std::filesystem::create_directories(dir / "stats");
  std::ofstream(dir / "stats" / "agent-1.json") << "[1, 2]\n";  // JSON, but no object: agent["..."] throws
  RunFacts facts;
  facts.transport = "inproc";
  facts.steps_completed = scenario.steps();
  facts.success = true;
  nlohmann::json s;
  ASSERT_NO_THROW(s = build_summary(scenario, dir.string(), facts));
  EXPECT_FALSE(s["success"].get<bool>());
  EXPECT_NE(s["summary_error"].get<std::string>().find("the summary could not be built: "), std::string::npos)
      << s["summary_error"];
  EXPECT_EQ(s["failure"], s["summary_error"]);
  EXPECT_EQ(s["steps_completed"], scenario.steps());
  facts.success = false;
  facts.failure = "agent-1: step 3: internal psi is not finite (inf)";
  ASSERT_NO_THROW(s = build_summary(scenario, dir.string(), facts));
  EXPECT_EQ(s["failure"], "agent-1: step 3: internal psi is not finite (inf)");  // the run's own failure stays
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace resbed
