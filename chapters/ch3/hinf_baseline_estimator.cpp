/// @file hinf_baseline_estimator.cpp
#include "chapters/ch3/hinf_baseline_estimator.hpp"

#include "resbed/errors.hpp"

namespace resbed {

HinfBaselineEstimator::HinfBaselineEstimator(const Ch3AgentModel& model, const HinfBaselineSpec& spec,
                                             const AgentSetup& setup)
    : SampledAgent(setup, model.nx(), "HinfBaselineEstimator(agent " + std::to_string(setup.id) + ")"),
      md_(model),
      spec_(spec) {
  const int nx = md_.nx(), m = md_.m();
  if (spec.K.size() == 0)
    throw Error("HinfBaselineEstimator(agent " + std::to_string(md_.agent) +
                "): no designed gains; run `resbed design SCENARIO --out FILE` and set gains_file: FILE");
  if (spec.K.rows() != nx || spec.K.cols() != m || spec.M.rows() != nx || spec.M.cols() != nx)
    throw Error("HinfBaselineEstimator(agent " + std::to_string(md_.agent) + "): K must be n_x x m_i, M n_x x n_x");
  if (spec.substeps < 1) throw Error("HinfBaselineEstimator: substeps >= 1 needed");
  if (measurement_size() != m) throw Error("HinfBaselineEstimator: the agent's channels do not match its sensor");
  x_ = spec.x0.size() ? spec.x0 : Eigen::VectorXd::Zero(nx);
  if (x_.size() != nx) throw Error("HinfBaselineEstimator: x0 has the wrong size");
}

Eigen::VectorXd HinfBaselineEstimator::innovation(double t_sample) const {
  return measurement() - md_.C * x_ - md_.Hh(x_, t_sample);
}

Eigen::VectorXd HinfBaselineEstimator::derivative(double t, const Eigen::VectorXd& x, double t_sample) const {
  Eigen::VectorXd dx = md_.A * x + md_.Gg(x, t);
  Eigen::VectorXd cons = Eigen::VectorXd::Zero(md_.nx());
  for (const auto& [j, nb] : neighbours())
    if (nb.value) cons += nb.a * (x - *nb.value);
  dx += spec_.M * cons;
  if (has_measurement()) dx += spec_.K * (measurement() - md_.C * x - md_.Hh(x, t_sample));
  return dx;
}

void HinfBaselineEstimator::advance(uint32_t k) {
  const double t = k * h();
  if (has_measurement()) residue_ = innovation(t).norm();
  x_ = rk4([&](double tt, const Eigen::VectorXd& xx) { return derivative(tt, xx, t); }, t, x_, h(), spec_.substeps);
}

}  // namespace resbed
