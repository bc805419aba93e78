/// @file hinf_baseline_estimator.hpp
/// The generic distributed H-infinity estimator of agent i, the baseline of
/// thesis Figures 3.2 and 3.5 (no disturbance observer, no attack observer):
///   xhat_i' = A xhat_i + K_i delta_i + M_i sum_j a_ij (xhat_i - xhat_j) + G g(xhat_i, t),
///   delta_i = y_i - C_i xhat_i - H_i h(xhat_i, t_k),
/// gains from the distributed H-infinity LMI (resbed/lmi/ch3_design.hpp, stage
/// hinf_baseline). Sampled data as in three_stage_estimator.hpp. Pure.
#pragma once

#include <Eigen/Dense>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "agents/agent_estimator.hpp"
#include "agents/ch3_agent_model.hpp"
#include "resbed/scenario.hpp"

namespace resbed {

class HinfBaselineEstimator final : public AgentEstimator {
 public:
  /// @pre K n_x x m, M n_x x n_x, h > 0 (throws resbed::Error).
  HinfBaselineEstimator(const Ch3AgentModel& model, const HinfBaselineSpec& spec, const std::map<int, double>& in_weights,
                        double h);
  void set_measurement(const Eigen::VectorXd& y) override;
  void receive(int j, const Eigen::VectorXd& value) override;
  void advance(uint32_t k) override;
  std::optional<Eigen::VectorXd> transmission(uint32_t) override { return x_; }
  const Eigen::VectorXd& estimate() const override { return x_; }
  /// delta_i at the current estimate with the sample instant t_sample.
  Eigen::VectorXd innovation(double t_sample) const;
  Eigen::VectorXd derivative(double t, const Eigen::VectorXd& x, double t_sample) const;
  /// internals(): residue |delta_i(t_k)| (recorded for comparison, no detector).
  std::vector<std::string> internal_names() const override { return {"residue"}; }
  Eigen::VectorXd internals() const override { return Eigen::VectorXd::Constant(1, residue_); }

 private:
  Ch3AgentModel md_;
  HinfBaselineSpec spec_;
  double h_;
  std::map<int, double> a_;
  std::map<int, Eigen::VectorXd> nbr_;
  std::optional<Eigen::VectorXd> y_;
  Eigen::VectorXd x_;
  double residue_ = 0.0;
};

}  // namespace resbed
