// The ProcessSupervisor (process_supervisor.hpp): children spawned before and
// after reaping started, their last lines kept whatever their log, and the
// stopped ones named.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include "process_supervisor.hpp"

namespace resbed {
namespace {

/// Collects the supervisor's exit reports and waits for them.
struct Exits {
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<ChildExit> seen;
  ProcessSupervisor::ExitFn callback() {
    return [this](const ChildExit& exit) {
      {
        std::lock_guard lock(mutex);
        seen.push_back(exit);
      }
      changed.notify_all();
    };
  }
  bool wait_for(std::size_t count) {
    std::unique_lock lock(mutex);
    return changed.wait_for(lock, std::chrono::seconds(20), [&] { return seen.size() >= count; });
  }
};

TEST(ProcessSupervisor, KeepsAChildsLastLinesWhenItsLogCannotBeWrittenAndSpawnsAfterReapingStarted) {
  Exits exits;
  ProcessSupervisor supervisor(exits.callback());
  supervisor.start_reaping();
  // /dev/full: every write fails with ENOSPC, as on a full disk.
  supervisor.spawn({"full", "/bin/sh", {"-c", "echo one; echo 'resbed: run failed: two' >&2; exit 3"}, "/dev/full"});
  ASSERT_TRUE(exits.wait_for(1));
  EXPECT_EQ(exits.seen[0].name, "full");
  EXPECT_EQ(exits.seen[0].exit_code, 3);
  EXPECT_EQ(exits.seen[0].tail, (std::vector<std::string>{"one", "resbed: run failed: two"}));
  EXPECT_EQ(exits.seen[0].last_message, "resbed: run failed: two");
  EXPECT_NE(supervisor.log_failure().find("/dev/full: write failed: No space left on device"), std::string::npos)
      << supervisor.log_failure();
  // A child started after the first was reaped is reaped too (a sweep spawns as it goes).
  const std::string log = (std::filesystem::temp_directory_path() / ("resbed-supervisor-" + std::to_string(::getpid()))).string();
  const pid_t second = supervisor.spawn({"second", "/bin/sh", {"-c", "exit 0"}, log});
  ASSERT_TRUE(exits.wait_for(2));
  EXPECT_EQ(exits.seen[1].pid, second);
  EXPECT_EQ(exits.seen[1].exit_code, 0);
  EXPECT_TRUE(supervisor.running().empty());
  std::filesystem::remove(log);
}

TEST(ProcessSupervisor, NamesTheStoppedChildren) {
  Exits exits;
  ProcessSupervisor supervisor(exits.callback());
  const std::string log = (std::filesystem::temp_directory_path() / ("resbed-supervisor-stop-" + std::to_string(::getpid()))).string();
  const pid_t sleeper = supervisor.spawn({"sleeper", "/bin/sleep", {"30"}, log});
  supervisor.spawn({"awake", "/bin/sleep", {"30"}, log + ".2"});
  supervisor.start_reaping();
  EXPECT_TRUE(supervisor.stopped().empty());
  ASSERT_EQ(::kill(sleeper, SIGSTOP), 0);
  std::vector<std::string> stopped;
  for (int i = 0; i < 200 && stopped.empty(); ++i) {  // the stop takes effect asynchronously
    stopped = supervisor.stopped();
    if (stopped.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(stopped, (std::vector<std::string>{"sleeper (pid " + std::to_string(sleeper) + ")"}));
  supervisor.signal_all(SIGCONT);
  supervisor.signal_all(SIGKILL);
  ASSERT_TRUE(exits.wait_for(2));
  std::filesystem::remove(log);
  std::filesystem::remove(log + ".2");
}

}  // namespace
}  // namespace resbed
