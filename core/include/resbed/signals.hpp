/// @file signals.hpp
/// Clean shutdown on SIGINT/SIGTERM without work in a signal handler: the
/// signals are blocked in every thread and one watcher thread receives them
/// with sigwait(), sets an atomic flag and runs a callback (which typically
/// closes the node's inbox so its blocking wait returns at once).
#pragma once

#include <atomic>
#include <functional>
#include <thread>

namespace resbed {

class SignalWatcher {
 public:
  /// Blocks SIGINT, SIGTERM, SIGHUP and SIGUSR1 in the calling thread. Call
  /// first thing in main(), before any thread (DDS threads included) exists,
  /// so that every thread inherits the mask.
  static void block_signals();

  /// Starts the watcher thread. `on_signal(signo)` runs on that thread.
  explicit SignalWatcher(std::function<void(int)> on_signal);
  ~SignalWatcher();
  SignalWatcher(const SignalWatcher&) = delete;
  SignalWatcher& operator=(const SignalWatcher&) = delete;

  bool received() const { return signal_.load() != 0; }
  int signal() const { return signal_.load(); }

 private:
  std::function<void(int)> on_signal_;
  std::atomic<int> signal_{0};
  std::thread thread_;
};

}  // namespace resbed
