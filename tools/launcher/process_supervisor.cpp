#include "process_supervisor.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "resbed/errors.hpp"

namespace resbed {

std::string ChildExit::describe() const {
  if (signal != 0) return name + " (pid " + std::to_string(pid) + ") was killed by signal " + std::to_string(signal) +
                          " (" + strsignal(signal) + ")";
  return name + " (pid " + std::to_string(pid) + ") exited with code " + std::to_string(exit_code);
}

ProcessSupervisor::ProcessSupervisor(ExitFn on_exit) : on_exit_(std::move(on_exit)) {}

ProcessSupervisor::~ProcessSupervisor() {
  if (!running().empty()) {
    signal_all(SIGKILL);
    wait_all(std::chrono::seconds(5));
  }
  if (reaper_.joinable()) reaper_.join();
}

void ProcessSupervisor::spawn(const ChildSpec& spec) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(spec.executable.c_str()));
  for (const std::string& arg : spec.args) argv.push_back(const_cast<char*>(arg.c_str()));
  argv.push_back(nullptr);
  const int log = ::open(spec.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log < 0) throw Error("cannot open log " + spec.log_path + ": " + std::strerror(errno));
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(log);
    throw Error("fork failed for " + spec.name + ": " + std::strerror(errno));
  }
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec.
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the launcher died already
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::dup2(log, STDOUT_FILENO);
    ::dup2(log, STDERR_FILENO);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
    ::execv(spec.executable.c_str(), argv.data());
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also from the parent, so signal_all never races the child
  ::close(log);
  std::lock_guard lock(mutex_);
  running_[pid] = spec.name;
}

void ProcessSupervisor::start_reaping() {
  reaper_ = std::thread([this] {
    for (;;) {
      {
        std::lock_guard lock(mutex_);
        if (running_.empty()) return;
      }
      int status = 0;
      const pid_t pid = ::waitpid(-1, &status, 0);
      if (pid < 0) {
        if (errno == EINTR) continue;
        return;  // ECHILD: nothing left
      }
      ChildExit exit;
      exit.pid = pid;
      if (WIFEXITED(status)) exit.exit_code = WEXITSTATUS(status);
      if (WIFSIGNALED(status)) exit.signal = WTERMSIG(status);
      {
        std::lock_guard lock(mutex_);
        auto it = running_.find(pid);
        if (it == running_.end()) continue;
        exit.name = it->second;
        running_.erase(it);
        exits_.push_back(exit);
      }
      changed_.notify_all();
      if (on_exit_) on_exit_(exit);
    }
  });
}

bool ProcessSupervisor::wait_all(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return running_.empty(); });
}

void ProcessSupervisor::signal_all(int signo) {
  std::lock_guard lock(mutex_);
  for (const auto& [pid, name] : running_) ::kill(-pid, signo);
}

std::vector<std::string> ProcessSupervisor::running() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> names;
  for (const auto& [pid, name] : running_) names.push_back(name);
  return names;
}

std::vector<ChildExit> ProcessSupervisor::exits() const {
  std::lock_guard lock(mutex_);
  return exits_;
}

}  // namespace resbed
