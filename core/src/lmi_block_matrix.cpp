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

Eigen::MatrixXd laplacian_kron(const Eigen::MatrixXd& adjacency, const std::vector<int>& ids, int n) {
  const int N = static_cast<int>(ids.size());
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(N * n, N * n);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      const double a = adjacency(ids[i] - 1, ids[j] - 1);
      if (i == j || a <= 0) continue;
      T.block(i * n, i * n, n, n) += a * I;
      T.block(i * n, j * n, n, n) -= a * I;
    }
  return T;
}

}  // namespace resbed::lmi
