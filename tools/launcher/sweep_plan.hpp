/// @file sweep_plan.hpp
/// The plan of `resbed sweep` (docs/sweeps.md): which runs a sweep makes,
/// where each one writes, and the `resbed run` command line of each. Pure:
/// no process, no clock; the file system is touched only by
/// run_is_complete().
///
/// A sweep is the cross product
///
///     scenarios x cells x seeds,   cells = axis_1 values x ... x axis_m values
///
/// in that nesting order (scenario outermost, seed innermost; the first
/// --grid axis varies slowest). Run r (0-based, in that order) is
///
///     resbed run SCENARIO --transport T --out DIR/runs/<name>[/<cell>]/seed-<s>
///         --set seed=<s> [--set k=v for every common override and every axis]
///         --domain <first + r mod (last - first + 1)> --quiet
///
/// optionally prefixed by a network-namespace wrapper (tools/netns-run.sh).
/// The domain depends only on r, so the printed command lines of --dry-run
/// and the runs of --jobs N are the same commands.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace resbed::sweep {

/// The largest sweep: at most this many runs (scenarios x cells x seeds),
/// counted before anything is expanded. A study beyond it is split into
/// several sweeps (each its own --out).
constexpr std::size_t kMaxRuns = 10000;

/// "1-20", "3", "1,5,9-11" -> the seeds in the order written (duplicates are
/// an error). The count is checked against kMaxRuns before any range is
/// expanded; a range may end at 2^64 - 1. Throws resbed::Error naming the
/// bad token ("--seeds 1-20000: 20000 seeds, more than the limit of 10000
/// runs of a sweep").
std::vector<uint64_t> parse_seeds(const std::string& text);

/// One --grid axis: a scenario key and its values.
struct GridAxis {
  std::string key;
  std::vector<std::string> values;
};

/// "key=v1,v2,..." -> {key, {v1, v2, ...}}. The values are split at commas
/// outside brackets, braces and quotes, so YAML lists and maps are values:
/// `attacks[0].links=["measurement:plant->1"],["measurement:plant->2","measurement:plant->3"]`
/// has two values. Empty key, no `=`, an empty value, unbalanced brackets or
/// quotes, or a key given twice across axes (checked by expand) throw
/// resbed::Error, whose message begins with "--grid <the axis>: ".
GridAxis parse_grid_axis(const std::string& text);

/// Splits at top-level commas (see parse_grid_axis).
std::vector<std::string> split_top_level(const std::string& text);

/// One cell of the grid: an assignment key=value per axis, in axis order.
struct GridCell {
  std::vector<std::pair<std::string, std::string>> assignments;
  /// Directory name of the cell: per assignment the key's last component,
  /// '=' and the value, characters outside [A-Za-z0-9.=+-] as '_' (runs
  /// collapsed), joined by "__" ("bias=5__from=25"); unless that is exactly
  /// the assignments' text, '-' and 8 hex digits of a hash of the text are
  /// appended (and the rest cut to 64 characters), so different cells never
  /// share a directory. Empty for the single cell of a sweep without --grid.
  std::string label;
};

/// The cross product of the axes (one empty cell when there are none).
std::vector<GridCell> expand_grid(const std::vector<GridAxis>& axes);

struct SweepSpec {
  std::vector<std::string> scenario_paths;   ///< as used in the commands (absolute)
  std::vector<std::string> scenario_names;   ///< `name:` of each scenario, same order
  std::vector<uint64_t> seeds;
  std::vector<GridAxis> axes;
  std::vector<std::string> overrides;        ///< --set of every run, before the axes
  std::string transport = "cyclone";
  std::string out_dir;                       ///< absolute
  int domain_first = 1, domain_last = 99;    ///< DDS domains handed out by run index
  std::string resbed_path;                   ///< the `resbed` executable (absolute)
  std::vector<std::string> wrapper;          ///< e.g. {"/src/tools/netns-run.sh"}; empty: none
};

struct PlannedRun {
  std::size_t index = 0;            ///< r, the position in the plan
  std::size_t scenario = 0;         ///< index into SweepSpec::scenario_paths
  std::size_t cell = 0;             ///< index into the cells
  uint64_t seed = 0;
  std::string id;                   ///< "<name>[/<cell label>]/seed-<s>", unique
  std::string out_dir;              ///< DIR/runs/<id>
  int domain = 0;
  std::vector<std::string> overrides;  ///< everything passed as --set, in order (seed first)
  std::vector<std::string> argv;       ///< the full command line, argv[0] the program
};

/// The number of runs, scenarios x cells x seeds, computed without
/// expanding anything. Throws resbed::Error when it exceeds kMaxRuns:
/// "--grid: 1000 x 1000 = 1000000 cells; x 1 seed x 1 scenario = 1000000
/// runs, more than the limit of 10000 runs of a sweep".
std::size_t count_runs(const SweepSpec& spec);

/// Every run of the sweep, in plan order. Throws resbed::Error when two
/// scenarios have the same name (their runs would share directories), a key
/// is swept twice, there are no seeds, the sweep is larger than kMaxRuns
/// (count_runs(), checked first), or the domain range is empty or outside
/// 0..232.
std::vector<PlannedRun> expand_sweep(const SweepSpec& spec, std::vector<GridCell>* cells_out = nullptr);


/// Whether a previous call already completed this run, from the files the
/// run left: `summary.json` says success and the transport of the plan, and
/// `scenario.yaml` (the resolved scenario the run wrote) is exactly
/// `expected_resolved_yaml` (same source file, overrides, seed and content).
/// Pure function of the texts, for tests; `run_is_complete` reads the files.
bool completed_from_texts(const std::string& summary_json, const std::string& scenario_yaml,
                          const std::string& expected_resolved_yaml, const std::string& transport);
bool run_is_complete(const PlannedRun& run, const std::string& expected_resolved_yaml, const std::string& transport);

/// Seconds still needed, from the runs done so far in this call: the mean
/// wall time per finished run (of this call's throughput, so parallelism is
/// included) times the runs remaining. Negative when unknown (none finished).
double eta_seconds(double elapsed_s, std::size_t finished_this_call, std::size_t remaining);

/// "[#########.......] 12/40 runs, 1 failed, 2 running, 3m02s elapsed, ETA 7m10s"
std::string progress_line(std::size_t done, std::size_t total, std::size_t failed, std::size_t running,
                          double elapsed_s, double eta_s, int width = 24);

/// "7m10s", "1h02m", "42s".
std::string format_duration(double seconds);

}  // namespace resbed::sweep
