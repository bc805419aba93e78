// The ProcessSupervisor (process_supervisor.hpp): children spawned before and
// after reaping started, their last lines kept whatever their log, and the
// stopped ones named.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <future>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include "bounded_teardown.hpp"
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

TEST(ProcessSupervisor, AChildHoldsNoneOfTheLaunchersDescriptors) {
  // A descriptor without FD_CLOEXEC, as Fast DDS's sockets are.
  const int leaky = ::open("/dev/null", O_RDONLY);
  ASSERT_GE(leaky, 3);
  Exits exits;
  ProcessSupervisor supervisor(exits.callback());
  supervisor.start_reaping();
  const std::string log =
      (std::filesystem::temp_directory_path() / ("resbed-supervisor-fds-" + std::to_string(::getpid()))).string();
  // Exit 0 if the child has no descriptor of that number, 1 if it has.
  supervisor.spawn({"fds", "/bin/sh", {"-c", "test -e /proc/self/fd/" + std::to_string(leaky) + " && exit 1; exit 0"}, log});
  ASSERT_TRUE(exits.wait_for(1));
  EXPECT_EQ(exits.seen[0].exit_code, 0) << "the child inherited descriptor " << leaky;
  ::close(leaky);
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

// The coordinator's participant is closed within a limit (bounded_teardown.hpp):
// a transport whose deletion blocks, as Fast DDS 2.9.1's can, is left behind.
class TransportClosingAfter final : public Transport {
 public:
  explicit TransportClosingAfter(std::shared_future<void> release) : release_(std::move(release)) {}
  ~TransportClosingAfter() override { release_.wait(); }
  std::string backend_name() const override { return "test"; }
  void open(const std::vector<TopicKey>&, const std::vector<TopicKey>&) override {}
  void write(const TopicKey&, const AnyMessage&) override {}
  void wait_matched(const MatchExpectation&, std::chrono::milliseconds) override {}

 private:
  std::shared_future<void> release_;
};

TEST(BoundedTeardown, ATransportThatDoesNotCloseInTimeIsLeftBehindAndCounted) {
  std::promise<void> release;
  const std::shared_future<void> released = release.get_future().share();
  const int before = abandoned_teardowns();
  EXPECT_FALSE(delete_within(std::make_unique<TransportClosingAfter>(released), std::chrono::milliseconds(50)));
  EXPECT_EQ(abandoned_teardowns(), before + 1);
  release.set_value();  // the detached deletion ends now; nothing waits for it

  std::promise<void> at_once;
  at_once.set_value();
  EXPECT_TRUE(delete_within(std::make_unique<TransportClosingAfter>(at_once.get_future().share()),
                            std::chrono::seconds(10)));
  EXPECT_TRUE(delete_within(nullptr, std::chrono::milliseconds(0)));
  EXPECT_EQ(abandoned_teardowns(), before + 1);
}

}  // namespace
}  // namespace resbed
