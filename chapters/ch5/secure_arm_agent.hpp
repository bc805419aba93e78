/// @file secure_arm_agent.hpp
/// The chapter-5 agent: the secure estimator (secure_estimator.hpp) of the
/// robot arm plus its input, either the open-loop u = 0.004 sin t of the
/// simulation study (ControlLaw::kOpenLoop) or the backstepping law of
/// Experiment 2 on the estimate (ControlLaw::kBackstepping). Shaped for a thin
/// AgentAlgorithm adapter, per lockstep step k:
///   update(t_k, y_k)   held encoder samples (l entries, rad) -> decisions of
///                      t_k (switch, eta) and u_k [N m];
///   actuation()        u_k, held by the plant on [t_k, t_{k+1});
///   record(), internals()  const;
///   advance()          filters t_k -> t_{k+1} with y_eta(t_k) and u_k held.
/// The agent sees only the encoder samples and its own u (the diagnostic
/// monitoring mode takes the true x1 as an explicit, labelled oracle argument).
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "chapters/ch5/backstepping_controller.hpp"
#include "chapters/ch5/robot_arm_model.hpp"
#include "chapters/ch5/secure_estimator.hpp"
#include "chapters/ch5/sinusoid.hpp"

namespace resbed::ch5 {

/// kOpenLoop: u = open_loop_input(t) (section 5.5's u = 0.004 sin t).
/// kFeedforward: the trajectory program of Experiment 1 ("the manipulator is
///   programmed to follow a desired trajectory"; the program is not printed):
///   the computed-torque feedforward of (5.4) along x1d, without feedback,
///     u = (x1d'' - varphi_2(x1d)) / bbar = J x1d'' + m g phi sin(x1d),
///   which keeps the disturbance-free arm on x1d exactly when x(0) = [x1d(0), x1d'(0)].
/// kBackstepping: (5.32)-(5.36) on the estimate (Experiment 2).
enum class ControlLaw { kOpenLoop, kBackstepping, kFeedforward };
inline const spec::Choices<ControlLaw> kControlLaws{
    "control law",
    {{"open_loop", ControlLaw::kOpenLoop}, {"feedforward", ControlLaw::kFeedforward}, {"backstepping", ControlLaw::kBackstepping}}};

struct SecureArmAgentConfig {
  SecureEstimatorConfig estimator;
  ControlLaw law = ControlLaw::kOpenLoop;
  Sinusoid open_loop_input{0.0, 0.004, 1.0, 0.0};  ///< u = 0.004 sin t [N m] (section 5.5)
  BacksteppingGains gains;                          ///< c1 = c2 = 2 (Experiment 2)
  Sinusoid desired{0.0, 0.5, 1.0, 0.0};             ///< x1d [rad] (not printed: docs/thesis-notes.md row 113)
};

class SecureArmAgent {
 public:
  /// The agent's model knowledge is `arm` (J, m, g, phi and the disturbance
  /// bound in the scale of arm.disturbance_scale).
  SecureArmAgent(const RobotArmParameters& arm, const SecureArmAgentConfig& config);

  /// Decisions of t_k and u_k. @pre y.size() == l; see SecureEstimator::update.
  void update(double t, const Eigen::VectorXd& y, std::optional<double> true_x1 = std::nullopt);
  /// u_k [N m] (after update()).
  double actuation() const { return u_; }
  /// t_k -> t_{k+1}.
  void advance();

  /// [xhat1, xhat2, u, y_eta, x1d] at t_k (x1d = 0 without the control law).
  const Eigen::VectorXd& record() const { return record_; }
  static std::vector<std::string> record_names();
  /// [psi, varpi, residual, kept_spread, eta, switched (0/1), switch_count] at t_k.
  Eigen::VectorXd internals() const;
  static std::vector<std::string> internal_names();

  const SecureEstimator& estimator() const { return estimator_; }
  const SecureArmAgentConfig& config() const { return config_; }
  /// The last backstepping terms (zero without the control law).
  const BacksteppingController::Terms& control_terms() const { return terms_; }
  /// x1d(t) of the control law (0 for kOpenLoop).
  double desired_angle(double t) const;

 private:
  SecureArmAgentConfig config_;
  ChainFormSystem system_;
  SecureEstimator estimator_;
  std::optional<BacksteppingController> controller_;
  BacksteppingController::Terms terms_;
  double t_ = 0.0, u_ = 0.0;
  Eigen::VectorXd record_ = Eigen::VectorXd::Zero(5);
};

}  // namespace resbed::ch5
