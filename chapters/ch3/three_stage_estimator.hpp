/// @file three_stage_estimator.hpp
/// The three-stage resilient estimator of thesis chapter 3, one agent i
/// (docs/thesis-notes.md rows 22-38 for the readings).
///
/// Stage 1, anti-disturbance estimator (3.6)-(3.7):
///   xhat_i' = A xhat_i + K_i delta_i + M_i sum_j a_ij (xhat_i - xhat_j) + G g(xhat_i, t),
///   dhat_i' = S_i dhat_i + L_i delta_i,
///   delta_i = y_i - C_i xhat_i - D1_i dhat_i - H_i h(xhat_i, t_k).
/// Switch (observable replacement of ||e|| <= varepsilon): at the first t_k >=
/// switch_min_time at which the RMS of delta_i(t_j) over the last
/// switch_window seconds (a full window of samples) is <= switch_level.
/// Then (3.24): chi_i = xhat_i, d^n_i = dhat_i, fhat_i = 0.
/// Stage 2, detector: rho_i = |M2 delta^n_i(t_k)|; alarm while rho_i > threshold
/// (beta of (3.23)), held for alarm_hold seconds after the last exceedance
/// (alarm_hold = 0: the logic of section 3.4 as written).
/// Stage 3, attack-resilient estimator (3.25)-(3.26):
///   chi_i' = A chi_i + Kn_i delta^n_i + Mn_i sum_j a_ij (chi_i - chi_j) + G g(chi_i, t),
///   fhat_i' = J_i delta^n_i while the alarm stands, 0 otherwise,
///   d^n_i' = S_i d^n_i  (the known disturbance model keeps running),
///   delta^n_i = y_i - C_i chi_i - D1_i d^n_i - H_i h(chi_i, t_k) - D2_i fhat_i.
/// fhat_i estimates f_i of (3.2); the measurement bias it stands for is D2_i fhat_i.
///
/// Sampled data: over [t_k, t_k + h) the measurement y_i(t_k) and the
/// neighbours' xhat_j(t_k) are held; the output prediction uses the sample
/// instant t_k in h(., t_k); the state equations are integrated with
/// `substeps` RK4 steps (t running in g). Terms never delivered are absent.
/// Pure: no DDS, no clock, no I/O; the agent sees only y_i and neighbours' xhat_j.
#pragma once

#include <Eigen/Dense>
#include <deque>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "chapters/ch3/ch3_agent_model.hpp"
#include "chapters/ch3/ch3_agent_specs.hpp"
#include "resbed/sampled_agent.hpp"

namespace resbed {

class ThreeStageEstimator final : public SampledAgent {
 public:
  /// @pre gains shaped as ThreeStageSpec states for `model`; setup.step > 0;
  ///      setup.in_weights: j -> a_ij > 0. Violations throw resbed::Error.
  ThreeStageEstimator(const Ch3AgentModel& model, const ThreeStageSpec& spec, const AgentSetup& setup);

  /// Integrate to t_{k+1} with the decisions of t_k. @pre on_sample(k) was the last sample.
  void advance(uint32_t k) override;
  /// The value sent to out-neighbours: xhat_i (chi_i after the switch).
  std::optional<Eigen::VectorXd> transmission(uint32_t) override { return x_; }

  /// [xhat_i; dhat_i; fhat_i] (n_x + p + n_f).
  const Eigen::VectorXd& record() const override { return z_; }
  const Eigen::VectorXd& estimate() const { return z_; }
  /// delta_i (stage 1) or delta^n_i (after the switch) at time t with the held values.
  /// @pre has_measurement().
  Eigen::VectorXd innovation(double t_sample) const;
  /// Right-hand side of the current stage's equations at (t, state [x; d; f]) with the
  /// held values and the sample instant t_sample.
  Eigen::VectorXd derivative(double t, const Eigen::VectorXd& state, double t_sample) const;

  /// residue, threshold (of residue), alarm, stage, residue_rms, f_hat1.., bias_hat1..
  std::vector<InternalColumn> internal_columns() const override;
  /// At t_k: the residue, alarm and stage that drive step k.
  Eigen::VectorXd internals() const override;
  /// stage_switch_s, detection_times_s (alarm onsets), f_hat_final, bias_hat_final,
  /// epsilon, beta, final_stage.
  nlohmann::json final_stats() const override;

  int stage() const { return stage_; }
  bool alarm() const { return alarm_; }
  std::optional<double> switch_time() const { return switch_time_; }
  const std::vector<double>& alarm_onsets() const { return onsets_; }

 private:
  /// Residue, switch and alarm at t_k (once per sample, after the deliveries of step k).
  void on_sample(uint32_t k, double t) override;
  void set_state(const Eigen::VectorXd& s);
  Ch3AgentModel md_;
  ThreeStageSpec spec_;
  Eigen::VectorXd x_, d_, f_, z_;
  uint32_t k_ = 0;  ///< index of the current sample t_k
  // Decision state, updated by on_sample() only.
  int stage_ = 1;
  bool alarm_ = false;
  double last_exceed_ = -1e300;
  std::optional<double> switch_time_;
  std::vector<double> onsets_;
  std::deque<double> window_;  ///< squared residues of the last window
  double window_sum_ = 0.0;
  size_t window_len_ = 1;
  double residue_ = 0.0, rms_ = 0.0;
};

}  // namespace resbed
