/// @file lockstep_node.hpp
/// A process of the run written as a reactor: the lockstep state machine of
/// the plant, the middlebox or an agent, driven by the samples it receives.
///
/// The same object runs two ways:
///  - run() (its own process, DDS): join the run, then react to every sample
///    right on the DDS listener thread (Transport::set_handler(), no hand-off
///    to a second thread) or, where the backend cannot, by pumping the inbox;
///    the main thread reports Progress to the coordinator now and then (off
///    the critical path) and fails the node when it has not advanced for
///    twice the step timeout once the run has started (before the
///    coordinator's start command the discovery barrier is the
///    coordinator's to judge: the node waits up to the discovery timeout
///    plus twice the step timeout for it);
///  - as a cooperative task of the inproc scheduler (inproc_scheduler.hpp),
///    which owns the only thread and hands every sample to on_receive()
///    without a thread hand-off or a wake-up.
/// A derived node implements begin(), on_receive(), completed(),
/// waiting_for() and end(); it never blocks. A node that must wait for the
/// wall clock (the plant in real-time mode) says until when (wakeup_at());
/// the driver does the waiting, in a wait that a signal or the stop command
/// ends at once, and then calls on_wakeup().
#pragma once

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <string>

#include "resbed/lockstep.hpp"
#include "resbed/node.hpp"

namespace resbed {

class LockstepNode : public Node {
 public:
  LockstepNode(const NodeContext& context, Role role, int agent_id);
  /// A node with its own name: a process hosting several agents
  /// ("agents-1-8", process_layout.hpp), whose agent_id() is its first.
  LockstepNode(const NodeContext& context, Role role, int agent_id, std::string name);

  /// Process mode: join_run(), begin(), the pump, end() (on every exit path
  /// after the barrier).
  void run() override;

  Role role() const { return role_; }
  int agent_id() const { return agent_id_; }
  const std::string& name() const { return name_; }
  Transport& transport() { return transport_; }

  /// The endpoints this node's participant opens and the matches it waits
  /// for (a process hosting several agents: all of theirs, one writer per topic).
  virtual Endpoints endpoints() const;
  /// The ids whose Ready this node writes once matched: its own (a process
  /// hosting several agents: each of them, in order).
  virtual std::vector<int32_t> ready_ids() const;

  // --- the reactor, called by run() or by the inproc scheduler
  /// After the barrier: open traces.
  virtual void begin() = 0;
  /// Files one received sample and does every step it completes (writing
  /// this node's frames). Throws StopRequested on the stop command.
  virtual void on_receive(const Received& received) = 0;
  /// Steps done so far.
  virtual uint32_t completed() const = 0;
  /// What the node waits for now ("the attacker's frame of step 12").
  virtual std::string waiting_for() const = 0;
  /// Writes the trace rows of every completed step that are still in memory
  /// (CsvTrace::commit() keeps them) to the kernel. Called before every
  /// Progress report, and first by end(): every step that a report or the
  /// stats count as completed is in the traces, also after a crash.
  /// Throws OutputError if a write fails.
  virtual void write_completed_rows() = 0;
  /// Writes the remaining trace rows (write_completed_rows()), then the
  /// node's stats; called once at the end. If the rows cannot be written
  /// it throws before the stats, so the stats never count a step the
  /// traces lack.
  virtual void end() = 0;
  /// The instant this node wants on_wakeup() called, if it waits for the
  /// wall clock now (the release of its next step, realtime_pacing.hpp);
  /// nullopt if it waits only for samples.
  virtual std::optional<std::chrono::steady_clock::time_point> wakeup_at() const { return std::nullopt; }
  /// Called once wakeup_at() has passed: does the steps now due (writing
  /// this node's frames, like on_receive()).
  virtual void on_wakeup() {}
  /// Steps this node finished after their real-time deadline (only a paced
  /// node has deadlines; the others report 0). Goes out with every Progress.
  virtual uint32_t deadline_misses() const { return 0; }

  bool finished() const { return completed() >= steps_; }
  /// Writes the completed rows (write_completed_rows()), then a Progress
  /// sample (a process hosting several agents: one per agent).
  virtual void report_progress();

 protected:
  const Scenario& scenario_;
  Transport& transport_;
  RunPaths paths_;
  uint32_t steps_;

 private:
  void pump();
  void watch_direct();
  void handle(const Received& received) noexcept;
  /// on_receive(), noting the coordinator's start command first.
  void receive(const Received& received);
  /// What both drivers (pump(), watch_direct()) keep between their waits.
  struct Watch {
    std::chrono::steady_clock::time_point last_report, stall_deadline;
    uint32_t last_completed = 0;
    bool started = false;         ///< run_started_ as last seen
    bool final_reported = false;  ///< the Progress of the last step went out
  };
  /// Reports progress (the first report) and starts the watch.
  Watch start_watch();
  /// When the next wait ends at the latest: the next report, the stall
  /// deadline, or the wall-clock instant a paced node waits for.
  std::chrono::steady_clock::time_point wait_end(const Watch& watch) const;
  /// After every wait: the steps a paced node has due, then the stall
  /// deadline (moved on by a step or the start command, else a RunError
  /// past it: twice the step timeout once the run has started, the discovery
  /// timeout on top before it), then Progress when it is due.
  void after_wait(Watch& watch);
  bool run_started_ = false;  ///< the coordinator's start command has arrived
  Role role_;
  int agent_id_;
  std::string name_;
  // Direct delivery: the listener thread runs the reactor, the main thread watches.
  std::mutex mutex_;                 ///< guards the reactor state between the two threads
  std::condition_variable changed_;  ///< finished, stopped or failed
  bool stopped_ = false;
  bool wakeup_changed_ = false;      ///< a sample made the node wait for the clock: the watcher recomputes its wait
  std::exception_ptr failure_;
};

}  // namespace resbed
