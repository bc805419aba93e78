/// @file agent_algorithm.hpp
/// What the agent process shell (agents/agent_node.cpp) drives: one agent's
/// estimator and/or controller and its communication policy, as a pure
/// object (no DDS, no clock, no I/O). The shell owns the lockstep protocol,
/// the traces and the acknowledgements; the algorithm owns the equations and
/// decides what to send, when, and what to actuate.
///
/// Per lockstep step k (sim time t_k = k h) the shell calls, in this order:
///   1. update(inputs)      the step's deliveries at t_k: fresh measurement
///                          samples, neighbour values, and the outcomes of the
///                          own transmissions whose acknowledgement round trip
///                          ended now (a transmission of step s is acknowledged
///                          in step s + 2 at the earliest; an ack not back by
///                          then counts as lost: this is how an agent learns
///                          about DoS, never from the attack schedule). The
///                          algorithm makes every decision of t_k here
///                          (switches, alarms, the control input u_k);
///   2. record(), internals()   recorded at t_k (const, no side effects);
///   3. actuation()         u_k, sent on the agent's actuation links through
///                          the middlebox and held by the plant on [t_k, t_{k+1});
///   4. advance(k)          integrate from t_k to t_{k+1} with the held inputs
///                          (u_k included);
///   5. transmission(k)     the value to send to the out-neighbours now
///                          (computed at t_{k+1}, delivered in step k + 1), or nothing.
/// At the end of the run (or when it is stopped) the shell asks final_stats().
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace resbed {

/// One sensor channel delivered at t_k (a fresh sample; a dropped one is absent).
struct MeasurementSample {
  int channel = 0;  ///< 0-based channel of the agent's own sensor
  Eigen::VectorXd values;
};

/// A value an in-neighbour transmitted in step k - 1 (or earlier, if delayed),
/// delivered at t_k.
struct NeighbourSample {
  int from = 0;  ///< sender agent id
  Eigen::VectorXd values;
};

/// Whether the own transmission of step `sent_step` reached every out-neighbour.
struct TransmissionOutcome {
  uint32_t sent_step = 0;
  bool acknowledged = false;
};

/// Everything an agent receives in step k, in canonical order (channels
/// ascending, senders ascending), so that arrival order never matters.
struct StepInputs {
  uint32_t k = 0;
  double t = 0.0;  ///< t_k = k h [s]
  std::vector<MeasurementSample> measurements;
  std::vector<NeighbourSample> messages;
  std::vector<TransmissionOutcome> outcomes;

  /// Builders (tests, shells): the step and its time, then append a
  /// delivery (keeping the canonical order is the caller's business).
  StepInputs& at(uint32_t step, double time) {
    k = step;
    t = time;
    return *this;
  }
  StepInputs& measure(int channel, Eigen::VectorXd values) {
    measurements.push_back({channel, std::move(values)});
    return *this;
  }
  StepInputs& from(int sender, Eigen::VectorXd values) {
    messages.push_back({sender, std::move(values)});
    return *this;
  }
  StepInputs& outcome(uint32_t sent_step, bool acknowledged) {
    outcomes.push_back({sent_step, acknowledged});
    return *this;
  }
};

/// u_k of one actuation channel, held by the plant on [t_k, t_{k+1}).
struct ActuationOutput {
  int channel = 0;  ///< plant input channel (declared in the agent's `actuations:`)
  Eigen::VectorXd value;
};

/// What an internal diagnostic column is, so that reports pick their figures
/// without guessing column names.
enum class InternalRole {
  kSignal,     ///< a continuous quantity (a residue, an adaptive estimate, a control signal)
  kThreshold,  ///< a level a signal column is compared with (`paired_with` names it)
  kFlag,       ///< 0/1 per step (an alarm, an event instant, a mode); `paired_with`: the threshold it shades
  kLevel,      ///< a small integer per step (a stage, a mode index)
};
const char* to_string(InternalRole role);

struct InternalColumn {
  std::string name;
  InternalRole role = InternalRole::kSignal;
  /// kThreshold: the signal column it bounds; kFlag: the threshold column
  /// whose figure it shades (the flag is up where the comparison matters).
  /// May be empty.
  std::string paired_with;
};

class AgentAlgorithm {
 public:
  virtual ~AgentAlgorithm() = default;

  /// Files the deliveries of t_k and makes the decisions of t_k.
  virtual void update(const StepInputs& inputs) = 0;

  /// The recorded vector (traces/estimate_agent_<i>.csv). For an agent kind
  /// that estimates the plant state, its first n_x entries are xhat_i.
  virtual const Eigen::VectorXd& record() const = 0;
  /// Extra per-step diagnostics (traces/internals_agent_<i>.csv); empty: none.
  virtual std::vector<InternalColumn> internal_columns() const { return {}; }
  virtual Eigen::VectorXd internals() const { return {}; }

  /// u_k for the channels this agent drives (after update()). Channels the
  /// agent declares but does not drive here are sent their nominal value.
  virtual std::vector<ActuationOutput> actuation() const { return {}; }

  /// Integrates from t_k to t_{k+1}.
  virtual void advance(uint32_t k) = 0;
  /// After advance(k): the value to send to every out-neighbour, or nothing.
  virtual std::optional<Eigen::VectorXd> transmission(uint32_t k) = 0;

  /// Final figures merged into stats/agent-<i>.json (and summary.json agents[]).
  virtual nlohmann::json final_stats() const { return nlohmann::json::object(); }
};

}  // namespace resbed
