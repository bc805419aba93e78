// run_summary: the digests of a run's traces, and a missing trace failing the run.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "resbed/errors.hpp"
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

}  // namespace
}  // namespace resbed
