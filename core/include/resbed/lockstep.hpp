/// @file lockstep.hpp
/// The lockstep logical-time protocol (docs/lockstep.md). Logical time only:
/// no process reads the wall clock to decide anything about the simulation;
/// wall time is used solely for timeouts that fail a run.
///
/// Per step k (t_k = k h):
///  1. the coordinator writes StepCommand{k};
///  2. the plant consumes the actuation delivered for step k (computed by the
///     agents in step k-1), integrates [t_{k-1}, t_k), writes the
///     measurements sampled at t_k and StepAck{k};
///  3. the middlebox forwards those measurements and reports to each agent
///     how many samples it delivered for step k (measurements of step k and
///     agent messages of step k-1);
///  4. each agent consumes its complete delivery set, records, computes, and
///     writes its messages (delivered in k+1), actuation (held by the plant
///     on [t_k, t_{k+1})) and StepAck{k};
///  5. once every agent acknowledged, the middlebox forwards their samples,
///     reports to the plant, and acknowledges;
///  6. the coordinator opens k+1 once all N+2 acknowledgements are in.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "resbed/messages.hpp"
#include "resbed/scenario.hpp"
#include "resbed/transport.hpp"

namespace resbed {

enum class Role { kCoordinator, kPlant, kAgent, kAttacker };

/// Header of a sample written in step k by `sender`: sim_time = k h.
Header make_header(uint32_t step, double step_size, int32_t sender, uint32_t delivery_step);

/// The scenario's lockstep timeouts as durations (wall time).
std::chrono::milliseconds step_timeout(const LockstepSpec& spec);
std::chrono::milliseconds discovery_timeout(const LockstepSpec& spec);

/// "plant", "agent-3", "attacker", "coordinator".
std::string node_name(Role role, int agent_id = 0);
/// Node id on the wire (messages.hpp node_id).
int32_t node_id_of(Role role, int agent_id = 0);
/// Human name of a node id ("agent-3", "plant", ...).
std::string node_name_of_id(int32_t id);

/// Topics a role writes and reads, and the matches it must see before it
/// declares itself ready. Counts are lower bounds on remote endpoints.
struct Endpoints {
  std::vector<TopicKey> writes;
  std::vector<TopicKey> reads;
  MatchExpectation expect;
};
Endpoints endpoints_for(Role role, int agent_count);
/// The endpoints of agent `agent_id`: its delivered topics are its own.
Endpoints endpoints_for_agent(int agent_id, int agent_count);

/// Opens the role's endpoints, waits until they are matched, then writes
/// its Ready sample (the discovery barrier, see Coordinator::wait_ready).
void join_run(Transport& transport, Role role, int agent_id, int agent_count,
              std::chrono::milliseconds timeout);

/// Thrown inside a node loop when the run is stopped (stop command or
/// closed inbox); the node then flushes its traces and exits cleanly.
struct StopRequested {};

/// Blocks on the transport inbox until `deadline`; throws RunError(what)
/// on timeout and StopRequested if the inbox was closed.
Received receive_or_fail(Transport& transport, std::chrono::steady_clock::time_point deadline,
                         const std::string& what);

/// Collects the link samples a receiver is owed for each delivery step and
/// says when a step's set is complete: the DeliveryReport of that step has
/// arrived and as many samples as it announces.
class DeliveryCollector {
 public:
  explicit DeliveryCollector(int32_t receiver) : receiver_(receiver) {}

  /// Files a received sample if it is addressed to this receiver; returns
  /// true if it was a link sample or report for us.
  bool accept(const Received& received);

  bool complete(uint32_t step) const;

  struct StepSet {
    std::vector<Measurement> measurements;  ///< sorted by (sensor, channel)
    std::vector<AgentMessage> messages;     ///< sorted by (sender, kind, step)
    std::vector<Actuation> actuations;      ///< sorted by channel
  };
  /// Removes and returns the complete set of `step`, in canonical order so
  /// that arrival order never influences results.
  StepSet take(uint32_t step);

 private:
  int32_t receiver_;
  std::map<uint32_t, DeliveryReport> reports_;
  std::map<uint32_t, StepSet> pending_;
};

/// The coordinator: runs the barrier, then opens steps one by one.
class Coordinator {
 public:
  struct Progress {
    uint32_t step;
    uint32_t steps;
    double sim_time;
  };
  using ProgressFn = std::function<void(const Progress&)>;

  Coordinator(Transport& transport, int agent_count, double step_size, uint32_t steps,
              std::chrono::milliseconds step_timeout);

  /// Waits for the Ready sample of every process (plant, attacker, agents).
  /// Throws RunError naming the processes that never became ready.
  void wait_ready(std::chrono::milliseconds timeout);

  /// Runs every step. Returns the number of completed steps (== steps on
  /// success). Throws RunError naming the silent process on a step timeout
  /// and StopRequested if the inbox was closed (Ctrl-C, child death).
  uint32_t run(const ProgressFn& progress);

  /// Tells every process that the run is over (idempotent).
  void stop();

  uint32_t completed_steps() const { return completed_; }

 private:
  Transport& transport_;
  int agent_count_;
  double step_size_;
  uint32_t steps_;
  std::chrono::milliseconds step_timeout_;
  uint32_t completed_ = 0;
  bool stopped_ = false;
};

/// All process ids of a run except the coordinator, in canonical order.
std::vector<int32_t> process_ids(int agent_count);

}  // namespace resbed
