/// @file secure_arm_agent.cpp
#include "chapters/ch5/secure_arm_agent.hpp"

#include <cmath>

#include "resbed/errors.hpp"

namespace resbed::ch5 {

SecureArmAgent::SecureArmAgent(const RobotArmParameters& arm, const SecureArmAgentConfig& config)
    : config_(config), system_(robot_arm_chain_form(arm)), estimator_(system_, config.estimator) {
  if (config.estimator.sensors != arm.encoder_count)
    throw Error("SecureArmAgent: the estimator's l differs from the arm's encoder count");
  if (config_.law == ControlLaw::kBackstepping)
    controller_.emplace(system_, estimator_.design(), config_.gains, config_.desired);
}

double SecureArmAgent::desired_angle(double t) const {
  return config_.law == ControlLaw::kOpenLoop ? 0.0 : config_.desired.value(t);
}

void SecureArmAgent::update(double t, const Eigen::VectorXd& y, std::optional<double> true_x1) {
  estimator_.update(t, y, true_x1);
  if (controller_) {
    const HighGainKFilters& f = estimator_.filters();
    terms_ = controller_->evaluate(t, f.xi1(), f.xi2(), f.xi3(), estimator_.y_eta());
    u_ = terms_.u;
  } else if (config_.law == ControlLaw::kFeedforward) {
    const double x1d = config_.desired.value(t);
    u_ = (config_.desired.second_derivative(t) - system_.varphi(x1d)(1)) / system_.bbar;
  } else {
    u_ = config_.open_loop_input.value(t);
  }
  if (!std::isfinite(u_)) throw Error("SecureArmAgent: non-finite control input");
  t_ = t;
  const Eigen::VectorXd xhat = estimator_.estimate();
  record_ << xhat(0), xhat(1), u_, estimator_.y_eta(), desired_angle(t);
}

void SecureArmAgent::advance() { estimator_.advance(u_); }

std::vector<std::string> SecureArmAgent::record_names() { return {"xhat1", "xhat2", "u", "y_eta", "x1d"}; }

Eigen::VectorXd SecureArmAgent::internals() const {
  Eigen::VectorXd v(7);
  v << estimator_.psi(), estimator_.varpi(), estimator_.residual(), estimator_.kept_spread(), estimator_.mode(),
      estimator_.switched() ? 1.0 : 0.0, estimator_.switch_count();
  return v;
}

std::vector<std::string> SecureArmAgent::internal_names() {
  return {"psi", "varpi", "residual", "kept_spread", "eta", "switched", "switch_count"};
}

}  // namespace resbed::ch5
