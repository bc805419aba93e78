#include "resbed/lockstep_node.hpp"

#include <optional>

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
    pump();
  } catch (const StopRequested&) {
  } catch (...) {
    end();
    throw;
  }
  end();
}

void LockstepNode::report_progress() {
  Progress progress;
  progress.header = make_header(completed(), scenario_.step, node_id_of(role_, agent_id_), completed());
  if (!finished()) progress.waiting = waiting_for();
  transport_.write(Topic::kProgress, progress);
}

// Progress goes out when the last step is done, and otherwise at most every
// progress interval (also while waiting), so the coordinator hears from every
// live process. A node that waits twice the step timeout for its input
// fails on its own: the coordinator, which watches the whole run, normally
// names the culprit first, after one step timeout.
void LockstepNode::pump() {
  using clock = std::chrono::steady_clock;
  const auto timeout = 2 * step_timeout(scenario_.lockstep);
  const auto interval = progress_interval(step_timeout(scenario_.lockstep));
  auto now = clock::now();
  auto last_report = now;
  auto step_deadline = now + timeout;
  uint32_t last_completed = completed();
  report_progress();
  bool final_reported = false;
  for (;;) {
    std::optional<Received> received = transport_.inbox().pop_until(std::min(step_deadline, last_report + interval));
    now = clock::now();
    if (received) {
      on_receive(*received);
      if (completed() != last_completed) {
        last_completed = completed();
        step_deadline = now + timeout;
      }
    } else {
      if (transport_.inbox().closed()) throw StopRequested{};
      if (now >= step_deadline)
        throw RunError(name_ + ": step " + std::to_string(completed()) + ": timed out waiting for " + waiting_for());
    }
    if ((finished() && !final_reported) || now >= last_report + interval) {
      report_progress();
      last_report = now;
      final_reported = finished();
    }
  }
}

}  // namespace resbed
