/// @file run_command.hpp
/// `resbed run`: validate, spawn, supervise, collect.
#pragma once

#include "host_deployment.hpp"
#include "resbed/realtime_pacing.hpp"
#include "run_directory.hpp"
#include <string>
#include <vector>

namespace resbed {

class SignalWatcher;

struct RunOptions {
  std::string scenario_path;
  std::vector<std::string> overrides;
  std::string transport = "cyclone";  ///< cyclone | fastdds | mixed | inproc
  std::string out_dir;                ///< empty: runs/<name>-<transport>-<date>
  int domain = -1;                    ///< -1: derived from the launcher's pid
  bool progress = true;
  /// false: start no process; coordinate processes started by hand (each
  /// with the command line the launcher prints), e.g. on other hosts.
  bool spawn = true;
  std::string bin_dir;                ///< where resbed-plant etc. live
  /// The launcher's command line, recorded as the holder of the run
  /// directory (run_directory.hpp) for a rival's message.
  std::string command_line = "resbed run";
  /// --interface/--peer/--multicast over the scenario's `network:`.
  NetworkOverride network;
  /// --realtime[=FACTOR] and --overrun: pace the plant against the wall clock.
  RealtimeOptions realtime;
  /// The program's signal watcher (started first thing in main()); a run
  /// swaps in its own callback while it runs. nullptr: the run starts one.
  SignalWatcher* signals = nullptr;
};

/// What every command that writes a run directory (`resbed run`, `resbed
/// reference`) does before it writes anything there: claims `out_dir` as a
/// run directory (claim_run_directory: refused, or held by another resbed,
/// with DirectoryRefused / DirectoryInUse naming the holder: exit 2, nothing
/// written; OutputError when it cannot be made: exit 1) with `command_line`
/// as the holder's, then empties what an earlier run left there
/// (RunDirectoryLock::empty_previous_run). Keep the lock to the last write.
RunDirectoryLock prepare_run_directory(const std::string& out_dir, const std::string& command_line);

/// Exit codes: 0 success, 1 run failure (or interrupted, or an output that
/// could not be written), 2 bad input (nothing started). Never throws.
int run_scenario(const RunOptions& options);

/// A set of scenarios (e.g. a method and its ablations), run one after the
/// other with the same options. All are validated before the first starts
/// (any bad one: exit 2, nothing started). With several scenarios each run
/// goes to <out_dir>/<scenario name> (out_dir empty: the default per run). A
/// run that fails (exit 1) does not stop the set: the others still run, the
/// failed ones are listed at the end, and the set exits 1. A signal (Ctrl-C)
/// or an exit 2 stops the set at once with that exit code.
int run_scenarios(const std::vector<std::string>& scenario_paths, const RunOptions& options);

}  // namespace resbed
