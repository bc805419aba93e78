/// @file inproc_scheduler.hpp
/// Runs every node of an inproc run as a cooperative task on the calling
/// thread: no thread per node, no hand-off or wake-up per sample. The
/// scheduler hands each queued sample to its node's on_receive() (which does
/// every step it completes and writes its frames into the other nodes'
/// inboxes), round-robin, until every node has done every step.
///
/// Results cannot depend on the order of the hand-offs: each node consumes
/// complete input sets in canonical order (docs/lockstep.md), exactly as in a
/// run with one thread or process per node.
///
/// A run in which no node can advance and no sample is queued is a protocol
/// deadlock: it fails at once, naming what every unfinished node waits for.
/// Closing the coordinator's inbox (Ctrl-C) stops the run between two
/// samples, and ends a wait for the wall clock (real-time mode) at once.
#pragma once

#include <chrono>
#include <vector>

#include "resbed/lockstep.hpp"
#include "resbed/lockstep_node.hpp"

namespace resbed {

class InprocScheduler {
 public:
  /// `nodes` and `coordinator` talk over one InprocBus; none is joined yet.
  InprocScheduler(std::vector<LockstepNode*> nodes, Transport& coordinator_transport, Coordinator& coordinator);

  /// Joins every node and the coordinator (the discovery barrier), runs
  /// every step, stops the nodes and calls their end(). Throws RunError
  /// ("<node> failed: ...", a deadlock) and StopRequested (inbox closed);
  /// end() is called for every node that began, on every exit path.
  /// `layout`: the run's processes (process_layout.hpp), which the
  /// coordinator's matches count.
  void run(const ProcessLayout& layout, const Coordinator::ProgressFn& progress);

  /// When the barrier was passed and step 0 started (the lockstep's own wall time starts here).
  std::chrono::steady_clock::time_point started_at() const { return started_at_; }

 private:
  /// Delivers every queued sample once; returns how many it delivered.
  std::size_t deliver_all(const Coordinator::ProgressFn& progress);
  /// With nothing to deliver: if a node waits for the wall clock (a paced
  /// plant), waits until the earliest wakeup_at() on the coordinator's inbox
  /// (which a signal closes: StopRequested at once), then wakes the nodes
  /// that are due. False if no node waits for the clock.
  bool wait_for_the_clock(const Coordinator::ProgressFn& progress);
  void end_all() noexcept;

  std::vector<LockstepNode*> nodes_;
  std::vector<bool> begun_;
  Transport& coordinator_transport_;
  Coordinator& coordinator_;
  std::chrono::steady_clock::time_point started_at_{};
};

}  // namespace resbed
