/// @file errors.hpp
/// The one exception family of resbed. Every C return code (CVODE, CSDP,
/// Fast DDS, Cyclone DDS) is checked at its adapter and turned into one of
/// these; nothing else is thrown across module boundaries.
#pragma once

#include <stdexcept>
#include <string>

namespace resbed {

/// Base of every resbed error.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A scenario that cannot be run. what() reads "file:line: key: reason".
/// The parts are made printable (control characters, NUL bytes and invalid
/// UTF-8 escaped) and bounded (a file of at most 4096 bytes, a key of 256,
/// a reason of 2000), so a hostile input can neither cut the message nor
/// make it huge.
class ScenarioError : public Error {
 public:
  ScenarioError(std::string file, int line, std::string key, std::string reason)
      : ScenarioError(Parts{message_part(file, 4096), line, message_part(key, 256), message_part(reason, 2000)}) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }

 private:
  struct Parts {
    std::string file;
    int line;
    std::string key;
    std::string reason;
  };
  explicit ScenarioError(Parts p)
      : Error(p.file + ":" + std::to_string(p.line) + ": " + p.key + ": " + p.reason),
        file_(std::move(p.file)),
        line_(p.line),
        key_(std::move(p.key)),
        reason_(std::move(p.reason)) {}
  /// `text` escaped and cut to at most `max_bytes` (spec::printable).
  static std::string message_part(const std::string& text, std::size_t max_bytes);

  std::string file_;
  int line_;
  std::string key_;
  std::string reason_;
};

/// A numerical solver (CVODE, CSDP, matrix functions) failed.
class SolverError : public Error {
 public:
  using Error::Error;
};

/// A value that must be finite is not: a right-hand side evaluated at an
/// integrator's trial point overflowed (e^{β²} of a Nussbaum gain, say), or
/// the trial point itself is not finite. The integrator adapters treat it as
/// a recoverable failure of that one evaluation: the integrator shrinks its
/// step and tries again (CVODE and ARKODE do this for a positive return of
/// the right-hand side), and only when it cannot get on does the run fail,
/// with this message.
class NonFiniteError : public SolverError {
 public:
  using SolverError::SolverError;
};

/// A transport backend failed (entity creation, write, discovery timeout).
class TransportError : public Error {
 public:
  using Error::Error;
};

/// The lockstep run failed: a process went silent, died, or broke protocol.
class RunError : public Error {
 public:
  using Error::Error;
};

}  // namespace resbed
