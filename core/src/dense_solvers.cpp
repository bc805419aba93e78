/// @file dense_solvers.cpp
#include "resbed/dense_solvers.hpp"

#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

namespace resbed::dense {

Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& m) { return m.eigenvalues(); }

Eigen::VectorXd self_adjoint_eigenvalues(const Eigen::MatrixXd& m, int options) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m, options).eigenvalues();
}

Eigen::MatrixXd exponential(const Eigen::MatrixXd& m) { return m.exp(); }

}  // namespace resbed::dense
