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
class ScenarioError : public Error {
 public:
  ScenarioError(std::string file, int line, std::string key, std::string reason)
      : Error(file + ":" + std::to_string(line) + ": " + key + ": " + reason),
        file_(std::move(file)),
        line_(line),
        key_(std::move(key)),
        reason_(std::move(reason)) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }

 private:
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
