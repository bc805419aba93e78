/// @file chain_form_system.hpp
/// The system class (5.1) of thesis chapter 5, as design knowledge of the
/// estimator (not a simulation model):
///   x' = A x + varphi(x1) + b (u + d),   |d(t)| <= dbar,
///   A = the n x n chain (ones on the superdiagonal), b = [0, ..., 0, bbar]^T,
/// measured by l sensors y = C x + a(t), C = [1 0 ... 0] in every row (5.2)-(5.3).
#pragma once

#include <Eigen/Dense>
#include <functional>

namespace resbed::ch5 {

struct ChainFormSystem {
  int n = 2;           ///< state dimension (>= 1)
  double bbar = 1.0;   ///< input gain bbar of b (!= 0)
  double dbar = 0.0;   ///< known bound of |d| (>= 0), in the unit of u
  /// varphi(x1) in R^n: known, smooth (must not be empty).
  std::function<Eigen::VectorXd(double)> varphi;
  /// Per-component Lipschitz constants L_j of varphi (n entries, >= 0):
  /// |varphi_j(a) - varphi_j(b)| <= L_j |a - b|. Used only by the sampled-data
  /// allowance of the model-residual monitoring (monitoring_function.hpp).
  Eigen::VectorXd varphi_lipschitz;

  /// The n x n chain matrix A of (5.1).
  Eigen::MatrixXd A() const;
  /// b = bbar e_n.
  Eigen::VectorXd b() const;
  /// E = e_1 (x1 = E^T x).
  Eigen::VectorXd E() const;
  /// Throws resbed::Error unless n >= 1, bbar finite and != 0, dbar >= 0,
  /// varphi set, varphi_lipschitz of size n and >= 0.
  void validate() const;
};

}  // namespace resbed::ch5
