/// @file time_expression.hpp
/// A scalar time function f(t) given as a muparser expression (t in
/// seconds, the constant pi defined). Pure: no I/O, same value for the same
/// t on every run.
#pragma once

#include <memory>
#include <string>

namespace mu {
class Parser;
}

namespace resbed {

class TimeExpression {
 public:
  /// Throws resbed::Error if `text` does not parse or evaluate.
  explicit TimeExpression(std::string text);
  ~TimeExpression();
  TimeExpression(TimeExpression&&) noexcept;
  TimeExpression& operator=(TimeExpression&&) noexcept;
  /// f(t). The last (t, f(t)) is kept: an integrator asks for the same t
  /// many times in a row (its Newton iterations and difference-quotient
  /// Jacobian), and the expression is a pure function of t, so the answer
  /// is the same bits either way. Not thread-safe (neither is the parser).
  double operator()(double t) const;
  const std::string& text() const { return text_; }

 private:
  std::string text_;
  std::unique_ptr<double> t_;  // muparser binds the variable by address
  std::unique_ptr<mu::Parser> parser_;
  mutable bool has_last_ = false;
  mutable double last_t_ = 0.0;
  mutable double last_value_ = 0.0;
};

}  // namespace resbed
