/// @file monitoring_function.cpp
#include "chapters/ch5/monitoring_function.hpp"

#include <algorithm>
#include <cmath>

#include "resbed/errors.hpp"

namespace resbed::ch5 {

void MonitoringParameters::validate() const {
  if (!(alpha_offset > 0.0) || !(alpha_slope > 0.0) || !std::isfinite(alpha_offset) || !std::isfinite(alpha_slope))
    throw Error("MonitoringParameters: alpha(j) = offset + slope j needs offset > 0 and slope > 0");
  if (!(velocity_bound >= 0.0) || !std::isfinite(velocity_bound))
    throw Error("MonitoringParameters: velocity_bound must be >= 0");
  if (!(step > 0.0) || !std::isfinite(step)) throw Error("MonitoringParameters: step must be > 0");
  if (!(encoder_noise_bound >= 0.0) || !std::isfinite(encoder_noise_bound))
    throw Error("MonitoringParameters: encoder_noise_bound must be >= 0");
}

MonitoringFunction::MonitoringFunction(const ChainFormSystem& system, const KFilterDesign& design,
                                       const MonitoringParameters& params)
    : params_(params) {
  params_.validate();
  system.validate();
  n_ = design.n();
  if (system.n != n_) throw Error("MonitoringFunction: system and design disagree on n");
  mu_ = design.mu();
  lmin_ = design.lambda_min();
  lmax_ = design.lambda_max();
  rate_ = design.decay_rate();
  printed_floor_ = design.printed_floor();
  if (params_.quantity == MonitoringQuantity::kModelResidual) {
    const Eigen::VectorXd& G = design.output_l1_gains();
    const double hx = params_.step * params_.velocity_bound;
    rho_ = G(n_ - 1) * std::abs(system.bbar) * system.dbar +
           hx * (design.output_l1_gain_Kmu() + G.dot(system.varphi_lipschitz));
  }
}

void MonitoringFunction::anchor(int q, double t_anchor, double residual, const Eigen::VectorXd& xhat) {
  if (q < 1) throw Error("MonitoringFunction::anchor: q must be >= 1");
  if (xhat.size() != n_) throw Error("MonitoringFunction::anchor: xhat must have n entries");
  double sum = 0.0;
  for (int i = 2; i <= n_; ++i) sum += xhat(i - 1) * xhat(i - 1) * std::pow(mu_, 2 - 2 * i);
  q_ = q;
  t_anchor_ = t_anchor;
  bracket_ = residual * residual + 2.0 * sum + alpha(q - 1);
}

double MonitoringFunction::transient(double t) const {
  if (q_ < 1) throw Error("MonitoringFunction: anchor() was never called");
  return std::pow(mu_, 2 * n_ - 2) * std::exp(-rate_ * (t - t_anchor_)) * lmax_ * bracket_;
}

double MonitoringFunction::monitored(double residual, double spread) const {
  double m = std::abs(residual);
  if (params_.quantity == MonitoringQuantity::kModelResidual && params_.kept_set_consistency)
    m = std::max(m, std::max(0.0, spread - 2.0 * params_.encoder_noise_bound));
  return m;
}

double MonitoringFunction::floor() const {
  return params_.quantity == MonitoringQuantity::kModelResidual ? lmin_ * rho_ * rho_ : printed_floor_;
}

double MonitoringFunction::psi(double t) const {
  const double T = transient(t);
  if (params_.quantity == MonitoringQuantity::kModelResidual) {
    const double s = std::sqrt(T) + std::sqrt(lmin_) * rho_;
    return s * s;
  }
  return T + printed_floor_;
}

}  // namespace resbed::ch5
