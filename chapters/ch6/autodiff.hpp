/// @file autodiff.hpp
/// The forward-mode automatic differentiation scalars of chapter 6, all
/// Eigen's AutoDiffScalar (unsupported/Eigen/AutoDiff):
///
///   AdScalar      derivatives in double, at most kMaxDirections of them, kept
///                 on the stack: ∂α_{i,1}/∂y_i (q unit directions) and the
///                 directional derivative along ṡ (one extra entry);
///   JacScalar     derivatives in double, any number (heap): the exact
///                 Jacobian of the continuous-time closed loop for the
///                 sample-free reference, one direction per input of the law;
///   NestedScalar  an AdScalar whose entries are JacScalars: ∂α_{i,1}/∂y_i
///                 inside a Jacobian, i.e. the second derivatives the control
///                 law (6.58) needs when it is differentiated once more.
///
/// A variable x_k is seeded with the unit vector e_k, a constant with zeros;
/// a directional derivative along v is seeded with v_k in one extra entry.
#pragma once

#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>

namespace resbed::ch6 {

inline constexpr int kMaxDirections = 8;

/// Derivatives of at most kMaxDirections entries of scalar type T, on the stack.
template <typename T>
using InnerDerivatives = Eigen::Matrix<T, Eigen::Dynamic, 1, 0, kMaxDirections, 1>;
/// The AutoDiff scalar over T with InnerDerivatives.
template <typename T>
using InnerScalar = Eigen::AutoDiffScalar<InnerDerivatives<T>>;

using AdDerivatives = InnerDerivatives<double>;
using AdScalar = InnerScalar<double>;
using AdVector = Eigen::Matrix<AdScalar, Eigen::Dynamic, 1>;

/// At most kMaxJacobianDirections inputs, kept on the stack (no heap allocation per operation).
inline constexpr int kMaxJacobianDirections = 64;
using JacDerivatives = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJacobianDirections, 1>;
using JacScalar = Eigen::AutoDiffScalar<JacDerivatives>;
using JacVector = Eigen::Matrix<JacScalar, Eigen::Dynamic, 1>;

using NestedScalar = InnerScalar<JacScalar>;
using NestedVector = Eigen::Matrix<NestedScalar, Eigen::Dynamic, 1>;

}  // namespace resbed::ch6
