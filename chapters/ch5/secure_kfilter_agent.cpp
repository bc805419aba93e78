/// @file secure_kfilter_agent.cpp
#include "chapters/ch5/secure_kfilter_agent.hpp"

#include <algorithm>
#include <cmath>

namespace resbed::ch5 {

SecureKFilterAgent::SecureKFilterAgent(const RobotArmSpec& plant, const SecureKFilterSpec& spec,
                                       const AgentSetup& setup)
    : SampledAgent(setup, -1, "secure_kfilter agent " + std::to_string(setup.id)),
      agent_(plant.arm, spec.config),
      encoders_(plant.arm.encoder_count),
      diagnostic_(spec.config.estimator.monitoring.quantity == MonitoringQuantity::kTrueStateDiagnostic) {
  require(!setup.actuations.empty(), "declares no actuation channel (its input u is sent on one)");
  channel_ = setup.actuations.front().channel;
  const auto channels = static_cast<int>(setup.channel_sizes.size());
  require(channels == encoders_ + (diagnostic_ ? 1 : 0),
          "expected " + std::to_string(encoders_) + (diagnostic_ ? " encoders and the true angle channel" : " encoders") +
              ", got " + std::to_string(channels) + " channels");
  require(std::abs(spec.config.estimator.monitoring.step - setup.step) <= 1e-12 * setup.step,
          "the monitoring's step differs from the scenario's step");
}

std::vector<InternalColumn> SecureKFilterAgent::internal_columns() const {
  return {{"psi", InternalRole::kThreshold, "varpi"},
          {"varpi", InternalRole::kSignal, ""},
          {"residual", InternalRole::kSignal, ""},
          {"kept_spread", InternalRole::kSignal, ""},
          {"eta", InternalRole::kLevel, ""},
          {"switched", InternalRole::kFlag, "psi"},
          {"switch_count", InternalRole::kLevel, ""}};
}

void SecureKFilterAgent::on_sample(uint32_t k, double t) {
  require(has_measurement(), "no encoder sample delivered by step " + std::to_string(k));
  const Eigen::VectorXd& y = measurement();
  std::optional<double> oracle;
  if (diagnostic_) oracle = y(encoders_);  // the labelled diagnostic's true angle
  agent_.update(t, y.head(encoders_), oracle);
  started_ = true;
  const double u = agent_.actuation();
  sum_u2_ += u * u;
  max_abs_u_ = std::max(max_abs_u_, std::abs(u));
  ++samples_;
}

std::vector<ActuationOutput> SecureKFilterAgent::driven_actuation() const {
  return {{channel_, Eigen::VectorXd::Constant(1, agent_.actuation())}};
}

void SecureKFilterAgent::advance(uint32_t) {
  if (started_) agent_.advance();
}

nlohmann::json SecureKFilterAgent::final_stats() const {
  const SecureEstimator& e = agent_.estimator();
  const KFilterDesign& d = e.design();
  const SecureEstimatorConfig& c = e.config();
  nlohmann::json s;
  s["switch_times_s"] = e.switch_times();
  s["switch_count"] = e.switch_count();
  s["final_mode"] = e.mode();
  s["final_excluded_sensors"] = e.excluded_sensors();
  s["mode_count"] = e.modes().count();
  s["monitoring"] = kMonitoringQuantities.name(c.monitoring.quantity);
  s["monitoring_reads_true_state"] = diagnostic_;
  s["switching_enabled"] = c.switching_enabled;
  s["control_law"] = kControlLaws.name(agent_.config().law);
  s["lambda_min_P0"] = d.lambda_min();
  s["lambda_max_P0"] = d.lambda_max();
  s["f"] = d.f();
  s["mu"] = d.mu();
  s["beta"] = c.beta;
  s["mu_min_524"] = d.minimal_mu(c.beta);
  s["mu_condition_524"] = e.mu_condition_holds();
  s["error_bound_525"] = d.asymptotic_error_bound();
  s["residual_floor_rho"] = e.monitor().residual_floor();
  s["control_rms"] = samples_ ? std::sqrt(sum_u2_ / static_cast<double>(samples_)) : 0.0;
  s["max_abs_u"] = max_abs_u_;
  return s;
}

}  // namespace resbed::ch5
