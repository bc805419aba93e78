/// @file hinf_baseline_estimator.cpp
#include "agents/hinf_baseline_estimator.hpp"

#include "resbed/errors.hpp"

namespace resbed {

HinfBaselineEstimator::HinfBaselineEstimator(const Ch3AgentModel& model, const HinfBaselineSpec& spec,
                                             const std::map<int, double>& in_weights, double h)
    : md_(model), spec_(spec), h_(h) {
  const int nx = md_.nx(), m = md_.m();
  if (spec.K.size() == 0)
    throw Error("HinfBaselineEstimator(agent " + std::to_string(md_.agent) +
                "): no designed gains; run `resbed design SCENARIO --out FILE` and set gains_file: FILE");
  if (spec.K.rows() != nx || spec.K.cols() != m || spec.M.rows() != nx || spec.M.cols() != nx)
    throw Error("HinfBaselineEstimator(agent " + std::to_string(md_.agent) + "): K must be n_x x m_i, M n_x x n_x");
  if (!(h > 0) || spec.substeps < 1) throw Error("HinfBaselineEstimator: h > 0 and substeps >= 1 needed");
  for (const auto& [j, a] : in_weights)
    if (a > 0) a_[j] = a;
  x_ = spec.x0.size() ? spec.x0 : Eigen::VectorXd::Zero(nx);
  if (x_.size() != nx) throw Error("HinfBaselineEstimator: x0 has the wrong size");
}

void HinfBaselineEstimator::set_measurement(const Eigen::VectorXd& y) {
  if (y.size() != md_.m()) throw Error("HinfBaselineEstimator: measurement of size " + std::to_string(y.size()));
  y_ = y;
}

void HinfBaselineEstimator::receive(int j, const Eigen::VectorXd& value) {
  if (!a_.count(j)) throw Error("HinfBaselineEstimator: " + std::to_string(j) + " is not an in-neighbour");
  if (value.size() < md_.nx()) throw Error("HinfBaselineEstimator: neighbour value too short");
  nbr_[j] = value.head(md_.nx());
}

Eigen::VectorXd HinfBaselineEstimator::innovation(double t_sample) const {
  return *y_ - md_.C * x_ - md_.Hh(x_, t_sample);
}

Eigen::VectorXd HinfBaselineEstimator::derivative(double t, const Eigen::VectorXd& x, double t_sample) const {
  Eigen::VectorXd dx = md_.A * x + md_.Gg(x, t);
  Eigen::VectorXd cons = Eigen::VectorXd::Zero(md_.nx());
  for (const auto& [j, xj] : nbr_) cons += a_.at(j) * (x - xj);
  dx += spec_.M * cons;
  if (y_) dx += spec_.K * (*y_ - md_.C * x - md_.Hh(x, t_sample));
  return dx;
}

void HinfBaselineEstimator::advance(uint32_t k) {
  const double t = k * h_;
  if (y_) residue_ = innovation(t).norm();
  x_ = rk4([&](double tt, const Eigen::VectorXd& xx) { return derivative(tt, xx, t); }, t, x_, h_, spec_.substeps);
}

}  // namespace resbed
