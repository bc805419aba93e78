/// @file agent_estimator.hpp
/// What the agent process shell (agent_node.cpp) drives: one agent's
/// estimator and its communication policy, as a pure object (no DDS, no
/// clock, no I/O). The shell owns the lockstep protocol, the traces and the
/// acknowledgements; the estimator owns the equations and decides what to
/// send and when.
///
/// Per lockstep step k (sim time t_k = k h) the shell calls, in this order:
///   1. set_measurement(y)           the latest delivered (held) measurement,
///                                   once every sensor channel has been delivered at least once;
///   2. receive(j, value)            for every neighbour value delivered at t_k;
///   3. transmission_outcome(s, ok)  for the own transmission made in step s = k - 2:
///                                   ok = every out-neighbour acknowledged it. Acks
///                                   travel back through the middlebox, so a
///                                   transmission of step s is acknowledged in step
///                                   s + 2 at the earliest; an ack not there by then
///                                   counts as lost (this is how an agent learns
///                                   about DoS: never from the attack schedule);
///   4. estimate(), internals()      recorded at t_k;
///   5. advance(k)                   integrate from t_k to t_{k+1} with the held inputs;
///   6. transmission(k)              the value to send to the out-neighbours now
///                                   (computed at t_{k+1}, delivered in step k + 1), or nothing.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "resbed/scenario.hpp"

namespace resbed {

class AgentEstimator {
 public:
  virtual ~AgentEstimator() = default;

  /// Latest delivered measurement y_i (stacked channels), held until replaced.
  virtual void set_measurement(const Eigen::VectorXd& y) = 0;
  /// A value transmitted by in-neighbour `from`, delivered now; held until replaced.
  virtual void receive(int from, const Eigen::VectorXd& value) = 0;
  /// Whether this agent's transmission of step `sent_step` reached every out-neighbour.
  virtual void transmission_outcome(uint32_t sent_step, bool acknowledged) {
    (void)sent_step;
    (void)acknowledged;
  }
  /// Integrates from t_k to t_{k+1}.
  virtual void advance(uint32_t k) = 0;
  /// After advance(k): the value to send to every out-neighbour, or nothing.
  virtual std::optional<Eigen::VectorXd> transmission(uint32_t k) = 0;

  /// The recorded estimate; its first n_x entries are xhat_i.
  virtual const Eigen::VectorXd& estimate() const = 0;
  /// Names and current values of extra per-step diagnostics
  /// (traces/internals_agent_<i>.csv); empty: no such trace.
  virtual std::vector<std::string> internal_names() const { return {}; }
  virtual Eigen::VectorXd internals() const { return {}; }
  /// Final figures merged into stats/agent-<i>.json (and summary.json agents[]).
  virtual nlohmann::json final_stats() const { return nlohmann::json::object(); }
};

/// The estimator the scenario asks for agent `agent_id` (AgentSpec::estimator).
std::unique_ptr<AgentEstimator> make_estimator(const Scenario& scenario, int agent_id);

}  // namespace resbed
