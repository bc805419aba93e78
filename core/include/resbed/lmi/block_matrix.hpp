/// @file block_matrix.hpp
/// Dense block helpers shared by the LMI designs (and their tests).
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace resbed::lmi {

/// diag(B_1, ..., B_N): blocks of any (possibly non-square) sizes on the diagonal, zero elsewhere.
Eigen::MatrixXd block_diagonal(const std::vector<Eigen::MatrixXd>& blocks);

/// The Kronecker product a (x) b.
Eigen::MatrixXd kronecker(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

/// Lap (x) I_n for the agents `ids` (1-based into `adjacency`, a_ij: i
/// receives from j), in that order: Lap_ii = sum_j a_ij, Lap_ij = -a_ij.
Eigen::MatrixXd laplacian_kron(const Eigen::MatrixXd& adjacency, const std::vector<int>& ids, int n);

}  // namespace resbed::lmi
