/// @file autodiff.hpp
/// The forward-mode automatic differentiation scalar of chapter 6: Eigen's
/// AutoDiffScalar (unsupported/Eigen/AutoDiff) with a derivative vector of
/// at most kMaxDirections entries, kept on the stack (no heap allocation per
/// operation). A variable x_k is seeded with the unit vector e_k, a constant
/// with zeros; a directional derivative along v is seeded with v_k in one
/// extra entry.
#pragma once

#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>

namespace resbed::ch6 {

inline constexpr int kMaxDirections = 8;
using AdDerivatives = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDirections, 1>;
using AdScalar = Eigen::AutoDiffScalar<AdDerivatives>;
using AdVector = Eigen::Matrix<AdScalar, Eigen::Dynamic, 1>;

}  // namespace resbed::ch6
