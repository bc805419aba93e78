/// @file process_supervisor.hpp
/// Spawns the child processes of a run and reaps them. Each child gets its
/// own process group (so a terminal Ctrl-C reaches only the launcher, which
/// then shuts the run down in order) and PR_SET_PDEATHSIG = SIGKILL (so no
/// child outlives the launcher, even if the launcher is killed). A reaper
/// thread blocks in waitpid(); the first unexpected exit is reported
/// through the callback.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace resbed {

struct ChildSpec {
  std::string name;               ///< "agent-3"
  std::string executable;         ///< absolute path
  std::vector<std::string> args;  ///< argv[1..]
  std::string log_path;           ///< stdout and stderr go here
};

struct ChildExit {
  std::string name;
  pid_t pid = 0;
  int exit_code = -1;  ///< -1 if killed by a signal
  int signal = 0;
  std::string describe() const;
};

class ProcessSupervisor {
 public:
  using ExitFn = std::function<void(const ChildExit&)>;
  explicit ProcessSupervisor(ExitFn on_exit);
  ~ProcessSupervisor();  ///< kills and reaps whatever is still running

  /// Starts a child; throws resbed::Error if fork/exec fails.
  void spawn(const ChildSpec& spec);
  /// Starts the reaper thread once every child is spawned.
  void start_reaping();

  /// Waits until every child has exited or `timeout` passed; true if all exited.
  bool wait_all(std::chrono::milliseconds timeout);
  /// Sends `signo` to every child still running (its whole process group).
  void signal_all(int signo);
  /// Running children's names.
  std::vector<std::string> running() const;
  std::vector<ChildExit> exits() const;

 private:
  ExitFn on_exit_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::map<pid_t, std::string> running_;
  std::vector<ChildExit> exits_;
  std::thread reaper_;
};

}  // namespace resbed
