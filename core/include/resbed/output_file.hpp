/// @file output_file.hpp
/// Checked output: every write of a run's outputs (traces, stats, summary,
/// logs, gains files) either succeeds or throws OutputError naming the file
/// and the OS error, "DIR/traces/true_state.csv: write failed: No space left
/// on device". A full disk can never pass silently (docs/failure-modes.md).
#pragma once

#include <string>

#include "resbed/errors.hpp"

namespace resbed {

/// A write, flush, sync, close or rename of an output file failed.
class OutputError : public RunError {
 public:
  using RunError::RunError;
};

/// "<path>: <what> failed: <strerror(err)>".
std::string output_failure(const std::string& path, const std::string& what, int err);

/// Writes `text` to `path` (created or truncated) and closes it, checking
/// every call. Throws OutputError.
void write_file(const std::string& path, const std::string& text);

/// Writes `text` to `path` atomically: into `path`.tmp in the same folder,
/// fsync()ed, then renamed over `path`. A reader sees the old file or the new
/// one, never a part. On failure the temporary file is removed, `path` is
/// left as it was, and OutputError is thrown.
void write_file_atomically(const std::string& path, const std::string& text);

/// Space set aside on the file system of `path` for a later
/// write_file_atomically() of at most `bytes` bytes, so that a file written
/// at the end of a run (summary.json) still fits when the run has filled the
/// disk: `path`.tmp is created and fallocate()d now. Without support for
/// fallocate the reservation is simply empty. Never throws.
void reserve_file(const std::string& path, std::size_t bytes);

/// reserve_file() for as long as the object lives: `path`.tmp is given back
/// (removed) when it goes, unless write_file_atomically(path, ...) has used
/// it by then, so that no exit path of a run leaves `path`.tmp behind.
class FileReservation {
 public:
  FileReservation(std::string path, std::size_t bytes);
  ~FileReservation();
  FileReservation(const FileReservation&) = delete;
  FileReservation& operator=(const FileReservation&) = delete;

 private:
  std::string path_;
};

}  // namespace resbed
