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

}  // namespace resbed::lmi
