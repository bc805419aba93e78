/// @file lockstep.hpp
/// The lockstep logical-time protocol (docs/lockstep.md). Logical time only:
/// no process reads the wall clock to decide anything about the simulation;
/// wall time is used solely for timeouts that fail a run and for progress
/// reports.
///
/// Link samples travel in step frames (messages.hpp StepFrame): one DDS
/// sample per sender, receiver and phase. Per step k (t_k = k h):
///  1. the plant consumes its delivered frame of step k (the actuation the
///     agents computed in step k-1; nothing for k = 0), integrates
///     [t_{k-1}, t_k), and writes one frame with every measurement sampled at
///     t_k (a plant that runs ahead: one frame for several steps, below);
///  2. the middlebox decides on every measurement of that frame and writes
///     each agent i its delivered frame of step k: the measurements and the
///     agent messages delivered to i for step k;
///  3. each agent consumes its frame, records, computes, and writes one
///     frame with its messages (delivered in k+1) and actuation (held by the
///     plant on [t_k, t_{k+1}));
///  4. once it holds the frames of all N agents, the middlebox decides on
///     their samples and writes the plant its delivered frame of step k+1.
/// Every process advances as soon as its input of a step is complete. The
/// coordinator only starts the run, watches the processes' Progress reports
/// (off the critical path) and stops the run.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "resbed/messages.hpp"
#include "resbed/process_layout.hpp"
#include "resbed/scenario.hpp"
#include "resbed/transport.hpp"

namespace resbed {

enum class Role { kCoordinator, kPlant, kAgent, kAttacker };

/// Header of a sample written in step k by `sender`: sim_time = k h.
Header make_header(uint32_t step, double step_size, int32_t sender, uint32_t delivery_step);

/// The scenario's lockstep timeouts as durations (wall time).
std::chrono::milliseconds step_timeout(const LockstepSpec& spec);
std::chrono::milliseconds discovery_timeout(const LockstepSpec& spec);
/// How often a process reports its progress while it runs or waits:
/// step_timeout / 20, between 1 ms and 100 ms.
std::chrono::milliseconds progress_interval(std::chrono::milliseconds step_timeout);

/// "plant", "agent-3", "attacker", "coordinator" (a split middlebox m > 1,
/// given as `agent_id`: "attacker-<m>", process_layout.hpp).
std::string node_name(Role role, int agent_id = 0);
/// Node id on the wire (messages.hpp node_id; middlebox m: kAttacker + m - 1).
int32_t node_id_of(Role role, int agent_id = 0);
/// Human name of a node id ("agent-3", "plant", ...).
std::string node_name_of_id(int32_t id);

/// The participant (node_name) that alone writes `message` on `topic` in a
/// run: the coordinator its commands, the middlebox ("attacker") every
/// delivered frame, and the plant, an agent or any process its own sent
/// frames, progress and Ready (the one of header.sender). The DDS backends
/// refuse a sample from any other writer (TransportOptions::legitimate_writer).
std::string legitimate_writer(const TopicKey& topic, const AnyMessage& message);
/// legitimate_writer() of a run whose agents are grouped (process_layout.hpp):
/// an agent's frames, progress and Ready come from the participant of the
/// process hosting it ("agents-1-8"). Equals legitimate_writer() for K = 1.
WriterRule legitimate_writer_of(const ProcessLayout& layout);
/// The participants of a run (the coordinator and layout.process_names()):
/// the only ones whose endpoints count as a node's matches
/// (TransportOptions::run_participants).
std::set<std::string> run_participant_names(const ProcessLayout& layout);

/// Topics a role writes and reads, and the matches it must see before it
/// declares itself ready. Counts are lower bounds on remote endpoints.
struct Endpoints {
  std::vector<TopicKey> writes;
  std::vector<TopicKey> reads;
  MatchExpectation expect;
};
/// `agent_processes`: the processes the agents run in (process_layout.hpp;
/// 0: one per agent), which is how many participants write sent frames.
Endpoints endpoints_for(Role role, int agent_count, int agent_processes = 0);
/// The endpoints of agent `agent_id`: its delivered topic is its own.
Endpoints endpoints_for_agent(int agent_id, int agent_count);
/// endpoints_for_agent() for agents, endpoints_for() otherwise.
Endpoints endpoints_of(Role role, int agent_id, int agent_count, int agent_processes = 0);
/// The endpoints of any process of a grouped and split run: `role` with its
/// `index` (an agent group 1.., a middlebox 1..; 0 for the plant and the
/// coordinator). The plant and the agents write their sent frames to every
/// middlebox; middlebox m writes the delivered topics of the receivers it
/// owns. Equals endpoints_of() for K = 1 and M = 1.
Endpoints endpoints_in(const ProcessLayout& layout, Role role, int index);
/// Every process id of a layout except the coordinator, in canonical order
/// (the plant, agents, middleboxes).
std::vector<int32_t> process_ids(const ProcessLayout& layout);
/// The endpoints of a process hosting the agents `agent_ids` on one
/// participant: one writer per topic, every hosted agent's delivered topic.
Endpoints endpoints_for_agents(const std::vector<int>& agent_ids, int agent_count);

/// Opens the role's endpoints, waits until they are matched, then writes
/// its Ready sample (the discovery barrier, see Coordinator::wait_ready).
void join_run(Transport& transport, Role role, int agent_id, int agent_count,
              std::chrono::milliseconds timeout, int agent_processes = 0);
/// The second half of join_run (after Transport::open): wait for the
/// matches, then write Ready. The inproc scheduler opens every node first.
void finish_join(Transport& transport, const Endpoints& endpoints, Role role, int agent_id,
                 std::chrono::milliseconds timeout);
/// finish_join() writing one Ready per id of `ready_ids` (a process hosting
/// several agents: each of them; the coordinator: none).
void finish_join(Transport& transport, const Endpoints& endpoints, const std::vector<int32_t>& ready_ids,
                 std::chrono::milliseconds timeout);

/// A plant without input channels that is not paced in real time needs
/// nothing of the agents, so it runs ahead (docs/lockstep.md, "A plant
/// without inputs"):
///  - its step k waits only for its delivered frame of step k -
///    kPlantLookahead (every frame is still consumed, and must be empty);
///  - it sends the measurements of up to kPlantBatch steps in one frame: a
///    frame is full, or it goes out as soon as the plant cannot take its
///    next step;
///  - the middlebox sends it one delivered frame per kPlantBatch delivery
///    steps (the last one may cover fewer), once all of them are ready.
/// kPlantLookahead >= kPlantBatch is what keeps this free of deadlock: a
/// plant stopped at its lookahead has sent the measurements of
/// kPlantLookahead steps beyond its last frame, enough for the agents to
/// complete the kPlantBatch steps its next frame waits for. Both the plant
/// and the middlebox decide it with plant_runs_ahead(), so both must be
/// told about --realtime (the launcher gives it to both).
inline constexpr uint32_t kPlantLookahead = 8;
inline constexpr uint32_t kPlantBatch = 4;
static_assert(kPlantLookahead >= kPlantBatch, "a plant that runs ahead must cover a whole frame of the middlebox's");
bool plant_runs_ahead(const Scenario& scenario, bool paced_in_real_time);

/// The rule that settles a plant's early frame (docs/lockstep.md, "It sends
/// the speculated measurements early"): every actuation `delivered` to the
/// plant for the frame's step carries, bit for bit, the value its channel
/// has in `assumed` (the early frame's actuations). The plant and the
/// middlebox both decide with this one function, so they cannot disagree on
/// whether the early frame was taken.
bool delivery_keeps_inputs(const std::vector<Actuation>& delivered, const std::vector<Actuation>& assumed);

/// Thrown inside a node loop when the run is stopped (stop command or
/// closed inbox); the node then flushes its traces and exits cleanly.
struct StopRequested {};

/// The delivered frames of one receiver, by delivery step. A step's input
/// set is complete when its frame has arrived (the frame is its own count).
class DeliveryCollector {
 public:
  explicit DeliveryCollector(int32_t receiver) : receiver_(receiver) {}

  /// Files a received sample if it is a delivered frame addressed to this
  /// receiver; returns true if it was. A frame that covers several steps
  /// (StepFrame::steps) is filed as one frame per step, each sample under
  /// its delivery step. A second frame for the same step, a frame that
  /// covers no step or more than kPlantBatch, or a sample outside the steps
  /// of its frame is a protocol error (RunError).
  bool accept(const Received& received);

  bool complete(uint32_t step) const { return frames_.contains(step); }

  struct StepSet {
    std::vector<Measurement> measurements;  ///< sorted by (sensor, channel, step)
    std::vector<AgentMessage> messages;     ///< sorted by (sender, kind, step, acked_step)
    std::vector<Actuation> actuations;      ///< sorted by (channel, sender, step)
  };
  /// Removes and returns the set of `step` (empty if it never arrived), in
  /// canonical order so that arrival order never influences results.
  StepSet take(uint32_t step);

 private:
  int32_t receiver_;
  std::map<uint32_t, StepFrame> frames_;
};

/// The coordinator: runs the barrier, starts the run, watches progress.
///
/// It is off the critical path: processes advance on their own inputs and
/// report Progress to it now and then. A step "does not complete" when the
/// least progressed process has not advanced for step_timeout; the error
/// names the processes that fell silent (no report for half the step
/// timeout), or else those stuck at that step and what they wait for.
///
/// Two drivers share one state: the blocking wait_ready()/run() of a
/// launcher with its own thread (DDS transports), and on_receive()/poll()
/// for the inproc scheduler, which owns the only thread.
class Coordinator {
 public:
  struct Progress {
    uint32_t step;
    uint32_t steps;
    double sim_time;
    uint32_t deadline_misses = 0;  ///< the most any process has reported (real-time mode)
  };
  using ProgressFn = std::function<void(const Progress&)>;

  /// `middleboxes`: the middlebox processes (process_layout.hpp), each its own Ready and Progress.
  Coordinator(Transport& transport, int agent_count, double step_size, uint32_t steps,
              std::chrono::milliseconds step_timeout, int middleboxes = 1);

  /// Waits for the Ready sample of every process (plant, attacker, agents).
  /// Throws RunError naming the processes that never became ready.
  void wait_ready(std::chrono::milliseconds timeout);

  /// Starts the run and watches it to its end. Returns the number of
  /// completed steps (== steps on success). Throws RunError naming the
  /// silent process on a step timeout and StopRequested if the inbox was
  /// closed (Ctrl-C, child death).
  uint32_t run(const ProgressFn& progress);

  /// Tells every process that the run is over (idempotent).
  void stop();

  /// Steps every process has completed, as far as their Progress reports
  /// have arrived (this lags the processes by up to a progress interval).
  uint32_t completed_steps() const { return completed_; }

  /// Steps the process `id` (plant, attacker or agent) last reported as
  /// completed; 0 before its first report or for an unknown id.
  uint32_t completed_by(int32_t id) const;

  /// The most deadline misses any process has reported (real-time mode).
  uint32_t deadline_misses() const { return deadline_misses_; }

  // --- the reactive core (used by run(), and directly by the inproc scheduler)
  /// Files a Ready or Progress sample; calls `progress` when the run advanced.
  void on_receive(const Received& received, const ProgressFn& progress);
  bool all_ready() const { return waiting_ready_.empty(); }
  /// Writes the start command (once every process is ready).
  void start();
  bool started() const { return started_; }
  /// Every process has reported all steps.
  bool done() const { return completed_ == steps_; }
  /// Throws RunError if the run has not advanced for step_timeout.
  void check_stall(std::chrono::steady_clock::time_point now) const;
  /// The failure message of a stall now (names the processes).
  std::string stall_message(std::chrono::steady_clock::time_point now, const std::string& why) const;

 private:
  struct Seen {
    uint32_t completed = 0;
    std::string waiting;
    std::chrono::steady_clock::time_point heard{};
  };
  Transport& transport_;
  int agent_count_;
  double step_size_;
  uint32_t steps_;
  std::chrono::milliseconds step_timeout_;
  std::map<int32_t, Seen> seen_;  ///< per process id
  std::map<int32_t, bool> waiting_ready_;
  uint32_t completed_ = 0;
  uint32_t deadline_misses_ = 0;  ///< the most any process has reported
  std::chrono::steady_clock::time_point advanced_{};  ///< when completed_ last changed (or the start)
  bool started_ = false;
  bool stopped_ = false;
};

/// All process ids of a run except the coordinator, in canonical order.
std::vector<int32_t> process_ids(int agent_count);

}  // namespace resbed
