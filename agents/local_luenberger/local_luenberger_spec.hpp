/// @file local_luenberger_spec.hpp
/// The spec of agent kind `local_luenberger` (local_luenberger_estimator.hpp
/// states the equations): section `agents[k].local_luenberger`.
#pragma once

#include <Eigen/Dense>

namespace resbed {

/// Partitioned Luenberger estimator of one agent i on its own block of the
/// plant state (n_b = n_x / N entries):
///   xhat_i' = A_ii xhat_i + sum_{j in N_i} A_ij xhat_j + L_i (y_i - C_i xhat_i)
struct LocalLuenbergerSpec {
  Eigen::MatrixXd L;   ///< n_b x m_i, the gain on the own measurement
  Eigen::VectorXd z0;  ///< initial estimate of the own block (size n_b)
};

}  // namespace resbed
