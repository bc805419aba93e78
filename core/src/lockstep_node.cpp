#include "resbed/lockstep_node.hpp"

#include <cstdlib>
#include <optional>

#include "resbed/csv_trace.hpp"
#include "resbed/errors.hpp"

namespace resbed {

LockstepNode::LockstepNode(const NodeContext& context, Role role, int agent_id)
    : scenario_(context.scenario),
      transport_(context.transport),
      paths_(context.paths),
      steps_(context.scenario.steps()),
      role_(role),
      agent_id_(agent_id),
      name_(node_name(role, agent_id)) {}

void LockstepNode::run() {
  join_run(transport_, role_, agent_id_, scenario_.agent_count(), discovery_timeout(scenario_.lockstep));
  begin();
  try {
    // RESBED_DIRECT_DELIVERY=0 keeps the inbox hand-off (to measure the difference).
    const char* direct = std::getenv("RESBED_DIRECT_DELIVERY");
    if (transport_.supports_direct_delivery() && !(direct != nullptr && std::string(direct) == "0"))
      watch_direct();
    else
      pump();
  } catch (const StopRequested&) {
  } catch (...) {
    // The first failure is the one to report (a full disk fails a trace
    // write first, then the stats); a failure of end() must not replace it.
    try {
      end();
    } catch (const std::exception&) {
    }
    throw;
  }
  end();
}

void LockstepNode::receive(const Received& received) {
  if (received.topic == Topic::kControl && !std::get<StepCommand>(received.message).stop) run_started_ = true;
  on_receive(received);
}

std::chrono::steady_clock::time_point LockstepNode::stall_deadline(std::chrono::steady_clock::time_point now) const {
  const auto deadline = now + 2 * step_timeout(scenario_.lockstep);
  return run_started_ ? deadline : deadline + discovery_timeout(scenario_.lockstep);
}

void LockstepNode::fail_stalled() const {
  if (!run_started_) {
    const auto waited = 2 * step_timeout(scenario_.lockstep) + discovery_timeout(scenario_.lockstep);
    throw RunError(name_ + ": the run did not start: no start command from the coordinator within " +
                   format_double(static_cast<double>(waited.count()) / 1000.0) + " s");
  }
  throw RunError(name_ + ": step " + std::to_string(completed()) + ": timed out waiting for " + waiting_for());
}

void LockstepNode::report_progress() {
  write_completed_rows();  // first: what the report counts is in the traces
  Progress progress;
  progress.header = make_header(completed(), scenario_.step, node_id_of(role_, agent_id_), completed());
  if (!finished()) progress.waiting = waiting_for();
  progress.deadline_misses = deadline_misses();
  transport_.write(Topic::kProgress, progress);
}

// Progress goes out when the last step is done, and otherwise at most every
// progress interval (also while waiting), so the coordinator hears from every
// live process. A node that waits twice the step timeout for its input
// fails on its own: the coordinator, which watches the whole run, normally
// names the culprit first, after one step timeout. Before the start command
// the node waits longer than the coordinator's discovery barrier, which
// names the processes that never became ready.
void LockstepNode::pump() {
  using clock = std::chrono::steady_clock;
  const auto interval = progress_interval(step_timeout(scenario_.lockstep));
  auto now = clock::now();
  auto last_report = now;
  auto step_deadline = stall_deadline(now);
  uint32_t last_completed = completed();
  bool started = run_started_;
  report_progress();
  bool final_reported = false;
  for (;;) {
    // A paced node's next release ends the wait too (the inbox's wait, so a
    // signal, which closes it, ends it at once).
    auto until = std::min(step_deadline, last_report + interval);
    if (const auto wake = wakeup_at(); wake && *wake < until) until = *wake;
    std::optional<Received> received = transport_.inbox().pop_until(until);
    now = clock::now();
    if (received) {
      receive(*received);
    } else if (transport_.inbox().closed()) {
      throw StopRequested{};
    }
    if (const auto wake = wakeup_at(); wake && *wake <= now) {
      on_wakeup();
      now = clock::now();
    }
    if (completed() != last_completed || run_started_ != started) {
      last_completed = completed();
      started = run_started_;
      step_deadline = stall_deadline(now);
    } else if (now >= step_deadline) {
      fail_stalled();
    }
    if ((finished() && !final_reported) || now >= last_report + interval) {
      report_progress();
      last_report = now;
      final_reported = finished();
    }
  }
}

void LockstepNode::handle(const Received& received) noexcept {
  bool wake = false;
  {
    std::lock_guard lock(mutex_);
    if (stopped_ || failure_) return;  // the run is over for this node; the rest is ignored
    try {
      receive(received);
      wake = finished();
      if (wakeup_at()) {  // the watcher waits for the clock now (and does the step)
        wakeup_changed_ = true;
        wake = true;
      }
    } catch (const StopRequested&) {
      stopped_ = true;
      wake = true;
    } catch (...) {
      failure_ = std::current_exception();
      wake = true;
    }
  }
  // Only the last step, a stop, a failure or a wait for the clock (real
  // time) wake the main thread, never an ordinary step.
  if (wake) changed_.notify_one();
}

// The main thread of a node under direct delivery: it wakes every progress
// interval (or when the node finished, stopped, failed or waits for the
// clock), reports progress, does the steps a paced node has due, and fails
// the node when it has not advanced for twice the step timeout.
void LockstepNode::watch_direct() {
  using clock = std::chrono::steady_clock;
  const auto interval = progress_interval(step_timeout(scenario_.lockstep));
  std::unique_lock lock(mutex_);
  report_progress();
  auto last_report = clock::now();
  lock.unlock();
  transport_.set_handler([this](const Received& received) { handle(received); });
  // On every way out: no listener may call into this node any more (the
  // reset waits for a running handler; the node lock must not be held then).
  struct Detach {
    Transport& transport;
    std::unique_lock<std::mutex>& lock;
    ~Detach() {
      if (lock.owns_lock()) lock.unlock();
      transport.set_handler(nullptr);
    }
  } detach{transport_, lock};
  lock.lock();
  uint32_t last_completed = completed();
  bool started = run_started_;
  auto step_deadline = stall_deadline(clock::now());
  bool final_reported = false;
  for (;;) {
    auto until = last_report + interval;
    if (const auto wake = wakeup_at(); wake && *wake < until) until = *wake;
    changed_.wait_until(lock, until, [&] {
      return stopped_ || failure_ || (finished() && !final_reported) || wakeup_changed_;
    });
    wakeup_changed_ = false;
    if (failure_) std::rethrow_exception(failure_);
    if (stopped_) throw StopRequested{};
    auto now = clock::now();
    if (transport_.inbox().closed()) throw StopRequested{};  // a signal
    // The steps a paced node has due now, on this thread (the listener
    // threads stay free for the stop command).
    if (const auto wake = wakeup_at(); wake && *wake <= now) {
      on_wakeup();
      now = clock::now();
    }
    if (completed() != last_completed || run_started_ != started) {
      last_completed = completed();
      started = run_started_;
      step_deadline = stall_deadline(now);
    } else if (now >= step_deadline) {
      fail_stalled();
    }
    if ((finished() && !final_reported) || now >= last_report + interval) {
      report_progress();
      last_report = now;
      final_reported = finished();
    }
  }
}

}  // namespace resbed
