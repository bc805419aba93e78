/// @file secure_kfilter_law.cpp
#include "chapters/ch5/secure_kfilter_law.hpp"

#include <cmath>

#include "resbed/errors.hpp"

namespace resbed::ch5 {

SecureKFilterLaw::SecureKFilterLaw(const RobotArmSpec& plant, const SecureKFilterSpec& spec, const AgentSetup& setup)
    : config_(spec.config),
      system_(robot_arm_chain_form(plant.arm)),
      estimator_(system_, spec.config.estimator),
      monitor_(estimator_.monitor()),
      n_(system_.n),
      encoders_(plant.arm.encoder_count),
      diagnostic_(spec.config.estimator.monitoring.quantity == MonitoringQuantity::kTrueStateDiagnostic),
      switching_(spec.config.estimator.switching_enabled) {
  const std::string who = "secure_kfilter law of agent " + std::to_string(setup.id);
  if (config_.estimator.sensors != encoders_) throw Error(who + ": the estimator's l differs from the arm's encoders");
  if (setup.actuations.empty()) throw Error(who + ": declares no actuation channel");
  channel_ = setup.actuations.front().channel;
  if (static_cast<int>(setup.channel_sizes.size()) != encoders_ + (diagnostic_ ? 1 : 0))
    throw Error(who + ": expected " + std::to_string(encoders_) + " encoder channels" +
                (diagnostic_ ? " and the true angle channel" : ""));
  if (config_.law == ControlLaw::kBackstepping)
    controller_.emplace(system_, estimator_.design(), config_.gains, config_.desired);
  record_ = Eigen::VectorXd::Zero(5);
  internals_ = Eigen::VectorXd::Zero(7);
}

std::vector<std::string> SecureKFilterLaw::state_names() const {
  std::vector<std::string> out;
  for (int f = 1; f <= 3; ++f)
    for (int i = 1; i <= n_; ++i) out.push_back("xi" + std::to_string(f) + "_" + std::to_string(i));
  return out;
}

const Eigen::VectorXd& SecureKFilterLaw::measurement(const LawInputs& in) const {
  if (in.y == nullptr || in.y->size() != encoders_ + (diagnostic_ ? 1 : 0))
    throw Error("secure_kfilter law: no measurement of its encoders");
  return *in.y;
}

SecureKFilterLaw::Point SecureKFilterLaw::point(const LawInputs& in, const Eigen::VectorXd& s, int eta) const {
  const Eigen::VectorXd& y = measurement(in);
  const Eigen::VectorXd encoders = y.head(encoders_);
  Point p;
  const Eigen::VectorXd xi1 = s.segment(0, n_), xi2 = s.segment(n_, n_), xi3 = s.segment(2 * n_, n_);
  p.xhat = xi1 + xi2 + xi3;
  p.y_eta = estimator_.modes().switched_measurement(encoders, eta);
  std::optional<double> oracle;
  if (diagnostic_) oracle = y(encoders_);  // the labelled diagnostic's true angle
  p.residual = estimator_.residual_for(p.y_eta, p.xhat, oracle);
  p.spread = estimator_.spread_of(encoders, eta);
  switch (config_.law) {
    case ControlLaw::kBackstepping: p.u = controller_->evaluate(in.t, xi1, xi2, xi3, p.y_eta).u; break;
    case ControlLaw::kFeedforward: {
      const double x1d = config_.desired.value(in.t);
      p.u = (config_.desired.second_derivative(in.t) - system_.varphi(x1d)(1)) / system_.bbar;
      break;
    }
    case ControlLaw::kOpenLoop: p.u = config_.open_loop_input.value(in.t); break;
  }
  p.x1d = config_.law == ControlLaw::kOpenLoop ? 0.0 : config_.desired.value(in.t);
  if (!std::isfinite(p.u)) throw NonFiniteError("secure_kfilter law: non-finite control input at t = " + std::to_string(in.t));
  return p;
}

void SecureKFilterLaw::evaluate(const LawInputs& in, const Eigen::VectorXd& s, LawRates& out) const {
  const Point p = point(in, s, eta_);
  out.state_rate = estimator_.filters().derivative(s, p.y_eta, p.u);  // (5.7)-(5.9)
  out.actuation = {{channel_, Eigen::VectorXd::Constant(1, p.u)}};
}

void SecureKFilterLaw::roots(const LawInputs& in, const Eigen::VectorXd& s, Eigen::Ref<Eigen::VectorXd> g) const {
  const Point p = point(in, s, eta_);
  g[0] = monitor_.varpi(monitor_.monitored(p.residual, p.spread)) - monitor_.psi(in.t);  // (5.23)
}

bool SecureKFilterLaw::on_event(const LawInputs& in, Eigen::VectorXd& s, const std::vector<int>& fired, bool initial) {
  if (initial) {
    const Point p = point(in, s, eta_);
    monitor_.anchor(1, in.t, p.residual, p.xhat);  // t_0
    return false;
  }
  if (!switching_ || fired.empty() || fired[0] <= 0) return false;
  const int q = monitor_.q() + 1;
  eta_ = estimator_.modes().index_for(q);
  const Point p = point(in, s, eta_);
  monitor_.anchor(q, in.t, p.residual, p.xhat);  // ψ restarts at t_q with the new mode's residual
  switch_times_.push_back(in.t);
  ++switches_since_sample_;
  return false;  // nothing is transmitted
}

void SecureKFilterLaw::observe(const LawInputs& in, const Eigen::VectorXd& s) {
  max_abs_u_ = std::max(max_abs_u_, std::abs(point(in, s, eta_).u));
}

void SecureKFilterLaw::sample(const LawInputs& in, const Eigen::VectorXd& s, const SampleContext&) {
  const Point p = point(in, s, eta_);
  record_ << p.xhat(0), p.xhat(1), p.u, p.y_eta, p.x1d;
  const double varpi = monitor_.varpi(monitor_.monitored(p.residual, p.spread));
  internals_ << monitor_.psi(in.t), varpi, p.residual, p.spread, eta_, switches_since_sample_ > 0 ? 1.0 : 0.0,
      monitor_.q() - 1;
  switches_since_sample_ = 0;
  sum_u2_ += p.u * p.u;
  max_abs_u_ = std::max(max_abs_u_, std::abs(p.u));
  ++samples_;
}

std::vector<InternalColumn> SecureKFilterLaw::internal_columns() const {
  return {{"psi", InternalRole::kThreshold, "varpi"},
          {"varpi", InternalRole::kSignal, ""},
          {"residual", InternalRole::kSignal, ""},
          {"kept_spread", InternalRole::kSignal, ""},
          {"eta", InternalRole::kLevel, ""},
          {"switched", InternalRole::kFlag, "psi"},
          {"switch_count", InternalRole::kLevel, ""}};
}

nlohmann::json SecureKFilterLaw::final_stats() const {
  const KFilterDesign& d = estimator_.design();
  const SecureEstimatorConfig& c = estimator_.config();
  nlohmann::json s;
  s["switch_times_s"] = switch_times_;
  s["switch_count"] = monitor_.q() - 1;
  s["final_mode"] = eta_;
  s["final_excluded_sensors"] = estimator_.modes().excluded(eta_);
  s["mode_count"] = estimator_.modes().count();
  s["monitoring"] = kMonitoringQuantities.name(c.monitoring.quantity);
  s["monitoring_reads_true_state"] = diagnostic_;
  s["switching_enabled"] = c.switching_enabled;
  s["control_law"] = kControlLaws.name(config_.law);
  s["lambda_min_P0"] = d.lambda_min();
  s["lambda_max_P0"] = d.lambda_max();
  s["f"] = d.f();
  s["mu"] = d.mu();
  s["beta"] = c.beta;
  s["mu_min_524"] = d.minimal_mu(c.beta);
  s["mu_condition_524"] = estimator_.mu_condition_holds();
  s["error_bound_525"] = d.asymptotic_error_bound();
  s["residual_floor_rho"] = monitor_.residual_floor();
  s["control_rms"] = samples_ ? std::sqrt(sum_u2_ / static_cast<double>(samples_)) : 0.0;
  s["max_abs_u"] = max_abs_u_;
  s["switching_located"] = "in continuous time (root finding on varpi - psi)";
  return s;
}

}  // namespace resbed::ch5
