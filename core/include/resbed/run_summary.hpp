/// @file run_summary.hpp
/// Builds summary.json of a run from what the processes left in its output
/// directory (traces/*.csv, stats/*.json) and what the launcher measured.
///
/// Metrics (x = plant state without the disturbance part, x_i = the first
/// n_x entries of agent i's estimate, on the recorded steps):
///   mse(t_k)  = (1/N) sum_i ||x(t_k) - x_i(t_k)||^2
///   mse_tail  = mean of mse over t_k >= t_end - duration/3
///   mse_mean  = mean of mse over the whole run
///   mse_windows.<name> = mean of mse over t_k in [start, end]
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "resbed/scenario.hpp"

namespace resbed {

struct RunFacts {
  std::string transport;
  uint32_t steps_completed = 0;
  double wall_time_s = 0.0;
  bool success = false;
  std::string failure;  ///< empty on success
};

/// 64-bit FNV-1a over the bytes of the files, in order, as 16 hex digits.
/// Throws RunError naming the file when one is missing or unreadable (a
/// digest of fewer files would look like a valid, different run).
/// build_summary() then writes a null digest and marks the run failed.
std::string digest_files(const std::vector<std::string>& paths);

/// The JSON document in `path` (a process's stats file); null if the file
/// is missing or not valid JSON (a process that was killed wrote none).
nlohmann::json read_json(const std::string& path);

/// The summary of a run (`resbed run`, `resbed reference`). Throws nothing
/// but std::bad_alloc, and never turns a failure into a success: a summary
/// section (a chapter's) that throws is recorded in `summary_errors` and
/// fails a run that had succeeded; a metric that is not finite fails it
/// too; if the summary cannot be built at all, a minimal one says how the
/// run ended (`failure`) and why there is no more (`summary_error`).
nlohmann::json build_summary(const Scenario& scenario, const std::string& out_dir, const RunFacts& facts);

}  // namespace resbed
