#include "chapters/ch6/output_regressors.hpp"

#include <cmath>
#include <type_traits>

#include "chapters/ch6/double_pendulum_model.hpp"
#include "resbed/errors.hpp"

namespace resbed::ch6 {

namespace {

/// A zero like v: +0.0 in double; for an AutoDiff scalar a constant whose
/// derivatives keep v's layout (all +0.0, recursively), so sums with it stay
/// coherent and a double zero is never -0.0.
template <typename S>
S zero_like(const S& v) {
  if constexpr (std::is_same_v<S, double>) {
    (void)v;
    return 0.0;
  } else {
    S z = v;
    z.value() = zero_like(v.value());
    for (Eigen::Index i = 0; i < z.derivatives().size(); ++i) z.derivatives()[i] = zero_like(v.derivatives()[i]);
    return z;
  }
}

template <typename S>
S constant_zero(const Eigen::Matrix<S, Eigen::Dynamic, 1>& y) {
  return zero_like(y[0]);
}

}  // namespace

template <typename S>
void DoublePendulumRegressors::values_of(const Eigen::Matrix<S, Eigen::Dynamic, 1>& y,
                                         std::vector<Eigen::Matrix<S, Eigen::Dynamic, 1>>& f) {
  using std::sin;
  if (y.size() != 2) throw Error("DoublePendulumRegressors: y must have 2 entries");
  const S zero = constant_zero(y);
  f.assign(2, Eigen::Matrix<S, Eigen::Dynamic, 1>::Constant(4, zero));
  f[0][2] = sin(y[0]);
  f[0][3] = sin(y[1]);
  const Eigen::Matrix<S, 2, 1> c = pendulum_coupling(y[0], y[1]);
  f[1][2] = c[0];
  f[1][3] = c[1];
}

template <typename S>
void DoublePendulumRegressors::zeros(const Eigen::Matrix<S, Eigen::Dynamic, 1>& y,
                                     std::vector<Eigen::Matrix<S, Eigen::Dynamic, 1>>& f1) {
  if (y.size() != 2) throw Error("DoublePendulumRegressors: y must have 2 entries");
  const S zero = constant_zero(y);
  f1.assign(2, Eigen::Matrix<S, Eigen::Dynamic, 1>::Constant(2, zero));
}

template void DoublePendulumRegressors::values_of(const Eigen::VectorXd&, std::vector<Eigen::VectorXd>&);
template void DoublePendulumRegressors::values_of(const JacVector&, std::vector<JacVector>&);
template void DoublePendulumRegressors::zeros(const Eigen::VectorXd&, std::vector<Eigen::VectorXd>&);
template void DoublePendulumRegressors::zeros(const AdVector&, std::vector<AdVector>&);
template void DoublePendulumRegressors::zeros(const JacVector&, std::vector<JacVector>&);
template void DoublePendulumRegressors::zeros(const NestedVector&, std::vector<NestedVector>&);

}  // namespace resbed::ch6
