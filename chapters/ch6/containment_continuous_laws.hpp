/// @file containment_continuous_laws.hpp
/// Chapter 6's agents as continuous-time laws (continuous_law.hpp) for the
/// sample-free reference (`resbed reference`): the same equations as the
/// sampled-data agents of containment_agents.hpp, without the hold.
///
///   follower i: s = the 48 controller states of ContainmentNussbaumLaw;
///     ṡ, ū = ContainmentNussbaumLaw::closed_loop(t, y_i(t), s, Σ_j a_ij, Σ_j a_ij ψ_j(t_{j,p})):
///     ū (6.58), (6.65) on the measured angles y_i(t) themselves, ξ̇ (6.31)
///     driven by that ū; exact Jacobian by nested AutoDiff; the neighbours
///     enter through ψ_j as they last transmitted it (a neighbour enters the
///     sums once its first value arrived, thesis-notes row 206); events
///     (6.13)-(6.14) located in continuous time (continuous_event_trigger.hpp);
///   leader j: s = [y_j; ẏ_j], ÿ_j + 2ẏ_j + y_j = r̃_j(t), transmits
///     ψ_j = y_j + ẏ_j under the same rule.
///
/// Records, internals and final_stats have the keys of the sampled agents;
/// the follower's extremes are taken after every internal step of the
/// integrator, not only at the sample instants: max_abs_z1 (per channel j,
/// max |z_{i,1,j}| = |y_{i,j} − η_{i,1,j}|), max_abs_u, beta_min_j/beta_max_j,
/// beta_max, max_abs_gain, phi_hat_max; beta_final_j is β_{i,j} at the last
/// sample.
#pragma once

#include <array>

#include <memory>

#include "chapters/ch6/ch6_specs.hpp"
#include "chapters/ch6/continuous_event_trigger.hpp"
#include "resbed/agent_setup.hpp"
#include "resbed/continuous_law.hpp"

namespace resbed::ch6 {

class ContainmentFollowerLaw final : public ContinuousLaw {
 public:
  /// @pre one declared actuation channel; a sensor with one channel of q = 2
  /// entries; in-neighbour weights positive (throws resbed::Error).
  ContainmentFollowerLaw(const ContainmentFollowerSpec& spec, const AgentSetup& setup);

  int state_size() const override { return law_.layout().size; }
  std::vector<std::string> state_names() const override { return law_.state_names(); }
  Eigen::VectorXd initial_state() const override { return law_.initial_state(); }
  void evaluate(const LawInputs& in, const Eigen::VectorXd& s, LawRates& out) const override;
  bool has_jacobian() const override { return law_.has_closed_loop_jacobian(); }
  void jacobian(const LawInputs& in, const Eigen::VectorXd& s, LawJacobian& out) const override;

  LawCommunication communication() const override;
  int message_size() const override { return law_.q(); }
  Eigen::VectorXd message(double t, const Eigen::VectorXd& s) const override;
  Eigen::MatrixXd message_jacobian(double t, const Eigen::VectorXd& s) const override;
  int root_count() const override { return trigger_.mode() == EventTrigger::Mode::kEvent ? 1 : 0; }
  void roots(const LawInputs& in, const Eigen::VectorXd& s, Eigen::Ref<Eigen::VectorXd> g) const override;
  bool on_event(const LawInputs& in, Eigen::VectorXd& s, const std::vector<int>& fired, bool initial) override;

  void observe(const LawInputs& in, const Eigen::VectorXd& s) override;
  void sample(const LawInputs& in, const Eigen::VectorXd& s, const SampleContext& context) override;
  const Eigen::VectorXd& record() const override { return record_; }
  std::vector<InternalColumn> internal_columns() const override;
  Eigen::VectorXd internals() const override { return internals_; }
  nlohmann::json final_stats() const override;

 private:
  /// Σ_j a_ij and Σ_j a_ij ψ_j over the neighbours that hold a value.
  void sums(const LawInputs& in, double& degree, Eigen::VectorXd& weighted) const;
  const Eigen::VectorXd& measurement(const LawInputs& in) const;
  /// Extremes at (t, s) with ū.
  void note_extremes(double t, const Eigen::VectorXd& y, const Eigen::VectorXd& s, const Eigen::VectorXd& u);

  ContainmentNussbaumLaw law_;
  std::map<int, double> weights_;
  ContinuousEventTrigger trigger_;
  int channel_ = -1;
  Eigen::VectorXd record_, internals_;
  Eigen::VectorXd max_abs_z1_, beta_min_, beta_max_, beta_final_;
  double max_abs_u_ = 0.0, max_abs_gain_ = 0.0, phi_hat_max_ = 0.0;
  double t_max_abs_u_ = 0.0, t_max_abs_z1_ = 0.0, t_observed_ = 0.0;
  /// Time with ||ū||_∞ above 1e3, 1e6, 1e9 (between observed instants: the actuation bandwidth the loop asks for).
  std::array<double, 3> u_above_s_{0.0, 0.0, 0.0};
};

class ContainmentLeaderLaw final : public ContinuousLaw {
 public:
  ContainmentLeaderLaw(const ContainmentLeaderSpec& spec, const AgentSetup& setup);

  int state_size() const override { return 2 * q_; }
  std::vector<std::string> state_names() const override;
  Eigen::VectorXd initial_state() const override { return initial_; }
  void evaluate(const LawInputs& in, const Eigen::VectorXd& s, LawRates& out) const override;
  bool has_jacobian() const override { return true; }
  void jacobian(const LawInputs& in, const Eigen::VectorXd& s, LawJacobian& out) const override;

  LawCommunication communication() const override;
  int message_size() const override { return q_; }
  Eigen::VectorXd message(double t, const Eigen::VectorXd& s) const override;
  Eigen::MatrixXd message_jacobian(double t, const Eigen::VectorXd& s) const override;
  int root_count() const override { return trigger_.mode() == EventTrigger::Mode::kEvent ? 1 : 0; }
  void roots(const LawInputs& in, const Eigen::VectorXd& s, Eigen::Ref<Eigen::VectorXd> g) const override;
  bool on_event(const LawInputs& in, Eigen::VectorXd& s, const std::vector<int>& fired, bool initial) override;

  void sample(const LawInputs& in, const Eigen::VectorXd& s, const SampleContext& context) override;
  const Eigen::VectorXd& record() const override { return record_; }
  std::vector<InternalColumn> internal_columns() const override;
  Eigen::VectorXd internals() const override { return internals_; }
  nlohmann::json final_stats() const override { return trigger_.stats_json(); }

 private:
  LeaderReference reference_;
  int q_ = 0;
  Eigen::VectorXd initial_;
  ContinuousEventTrigger trigger_;
  Eigen::VectorXd record_, internals_;
};

}  // namespace resbed::ch6
