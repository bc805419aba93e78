/// @file signals.hpp
/// Clean shutdown on SIGINT/SIGTERM without work in a signal handler: the
/// signals are blocked in every thread and one watcher thread receives them
/// with sigwait(), sets an atomic flag and runs a callback (which typically
/// closes the node's inbox so its blocking wait returns at once).
///
/// The watcher is meant to exist from the first line of main() on: a
/// program starts it with a callback for its start-up phase (loading a
/// scenario, designing: nothing to save, so print and exit) and swaps in
/// the callback of its run phase with set_callback() once there is a run to
/// stop in order.
#pragma once

#include <atomic>
#include <functional>
#include <mutex>
#include <thread>

namespace resbed {

class SignalWatcher {
 public:
  /// Blocks SIGINT, SIGTERM, SIGHUP and SIGUSR1 in the calling thread, and
  /// ignores SIGPIPE and SIGXFSZ (a write to a closed pipe or beyond
  /// RLIMIT_FSIZE then fails with EPIPE or EFBIG, which the checked writes
  /// report, instead of killing the process). Call first thing in main(),
  /// before any thread (DDS threads included) exists, so that every thread
  /// inherits the mask.
  static void block_signals();

  /// Starts the watcher thread. `on_signal(signo)` runs on that thread.
  explicit SignalWatcher(std::function<void(int)> on_signal);
  ~SignalWatcher();
  SignalWatcher(const SignalWatcher&) = delete;
  SignalWatcher& operator=(const SignalWatcher&) = delete;

  /// Replaces the callback; returns the previous one. Waits until a
  /// callback that is running has returned, so the old one never runs after
  /// this (a callback must not call set_callback itself).
  std::function<void(int)> set_callback(std::function<void(int)> on_signal);

  bool received() const { return signal_.load() != 0; }
  int signal() const { return signal_.load(); }

 private:
  std::mutex mutex_;  ///< guards on_signal_ and its calls
  std::function<void(int)> on_signal_;
  std::atomic<int> signal_{0};
  std::thread thread_;
};

/// "SIGINT", "SIGTERM", ... ("signal N" for an unknown one).
std::string signal_name(int signo);

}  // namespace resbed
