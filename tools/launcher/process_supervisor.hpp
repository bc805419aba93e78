/// @file process_supervisor.hpp
/// Spawns child processes (the processes of a run, the runs of a sweep) and
/// reaps them. Each child gets its own process group (so a terminal Ctrl-C
/// reaches only the launcher, which then shuts the run down in order) and a
/// PR_SET_PDEATHSIG (SIGKILL by default: no child outlives the launcher,
/// even if the launcher is killed). A reaper thread blocks in waitpid();
/// every exit is reported through the callback. Children may be spawned
/// before and after start_reaping().
///
/// A child's stdout and stderr go into a pipe that a pump thread copies to
/// the child's log file with checked writes. So the launcher knows the last
/// line a child wrote (its error message) even when the log cannot be
/// written (a full disk), a child never blocks on a full log, and a failed
/// log write is reported (log_failure()) instead of being lost.
#pragma once

#include <sys/types.h>

#include <csignal>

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
  /// Sent to the child when the launcher dies: SIGKILL, or SIGTERM for a
  /// child that must stop its own children in order (a sweep's `resbed run`).
  int death_signal = SIGKILL;
};

struct ChildExit {
  std::string name;
  pid_t pid = 0;
  int exit_code = -1;  ///< -1 if killed by a signal
  int signal = 0;
  /// The child's last error line (spdlog's "[error]"), else its last line,
  /// without spdlog's "[time] [name] [level] " prefix; "" if it wrote none.
  std::string last_message;
  /// Its last lines (at most kTailLines, oldest first), without spdlog's
  /// prefix: what it said even when its log could not be written.
  std::vector<std::string> tail;
  static constexpr std::size_t kTailLines = 16;
  /// "plant (pid 12) was killed by SIGKILL", "agent-1 (pid 13) exited with code 1".
  std::string describe() const;
};

class ProcessSupervisor {
 public:
  using ExitFn = std::function<void(const ChildExit&)>;
  explicit ProcessSupervisor(ExitFn on_exit);
  ~ProcessSupervisor();  ///< kills and reaps whatever is still running

  /// Starts a child and returns its pid; throws resbed::Error if its log,
  /// pipe or fork fails.
  pid_t spawn(const ChildSpec& spec);
  /// Starts the reaper and pump threads (once; children spawned before are
  /// reaped from then on, later ones at once).
  void start_reaping();

  /// Waits until every child has exited or `timeout` passed; true if all exited.
  bool wait_all(std::chrono::milliseconds timeout);
  /// Sends `signo` to every child still running (its whole process group).
  /// Sends `signo` to the process group of the running child(ren) named `name`.
  void signal(const std::string& name, int signo);
  void signal_all(int signo);
  /// Running children's names.
  std::vector<std::string> running() const;
  /// The running children that are stopped now (SIGSTOP, SIGTSTP, a
  /// debugger: state T or t in /proc/PID/stat), as "plant (pid 123)": a
  /// stopped process is the cause of a stall, never its effect.
  std::vector<std::string> stopped() const;
  std::vector<ChildExit> exits() const;
  /// The first failed write of a log file ("DIR/logs/plant.log: write failed:
  /// No space left on device"), or "".
  std::string log_failure() const;

 private:
  struct Output {
    std::string name;
    int pipe = -1;  ///< read end; -1 once at EOF
    int log = -1;   ///< the log file
    std::string log_path;
    bool log_failed = false;
    std::string partial;       ///< the line being received
    std::string last_line;     ///< the last complete non-empty line
    std::string last_error;    ///< the last complete "[error]" line
    std::vector<std::string> tail;  ///< the last complete lines (ChildExit::tail)
  };
  void pump();
  void reap();
  void take_line(Output& out, const std::string& line);
  /// Waits (bounded) until the output of `pid` reached EOF; fills in its
  /// last message and lines.
  void drain(pid_t pid, ChildExit& exit);

  ExitFn on_exit_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::map<pid_t, std::string> running_;
  std::map<pid_t, Output> outputs_;
  std::vector<ChildExit> exits_;
  std::string log_failure_;
  bool closing_ = false;    ///< the destructor runs: the threads end
  int wake_[2] = {-1, -1};  ///< self-pipe: the pump looks at its children again (a new one, or closing_)
  std::thread reaper_;
  std::thread pump_;
};

}  // namespace resbed
