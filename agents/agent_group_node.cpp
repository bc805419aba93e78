#include "agents/agent_group_node.hpp"

#include <algorithm>
#include <exception>
#include <map>

#include "agents/agent_node.hpp"
#include "resbed/errors.hpp"
#include "resbed/output_file.hpp"
#include "resbed/process_layout.hpp"

namespace resbed {
namespace {

class AgentGroupNode final : public LockstepNode {
 public:
  AgentGroupNode(const NodeContext& context, const ProcessLayout& layout, int group)
      : LockstepNode(context, Role::kAgent, layout.agents_of(group).front(), layout.group_name(group)),
        layout_(layout),
        group_(group),
        ids_(layout.agents_of(group)) {
    for (int id : ids_) {
      try {
        members_.push_back(make_agent_node(context, id));
      } catch (const std::exception& e) {
        fail(id, e);
      }
      by_id_[id] = members_.back().get();
    }
  }

  Endpoints endpoints() const override { return endpoints_in(layout_, Role::kAgent, group_); }
  std::vector<int32_t> ready_ids() const override { return {ids_.begin(), ids_.end()}; }

  void begin() override {
    for_each_member([](LockstepNode& m) { m.begin(); });
  }

  void on_receive(const Received& received) override {
    if (received.topic == Topic::kControl) {
      if (std::get<StepCommand>(received.message).stop) throw StopRequested{};
      return;
    }
    if (received.topic != Topic::kFrameDelivered) return;
    const int32_t receiver = std::get<StepFrame>(received.message).receiver;
    const auto it = by_id_.find(receiver);
    if (it == by_id_.end())
      throw RunError(name() + ": a delivered frame for " + node_name_of_id(receiver) + ", which this process does not host");
    try {
      it->second->on_receive(received);
    } catch (const StopRequested&) {
      throw;
    } catch (const std::exception& e) {
      fail(receiver, e);
    }
  }

  uint32_t completed() const override { return least().completed(); }

  std::string waiting_for() const override {
    const LockstepNode& slowest = least();
    return slowest.name() + ": " + slowest.waiting_for();
  }

  void write_completed_rows() override {
    for_each_member([](LockstepNode& m) { m.write_completed_rows(); });
  }

  /// One Progress per hosted agent, its own count and wait.
  void report_progress() override {
    for_each_member([](LockstepNode& m) { m.report_progress(); });
  }

  /// Every hosted agent's rows and stats, also when one of them fails (the
  /// first failure is the one thrown).
  void end() override {
    std::exception_ptr first;
    for (std::size_t i = 0; i < members_.size(); ++i) {
      try {
        members_[i]->end();
      } catch (const std::exception& e) {
        if (!first) {
          try {
            fail(ids_[i], e);
          } catch (...) {
            first = std::current_exception();
          }
        }
      }
    }
    if (first) std::rethrow_exception(first);
  }

 private:
  /// The hosted agent that has completed the fewest steps (the first of them).
  const LockstepNode& least() const {
    return **std::min_element(members_.begin(), members_.end(),
                              [](const auto& a, const auto& b) { return a->completed() < b->completed(); });
  }

  template <class F>
  void for_each_member(F&& f) {
    for (std::size_t i = 0; i < members_.size(); ++i) {
      try {
        f(*members_[i]);
      } catch (const StopRequested&) {
        throw;
      } catch (const std::exception& e) {
        fail(ids_[i], e);
      }
    }
  }

  /// Names the agent and its process: "agent-6 (in process agents-5-8) failed: ...".
  [[noreturn]] void fail(int id, const std::exception& e) const {
    const std::string what = node_name(Role::kAgent, id) + " (in process " + name() + ") failed: " + e.what();
    if (dynamic_cast<const OutputError*>(&e) != nullptr) throw OutputError(what);
    throw RunError(what);
  }

  ProcessLayout layout_;
  int group_;
  std::vector<int> ids_;
  std::vector<std::unique_ptr<LockstepNode>> members_;
  std::map<int32_t, LockstepNode*> by_id_;
};

}  // namespace

std::unique_ptr<LockstepNode> make_agent_group_node(const NodeContext& context, int group) {
  const ProcessLayout layout(context.scenario.agent_count(), context.scenario.deployment.processes);
  if (layout.agents_per_process() == 1) return make_agent_node(context, layout.agents_of(group).front());
  return std::make_unique<AgentGroupNode>(context, layout, group);
}

}  // namespace resbed
