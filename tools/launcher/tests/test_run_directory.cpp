// Run and sweep directories (run_directory.hpp): what resbed may write and
// empty, and one writer at a time.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include "resbed/deployment_spec.hpp"
#include "resbed/output_file.hpp"
#include "run_command.hpp"
#include "run_directory.hpp"

namespace resbed {
namespace {

namespace fs = std::filesystem;

class RunDirectoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("resbed-run-directory-" + std::to_string(::getpid()) + "-" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  std::string path(const std::string& name) const { return (root_ / name).string(); }
  static void write(const std::string& file, const std::string& text) {
    fs::create_directories(fs::path(file).parent_path());
    std::ofstream(file) << text;
  }
  fs::path root_;
};

TEST_F(RunDirectoryTest, ANewOrEmptyDirectoryIsCreatedAndMarked) {
  claim_run_directory(path("a/b/run"), "resbed run x.yaml");
  EXPECT_TRUE(fs::is_regular_file(path("a/b/run/.resbed-run")));
  fs::create_directories(path("empty"));
  claim_run_directory(path("empty"), "resbed run x.yaml");
  EXPECT_TRUE(fs::is_regular_file(path("empty/.resbed-run")));
  EXPECT_EQ(directory_refusal(path("empty"), DirectoryKind::kRun), "");
}

TEST_F(RunDirectoryTest, AMarkedDirectoryIsReusedAfterItsWriterEnded) {
  { claim_run_directory(path("run"), "first"); }
  write(path("run/traces/true_state.csv"), "step\n");
  EXPECT_EQ(directory_refusal(path("run"), DirectoryKind::kRun), "");
  EXPECT_NO_THROW(claim_run_directory(path("run"), "second"));
}

TEST_F(RunDirectoryTest, ASecondWriterIsRefusedNamingTheHolder) {
  const RunDirectoryLock held = claim_run_directory(path("run"), "resbed run scenarios/a.yaml --out run");
  try {
    claim_run_directory(path("run"), "resbed run scenarios/b.yaml --out run");
    FAIL() << "a second claim was granted";
  } catch (const DirectoryInUse& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("is being written by another resbed (pid " + std::to_string(::getpid()) + ", started 20"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find(": resbed run scenarios/a.yaml --out run)"), std::string::npos) << what;
  }
  // A sweep directory is locked the same way.
  const RunDirectoryLock sweep = claim_run_directory(path("sweep"), "resbed sweep a", DirectoryKind::kSweep);
  EXPECT_THROW(claim_run_directory(path("sweep"), "resbed sweep b", DirectoryKind::kSweep), DirectoryInUse);
}

TEST_F(RunDirectoryTest, TheLockGoesWithItsObject) {
  std::optional<RunDirectoryLock> first;
  first.emplace(claim_run_directory(path("run"), "first"));
  RunDirectoryLock moved = std::move(*first);
  first.reset();  // the moved-from object gives nothing back
  EXPECT_THROW(claim_run_directory(path("run"), "second"), DirectoryInUse);
  { RunDirectoryLock gone = std::move(moved); }
  EXPECT_NO_THROW(claim_run_directory(path("run"), "third"));
}

TEST_F(RunDirectoryTest, ANonEmptyUnmarkedDirectoryIsRefusedAndLeftAlone) {
  write(path("mine/traces/measured.csv"), "1,2\n");
  write(path("mine/notes.txt"), "mine\n");
  try {
    claim_run_directory(path("mine"), "resbed run");
    FAIL() << "claimed a directory resbed did not make";
  } catch (const DirectoryInUse&) {
    FAIL() << "refused as in use";
  } catch (const DirectoryRefused& e) {
    EXPECT_NE(std::string(e.what()).find("is not empty and is not a resbed run directory (it has no .resbed-run)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(path("mine/.resbed-run")));
  EXPECT_TRUE(fs::exists(path("mine/traces/measured.csv")));
  EXPECT_THROW(mark_run_directory(path("mine")), DirectoryRefused);
}

TEST_F(RunDirectoryTest, RootHomeFilesAndTheOtherKindAreRefused) {
  EXPECT_NE(directory_refusal("/", DirectoryKind::kRun).find("is the root directory"), std::string::npos);
  EXPECT_NE(directory_refusal("/tmp/..", DirectoryKind::kSweep).find("is the root directory"), std::string::npos);
  const char* old_home = std::getenv("HOME");
  const std::string saved = old_home ? old_home : "";
  fs::create_directories(path("home"));
  ::setenv("HOME", path("home").c_str(), 1);
  EXPECT_NE(directory_refusal(path("home"), DirectoryKind::kRun).find("is a home directory"), std::string::npos);
  EXPECT_NE(directory_refusal(path("home") + "/.", DirectoryKind::kRun).find("is a home directory"), std::string::npos);
  EXPECT_EQ(directory_refusal(path("home/runs/x"), DirectoryKind::kRun), "");
  if (old_home) ::setenv("HOME", saved.c_str(), 1);
  else ::unsetenv("HOME");
  write(path("file"), "x");
  EXPECT_NE(directory_refusal(path("file"), DirectoryKind::kRun).find("exists and is not a directory"), std::string::npos);
  { claim_run_directory(path("sweep"), "resbed sweep", DirectoryKind::kSweep); }
  EXPECT_NE(directory_refusal(path("sweep"), DirectoryKind::kRun).find("is a sweep directory, not a run directory"),
            std::string::npos);
  { claim_run_directory(path("run"), "resbed run"); }
  EXPECT_NE(directory_refusal(path("run"), DirectoryKind::kSweep).find("is a run directory, not a sweep directory"),
            std::string::npos);
  EXPECT_FALSE(directory_refusal("", DirectoryKind::kRun).empty());
}

TEST_F(RunDirectoryTest, APreparedRunDirectoryIsHeldAndKeepsNothingOfTheEarlierRunButItsInputs) {
  {
    const RunDirectoryLock earlier = claim_run_directory(path("run"), "resbed run a.yaml");
    for (const char* file : {"traces/true_state.csv", "stats/plant.json", "logs/plant.log", "summary.json",
                             "summary.json.tmp", "gains.yaml", "scenario.yaml", "attempts/1/logs/plant.log"})
      write(path("run/") + file, "earlier\n");
  }
  const RunDirectoryLock held = prepare_run_directory(path("run"), "resbed reference b.yaml --out run");
  for (const char* sub : {"traces", "stats", "logs"}) {
    EXPECT_TRUE(fs::is_directory(path("run/") + sub)) << sub;
    EXPECT_TRUE(fs::is_empty(path("run/") + sub)) << sub;
  }
  EXPECT_FALSE(fs::exists(path("run/summary.json")));
  EXPECT_FALSE(fs::exists(path("run/summary.json.tmp")));
  EXPECT_FALSE(fs::exists(path("run/attempts")));  // the earlier run's attempts started again
  EXPECT_TRUE(fs::exists(path("run/gains.yaml")));  // a design on the fly writes it before the run empties
  EXPECT_TRUE(fs::is_regular_file(path("run/.resbed-run")));
  try {
    prepare_run_directory(path("run"), "resbed run c.yaml");
    FAIL() << "a second writer was let in";
  } catch (const DirectoryInUse& e) {
    EXPECT_NE(std::string(e.what()).find(": resbed reference b.yaml --out run)"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_directory(path("run/traces")));  // the rival emptied nothing
  write(path("mine/traces/measured.csv"), "1,2\n");
  EXPECT_THROW(prepare_run_directory(path("mine"), "resbed reference"), DirectoryRefused);
  EXPECT_TRUE(fs::exists(path("mine/traces/measured.csv")));
  // Only a run directory's lock empties anything.
  const RunDirectoryLock sweep = claim_run_directory(path("sweep"), "resbed sweep", DirectoryKind::kSweep);
  EXPECT_THROW(sweep.empty_previous_run(), std::logic_error);
}

// A secured run started again (authentication_restart.hpp) keeps what the
// failed attempt wrote, and the next attempt begins with empty outputs.
TEST_F(RunDirectoryTest, AnAttemptSetAsideKeepsItsOutputsAndLeavesTheInputs) {
  const RunDirectoryLock held = prepare_run_directory(path("run"), "resbed run a.yaml");
  for (const char* file : {"traces/true_state.csv", "stats/plant.json", "logs/plant.log", "logs/agent-1.log",
                           "rogue/outsider.json", "scenario.yaml", "security/plant/key.pem", "summary.json"})
    write(path("run/") + file, "attempt 1\n");
  held.set_aside_attempt("attempts/1");
  for (const char* file : {"traces/true_state.csv", "stats/plant.json", "logs/plant.log", "logs/agent-1.log",
                           "rogue/outsider.json"})
    EXPECT_TRUE(fs::is_regular_file(path("run/attempts/1/") + file)) << file;
  for (const char* sub : {"traces", "stats", "logs"}) {
    EXPECT_TRUE(fs::is_directory(path("run/") + sub)) << sub;
    EXPECT_TRUE(fs::is_empty(path("run/") + sub)) << sub;
  }
  EXPECT_FALSE(fs::exists(path("run/rogue")));  // the next outsider makes its own
  for (const char* file : {"scenario.yaml", "security/plant/key.pem", "summary.json"})  // the run's inputs stay
    EXPECT_TRUE(fs::is_regular_file(path("run/") + file)) << file;
  // A second attempt's outputs go beside the first's, never into them.
  write(path("run/logs/plant.log"), "attempt 2\n");
  held.set_aside_attempt("attempts/2");
  EXPECT_TRUE(fs::is_regular_file(path("run/attempts/2/logs/plant.log")));
  EXPECT_THROW(held.set_aside_attempt("attempts/2"), OutputError);
  const RunDirectoryLock sweep = claim_run_directory(path("sweep"), "resbed sweep", DirectoryKind::kSweep);
  EXPECT_THROW(sweep.set_aside_attempt("attempts/1"), std::logic_error);
}

TEST_F(RunDirectoryTest, TheRemoteScriptRefusesAndMarksLikeTheLocalCheck) {
  auto run = [&](const std::string& dir) {
    const std::string script = remote_run_directory_script(dir, "cat > \"$d/scenario.yaml\"");
    const std::string command =
        "echo scenario | HOME=" + shell_word(path("home")) + " sh -c " + shell_word(script) + " 2>/dev/null";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  fs::create_directories(path("home"));
  EXPECT_EQ(run("/"), kRemoteRefusedExit);
  EXPECT_EQ(run(path("home")), kRemoteRefusedExit);
  write(path("mine/logs/lab.log"), "x\n");
  EXPECT_EQ(run(path("mine")), kRemoteRefusedExit);
  EXPECT_TRUE(fs::exists(path("mine/logs/lab.log")));
  write(path("afile"), "x");
  EXPECT_EQ(run(path("afile")), kRemoteRefusedExit);
  // A new directory, then again (marked, with an earlier run's files).
  EXPECT_EQ(run(path("host out")), 0);
  EXPECT_TRUE(fs::is_regular_file(path("host out/.resbed-run")));
  EXPECT_TRUE(fs::is_directory(path("host out/traces")));
  write(path("host out/traces/old.csv"), "old\n");
  EXPECT_EQ(run(path("host out")), 0);
  EXPECT_FALSE(fs::exists(path("host out/traces/old.csv")));
  std::ifstream scenario(path("host out/scenario.yaml"));
  std::string text;
  std::getline(scenario, text);
  EXPECT_EQ(text, "scenario");
}

}  // namespace
}  // namespace resbed
