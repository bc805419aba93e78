/// @file secure_estimator.cpp
#include "chapters/ch5/secure_estimator.hpp"

#include <algorithm>
#include <cmath>

#include "resbed/errors.hpp"

namespace resbed::ch5 {

namespace {

AttackModes make_modes(const SecureEstimatorConfig& c) {
  if (!c.explicit_order.empty()) return AttackModes(c.sensors, c.attacked, c.explicit_order);
  return AttackModes(c.sensors, c.attacked, c.order);
}

}  // namespace

SecureEstimator::SecureEstimator(const ChainFormSystem& system, const SecureEstimatorConfig& config)
    : config_(config),
      design_(system, config.K0, config.mu),
      modes_(make_modes(config)),
      filters_(system, design_, config.monitoring.step),
      monitor_(system, design_, config.monitoring) {
  if (!(config.beta > 0.0) || !std::isfinite(config.beta)) throw Error("SecureEstimator: beta must be > 0");
}

double SecureEstimator::residual_for(double y_eta, const Eigen::VectorXd& xhat,
                                     std::optional<double> true_x1) const {
  if (config_.monitoring.quantity == MonitoringQuantity::kTrueStateDiagnostic) {
    if (!true_x1) throw Error("SecureEstimator: the true_state_diagnostic monitoring needs the true x1");
    return *true_x1 - xhat(0);
  }
  return y_eta - xhat(0);
}

double SecureEstimator::spread_of(const Eigen::VectorXd& y, int eta) const {
  const std::vector<int> kept = modes_.kept(eta);
  double lo = y(kept.front() - 1), hi = lo;
  for (int i : kept) {
    lo = std::min(lo, y(i - 1));
    hi = std::max(hi, y(i - 1));
  }
  return hi - lo;
}

void SecureEstimator::update(double t, const Eigen::VectorXd& y, std::optional<double> true_x1) {
  if (y.size() != modes_.sensors()) throw Error("SecureEstimator::update: y must have l entries");
  if (!y.allFinite()) throw Error("SecureEstimator::update: non-finite measurement");
  if (started_ && !(t > t_)) throw Error("SecureEstimator::update: time must increase");
  const Eigen::VectorXd xhat = filters_.estimate();
  switched_ = false;
  y_eta_ = modes_.switched_measurement(y, eta_);
  residual_ = residual_for(y_eta_, xhat, true_x1);
  spread_ = spread_of(y, eta_);
  if (!started_) {
    monitor_.anchor(1, t, residual_, xhat);  // t_0 := first sample instant
    started_ = true;
  } else if (config_.switching_enabled &&
             monitor_.varpi(monitor_.monitored(residual_, spread_)) >= monitor_.psi(t)) {
    psi_left_ = monitor_.psi(t);
    const int q = monitor_.q() + 1;
    eta_ = modes_.index_for(q);
    y_eta_ = modes_.switched_measurement(y, eta_);
    residual_ = residual_for(y_eta_, xhat, true_x1);
    spread_ = spread_of(y, eta_);
    monitor_.anchor(q, t, residual_, xhat);
    switched_ = true;
    switch_times_.push_back(t);
  }
  psi_ = monitor_.psi(t);
  if (!switched_) psi_left_ = psi_;
  varpi_ = monitor_.varpi(monitor_.monitored(residual_, spread_));
  t_ = t;
  updated_ = true;
}

void SecureEstimator::advance(double u) {
  if (!updated_) throw Error("SecureEstimator::advance: update() must be called for t_k first");
  filters_.advance_held(y_eta_, u);
  updated_ = false;
}

}  // namespace resbed::ch5
