/// @file csv_trace.hpp
/// A CSV trace file with a header row. Doubles are written with %.17g, so a
/// trace round-trips exactly and two runs can be compared byte for byte.
/// Every row is flushed to the kernel as it is written: a run that is
/// stopped keeps every row up to its last completed step.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace resbed {

class CsvTrace {
 public:
  CsvTrace(const std::string& path, const std::vector<std::string>& columns);
  ~CsvTrace();
  CsvTrace(const CsvTrace&) = delete;
  CsvTrace& operator=(const CsvTrace&) = delete;

  /// step, time, then the values.
  void row(uint32_t step, double time, const Eigen::VectorXd& values);
  /// A row of already formatted cells.
  void row(const std::vector<std::string>& cells);
  /// Several rows of formatted cells (e.g. one step's), flushed once.
  void rows(const std::vector<std::vector<std::string>>& rows);

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
};

/// %.17g of a double (std::to_chars with precision 17, which is specified
/// to give exactly what printf("%.17g") gives in the C locale, faster).
std::string format_double(double value);

/// Creates a directory and its parents; throws resbed::Error on failure.
void make_directories(const std::string& path);

}  // namespace resbed
