/// @file writer.hpp
/// The loader framework's writer: canonical YAML of a spec, emitted with
/// yaml-cpp's emitter (kept private to resbed_core behind this class).
/// Doubles are written in shortest round-trip form (std::to_chars), so
/// loading the output again reproduces every value bit for bit. Matrices are
/// written as lists of rows (a 1-row matrix in flow style), an empty matrix
/// as {zeros: [r, c]}.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "resbed/integrator_spec.hpp"

namespace resbed::spec {

class Writer {
 public:
  Writer();
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Structure.
  void begin_map(bool flow = false);
  void end_map();
  void begin_seq(bool flow = false);
  void end_seq();
  /// The key of the next map entry; follow it by a value or a begin_*.
  void key(const std::string& k);

  // Values.
  void number(double v);
  void integer(long long v);
  void text(const std::string& s);
  /// A string in double quotes (link selectors, expressions).
  void quoted(const std::string& s);
  void boolean(bool b);
  /// A null value (`~`).
  void null();
  void matrix(const Eigen::MatrixXd& M);
  void vector(const Eigen::VectorXd& v);
  void interval(double start, double end);

  // Key-value shorthands.
  void number(const std::string& k, double v) { key(k), number(v); }
  void integer(const std::string& k, long long v) { key(k), integer(v); }
  void text(const std::string& k, const std::string& s) { key(k), text(s); }
  void quoted(const std::string& k, const std::string& s) { key(k), quoted(s); }
  void boolean(const std::string& k, bool b) { key(k), boolean(b); }
  void matrix(const std::string& k, const Eigen::MatrixXd& M) { key(k), matrix(M); }
  void vector(const std::string& k, const Eigen::VectorXd& v) { key(k), vector(v); }
  /// `integrator: {rtol, atol, max_internal_step, max_num_steps}`.
  void integrator(const std::string& k, const IntegratorSpec& spec);

  /// A comment line before the next item.
  void comment(const std::string& text);

  /// The document so far. @throws resbed::Error if the emitter is in error.
  std::string str() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace resbed::spec
