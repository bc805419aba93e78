/// @file sparse_attack.cpp
#include "chapters/ch5/sparse_attack.hpp"

#include "resbed/errors.hpp"

namespace resbed::ch5 {

Eigen::VectorXd SparseAttack::value(int l, double t) const {
  Eigen::VectorXd a = Eigen::VectorXd::Zero(l);
  if (t < start) return a;
  for (int i : sensors) {
    if (i < 1 || i > l) throw Error("SparseAttack: sensor id out of range");
    a(i - 1) = offset + slope * t;
  }
  return a;
}

}  // namespace resbed::ch5
