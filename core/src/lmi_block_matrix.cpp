#include "resbed/lmi/block_matrix.hpp"

namespace resbed::lmi {

Eigen::MatrixXd block_diagonal(const std::vector<Eigen::MatrixXd>& blocks) {
  Eigen::Index rows = 0, cols = 0;
  for (const auto& b : blocks) rows += b.rows(), cols += b.cols();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(rows, cols);
  rows = cols = 0;
  for (const auto& b : blocks) {
    M.block(rows, cols, b.rows(), b.cols()) = b;
    rows += b.rows();
    cols += b.cols();
  }
  return M;
}

Eigen::MatrixXd kronecker(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  Eigen::MatrixXd k(a.rows() * b.rows(), a.cols() * b.cols());
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j) k.block(i * b.rows(), j * b.cols(), b.rows(), b.cols()) = a(i, j) * b;
  return k;
}

}  // namespace resbed::lmi
