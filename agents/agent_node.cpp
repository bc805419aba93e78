#include "agents/agent_node.hpp"

#include <fstream>
#include <algorithm>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <nlohmann/json.hpp>

#include "agents/agent_estimator.hpp"
#include "resbed/csv_trace.hpp"
#include "resbed/errors.hpp"
#include "resbed/graph.hpp"

namespace resbed {
namespace {

class AgentNode final : public Node {
 public:
  AgentNode(const NodeContext& context, int id)
      : scenario_(context.scenario),
        transport_(context.transport),
        paths_(context.paths),
        id_(id),
        spec_(context.scenario.agents.at(id - 1)),
        out_neighbours_(graph::out_neighbours(context.scenario.topology.adjacency, id)),
        estimator_(make_estimator(context.scenario, id)),
        collector_(id) {
    const SensorSpec& sensor = scenario_.plant.linear.sensors.at(id - 1);
    for (const ChannelSpec& channel : sensor.channels) {
      channel_sizes_.push_back(static_cast<int>(channel.C.rows()));
      held_.push_back(Eigen::VectorXd::Zero(channel.C.rows()));
      ever_delivered_.push_back(false);
    }
  }

  void run() override {
    join_run(transport_, Role::kAgent, id_, scenario_.agent_count(), discovery_timeout(scenario_.lockstep));
    make_directories(paths_.traces());
    const std::string suffix = "_agent_" + std::to_string(id_) + ".csv";
    std::vector<std::string> columns{"step", "time"};
    for (Eigen::Index i = 0; i < estimator_->estimate().size(); ++i) columns.push_back("z" + std::to_string(i + 1));
    estimate_trace_ = std::make_unique<CsvTrace>(paths_.traces() + "/estimate" + suffix, columns);
    if (const std::vector<std::string> names = estimator_->internal_names(); !names.empty()) {
      columns = {"step", "time"};
      columns.insert(columns.end(), names.begin(), names.end());
      internals_trace_ = std::make_unique<CsvTrace>(paths_.traces() + "/internals" + suffix, columns);
    }
    columns = {"step", "time"};
    for (std::size_t c = 0; c < channel_sizes_.size(); ++c) {
      columns.push_back("delivered_c" + std::to_string(c));
      for (int r = 0; r < channel_sizes_[c]; ++r) columns.push_back("y_c" + std::to_string(c) + "_" + std::to_string(r + 1));
    }
    measurement_trace_ = std::make_unique<CsvTrace>(paths_.traces() + "/measurements" + suffix, columns);
    try {
      loop();
    } catch (const StopRequested&) {
    }
    write_stats();
  }

 private:
  void loop() {
    const auto timeout = step_timeout(scenario_.lockstep);
    const uint32_t steps = scenario_.steps();
    for (uint32_t k = 0; k < steps; ++k) {
      const auto deadline = std::chrono::steady_clock::now() + timeout;
      while (!collector_.complete(k))
        file(receive_or_fail(transport_, deadline,
                             "agent-" + std::to_string(id_) + ": step " + std::to_string(k) +
                                 ": waiting for the attacker's delivery"));
      process(k, collector_.take(k));
      completed_ = k + 1;
    }
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) file(receive_or_fail(transport_, deadline, "agent-" + std::to_string(id_) + ": waiting for the stop command"));
  }

  void file(const Received& received) {
    if (received.topic == Topic::kControl) {
      if (std::get<StepCommand>(received.message).stop) throw StopRequested{};
      return;
    }
    collector_.accept(received);
  }

  /// Header of what this agent writes in step k (consumed in step k+1).
  Header header(uint32_t k) const { return make_header(k, scenario_.step, id_, k + 1); }

  void process(uint32_t k, const DeliveryCollector::StepSet& set) {
    const double t_k = k * scenario_.step;
    std::vector<bool> delivered(channel_sizes_.size(), false);
    for (const Measurement& m : set.measurements) {
      if (m.channel < 0 || m.channel >= static_cast<int>(held_.size()) ||
          static_cast<int>(m.values.size()) != channel_sizes_[m.channel])
        throw RunError("agent-" + std::to_string(id_) + ": measurement channel " + std::to_string(m.channel) +
                       " does not fit the scenario's sensor");
      held_[m.channel] = Eigen::Map<const Eigen::VectorXd>(m.values.data(), m.values.size());
      delivered[m.channel] = true;
      ever_delivered_[m.channel] = true;
    }
    if (std::all_of(ever_delivered_.begin(), ever_delivered_.end(), [](bool b) { return b; })) {
      Eigen::VectorXd y(std::accumulate(channel_sizes_.begin(), channel_sizes_.end(), 0));
      Eigen::Index offset = 0;
      for (const Eigen::VectorXd& channel : held_) {
        y.segment(offset, channel.size()) = channel;
        offset += channel.size();
      }
      estimator_->set_measurement(y);
    }
    uint32_t sent = 0;
    for (const AgentMessage& m : set.messages) {
      if (m.kind == AgentMessageKind::kAck) {
        ++acks_received_;
        if (auto it = awaiting_acks_.find(m.acked_step); it != awaiting_acks_.end()) it->second.erase(m.header.sender);
        continue;
      }
      estimator_->receive(m.header.sender, Eigen::Map<const Eigen::VectorXd>(m.values.data(), m.values.size()));
      AgentMessage ack;
      ack.header = header(k);
      ack.receiver = m.header.sender;
      ack.kind = AgentMessageKind::kAck;
      ack.acked_step = m.header.step;
      transport_.write(Topic::kMessageSent, ack);
      ++sent;
      ++acks_sent_;
    }

    // Acknowledgements of the transmission of step k - 2 are due now (the
    // round trip through the middlebox); any still missing counts as lost.
    for (auto it = awaiting_acks_.begin(); it != awaiting_acks_.end() && it->first + 2 <= k;) {
      const bool acknowledged = it->second.empty();
      if (!acknowledged) ++blocked_;
      estimator_->transmission_outcome(it->first, acknowledged);
      it = awaiting_acks_.erase(it);
    }

    const bool record = k % scenario_.recording.every == 0 || k + 1 == scenario_.steps();
    if (record) {
      estimate_trace_->row(k, t_k, estimator_->estimate());
      if (internals_trace_) internals_trace_->row(k, t_k, estimator_->internals());
      std::vector<std::string> cells{std::to_string(k), format_double(t_k)};
      for (std::size_t c = 0; c < held_.size(); ++c) {
        cells.push_back(delivered[c] ? "1" : "0");
        for (Eigen::Index r = 0; r < held_[c].size(); ++r) cells.push_back(format_double(held_[c][r]));
      }
      measurement_trace_->row(cells);
    }

    estimator_->advance(k);
    if (const std::optional<Eigen::VectorXd> value = estimator_->transmission(k);
        value && !out_neighbours_.empty()) {
      for (int j : out_neighbours_) {
        AgentMessage m;
        m.header = header(k);
        m.receiver = j;
        m.kind = AgentMessageKind::kEstimate;
        m.values.assign(value->data(), value->data() + value->size());
        transport_.write(Topic::kMessageSent, m);
        ++sent;
      }
      awaiting_acks_[k] = std::set<int>(out_neighbours_.begin(), out_neighbours_.end());
      note_event(k);
    }
    for (const ActuationSpec& actuation : spec_.actuations) {
      Actuation a;
      a.header = header(k);
      a.channel = actuation.channel;
      a.values.assign(actuation.nominal.data(), actuation.nominal.data() + actuation.nominal.size());
      transport_.write(Topic::kActuationSent, a);
      ++sent;
    }
    StepAck ack;
    ack.header = header(k);
    ack.header.delivery_step = k;
    ack.sent = sent;
    transport_.write(Topic::kAck, ack);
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
                         {"estimator", spec_.estimator},
                         {"transmissions", transmissions_},
                         {"blocked", blocked_},
                         {"messages_per_transmission", out_neighbours_.size()},
                         {"acks_sent", acks_sent_},
                         {"acks_received", acks_received_},
                         {"steps_completed", completed_}};
    stats["min_inter_event_s"] =
        transmissions_ > 1 ? nlohmann::json(min_inter_event_steps_ * scenario_.step) : nlohmann::json(nullptr);
    const nlohmann::json extra = estimator_->final_stats();
    for (const auto& [key, value] : extra.items()) stats[key] = value;
    make_directories(paths_.stats());
    std::ofstream(paths_.stats() + "/agent-" + std::to_string(id_) + ".json") << stats.dump(2);
  }

  const Scenario& scenario_;
  Transport& transport_;
  RunPaths paths_;
  int id_;
  const AgentSpec& spec_;
  std::vector<int> out_neighbours_;
  std::unique_ptr<AgentEstimator> estimator_;
  DeliveryCollector collector_;
  std::vector<int> channel_sizes_;
  std::vector<Eigen::VectorXd> held_;
  std::vector<bool> ever_delivered_;
  std::unique_ptr<CsvTrace> estimate_trace_, measurement_trace_, internals_trace_;
  /// Own transmissions (by step) still waiting for acknowledgements: the out-neighbours not heard from.
  std::map<uint32_t, std::set<int>> awaiting_acks_;
  uint64_t transmissions_ = 0, acks_sent_ = 0, acks_received_ = 0, blocked_ = 0;
  int64_t last_event_step_ = -1;
  int64_t min_inter_event_steps_ = std::numeric_limits<int64_t>::max();
  uint32_t completed_ = 0;
};

}  // namespace

std::unique_ptr<Node> make_agent_node(const NodeContext& context, int agent_id) {
  return std::make_unique<AgentNode>(context, agent_id);
}

}  // namespace resbed
