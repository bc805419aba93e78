/// @file csv_trace.hpp
/// A CSV trace file with a header row. Doubles are written with %.17g, so a
/// trace round-trips exactly and two runs can be compared byte for byte.
/// A lockstep node stages the rows of a step, commits them once the step
/// is done, and writes what it has committed before every Progress report
/// and at its end (LockstepNode::write_completed_rows()): every step a
/// report or the stats count as completed is in the file, and a step costs
/// no write of its own (a committed 64 KiB goes out at once). row() writes
/// at once. Every write is checked: a failure (a full disk, EIO, EFBIG)
/// throws OutputError naming the file and the OS error, never passes
/// silently.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

namespace resbed {

class CsvTrace {
 public:
  CsvTrace(const std::string& path, const std::vector<std::string>& columns);
  ~CsvTrace();
  CsvTrace(const CsvTrace&) = delete;
  CsvTrace& operator=(const CsvTrace&) = delete;

  /// step, time, then the values. Throws OutputError if the write fails.
  void row(uint32_t step, double time, const Eigen::VectorXd& values);
  /// A row of already formatted cells. Throws OutputError if the write fails.
  void row(const std::vector<std::string>& cells);
  /// Formats a row now and keeps it for commit(), so that a process can take
  /// its values before it changes them and commit them after it has sent
  /// its frame (the row then leaves the step's critical path). Rows staged
  /// and never committed (a step that did not complete) are dropped.
  void stage(uint32_t step, double time, const Eigen::VectorXd& values);
  void stage(const std::vector<std::string>& cells);
  /// The same for cells that need no strings of their own (CellText,
  /// literals, names kept elsewhere): one row per call, nothing allocated
  /// but the staging buffer's growth.
  void stage_cells(std::initializer_list<std::string_view> cells);
  /// The staged rows belong to a completed step: they are kept for
  /// write_committed(), and written at once when kWriteBatchBytes are
  /// committed. Throws OutputError if that write fails.
  void commit();
  /// Writes every committed row in one checked write (nothing if none).
  /// Throws OutputError if the write fails. The destructor writes them too
  /// (unchecked: call this first where a failure must be reported).
  void write_committed();
  /// Committed rows beyond this size are written without waiting.
  static constexpr std::size_t kWriteBatchBytes = 64 * 1024;

  const std::string& path() const { return path_; }

 private:
  void write(const std::string& line);

  std::string path_;
  std::string staged_;     ///< rows formatted by stage(), not yet committed
  std::string committed_;  ///< rows of completed steps, not yet written
  int fd_ = -1;
  int failed_ = 0;  ///< errno of the first failed write
};

/// Cuts a trace back to whole rows of steps < `steps` (its header kept): a
/// row of an unfinished step, and a last line without its newline (a write
/// cut short by a full disk or a kill), are removed. Rows are in step order,
/// so only the end of the file is read. A file whose first column is not a
/// step is left alone. Throws OutputError if the file cannot be cut.
void cut_trace_to_steps(const std::string& path, uint32_t steps);

/// %.17g of a double (std::to_chars with precision 17, which is specified
/// to give exactly what printf("%.17g") gives in the C locale, faster).
std::string format_double(double value);
/// format_double(value) appended to `out`, without a temporary string.
void append_double(std::string& out, double value);

/// A number formatted as a CSV cell into a buffer of its own (integers in
/// decimal, doubles as format_double()), for CsvTrace::stage_cells().
class CellText {
 public:
  static CellText integer(int64_t value);
  static CellText real(double value);
  std::string_view view() const { return {buffer_, size_}; }

 private:
  CellText() = default;
  char buffer_[32];
  std::size_t size_ = 0;
};

/// Creates a directory and its parents; throws OutputError on failure.
void make_directories(const std::string& path);

}  // namespace resbed
