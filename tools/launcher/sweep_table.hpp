/// @file sweep_table.hpp
/// The tables of `resbed sweep` (docs/sweeps.md): one tidy row per run
/// (runs.csv / runs.json) and the statistics per grid cell (aggregate.csv).
/// Pure: the caller reads the files and writes the results.
///
/// Statistics of the finite samples x_1..x_n of a metric in a cell:
///
///     mean   = (1/n) sum x_k
///     std    = sqrt( sum (x_k - mean)^2 / (n - 1) )       (sample std; n >= 2)
///     median = middle value (mean of the two middle values for even n)
///     ci95   = mean -+ t_{0.975, n-1} std / sqrt(n)       (Student t, n >= 2)
///
/// ci95 is the two-sided 95% confidence interval of the mean under the usual
/// assumption of independent, roughly normal samples (the seeds give
/// independent noise and attack draws; normality is an assumption, and the
/// median and range are given next to it). Undefined values are NaN and are
/// written as empty cells.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace resbed::sweep {

/// One row: column name -> value (a number, boolean, string or null), in
/// insertion order.
using Row = std::vector<std::pair<std::string, nlohmann::json>>;

/// The columns a run's summary.json contributes to its row:
///  * top-level scalars (success, failure, steps_completed, wall_time_s,
///    real_time_factor, the digests, ...), except `scenario`, `seed` and
///    `transport`, which the sweep writes itself;
///  * `metrics.*`, nested maps dotted (`metrics.mse_windows.pre_attack`);
///  * `provenance.<key>` (release, commit, dirty, build_type and the library
///    versions; never a metric) and `plugin[i].path` / `plugin[i].sha256`;
///  * per agent `agent<id>.<key>`;
///  * per attack `attack.<name>.<key>` for its scalar counters, plus
///    `attack.<name>.windows` (number of active windows) and
///    `attack.<name>.active_s` (their total length);
/// arrays of scalars become `<key>.n` (the length) and `<key>[i]` for the
/// first 8 entries. Objects and arrays elsewhere (links, derived seeds) are
/// left out.
Row flatten_summary(const nlohmann::json& summary);

struct SampleStats {
  std::size_t n = 0;
  double mean, std, median, min, max, ci95_low, ci95_high;
};

/// Statistics of the finite entries of `samples` (NaN and inf are ignored;
/// n counts the finite ones). All NaN when n = 0; std and ci95 NaN when n = 1.
SampleStats describe(const std::vector<double>& samples);

/// t_{p, dof}: the p-quantile of Student's t distribution (Boost.Math).
double student_t_quantile(double p, double dof);

/// Columns that are numbers (or booleans, as 0/1) in at least one row and
/// are metrics: not the identity columns (seed, domain, exit_code, index,
/// steps_planned, and the swept keys).
std::vector<std::string> metric_columns(const std::vector<Row>& rows, const std::vector<std::string>& identity);

/// The value of a column as a number: numbers as they are, booleans 1/0,
/// anything else (missing, null, strings) NaN.
double numeric(const Row& row, const std::string& column);

/// aggregate.csv in long form: per cell (rows with equal values in
/// `cell_columns`, in order of first appearance) and per metric column, one
/// row: the cell columns, metric, n, mean, std, median, min, max, ci95_low,
/// ci95_high. `success` is aggregated over every run of the cell (so its
/// mean is the success rate); every other metric over the runs that
/// succeeded.
std::vector<Row> aggregate(const std::vector<Row>& rows, const std::vector<std::string>& cell_columns,
                           const std::vector<std::string>& metrics);

/// The union of the rows' columns: first `leading` (in order), then every
/// other column in order of first appearance.
std::vector<std::string> columns_of(const std::vector<Row>& rows, const std::vector<std::string>& leading);

/// CSV (RFC 4180: fields with , " CR or LF quoted, " doubled). Numbers in
/// shortest round-trip form ("%.17g" trimmed), booleans true/false, null and
/// NaN empty.
std::string to_csv(const std::vector<Row>& rows, const std::vector<std::string>& columns);
std::string csv_field(const nlohmann::json& value);

}  // namespace resbed::sweep
