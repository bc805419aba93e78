#include "process_supervisor.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

#include "resbed/errors.hpp"
#include "resbed/output_file.hpp"
#include "resbed/signals.hpp"

namespace resbed {

namespace {

constexpr std::size_t kLineBytes = 1000;  ///< kept of a child's line for messages

/// `line` without spdlog's "[time] [name] [level] " prefix.
std::string without_log_prefix(const std::string& line) {
  std::size_t at = 0;
  for (int group = 0; group < 3 && at < line.size() && line[at] == '['; ++group) {
    const std::size_t close = line.find("] ", at);
    if (close == std::string::npos) break;
    at = close + 2;
  }
  return line.substr(at);
}

}  // namespace

std::string ChildExit::describe() const {
  if (signal != 0) return name + " (pid " + std::to_string(pid) + ") was killed by " + signal_name(signal);
  return name + " (pid " + std::to_string(pid) + ") exited with code " + std::to_string(exit_code);
}

ProcessSupervisor::ProcessSupervisor(ExitFn on_exit) : on_exit_(std::move(on_exit)) {
  if (::pipe2(wake_, O_CLOEXEC) != 0) throw Error(std::string("pipe failed: ") + std::strerror(errno));
}

ProcessSupervisor::~ProcessSupervisor() {
  if (!running().empty()) {
    signal_all(SIGCONT);
    signal_all(SIGKILL);
    wait_all(std::chrono::seconds(5));
  }
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  if (reaper_.joinable()) reaper_.join();
  if (pump_.joinable()) {
    const char byte = 0;
    (void)!::write(wake_[1], &byte, 1);
    pump_.join();
  }
  for (auto& [pid, out] : outputs_) {
    if (out.pipe >= 0) ::close(out.pipe);
    if (out.log >= 0) ::close(out.log);
  }
  ::close(wake_[0]);
  ::close(wake_[1]);
}

pid_t ProcessSupervisor::spawn(const ChildSpec& spec) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(spec.executable.c_str()));
  for (const std::string& arg : spec.args) argv.push_back(const_cast<char*>(arg.c_str()));
  argv.push_back(nullptr);
  const int log = ::open(spec.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log < 0) throw Error(output_failure(spec.log_path, "open", errno));
  int out[2];
  if (::pipe2(out, O_CLOEXEC) != 0) {
    const int err = errno;
    ::close(log);
    throw Error("pipe failed for " + spec.name + ": " + std::strerror(err));
  }
  const pid_t parent = ::getpid();
  // Held from the fork to the registration: the reaper, which may already
  // run (a sweep spawns as it goes), looks the pid up under this lock, so
  // it cannot miss a child that exits at once.
  std::unique_lock lock(mutex_);
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    lock.unlock();
    ::close(log);
    ::close(out[0]);
    ::close(out[1]);
    throw Error("fork failed for " + spec.name + ": " + std::strerror(err));
  }
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec.
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, spec.death_signal);
    if (::getppid() != parent) ::_exit(127);  // the launcher died already
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::dup2(out[1], STDOUT_FILENO);
    ::dup2(out[1], STDERR_FILENO);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
    // Nothing else of the launcher's: Fast DDS opens its sockets without
    // FD_CLOEXEC, so every child spawned after the coordinator's participant
    // held the coordinator's discovery and data sockets (seen with ss at
    // N = 128). A kernel without close_range keeps them, as before.
    (void)::close_range(3, ~0U, 0);
    ::execv(spec.executable.c_str(), argv.data());
    static const char kExecFailed[] = "resbed: exec failed\n";
    (void)!::write(STDERR_FILENO, kExecFailed, sizeof kExecFailed - 1);
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also from the parent, so signal_all never races the child
  ::close(out[1]);
  running_[pid] = spec.name;
  Output& o = outputs_[pid];
  o.name = spec.name;
  o.pipe = out[0];
  o.log = log;
  o.log_path = spec.log_path;
  lock.unlock();
  changed_.notify_all();  // the reaper has a child to wait for
  const char byte = 0;
  (void)!::write(wake_[1], &byte, 1);  // the pump has a pipe to read
  return pid;
}

void ProcessSupervisor::take_line(Output& out, const std::string& line) {
  if (line.find_first_not_of(" \t\r") == std::string::npos) return;
  out.last_line = without_log_prefix(line);
  out.tail.push_back(out.last_line);
  if (out.tail.size() > ChildExit::kTailLines) out.tail.erase(out.tail.begin());
  if (line.find("] [error] ") != std::string::npos || line.find("] [critical] ") != std::string::npos)
    out.last_error = out.last_line;
}

void ProcessSupervisor::pump() {
  char buffer[1 << 16];
  for (;;) {
    std::vector<pollfd> fds{{wake_[0], POLLIN, 0}};
    std::vector<pid_t> owners{0};
    {
      std::lock_guard lock(mutex_);
      for (const auto& [pid, out] : outputs_)
        if (out.pipe >= 0) {
          fds.push_back({out.pipe, POLLIN, 0});
          owners.push_back(pid);
        }
    }
    if (::poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      return;
    }
    if (fds[0].revents != 0) {  // a new child, or the end
      char bytes[64];
      (void)!::read(wake_[0], bytes, sizeof bytes);
      std::lock_guard lock(mutex_);
      if (closing_) return;
      continue;
    }
    for (std::size_t i = 1; i < fds.size(); ++i) {
      if (fds[i].revents == 0) continue;
      const ssize_t n = ::read(fds[i].fd, buffer, sizeof buffer);
      if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
      std::lock_guard lock(mutex_);
      Output& out = outputs_[owners[i]];
      if (n <= 0) {
        ::close(out.pipe);
        out.pipe = -1;
        if (!out.partial.empty()) take_line(out, out.partial);
        out.partial.clear();
        changed_.notify_all();
        continue;
      }
      if (!out.log_failed) {
        std::size_t done = 0;
        while (done < static_cast<std::size_t>(n)) {
          const ssize_t w = ::write(out.log, buffer + done, static_cast<std::size_t>(n) - done);
          if (w < 0 && errno == EINTR) continue;
          if (w <= 0) {
            out.log_failed = true;
            if (log_failure_.empty()) log_failure_ = output_failure(out.log_path, "write", w < 0 ? errno : EIO);
            break;
          }
          done += static_cast<std::size_t>(w);
        }
      }
      for (ssize_t k = 0; k < n; ++k) {
        if (buffer[k] == '\n') {
          take_line(out, out.partial);
          out.partial.clear();
        } else if (out.partial.size() < kLineBytes) {
          out.partial += buffer[k];
        }
      }
    }
  }
}

void ProcessSupervisor::drain(pid_t pid, ChildExit& exit) {
  std::unique_lock lock(mutex_);
  auto it = outputs_.find(pid);
  if (it == outputs_.end()) return;
  changed_.wait_for(lock, std::chrono::seconds(1), [&] { return it->second.pipe < 0; });
  exit.last_message = it->second.last_error.empty() ? it->second.last_line : it->second.last_error;
  exit.tail = it->second.tail;
}

void ProcessSupervisor::start_reaping() {
  pump_ = std::thread([this] { pump(); });
  reaper_ = std::thread([this] { reap(); });
}

void ProcessSupervisor::reap() {
  for (;;) {
    {
      // Blocks in waitpid() only while a child of ours runs (a popen() or
      // system() of the launcher must keep its own child).
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return closing_ || !running_.empty(); });
      if (running_.empty()) return;  // closing, and nothing left to reap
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
    }
    // Its last words first (the pipe reaches EOF with the process), then the report.
    drain(pid, exit);
    {
      std::lock_guard lock(mutex_);
      running_.erase(pid);
      exits_.push_back(exit);
    }
    changed_.notify_all();
    if (on_exit_) on_exit_(exit);
  }
}

bool ProcessSupervisor::wait_all(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return running_.empty(); });
}

void ProcessSupervisor::signal_all(int signo) {
  std::lock_guard lock(mutex_);
  for (const auto& [pid, name] : running_) ::kill(-pid, signo);
}

void ProcessSupervisor::signal(const std::string& name, int signo) {
  std::lock_guard lock(mutex_);
  for (const auto& [pid, running_name] : running_)
    if (running_name == name) ::kill(-pid, signo);
}

std::vector<std::string> ProcessSupervisor::running() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> names;
  for (const auto& [pid, name] : running_) names.push_back(name);
  return names;
}

std::vector<std::string> ProcessSupervisor::stopped() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> names;
  for (const auto& [pid, name] : running_) {
    // /proc/PID/stat: "PID (comm) S ...": the state follows the last ')'.
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    const auto close = text.rfind(')');
    if (close != std::string::npos && close + 2 < text.size() && (text[close + 2] == 'T' || text[close + 2] == 't'))
      names.push_back(name + " (pid " + std::to_string(pid) + ")");
  }
  return names;
}

std::vector<ChildExit> ProcessSupervisor::exits() const {
  std::lock_guard lock(mutex_);
  return exits_;
}

std::string ProcessSupervisor::log_failure() const {
  std::lock_guard lock(mutex_);
  return log_failure_;
}

}  // namespace resbed
