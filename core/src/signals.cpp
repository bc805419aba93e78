#include "resbed/signals.hpp"

#include <pthread.h>
#include <signal.h>
#include <string.h>

#include <string>

namespace resbed {
namespace {
sigset_t watched_set() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  sigaddset(&set, SIGUSR1);  // internal: asks the watcher to quit
  return set;
}
}  // namespace

std::string signal_name(int signo) {
  if (const char* abbrev = ::sigabbrev_np(signo)) return std::string("SIG") + abbrev;
  return "signal " + std::to_string(signo);
}

void SignalWatcher::block_signals() {
  ::signal(SIGPIPE, SIG_IGN);
  ::signal(SIGXFSZ, SIG_IGN);
  sigset_t set = watched_set();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

SignalWatcher::SignalWatcher(std::function<void(int)> on_signal) : on_signal_(std::move(on_signal)) {
  block_signals();
  thread_ = std::thread([this] {
    sigset_t set = watched_set();
    for (;;) {
      int signo = 0;
      if (sigwait(&set, &signo) != 0) continue;
      if (signo == SIGUSR1) return;
      signal_.store(signo);
      std::lock_guard lock(mutex_);
      if (on_signal_) on_signal_(signo);
    }
  });
}

std::function<void(int)> SignalWatcher::set_callback(std::function<void(int)> on_signal) {
  std::lock_guard lock(mutex_);
  std::swap(on_signal_, on_signal);
  return on_signal;
}

SignalWatcher::~SignalWatcher() {
  pthread_kill(thread_.native_handle(), SIGUSR1);
  thread_.join();
}

}  // namespace resbed
