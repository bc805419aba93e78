/// @file run_directory.hpp
/// Where resbed may write, and what it may delete (docs/failure-modes.md,
/// "Output directories").
///
/// A *run directory* is a directory that resbed created, or found empty,
/// and marked with the file `.resbed-run`; a *sweep directory* likewise
/// with `.resbed-sweep`. A run empties only the `traces/`, `stats/` and
/// `logs/` of a run directory, so nothing outside one is ever deleted.
/// Refused, before anything is written: `/`, a home directory, a path that
/// is not a directory, an existing non-empty directory without the marker,
/// and a directory of the other kind.
///
/// One writer at a time: claim_run_directory() takes an exclusive flock()
/// on the marker, before anything else is written there, and holds it for
/// as long as the returned lock lives (the kernel drops it however the
/// process ends). A second claim of the same directory, from this or any
/// other process, fails naming the holder: its pid, command line and start
/// time, which the holder writes into the marker.
#pragma once

#include <string>

#include "resbed/errors.hpp"

namespace resbed {

enum class DirectoryKind {
  kRun,    ///< `resbed run` (and `resbed reference`): marker `.resbed-run`
  kSweep,  ///< `resbed sweep`: marker `.resbed-sweep`
};

/// The marker's file name: ".resbed-run" or ".resbed-sweep".
const char* marker_name(DirectoryKind kind);

/// `path` may not be written by resbed (bad input: exit 2). what() is the
/// reason, beginning with the path: "'/home/me' is a home directory; ...".
class DirectoryRefused : public Error {
 public:
  using Error::Error;
};

/// Another resbed writes the directory now (bad input: exit 2). what():
/// "'runs/x' is being written by another resbed (pid 4242, started
/// 2025-05-01 10:00:00 +0000: resbed run ...); ...".
class DirectoryInUse : public DirectoryRefused {
 public:
  using DirectoryRefused::DirectoryRefused;
};

/// The reason resbed may not make `path` a `kind` directory, or "" if it
/// may (it does not exist, is empty, or carries the marker of `kind`).
/// Reads the file system; writes nothing.
std::string directory_refusal(const std::string& path, DirectoryKind kind);

/// Checks `path` (directory_refusal), creates it and its parents if needed
/// and marks it as a `kind` directory. Takes no lock: for the run
/// directories a sweep makes for its runs, which then claim them. Throws
/// DirectoryRefused, or OutputError when a directory or the marker cannot
/// be created.
void mark_run_directory(const std::string& path, DirectoryKind kind = DirectoryKind::kRun);

/// Held for as long as it lives: the directory's one writer.
class RunDirectoryLock {
 public:
  RunDirectoryLock(RunDirectoryLock&& other) noexcept;
  RunDirectoryLock& operator=(RunDirectoryLock&&) = delete;
  RunDirectoryLock(const RunDirectoryLock&) = delete;
  ~RunDirectoryLock();  ///< releases the lock; the marker stays

  const std::string& path() const { return path_; }

  /// Removes what an earlier run left in the run directory it holds:
  /// traces/, stats/, logs/, security/, rogue/, attempts/, summary.json and summary.json.tmp (nothing
  /// else: scenario.yaml is rewritten, gains.yaml may be this run's), and
  /// makes traces/, stats/ and logs/ again. The only place resbed deletes
  /// a run's files. Throws OutputError; std::logic_error for a sweep
  /// directory's lock.
  void empty_previous_run() const;

  /// Keeps what a run's attempt wrote before it is started again (a secured
  /// run whose authentication never completed, run_command.cpp): moves its
  /// traces/, stats/, logs/ and rogue/ into `attempt_dir` (relative, e.g.
  /// "attempts/1", which must not exist) and makes traces/, stats/ and logs/
  /// again. empty_previous_run() removes attempts/. Throws OutputError.
  void set_aside_attempt(const std::string& attempt_dir) const;

 private:
  friend RunDirectoryLock claim_run_directory(const std::string&, const std::string&, DirectoryKind);
  RunDirectoryLock(int fd, std::string path, DirectoryKind kind) : fd_(fd), path_(std::move(path)), kind_(kind) {}
  int fd_;
  std::string path_;
  DirectoryKind kind_;
};

/// mark_run_directory(path, kind), then the exclusive lock on the
/// marker, then this process' pid, `command_line` and the start time
/// written into it for a rival's message. Call it before writing anything
/// into `path`. Throws DirectoryInUse naming the holder, DirectoryRefused
/// or OutputError.
RunDirectoryLock claim_run_directory(const std::string& path, const std::string& command_line,
                                     DirectoryKind kind = DirectoryKind::kRun);

/// The shell script that does on another host what claim_run_directory()
/// and empty_previous_run() do here (without the lock), for `hosts.<H>.out_dir` (docs/hosts.md): refuses `/`, the
/// home directory, a non-directory and a non-empty directory without
/// `.resbed-run` with an exit code of its own (kRemoteRefusedExit, a line
/// on stderr), else marks the directory, empties its logs/, traces/ and
/// stats/, and then runs `then` (a shell command). `dir` is shell-quoted.
std::string remote_run_directory_script(const std::string& dir, const std::string& then);
constexpr int kRemoteRefusedExit = 73;

}  // namespace resbed
