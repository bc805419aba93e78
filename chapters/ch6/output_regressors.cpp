#include "chapters/ch6/output_regressors.hpp"

#include <cmath>

#include "chapters/ch6/double_pendulum_model.hpp"
#include "resbed/errors.hpp"

namespace resbed::ch6 {

void DoublePendulumRegressors::values(const Eigen::VectorXd& y, std::vector<Eigen::VectorXd>& f) const {
  if (y.size() != 2) throw Error("DoublePendulumRegressors: y must have 2 entries");
  f.assign(2, Eigen::VectorXd::Zero(4));
  f[0][2] = std::sin(y[0]);
  f[0][3] = std::sin(y[1]);
  f[1].tail(2) = pendulum_coupling(y[0], y[1]);
}

void DoublePendulumRegressors::first_blocks(const AdVector& y, std::vector<AdVector>& f1) const {
  if (y.size() != 2) throw Error("DoublePendulumRegressors: y must have 2 entries");
  const int dirs = static_cast<int>(y[0].derivatives().size());
  const AdScalar zero(0.0, AdDerivatives::Zero(dirs));
  f1.assign(2, AdVector::Constant(2, zero));
}

void DoublePendulumRegressors::first_blocks(const Eigen::VectorXd& y, std::vector<Eigen::VectorXd>& f1) const {
  if (y.size() != 2) throw Error("DoublePendulumRegressors: y must have 2 entries");
  f1.assign(2, Eigen::VectorXd::Zero(2));
}

}  // namespace resbed::ch6
