/// @file time_expression.cpp
#include "resbed/time_expression.hpp"

#include <muParser.h>

#include <cstring>

#include "resbed/errors.hpp"

namespace resbed {

TimeExpression::TimeExpression(std::string text)
    : text_(std::move(text)), t_(std::make_unique<double>(0.0)), parser_(std::make_unique<mu::Parser>()) {
  try {
    parser_->DefineVar("t", t_.get());
    parser_->DefineConst("pi", 3.14159265358979323846);
    parser_->SetExpr(text_);
    (void)parser_->Eval();
  } catch (const mu::Parser::exception_type& e) {
    throw Error("expression '" + text_ + "' does not parse: " + std::string(e.GetMsg()));
  }
}

TimeExpression::~TimeExpression() = default;
TimeExpression::TimeExpression(TimeExpression&&) noexcept = default;
TimeExpression& TimeExpression::operator=(TimeExpression&&) noexcept = default;

double TimeExpression::operator()(double t) const {
  // Compared bit for bit (so -0.0 and +0.0, and NaN, are evaluated anew).
  if (has_last_ && std::memcmp(&t, &last_t_, sizeof t) == 0) return last_value_;
  *t_ = t;
  last_value_ = parser_->Eval();
  last_t_ = t;
  has_last_ = true;
  return last_value_;
}

}  // namespace resbed
