#include "resbed/csv_trace.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>

#include "resbed/errors.hpp"

namespace resbed {

std::string format_double(double value) {
  char buffer[32];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 17);
  return std::string(buffer, r.ptr);
}

void make_directories(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) throw Error("cannot create directory " + path + ": " + ec.message());
}

CsvTrace::CsvTrace(const std::string& path, const std::vector<std::string>& columns) : path_(path) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) throw Error("cannot open trace " + path + ": " + std::strerror(errno));
  row(columns);
}

CsvTrace::~CsvTrace() {
  if (file_ != nullptr) std::fclose(file_);
}

void CsvTrace::row(uint32_t step, double time, const Eigen::VectorXd& values) {
  std::string line = std::to_string(step) + "," + format_double(time);
  for (Eigen::Index i = 0; i < values.size(); ++i) line += "," + format_double(values[i]);
  line += "\n";
  std::fputs(line.c_str(), file_);
  std::fflush(file_);
}

void CsvTrace::row(const std::vector<std::string>& cells) {
  std::string line;
  for (std::size_t i = 0; i < cells.size(); ++i) line += (i ? "," : "") + cells[i];
  line += "\n";
  std::fputs(line.c_str(), file_);
  std::fflush(file_);
}

void CsvTrace::rows(const std::vector<std::vector<std::string>>& rows) {
  if (rows.empty()) return;
  std::string text;
  for (const std::vector<std::string>& cells : rows) {
    for (std::size_t i = 0; i < cells.size(); ++i) text += (i ? "," : "") + cells[i];
    text += "\n";
  }
  std::fputs(text.c_str(), file_);
  std::fflush(file_);
}

}  // namespace resbed
