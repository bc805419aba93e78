/// @file luenberger_spec.hpp
/// The spec of agent kind `luenberger` (luenberger_estimator.hpp states the
/// equations): section `agents[k].luenberger`.
#pragma once

#include <Eigen/Dense>
#include <map>

namespace resbed {

/// Estimator (1.3) of one agent:
///   zhat_i' = A_e zhat_i + K_i (y_i - C_e,i zhat_i) + sum_j a_ij L_ij (zhat_i - zhat_j)
/// on the estimator model (A, C_i); with `augmented` on z = [x; d],
/// A_e = [[A, B], [0, S]], C_e,i = [C_i D_i].
struct LuenbergerSpec {
  bool augmented = true;
  Eigen::MatrixXd K;                               ///< n x m_i (m_i: total channel rows)
  Eigen::MatrixXd L;                               ///< n x n, L_ij = L for every neighbour j
  std::map<int, Eigen::MatrixXd> L_per_neighbour;  ///< optional overrides L_ij
  Eigen::VectorXd z0;                              ///< initial estimate (size n)
};

}  // namespace resbed
