#include "resbed/csv_trace.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <algorithm>
#include <cstdint>
#include <filesystem>

#include "resbed/errors.hpp"
#include "resbed/output_file.hpp"

namespace resbed {

std::string format_double(double value) {
  std::string out;
  append_double(out, value);
  return out;
}

void append_double(std::string& out, double value) { out += CellText::real(value).view(); }

CellText CellText::integer(int64_t value) {
  CellText text;
  text.size_ = static_cast<std::size_t>(std::to_chars(text.buffer_, text.buffer_ + sizeof text.buffer_, value).ptr - text.buffer_);
  return text;
}

CellText CellText::real(double value) {
  CellText text;
  const std::to_chars_result r =
      std::to_chars(text.buffer_, text.buffer_ + sizeof text.buffer_, value, std::chars_format::general, 17);
  text.size_ = static_cast<std::size_t>(r.ptr - text.buffer_);
  return text;
}

void make_directories(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) throw OutputError(path + ": cannot create the directory: " + ec.message());
}

CsvTrace::CsvTrace(const std::string& path, const std::vector<std::string>& columns) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw OutputError(path + ": cannot create: " + std::strerror(errno));
  try {
    row(columns);
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

CsvTrace::~CsvTrace() {
  if (fd_ < 0) return;
  // Committed rows are rows of completed steps: they go out (a destructor
  // cannot report a failure; end() writes them first, checked). Staged
  // rows of a step that did not complete are dropped.
  if (!failed_ && !committed_.empty()) {
    try {
      write_committed();
    } catch (const OutputError&) {
    }
  }
  ::close(fd_);
}

void CsvTrace::row(uint32_t step, double time, const Eigen::VectorXd& values) {
  stage(step, time, values);
  commit();
  write_committed();
}

void CsvTrace::row(const std::vector<std::string>& cells) {
  stage(cells);
  commit();
  write_committed();
}

void CsvTrace::stage(uint32_t step, double time, const Eigen::VectorXd& values) {
  char buffer[16];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, step);
  staged_.append(buffer, r.ptr);
  staged_ += ',';
  append_double(staged_, time);
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    staged_ += ',';
    append_double(staged_, values[i]);
  }
  staged_ += '\n';
}

void CsvTrace::stage(const std::vector<std::string>& cells) {
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) staged_ += ',';
    staged_ += cells[i];
  }
  staged_ += '\n';
}

void CsvTrace::stage_cells(std::initializer_list<std::string_view> cells) {
  bool first = true;
  for (std::string_view cell : cells) {
    if (!first) staged_ += ',';
    staged_ += cell;
    first = false;
  }
  staged_ += '\n';
}

void CsvTrace::commit() {
  if (staged_.empty()) return;
  if (committed_.empty()) {
    committed_.swap(staged_);  // staged_ keeps the old buffer's capacity
  } else {
    committed_ += staged_;
    staged_.clear();
  }
  if (committed_.size() >= kWriteBatchBytes) write_committed();
}

void CsvTrace::write_committed() {
  if (committed_.empty()) return;
  write(committed_);
  committed_.clear();
}

void CsvTrace::write(const std::string& line) {
  // Whole rows, straight to the kernel (no stdio buffer that could flush a
  // piece of a row later). Once a write has failed the file is left as it
  // is: the run fails, and the launcher cuts every trace back to its last
  // whole completed step.
  if (failed_) throw OutputError(output_failure(path_, "write", failed_));
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      failed_ = n < 0 ? errno : EIO;
      throw OutputError(output_failure(path_, "write", failed_));
    }
    done += static_cast<std::size_t>(n);
  }
}

void cut_trace_to_steps(const std::string& path, uint32_t steps) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) throw OutputError(output_failure(path, "open", errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  const off_t size = ::lseek(fd, 0, SEEK_END);
  if (size <= 0) return;
  // tail holds bytes [base, size) of the file, read backwards as needed.
  std::string tail;
  off_t base = size;
  auto byte_at = [&](off_t pos) -> char {
    while (pos < base) {
      const off_t want = std::min<off_t>(base, std::max<off_t>(65536, static_cast<off_t>(tail.size())));
      std::string chunk(static_cast<std::size_t>(want), '\0');
      const ssize_t n = ::pread(fd, chunk.data(), chunk.size(), base - want);
      if (n != static_cast<ssize_t>(want)) throw OutputError(output_failure(path, "read", n < 0 ? errno : EIO));
      tail.insert(0, chunk);
      base -= want;
    }
    return tail[static_cast<std::size_t>(pos - base)];
  };
  // The start of the line that ends just before `end` (end > 0, byte end-1 is '\n' or the cut).
  auto line_start = [&](off_t end) {
    off_t p = end - 1;
    while (p > 0 && byte_at(p - 1) != '\n') --p;
    return p;
  };
  off_t keep = size;
  if (byte_at(size - 1) != '\n') keep = line_start(size);  // a row cut short
  while (keep > 0) {
    const off_t start = line_start(keep);
    if (start == 0) break;  // the header
    uint64_t step = 0;
    off_t p = start;
    bool digits = false;
    for (; p < keep && byte_at(p) >= '0' && byte_at(p) <= '9'; ++p) {
      step = step * 10 + static_cast<uint64_t>(byte_at(p) - '0');
      digits = true;
      if (step > UINT32_MAX) break;
    }
    if (!digits || p >= keep || byte_at(p) != ',') return;  // not a step column: not ours to cut
    if (step < steps) break;
    keep = start;
  }
  if (keep == 0) return;  // not even a whole header: leave it
  if (keep < size && ::ftruncate(fd, keep) != 0) throw OutputError(output_failure(path, "truncate", errno));
}

}  // namespace resbed
