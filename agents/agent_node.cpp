#include "agents/agent_node.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "resbed/agent_algorithm.hpp"
#include "resbed/agent_setup.hpp"
#include "resbed/csv_trace.hpp"
#include "resbed/errors.hpp"
#include "resbed/finite_values.hpp"
#include "resbed/held_channels.hpp"
#include "resbed/output_file.hpp"
#include "resbed/registry.hpp"

namespace resbed {
namespace {

std::unique_ptr<AgentAlgorithm> make_algorithm(const Scenario& scenario, int id) {
  const AgentSpec& spec = scenario.agent(id);
  const AgentKindEntry* kind = registry().agent(spec.algorithm);
  if (kind == nullptr) throw Error("agent " + std::to_string(id) + ": agent kind '" + spec.algorithm + "' is not registered");
  return kind->make(spec.spec, AgentSetup::of(scenario, id));
}

class AgentNode final : public LockstepNode {
 public:
  AgentNode(const NodeContext& context, int id)
      : LockstepNode(context, Role::kAgent, id),
        id_(id),
        name_("agent-" + std::to_string(id)),
        spec_(context.scenario.agent(id)),
        out_neighbours_(AgentSetup::of(context.scenario, id).out_neighbours),
        algorithm_(make_algorithm(context.scenario, id)),
        held_(AgentSetup::of(context.scenario, id).channel_sizes),
        collector_(id) {}

  void begin() override {
    make_directories(paths_.traces());
    const std::string suffix = "_agent_" + std::to_string(id_) + ".csv";
    std::vector<std::string> columns{"step", "time"};
    for (Eigen::Index i = 0; i < algorithm_->record().size(); ++i) {
      record_names_.push_back("z" + std::to_string(i + 1));
      columns.push_back(record_names_.back());
    }
    estimate_trace_ = std::make_unique<CsvTrace>(paths_.traces() + "/estimate" + suffix, columns);
    for (const InternalColumn& c : algorithm_->internal_columns()) internal_names_.push_back(c.name);
    if (!internal_names_.empty()) {
      columns = {"step", "time"};
      columns.insert(columns.end(), internal_names_.begin(), internal_names_.end());
      internals_trace_ = std::make_unique<CsvTrace>(paths_.traces() + "/internals" + suffix, columns);
    }
    if (held_.channel_count() > 0) {
      columns = {"step", "time"};
      for (int c = 0; c < held_.channel_count(); ++c) {
        columns.push_back("delivered_c" + std::to_string(c));
        for (int r = 0; r < held_.sizes()[static_cast<std::size_t>(c)]; ++r)
          columns.push_back("y_c" + std::to_string(c) + "_" + std::to_string(r + 1));
      }
      measurement_trace_ = std::make_unique<CsvTrace>(paths_.traces() + "/measurements" + suffix, columns);
    }
  }

  void on_receive(const Received& received) override {
    if (received.topic == Topic::kControl) {
      if (std::get<StepCommand>(received.message).stop) throw StopRequested{};
      return;
    }
    collector_.accept(received);
    while (completed_ < steps_ && collector_.complete(completed_)) {
      process(completed_, collector_.take(completed_));
      completed_ = completed_ + 1;
    }
  }

  uint32_t completed() const override { return completed_; }

  std::string waiting_for() const override {
    if (completed_ >= steps_) return "the stop command";
    return "the attacker's frame of step " + std::to_string(completed_);
  }

  void write_completed_rows() override {
    for (CsvTrace* trace : {estimate_trace_.get(), internals_trace_.get(), measurement_trace_.get()})
      if (trace) trace->write_committed();
  }

  void end() override {
    write_completed_rows();
    write_stats();
  }

 private:

  /// Header of what this agent writes in step k (consumed in step k+1).
  Header header(uint32_t k) const { return make_header(k, scenario_.step, id_, k + 1); }

  void process(uint32_t k, const DeliveryCollector::StepSet& set) {
    const double t_k = k * scenario_.step;
    StepInputs inputs;
    inputs.k = k;
    inputs.t = t_k;
    for (const Measurement& m : set.measurements)
      inputs.measure(m.channel, Eigen::Map<const Eigen::VectorXd>(m.values.data(), static_cast<Eigen::Index>(m.values.size())));
    held_.file(inputs.measurements, name_);

    StepFrame frame;  // everything this agent sends in step k, in one sample
    frame.header = header(k);
    frame.receiver = node_id::kAttacker;
    for (const AgentMessage& m : set.messages) {
      if (m.kind == AgentMessageKind::kAck) {
        ++acks_received_;
        if (auto it = awaiting_acks_.find(m.acked_step); it != awaiting_acks_.end()) it->second.erase(m.header.sender);
        continue;
      }
      inputs.from(m.header.sender, Eigen::Map<const Eigen::VectorXd>(m.values.data(), static_cast<Eigen::Index>(m.values.size())));
      AgentMessage ack;
      ack.header = header(k);
      ack.receiver = m.header.sender;
      ack.kind = AgentMessageKind::kAck;
      ack.acked_step = m.header.step;
      frame.messages.push_back(std::move(ack));
      ++acks_sent_;
    }

    // Acknowledgements of the transmission of step k - 2 are due now (the
    // round trip through the middlebox); any still missing counts as lost.
    for (auto it = awaiting_acks_.begin(); it != awaiting_acks_.end() && it->first + 2 <= k;) {
      const bool acknowledged = it->second.empty();
      if (!acknowledged) ++blocked_;
      inputs.outcome(it->first, acknowledged);
      it = awaiting_acks_.erase(it);
    }

    algorithm_->update(inputs);
    const std::vector<ActuationOutput> actuation = algorithm_->actuation();

    const bool record = k % scenario_.recording.every == 0 || k + 1 == scenario_.steps();
    if (record) {
      require_finite(algorithm_->record(), record_names_, "recorded entry", name_, k);
      // Staged now (the values of t_k), written once the frame is out.
      estimate_trace_->stage(k, t_k, algorithm_->record());
      if (internals_trace_) {
        const Eigen::VectorXd internals = algorithm_->internals();
        require_finite(internals, internal_names_, "internal", name_, k);
        internals_trace_->stage(k, t_k, internals);
      }
      if (measurement_trace_) {
        std::vector<std::string> cells{std::to_string(k), format_double(t_k)};
        for (int c = 0; c < held_.channel_count(); ++c) {
          cells.push_back(held_.delivered_now(c) ? "1" : "0");
          for (Eigen::Index r = 0; r < held_.held(c).size(); ++r) cells.push_back(format_double(held_.held(c)[r]));
        }
        measurement_trace_->stage(cells);
      }
    }

    algorithm_->advance(k);
    if (const std::optional<Eigen::VectorXd> value = algorithm_->transmission(k); value && !out_neighbours_.empty()) {
      require_finite(*value, {}, "transmitted entry", name_, k);
      for (int j : out_neighbours_) {
        AgentMessage m;
        m.header = header(k);
        m.receiver = j;
        m.kind = AgentMessageKind::kEstimate;
        m.values.assign(value->data(), value->data() + value->size());
        frame.messages.push_back(std::move(m));
      }
      awaiting_acks_[k] = std::set<int>(out_neighbours_.begin(), out_neighbours_.end());
      note_event(k);
    }
    for (const ActuationOutput& out : actuation) {
      require_finite(out.value, {}, "actuation of input channel " + std::to_string(out.channel) + ",", name_, k);
      Actuation a;
      a.header = header(k);
      a.channel = out.channel;
      a.values.assign(out.value.data(), out.value.data() + out.value.size());
      frame.actuations.push_back(std::move(a));
    }
    transport_.write(Topic::kFrameSent, AnyMessage(std::move(frame)));  // moved: no copy of the frame
    // The trace rows of step k leave the critical path: the middlebox and
    // the other agents wait for the frame, nobody waits for the rows. They
    // are committed before the step counts as completed.
    if (record) {
      estimate_trace_->commit();
      if (internals_trace_) internals_trace_->commit();
      if (measurement_trace_) measurement_trace_->commit();
    }
  }

  /// Inter-event times are counted in whole steps, then scaled, so that
  /// they are exact multiples of h.
  void note_event(uint32_t k) {
    ++transmissions_;
    if (last_event_step_ >= 0) min_inter_event_steps_ = std::min<int64_t>(min_inter_event_steps_, k - last_event_step_);
    last_event_step_ = k;
  }

  void write_stats() const {
    nlohmann::json stats{{"id", id_},
                         {"algorithm", spec_.algorithm},
                         {"transmissions", transmissions_},
                         {"blocked", blocked_},
                         {"messages_per_transmission", out_neighbours_.size()},
                         {"acks_sent", acks_sent_},
                         {"acks_received", acks_received_},
                         {"steps_completed", completed_}};
    stats["min_inter_event_s"] =
        transmissions_ > 1 ? nlohmann::json(min_inter_event_steps_ * scenario_.step) : nlohmann::json(nullptr);
    nlohmann::json columns = nlohmann::json::array();
    for (const InternalColumn& c : algorithm_->internal_columns()) {
      nlohmann::json col{{"name", c.name}, {"role", to_string(c.role)}};
      if (!c.paired_with.empty()) col["paired_with"] = c.paired_with;
      columns.push_back(col);
    }
    stats["internal_columns"] = columns;
    const nlohmann::json extra = algorithm_->final_stats();
    for (const auto& [key, value] : extra.items()) stats[key] = value;
    make_directories(paths_.stats());
    // Checked and atomic (output_file.hpp); invalid UTF-8 cannot abort the dump.
    write_file_atomically(paths_.stats() + "/agent-" + std::to_string(id_) + ".json",
                          stats.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
  }

  int id_;
  std::string name_;
  const AgentSpec& spec_;
  std::vector<int> out_neighbours_;
  std::unique_ptr<AgentAlgorithm> algorithm_;
  HeldChannels held_;  ///< what was delivered, for the measurement trace
  DeliveryCollector collector_;
  std::vector<std::string> record_names_, internal_names_;
  std::unique_ptr<CsvTrace> estimate_trace_, measurement_trace_, internals_trace_;
  /// Own transmissions (by step) still waiting for acknowledgements: the out-neighbours not heard from.
  std::map<uint32_t, std::set<int>> awaiting_acks_;
  uint64_t transmissions_ = 0, acks_sent_ = 0, acks_received_ = 0, blocked_ = 0;
  int64_t last_event_step_ = -1;
  int64_t min_inter_event_steps_ = std::numeric_limits<int64_t>::max();
  uint32_t completed_ = 0;
};

}  // namespace

std::unique_ptr<LockstepNode> make_agent_node(const NodeContext& context, int agent_id) {
  return std::make_unique<AgentNode>(context, agent_id);
}

}  // namespace resbed
