#include "inproc/inproc_scheduler.hpp"

#include <chrono>
#include <optional>
#include <string>

#include "resbed/errors.hpp"

namespace resbed {

InprocScheduler::InprocScheduler(std::vector<LockstepNode*> nodes, Transport& coordinator_transport,
                                 Coordinator& coordinator)
    : nodes_(std::move(nodes)),
      begun_(nodes_.size(), false),
      coordinator_transport_(coordinator_transport),
      coordinator_(coordinator) {}

namespace {
std::optional<Received> try_pop(Transport& transport) {
  return transport.inbox().pop_until(std::chrono::steady_clock::time_point::min());
}
}  // namespace

std::size_t InprocScheduler::deliver_all(const Coordinator::ProgressFn& progress) {
  std::size_t delivered = 0;
  if (coordinator_transport_.inbox().closed()) throw StopRequested{};
  while (std::optional<Received> received = try_pop(coordinator_transport_)) {
    coordinator_.on_receive(*received, progress);
    ++delivered;
  }
  for (LockstepNode* node : nodes_) {
    while (std::optional<Received> received = try_pop(node->transport())) {
      const uint32_t before = node->completed();
      try {
        node->on_receive(*received);
        // The coordinator hears of every 64th step the moment it is done (no
        // wall clock needed here); the report writes the node's rows first.
        if (node->completed() != before && (node->finished() || node->completed() % 64 == 0)) node->report_progress();
      } catch (const StopRequested&) {
        throw;
      } catch (const std::exception& e) {
        throw RunError(node->name() + " failed: " + e.what());
      }
      ++delivered;
    }
  }
  return delivered;
}

bool InprocScheduler::wait_for_the_clock(const Coordinator::ProgressFn& progress) {
  std::optional<std::chrono::steady_clock::time_point> earliest;
  for (LockstepNode* node : nodes_)
    if (const auto wake = node->wakeup_at(); wake && (!earliest || *wake < *earliest)) earliest = wake;
  if (!earliest) return false;
  // The coordinator's inbox is the one a signal closes: waiting on it ends
  // the wait at once (nothing else can arrive there: every node runs here).
  if (std::optional<Received> received = coordinator_transport_.inbox().pop_until(*earliest))
    coordinator_.on_receive(*received, progress);
  if (coordinator_transport_.inbox().closed()) throw StopRequested{};
  const auto now = std::chrono::steady_clock::now();
  for (LockstepNode* node : nodes_) {
    const auto wake = node->wakeup_at();
    if (!wake || *wake > now) continue;
    const uint32_t before = node->completed();
    try {
      node->on_wakeup();
      if (node->completed() != before && (node->finished() || node->completed() % 64 == 0)) node->report_progress();
    } catch (const StopRequested&) {
      throw;
    } catch (const std::exception& e) {
      throw RunError(node->name() + " failed: " + e.what());
    }
  }
  return true;
}

void InprocScheduler::end_all() noexcept {
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    if (!begun_[i]) continue;
    begun_[i] = false;
    try {
      nodes_[i]->end();
    } catch (...) {
      // Stats of a failed node are best effort; the run's failure is reported already.
    }
  }
}

void InprocScheduler::run(const ProcessLayout& layout, const Coordinator::ProgressFn& progress) {
  try {
    // Open every endpoint first: on one thread, matching can only complete
    // once every node is attached to the bus.
    const Endpoints coordinator_endpoints = endpoints_in(layout, Role::kCoordinator, 0);
    coordinator_transport_.open(coordinator_endpoints.writes, coordinator_endpoints.reads);
    std::vector<Endpoints> endpoints;
    for (LockstepNode* node : nodes_) {
      endpoints.push_back(node->endpoints());
      node->transport().open(endpoints.back().writes, endpoints.back().reads);
    }
    const auto immediately = std::chrono::milliseconds(1000);
    finish_join(coordinator_transport_, coordinator_endpoints, Role::kCoordinator, 0, immediately);
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      finish_join(nodes_[i]->transport(), endpoints[i], nodes_[i]->ready_ids(), immediately);
      nodes_[i]->begin();
      begun_[i] = true;
    }
    while (!coordinator_.all_ready()) {
      if (deliver_all(progress) == 0) throw RunError("inproc: discovery barrier: not every node became ready");
    }
    started_at_ = std::chrono::steady_clock::now();
    coordinator_.start();
    while (!coordinator_.done()) {
      if (deliver_all(progress) > 0) continue;
      if (wait_for_the_clock(progress)) continue;
      // Deadlock: let the coordinator hear where everyone stands, then name them.
      for (LockstepNode* node : nodes_) node->report_progress();
      while (std::optional<Received> received = try_pop(coordinator_transport_)) coordinator_.on_receive(*received, progress);
      throw RunError(coordinator_.stall_message(std::chrono::steady_clock::now(), "cannot complete") +
                     " (no inproc node can advance)");
    }
    coordinator_.stop();
    // Let every node see the stop command (each throws StopRequested on it).
    for (LockstepNode* node : nodes_) {
      try {
        while (std::optional<Received> received = try_pop(node->transport())) node->on_receive(*received);
      } catch (const StopRequested&) {
      }
    }
  } catch (...) {
    end_all();
    throw;
  }
  end_all();
}

}  // namespace resbed
