/// @file dense_solvers.hpp
/// The Eigen solvers that several translation units call, compiled once
/// (core/src/dense_solvers.cpp). Eigen's solvers are templates that every
/// calling translation unit instantiates and optimises anew: at -O2 one use
/// of EigenSolver<MatrixXd> costs about 8 s of CPU in each unit
/// (docs/performance.md, "Build time"). Each function is exactly the Eigen
/// call it names, with the same flags, so its results are bit for bit those
/// of calling Eigen in place.
#pragma once

#include <Eigen/Core>

namespace resbed::dense {

/// `m.eigenvalues()`: the eigenvalues of a square matrix
/// (Eigen::EigenSolver without eigenvectors).
Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& m);

/// `Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m, options).eigenvalues()`:
/// the eigenvalues of a symmetric matrix, ascending. `options` as Eigen's
/// (Eigen::ComputeEigenvectors, its default, or Eigen::EigenvaluesOnly).
Eigen::VectorXd self_adjoint_eigenvalues(const Eigen::MatrixXd& m, int options);

/// `m.exp()` of unsupported/Eigen/MatrixFunctions: the matrix exponential.
Eigen::MatrixXd exponential(const Eigen::MatrixXd& m);

}  // namespace resbed::dense
