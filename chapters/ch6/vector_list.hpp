/// @file vector_list.hpp
/// An Eigen vector as a std::vector<double>: the JSON arrays of the chapter 6
/// agents' and laws' internals (nlohmann::json takes std::vector, not Eigen).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace resbed::ch6 {

inline std::vector<double> to_list(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

}  // namespace resbed::ch6
