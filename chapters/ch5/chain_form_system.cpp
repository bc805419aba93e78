/// @file chain_form_system.cpp
#include "chapters/ch5/chain_form_system.hpp"

#include <cmath>

#include "resbed/errors.hpp"

namespace resbed::ch5 {

Eigen::MatrixXd ChainFormSystem::A() const {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i + 1 < n; ++i) a(i, i + 1) = 1.0;
  return a;
}

Eigen::VectorXd ChainFormSystem::b() const {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
  v(n - 1) = bbar;
  return v;
}

Eigen::VectorXd ChainFormSystem::E() const {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
  v(0) = 1.0;
  return v;
}

void ChainFormSystem::validate() const {
  if (n < 1) throw Error("ChainFormSystem: n must be >= 1");
  if (!std::isfinite(bbar) || bbar == 0.0) throw Error("ChainFormSystem: bbar must be finite and nonzero");
  if (!std::isfinite(dbar) || dbar < 0.0) throw Error("ChainFormSystem: dbar must be >= 0");
  if (!varphi) throw Error("ChainFormSystem: varphi is not set");
  if (varphi_lipschitz.size() != n || !varphi_lipschitz.allFinite() || (varphi_lipschitz.array() < 0).any())
    throw Error("ChainFormSystem: varphi_lipschitz must have n entries >= 0");
}

}  // namespace resbed::ch5
