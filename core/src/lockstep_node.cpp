#include "resbed/lockstep_node.hpp"

#include <algorithm>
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

LockstepNode::LockstepNode(const NodeContext& context, Role role, int agent_id, std::string name)
    : LockstepNode(context, role, agent_id) {
  name_ = std::move(name);
}

Endpoints LockstepNode::endpoints() const {
  const ProcessLayout layout(scenario_.agent_count(), scenario_.deployment.processes);
  // An agent node (K = 1) is its own group; a middlebox is given its number as agent_id.
  const int index = role_ == Role::kAgent ? layout.group_of(agent_id_) : role_ == Role::kAttacker ? std::max(agent_id_, 1) : 0;
  return endpoints_in(layout, role_, index);
}

std::vector<int32_t> LockstepNode::ready_ids() const { return {node_id_of(role_, agent_id_)}; }

void LockstepNode::run() {
  const Endpoints own = endpoints();
  transport_.open(own.writes, own.reads);
  finish_join(transport_, own, ready_ids(), discovery_timeout(scenario_.lockstep));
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

namespace {
/// The stall deadline from `now`: twice the step timeout once the run has
/// started, before it the discovery timeout on top.
std::chrono::steady_clock::time_point stall_deadline(const LockstepSpec& lockstep, bool started,
                                                     std::chrono::steady_clock::time_point now) {
  const auto deadline = now + 2 * step_timeout(lockstep);
  return started ? deadline : deadline + discovery_timeout(lockstep);
}
}  // namespace

LockstepNode::Watch LockstepNode::start_watch() {
  report_progress();
  Watch watch;
  watch.last_report = std::chrono::steady_clock::now();
  watch.started = run_started_;
  watch.last_completed = completed();
  watch.stall_deadline = stall_deadline(scenario_.lockstep, run_started_, watch.last_report);
  return watch;
}

std::chrono::steady_clock::time_point LockstepNode::wait_end(const Watch& watch) const {
  auto until = std::min(watch.stall_deadline, watch.last_report + progress_interval(step_timeout(scenario_.lockstep)));
  if (const auto wake = wakeup_at(); wake && *wake < until) until = *wake;
  return until;
}

void LockstepNode::after_wait(Watch& watch) {
  auto now = std::chrono::steady_clock::now();
  if (const auto wake = wakeup_at(); wake && *wake <= now) {
    on_wakeup();
    now = std::chrono::steady_clock::now();
  }
  if (completed() != watch.last_completed || run_started_ != watch.started) {
    watch.last_completed = completed();
    watch.started = run_started_;
    watch.stall_deadline = stall_deadline(scenario_.lockstep, run_started_, now);
  } else if (now >= watch.stall_deadline) {
    if (!run_started_) {
      const auto waited = 2 * step_timeout(scenario_.lockstep) + discovery_timeout(scenario_.lockstep);
      throw RunError(name_ + ": the run did not start: no start command from the coordinator within " +
                     format_double(static_cast<double>(waited.count()) / 1000.0) + " s");
    }
    throw RunError(name_ + ": step " + std::to_string(completed()) + ": timed out waiting for " + waiting_for());
  }
  if ((finished() && !watch.final_reported) || now >= watch.last_report + progress_interval(step_timeout(scenario_.lockstep))) {
    report_progress();
    watch.last_report = now;
    watch.final_reported = finished();
  }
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
  Watch watch = start_watch();
  for (;;) {
    // A paced node's next release ends the wait too (the inbox's wait, so a
    // signal, which closes it, ends it at once).
    if (std::optional<Received> received = transport_.inbox().pop_until(wait_end(watch)))
      receive(*received);
    else if (transport_.inbox().closed())
      throw StopRequested{};
    after_wait(watch);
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
  std::unique_lock lock(mutex_);
  Watch watch = start_watch();
  lock.unlock();
  transport_.set_handler([this](const Received& received) { handle(received); },
                         [this](std::exception_ptr failure) {
                           {
                             std::lock_guard failed(mutex_);
                             if (!failure_) failure_ = std::move(failure);
                           }
                           changed_.notify_one();
                         });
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
  for (;;) {
    changed_.wait_until(lock, wait_end(watch), [&] {
      return stopped_ || failure_ || (finished() && !watch.final_reported) || wakeup_changed_;
    });
    wakeup_changed_ = false;
    if (failure_) std::rethrow_exception(failure_);
    if (stopped_) throw StopRequested{};
    if (transport_.inbox().closed()) throw StopRequested{};  // a signal
    // The steps a paced node has due now run on this thread (the listener
    // threads stay free for the stop command).
    after_wait(watch);
  }
}

}  // namespace resbed
