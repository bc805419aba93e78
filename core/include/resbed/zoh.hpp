/// @file zoh.hpp
/// Exact zero-order-hold discretisation of a linear time-invariant system.
#pragma once

#include <Eigen/Dense>

namespace resbed {

/// x_{k+1} = Phi x_k + Gamma u_k: the exact solution at t_k + h of
/// x' = M x + N u with u(t) = u_k held constant on [t_k, t_k + h).
struct ZohDiscretisation {
  Eigen::MatrixXd Phi;    ///< e^{M h}, n x n
  Eigen::MatrixXd Gamma;  ///< (integral_0^h e^{M s} ds) N, n x m
};

/// Computes Phi = e^{M h} and Gamma = integral_0^h e^{M s} ds N from one
/// matrix exponential of the block matrix (Van Loan):
///   exp( [[M, N], [0, 0]] h ) = [[Phi, Gamma], [0, I]].
/// Valid for singular M (no inverse of M is formed). Uses Eigen's
/// unsupported MatrixFunctions (Pade approximation with scaling and squaring).
/// @pre M is n x n (n >= 1), N has n rows (m >= 0 columns), h > 0 finite,
///      all entries finite. Violations throw resbed::Error.
/// @throws SolverError if the exponential is not finite (overflow).
ZohDiscretisation zoh_discretise(const Eigen::MatrixXd& M, const Eigen::MatrixXd& N, double h);

}  // namespace resbed
