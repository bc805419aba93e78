/// @file matrix_shape.hpp
/// "RxC": a matrix's shape as the error messages of the models and
/// estimators print it ("A must be square and non-empty, got 2x3").
#pragma once

#include <Eigen/Core>
#include <string>

namespace resbed {

inline std::string dims(const Eigen::MatrixXd& m) { return std::to_string(m.rows()) + "x" + std::to_string(m.cols()); }

}  // namespace resbed
