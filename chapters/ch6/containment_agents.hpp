/// @file containment_agents.hpp
/// Chapter 6's agent algorithms for the process shells: thin SampledAgent
/// adapters around the pure classes (containment_nussbaum_follower.hpp,
/// containment_leader.hpp). Per lockstep step k (agent_algorithm.hpp):
///
///   on_sample(k, t_k)  follower: y_i(t_k) (the own angles, held) and the last
///                      ψ_j delivered from every in-neighbour (a neighbour
///                      enters the filter once its first value arrived,
///                      thesis-notes row 206); decides the event of t_k on ψ_i(t_k)
///                      (6.13) and computes ū_i(t_k) (6.65);
///                      leader: decides the event of t_k on ψ_j(t_k);
///   driven_actuation() follower: ū_i(t_k) on its one declared actuation
///                      channel (size q); the middlebox applies the faults
///                      (6.3) (`actuator_fault` attacks), the agent never
///                      sees them;
///   advance(k)         CVODE t_k -> t_{k+1} (the pure classes' own integrators);
///   transmission(k)    ψ(t_k) if t_k was an event (delivered in step k + 1:
///                      one step of delay, as the in-process harness).
///
/// Records: follower [η_{i,1}, z_{i,1}, ū_i, β_i, ψ_i, event] (5q + 1);
/// leader [y_j, ẏ_j, ψ_j, event] (3q + 1). Internals: ||ψ̄(t_k)|| before the
/// decision (signal), λ/σ (threshold), event (flag); followers also H_j(β_{i,j})
/// (or s_j) and φ̂_i. final_stats: transmissions, continuous_equivalent
/// (decisions), min_inter_event_s, iota_estimated and
/// inter_event_bound_estimated_s = λ²/(σ² ι̂) (Lemma 6.3.1, estimated from the
/// sample instants, thesis-notes row 217; null with continuous communication);
/// followers also max_abs_u, beta_max, beta_min_j/beta_max_j per element,
/// beta_final_j (at the last sample), max_abs_z1 (|z_{i,1,j}| over the sample
/// instants, per element), max_abs_gain, phi_hat_max.
/// A numeric blow-up throws resbed::SolverError naming the agent, t and the
/// quantity (the agent shell then fails the run).
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "chapters/ch6/ch6_specs.hpp"
#include "chapters/ch6/containment_leader.hpp"
#include "chapters/ch6/containment_nussbaum_follower.hpp"
#include "resbed/sampled_agent.hpp"

namespace resbed::ch6 {

/// The event statistics of final_stats (shared by followers and leaders).
nlohmann::json event_stats_json(const EventTrigger& trigger);

class ContainmentFollowerAgent final : public SampledAgent {
 public:
  /// @pre one declared actuation channel; a sensor with one channel of q = 2
  /// entries (the double pendulum group); throws resbed::Error otherwise.
  ContainmentFollowerAgent(const ContainmentFollowerSpec& spec, const AgentSetup& setup);

  void advance(uint32_t k) override;
  std::optional<Eigen::VectorXd> transmission(uint32_t k) override;
  const Eigen::VectorXd& record() const override { return follower_.record(); }
  std::vector<InternalColumn> internal_columns() const override;
  Eigen::VectorXd internals() const override { return internals_; }
  nlohmann::json final_stats() const override;

 private:
  void on_sample(uint32_t k, double t) override;
  std::vector<ActuationOutput> driven_actuation() const override;

  ContainmentNussbaumFollower follower_;
  std::optional<Eigen::VectorXd> pending_;  ///< ψ_i(t_k) if t_k was an event (decided in on_sample)
  int channel_ = -1;
  Eigen::VectorXd internals_;
  double max_abs_u_ = 0.0, max_abs_gain_ = 0.0, phi_hat_max_ = 0.0;
  Eigen::VectorXd beta_min_, beta_max_, beta_final_, max_abs_z1_;
};

class ContainmentLeaderAgent final : public SampledAgent {
 public:
  ContainmentLeaderAgent(const ContainmentLeaderSpec& spec, const AgentSetup& setup);

  void advance(uint32_t k) override;
  std::optional<Eigen::VectorXd> transmission(uint32_t) override { return std::exchange(pending_, std::nullopt); }
  const Eigen::VectorXd& record() const override { return record_; }
  std::vector<InternalColumn> internal_columns() const override;
  Eigen::VectorXd internals() const override { return internals_; }
  nlohmann::json final_stats() const override { return event_stats_json(leader_.trigger()); }

 private:
  void on_sample(uint32_t k, double t) override;

  ContainmentLeader leader_;
  std::optional<Eigen::VectorXd> pending_;  ///< ψ_j(t_k) if t_k was an event (decided in on_sample)
  Eigen::VectorXd record_, internals_;
};

}  // namespace resbed::ch6
