/// @file sweep_command.hpp
/// `resbed sweep`: run the cross product scenarios x --grid cells x --seeds,
/// each run as its own `resbed run` process in its own DDS domain (and its
/// own network namespace where available), N at a time; resumable; then the
/// tables runs.csv, runs.json and aggregate.csv (docs/sweeps.md). The plan
/// and the statistics are the pure parts (sweep_plan.hpp, sweep_table.hpp).
#pragma once

#include <string>
#include <vector>

#include "sweep_slurm.hpp"

namespace resbed {

class SignalWatcher;

struct SweepOptions {
  std::vector<std::string> scenario_paths;
  std::string seeds = "1";                  ///< "1-20", "1,4,7-9"
  std::vector<std::string> grid;            ///< "key=v1,v2,..." per axis
  std::vector<std::string> overrides;       ///< --set of every run
  std::string transport = "cyclone";
  std::string out_dir;                      ///< required
  int jobs = 1;
  std::string domains = "1-99";             ///< DDS domains handed out by run index
  std::string isolation = "auto";           ///< auto | netns | none
  bool dry_run = false;                     ///< print every run's command line, run nothing
  bool collect_only = false;                ///< run nothing; tabulate what exists
  /// --slurm: submit the runs not complete as one Slurm job array and exit
  /// (sweep_slurm.hpp); with slurm_options.wait, then tabulate as --collect.
  bool slurm = false;
  SlurmOptions slurm_options;
  bool progress = true;
  std::string bin_dir;                      ///< where `resbed` lives
  std::string command_line = "resbed sweep";  ///< recorded as the holder of the sweep directory
  /// The program's signal watcher (started first thing in main()); the
  /// sweep swaps in its own callback while it runs. nullptr: it starts one.
  SignalWatcher* signals = nullptr;
};

/// Exit codes: 0 every run succeeded (or --dry-run, or --slurm submitted the
/// array); 1 some run failed, was not run (--collect, --slurm with --wait) or
/// the sweep was interrupted (the tables are written all the same); 2 bad
/// input (nothing started; with --slurm also: no sbatch, sbatch refused).
int sweep_scenarios(const SweepOptions& options);

}  // namespace resbed
