/// @file zoh.cpp
#include "resbed/zoh.hpp"

#include <cmath>
#include <string>

#include "resbed/errors.hpp"
#include "resbed/dense_solvers.hpp"

namespace resbed {

ZohDiscretisation zoh_discretise(const Eigen::MatrixXd& M, const Eigen::MatrixXd& N, double h) {
  const Eigen::Index n = M.rows();
  const Eigen::Index m = N.cols();
  if (n < 1 || M.cols() != n)
    throw Error("zoh_discretise: M must be square and non-empty, got " + std::to_string(M.rows()) +
                "x" + std::to_string(M.cols()));
  if (N.rows() != n && !(N.size() == 0))
    throw Error("zoh_discretise: N must have " + std::to_string(n) + " rows, got " +
                std::to_string(N.rows()));
  if (!(h > 0.0) || !std::isfinite(h)) throw Error("zoh_discretise: h must be > 0 and finite");
  if (!M.allFinite() || !N.allFinite()) throw Error("zoh_discretise: non-finite M or N");

  Eigen::MatrixXd block = Eigen::MatrixXd::Zero(n + m, n + m);
  block.topLeftCorner(n, n) = M * h;
  if (m > 0) block.topRightCorner(n, m) = N * h;
  const Eigen::MatrixXd E = dense::exponential(block);
  if (!E.allFinite()) throw SolverError("zoh_discretise: matrix exponential is not finite");

  ZohDiscretisation out;
  out.Phi = E.topLeftCorner(n, n);
  out.Gamma = E.topRightCorner(n, m);
  return out;
}

}  // namespace resbed
