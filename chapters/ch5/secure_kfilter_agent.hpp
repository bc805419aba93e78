/// @file secure_kfilter_agent.hpp
/// Agent kind `secure_kfilter` (register.cpp): SecureArmAgent
/// (secure_arm_agent.hpp: the secure estimator (5.5)-(5.23) and the input of
/// the agent) driven by the agent shell through SampledAgent. Per step k:
///   on_sample(k, t_k)  the held encoder samples y(t_k) (its l channels, as the
///                      middlebox delivered them, attacked or not) -> switch
///                      decision, eta, y_eta and u_k;
///   driven_actuation() u_k on the declared actuation channel;
///   advance(k)         the K-filters t_k -> t_{k+1} by their exact ZOH;
///   transmission(k)    nothing (the agent has no out-neighbours).
/// The agent sees only its sensor's channels. With the labelled diagnostic
/// monitoring `true_state_diagnostic` the plant must expose its
/// `true_angle_channel` (channel l), which that monitoring reads as the oracle
/// x1 of (5.22) as printed; every other monitoring refuses such a channel.
#pragma once

#include <Eigen/Dense>
#include <optional>

#include "chapters/ch5/ch5_specs.hpp"
#include "resbed/sampled_agent.hpp"

namespace resbed::ch5 {

class SecureKFilterAgent final : public SampledAgent {
 public:
  SecureKFilterAgent(const RobotArmSpec& plant, const SecureKFilterSpec& spec, const AgentSetup& setup);

  /// [xhat1, xhat2, u, y_eta, x1d] (SecureArmAgent::record()).
  const Eigen::VectorXd& record() const override { return agent_.record(); }
  /// psi (threshold of varpi), varpi, residual, kept_spread, eta (level),
  /// switched (flag shading psi), switch_count (level).
  std::vector<InternalColumn> internal_columns() const override;
  Eigen::VectorXd internals() const override { return agent_.internals(); }
  void advance(uint32_t k) override;
  std::optional<Eigen::VectorXd> transmission(uint32_t) override { return std::nullopt; }
  /// switch_times_s, switch_count, final_mode, final_excluded_sensors (1-based),
  /// monitoring (+ diagnostic: true when it read the true angle), mode order,
  /// the K-filter constants (lambda_min/max(P0), f, (5.24) minimal mu for beta
  /// and whether mu meets it, (5.25) bound, rho), control_rms, max_abs_u.
  nlohmann::json final_stats() const override;

 private:
  void on_sample(uint32_t k, double t) override;
  std::vector<ActuationOutput> driven_actuation() const override;

  SecureArmAgent agent_;
  int encoders_ = 0;
  int channel_ = 0;
  bool diagnostic_ = false;
  bool started_ = false;
  double sum_u2_ = 0.0, max_abs_u_ = 0.0;
  uint64_t samples_ = 0;
};

}  // namespace resbed::ch5
