/// @file secure_kfilter_law.hpp
/// Agent kind `secure_kfilter` as a continuous-time law (continuous_law.hpp)
/// for the sample-free reference (`resbed reference`): the secure estimator
/// (5.5)-(5.23) and its input without the hold, the same objects as the
/// sampled agent (secure_arm_agent.hpp):
///
///   s = [ξ1; ξ2; ξ3]   the high-gain K-filters (5.7)-(5.9), driven by the
///                      switched measurement y_η(t) (5.6) of the live encoder
///                      signals and by u(t);
///   u(t)               open loop (u = 0.004 sin t), feedforward, or the
///                      backstepping law (5.32)-(5.36) on ξ(t) and y_η(t);
///   switching (5.23)   t_q = inf{t > t_{q−1} : ϖ(t) = ψ(t⁻)}, located as the
///                      rising zero crossing of g = ϖ(t) − ψ(t); at t_q the
///                      mode becomes η(q) and ψ is re-anchored there with the
///                      new mode's residual (MonitoringFunction::anchor), as
///                      the sampled estimator does at a sample instant.
///
/// The monitoring's level ψ is the scenario's own (monitoring_function.hpp),
/// including the sampled-data allowance h x̄2 of its floor ρ: the reference
/// changes how the law is realised, not the law (docs/thesis-notes.md).
/// No exact Jacobian (the reference then uses difference quotients over the
/// 2 + 3n states; nothing in chapter 5 is stiff enough to need more).
#pragma once

#include <optional>

#include "chapters/ch5/backstepping_controller.hpp"
#include "chapters/ch5/ch5_specs.hpp"
#include "chapters/ch5/secure_estimator.hpp"
#include "resbed/agent_setup.hpp"
#include "resbed/continuous_law.hpp"

namespace resbed::ch5 {

class SecureKFilterLaw final : public ContinuousLaw {
 public:
  /// @pre the sensor has the arm's encoders (+ the true-angle channel for the
  /// diagnostic monitoring) and one actuation channel (throws resbed::Error).
  SecureKFilterLaw(const RobotArmSpec& plant, const SecureKFilterSpec& spec, const AgentSetup& setup);

  int state_size() const override { return 3 * n_; }
  std::vector<std::string> state_names() const override;
  Eigen::VectorXd initial_state() const override { return Eigen::VectorXd::Zero(3 * n_); }
  void evaluate(const LawInputs& in, const Eigen::VectorXd& s, LawRates& out) const override;

  int root_count() const override { return switching_ ? 1 : 0; }
  void roots(const LawInputs& in, const Eigen::VectorXd& s, Eigen::Ref<Eigen::VectorXd> g) const override;
  bool on_event(const LawInputs& in, Eigen::VectorXd& s, const std::vector<int>& fired, bool initial) override;

  void observe(const LawInputs& in, const Eigen::VectorXd& s) override;
  void sample(const LawInputs& in, const Eigen::VectorXd& s, const SampleContext& context) override;
  const Eigen::VectorXd& record() const override { return record_; }
  std::vector<InternalColumn> internal_columns() const override;
  Eigen::VectorXd internals() const override { return internals_; }
  nlohmann::json final_stats() const override;

 private:
  /// What the law computes from (t, s, y) in the current mode.
  struct Point {
    double y_eta = 0.0, residual = 0.0, spread = 0.0, u = 0.0, x1d = 0.0;
    Eigen::VectorXd xhat;
  };
  Point point(const LawInputs& in, const Eigen::VectorXd& s, int eta) const;
  const Eigen::VectorXd& measurement(const LawInputs& in) const;

  SecureArmAgentConfig config_;
  ChainFormSystem system_;
  SecureEstimator estimator_;  ///< its design, modes and filter matrices; its monitor is copied below
  MonitoringFunction monitor_;
  std::optional<BacksteppingController> controller_;
  int n_ = 2, encoders_ = 0, channel_ = -1;
  bool diagnostic_ = false, switching_ = true;
  int eta_ = 1;
  std::vector<double> switch_times_;
  long switches_since_sample_ = 0;
  Eigen::VectorXd record_, internals_;
  double sum_u2_ = 0.0, max_abs_u_ = 0.0;
  long samples_ = 0;
};

}  // namespace resbed::ch5
