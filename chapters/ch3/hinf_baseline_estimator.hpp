/// @file hinf_baseline_estimator.hpp
/// The generic distributed H-infinity estimator of agent i, the baseline of
/// thesis Figures 3.2 and 3.5 (no disturbance observer, no attack observer):
///   xhat_i' = A xhat_i + K_i delta_i + M_i sum_j a_ij (xhat_i - xhat_j) + G g(xhat_i, t),
///   delta_i = y_i - C_i xhat_i - H_i h(xhat_i, t_k),
/// gains from the distributed H-infinity LMI (chapters/ch3/ch3_design.hpp, stage
/// hinf_baseline). Sampled data as in three_stage_estimator.hpp. Pure.
#pragma once

#include <Eigen/Dense>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "chapters/ch3/ch3_agent_model.hpp"
#include "chapters/ch3/ch3_agent_specs.hpp"
#include "resbed/sampled_agent.hpp"

namespace resbed {

class HinfBaselineEstimator final : public SampledAgent {
 public:
  /// @pre K n_x x m, M n_x x n_x, setup.step > 0 (throws resbed::Error).
  HinfBaselineEstimator(const Ch3AgentModel& model, const HinfBaselineSpec& spec, const AgentSetup& setup);
  /// Records |delta_i(t_k)| as the residue, then integrates to t_{k+1}.
  void advance(uint32_t k) override;
  std::optional<Eigen::VectorXd> transmission(uint32_t) override { return x_; }
  const Eigen::VectorXd& record() const override { return x_; }
  const Eigen::VectorXd& estimate() const { return x_; }
  /// delta_i at the current estimate with the sample instant t_sample. @pre has_measurement().
  Eigen::VectorXd innovation(double t_sample) const;
  Eigen::VectorXd derivative(double t, const Eigen::VectorXd& x, double t_sample) const;
  /// internals(): residue |delta_i| of the previous sample instant (advance()
  /// computes it; recorded for comparison, no detector).
  std::vector<InternalColumn> internal_columns() const override { return {{"residue", InternalRole::kSignal, ""}}; }
  Eigen::VectorXd internals() const override { return Eigen::VectorXd::Constant(1, residue_); }

 private:
  Ch3AgentModel md_;
  HinfBaselineSpec spec_;
  Eigen::VectorXd x_;
  double residue_ = 0.0;
};

}  // namespace resbed
