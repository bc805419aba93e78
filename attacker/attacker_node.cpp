#include "attacker/attacker_node.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "resbed/errors.hpp"
#include "resbed/output_file.hpp"

namespace resbed {
namespace {

const char* kind_name(LinkKind kind) {
  switch (kind) {
    case LinkKind::kMeasurement: return "measurement";
    case LinkKind::kEstimate: return "estimate";
    case LinkKind::kActuation: return "actuation";
  }
  return "?";
}

struct LinkCounters {
  uint64_t sent = 0, delivered = 0, dropped = 0, altered = 0, delayed = 0;
  uint64_t acks_sent = 0, acks_delivered = 0, acks_dropped = 0;
};

std::string values_cell(const std::vector<double>& values) {
  std::string cell;
  for (std::size_t i = 0; i < values.size(); ++i) cell += (i ? " " : "") + format_double(values[i]);
  return cell;
}

class AttackerNode final : public Node {
 public:
  explicit AttackerNode(const NodeContext& context)
      : scenario_(context.scenario),
        transport_(context.transport),
        paths_(context.paths),
        pipeline_(context.scenario),
        agents_(context.scenario.agent_count()) {
    for (const LinkId& link : scenario_.links()) counters_[link];
    for (const auto& attack : pipeline_.attacks()) attack_counts_[attack->name()];
  }

  void run() override {
    const auto timeout = std::chrono::milliseconds(static_cast<int64_t>(scenario_.lockstep.discovery_timeout_s * 1000));
    join_run(transport_, Role::kAttacker, 0, agents_, timeout);
    make_directories(paths_.traces());
    attack_log_ = std::make_unique<CsvTrace>(
        paths_.traces() + "/attack_log.csv",
        std::vector<std::string>{"step", "time", "attack", "kind", "link", "from", "to", "channel", "ack",
                                 "action", "delivery_step", "original", "delivered"});
    transmissions_ = std::make_unique<CsvTrace>(
        paths_.traces() + "/transmissions.csv",
        std::vector<std::string>{"step", "time", "kind", "from", "to", "channel", "message", "outcome"});
    try {
      loop();
    } catch (const StopRequested&) {
    }
    write_stats();
  }

 private:
  void loop() {
    const auto step_timeout =
        std::chrono::milliseconds(static_cast<int64_t>(scenario_.lockstep.step_timeout_s * 1000));
    const uint32_t steps = scenario_.steps();
    uint32_t k = 0;
    bool phase_b = false;  // false: waiting for the plant's step k; true: the agents' step k
    while (k < steps) {
      if (!phase_b && plant_ready(k)) {
        forward_measurements(k);
        phase_b = true;
        continue;
      }
      if (phase_b && agents_ready(k)) {
        forward_agent_samples(k);
        StepAck ack;
        ack.header = header(k);
        ack.sent = 0;
        transport_.write(Topic::kAck, ack);
        phase_b = false;
        ++k;
        continue;
      }
      Received received = receive_or_fail(transport_, std::chrono::steady_clock::now() + step_timeout,
                                          "attacker: step " + std::to_string(k) + ": waiting for " +
                                              (phase_b ? missing_agents(k) : std::string("plant")));
      file(received);
      if (stop_) return;
    }
    // Wait for the coordinator's stop so that the shell exits with the run.
    while (!stop_) {
      Received received = receive_or_fail(transport_, std::chrono::steady_clock::now() + step_timeout,
                                          "attacker: waiting for the stop command");
      file(received);
    }
  }

  Header header(uint32_t k) const {
    Header h;
    h.step = k;
    h.sim_time = k * scenario_.step;
    h.sender = node_id::kAttacker;
    h.delivery_step = k;
    return h;
  }

  void file(const Received& received) {
    switch (received.topic) {
      case Topic::kControl:
        if (std::get<StepCommand>(received.message).stop) stop_ = true;
        break;
      case Topic::kAck: {
        const auto& ack = std::get<StepAck>(received.message);
        if (ack.header.sender == node_id::kAttacker) break;  // our own ack, matched locally
        acks_[ack.header.step][ack.header.sender] = ack.sent;
        break;
      }
      case Topic::kMeasurementSent: {
        const auto& m = std::get<Measurement>(received.message);
        sent_[m.header.step].measurements.push_back(m);
        break;
      }
      case Topic::kMessageSent: {
        const auto& m = std::get<AgentMessage>(received.message);
        sent_[m.header.step].messages.push_back(m);
        break;
      }
      case Topic::kActuationSent: {
        const auto& a = std::get<Actuation>(received.message);
        sent_[a.header.step].actuations.push_back(a);
        break;
      }
      default:
        break;
    }
  }

  struct SentSet {
    std::vector<Measurement> measurements;
    std::vector<AgentMessage> messages;
    std::vector<Actuation> actuations;
  };

  bool plant_ready(uint32_t k) const {
    auto acks = acks_.find(k);
    if (acks == acks_.end()) return false;
    auto plant = acks->second.find(node_id::kPlant);
    if (plant == acks->second.end()) return false;
    auto sent = sent_.find(k);
    const std::size_t have = sent == sent_.end() ? 0 : sent->second.measurements.size();
    return have == plant->second;
  }

  bool agents_ready(uint32_t k) const {
    auto acks = acks_.find(k);
    if (acks == acks_.end()) return false;
    uint64_t expected = 0;
    for (int i = 1; i <= agents_; ++i) {
      auto it = acks->second.find(i);
      if (it == acks->second.end()) return false;
      expected += it->second;
    }
    auto sent = sent_.find(k);
    const std::size_t have =
        sent == sent_.end() ? 0 : sent->second.messages.size() + sent->second.actuations.size();
    return have == expected;
  }

  std::string missing_agents(uint32_t k) const {
    std::string names;
    auto acks = acks_.find(k);
    for (int i = 1; i <= agents_; ++i)
      if (acks == acks_.end() || !acks->second.contains(i)) names += (names.empty() ? "" : ", ") + node_name_of_id(i);
    return names.empty() ? "link samples announced by the agents" : names;
  }

  /// Runs the pipeline on one sample; returns false if it is dropped.
  /// One attack-log row per attack that acted: its own action, the values
  /// as sent and as finally delivered, and the final delivery step.
  bool decide(LinkSample& sample) {
    auto counter = counters_.find(sample.link);
    if (counter == counters_.end())
      throw RunError("attacker: sample on a link that is not in the scenario: " + std::string(kind_name(sample.link.kind)) +
                     " " + node_name_of_id(sample.link.from) + "->" + node_name_of_id(sample.link.to));
    const std::vector<double> original = sample.values;
    const PipelineOutcome outcome = pipeline_.process(sample);
    LinkCounters& c = counter->second;
    (sample.is_ack ? c.acks_sent : c.sent)++;
    std::string outcome_text = "delivered";
    if (outcome.dropped) {
      (sample.is_ack ? c.acks_dropped : c.dropped)++;
      outcome_text = "dropped";
    } else {
      (sample.is_ack ? c.acks_delivered : c.delivered)++;
      if (outcome.altered) {
        c.altered++;
        outcome_text = "altered";
      }
      if (outcome.delayed) {
        c.delayed++;
        outcome_text += outcome.altered ? "+delayed" : "";
        if (!outcome.altered) outcome_text = "delayed";
      }
    }
    for (const auto& [index, action] : outcome.acted) {
      const Attack& attack = *pipeline_.attacks()[index];
      AttackCounts& counts = attack_counts_[attack.name()];
      switch (action) {
        case Action::kDrop: counts.dropped++; break;
        case Action::kAlter: counts.altered++; break;
        case Action::kReplay: counts.altered++, counts.replayed++; break;
        case Action::kDelay: counts.delayed++; break;
        case Action::kNone: break;
      }
      attack_log_->row({std::to_string(sample.step), format_double(sample.time), attack.name(), attack.kind(),
                        kind_name(sample.link.kind), node_name_of_id(sample.link.from),
                        node_name_of_id(sample.link.to), std::to_string(sample.channel), sample.is_ack ? "1" : "0",
                        action_name(action), outcome.dropped ? "" : std::to_string(sample.delivery_step),
                        values_cell(original), outcome.dropped ? "" : values_cell(sample.values)});
    }
    if (sample.link.kind != LinkKind::kMeasurement) {
      const bool forward = !sample.is_ack;
      transmissions_->row({std::to_string(sample.step), format_double(sample.time), kind_name(sample.link.kind),
                           node_name_of_id(forward ? sample.link.from : sample.link.to),
                           node_name_of_id(forward ? sample.link.to : sample.link.from),
                           std::to_string(sample.channel), sample.is_ack ? "ack" : "data", outcome_text});
    }
    return !outcome.dropped;
  }

  void count_delivery(uint32_t delivery_step, int32_t receiver, int which) {
    auto& counts = owed_[delivery_step][receiver];
    counts[which]++;
  }

  void send_report(uint32_t delivery_step, int32_t receiver, uint32_t written_in_step) {
    DeliveryReport report;
    report.header = header(written_in_step);
    report.header.step = delivery_step;
    report.header.delivery_step = delivery_step;
    report.receiver = receiver;
    auto step_it = owed_.find(delivery_step);
    if (step_it != owed_.end()) {
      auto it = step_it->second.find(receiver);
      if (it != step_it->second.end()) {
        report.measurements = it->second[0];
        report.messages = it->second[1];
        report.actuations = it->second[2];
        step_it->second.erase(it);
      }
      if (step_it->second.empty()) owed_.erase(step_it);
    }
    transport_.write(TopicKey(Topic::kDeliveryReport, receiver), report);
  }

  // Phase (a) of step k: the plant's measurements sampled at t_k.
  void forward_measurements(uint32_t k) {
    SentSet& set = sent_[k];
    std::sort(set.measurements.begin(), set.measurements.end(), [](const Measurement& a, const Measurement& b) {
      return std::tie(a.sensor, a.channel) < std::tie(b.sensor, b.channel);
    });
    for (Measurement& m : set.measurements) {
      LinkSample sample{LinkId{LinkKind::kMeasurement, node_id::kPlant, m.sensor}, m.channel, false, m.header.step,
                        m.header.sim_time, m.values, m.header.delivery_step};
      if (!decide(sample)) continue;
      m.values = sample.values;
      m.header.delivery_step = sample.delivery_step;
      transport_.write(TopicKey(Topic::kMeasurementDelivered, m.sensor), m);
      count_delivery(m.header.delivery_step, m.sensor, 0);
    }
    set.measurements.clear();
    for (int i = 1; i <= agents_; ++i) send_report(k, i, k);
  }

  // Phase (b) of step k: the agents' messages and actuation of step k.
  void forward_agent_samples(uint32_t k) {
    SentSet set = std::move(sent_[k]);
    sent_.erase(k);
    acks_.erase(k);
    std::sort(set.messages.begin(), set.messages.end(), [](const AgentMessage& a, const AgentMessage& b) {
      return std::tuple(a.header.sender, a.receiver, static_cast<int>(a.kind), a.acked_step) <
             std::tuple(b.header.sender, b.receiver, static_cast<int>(b.kind), b.acked_step);
    });
    for (AgentMessage& m : set.messages) {
      const bool is_ack = m.kind == AgentMessageKind::kAck;
      // An ack from j to i travels back on the estimate link i -> j.
      LinkId link = is_ack ? LinkId{LinkKind::kEstimate, m.receiver, m.header.sender}
                           : LinkId{LinkKind::kEstimate, m.header.sender, m.receiver};
      LinkSample sample{link, -1, is_ack, m.header.step, m.header.sim_time, m.values, m.header.delivery_step};
      if (!decide(sample)) continue;
      m.values = sample.values;
      m.header.delivery_step = sample.delivery_step;
      transport_.write(TopicKey(Topic::kMessageDelivered, m.receiver), m);
      count_delivery(m.header.delivery_step, m.receiver, 1);
    }
    std::sort(set.actuations.begin(), set.actuations.end(), [](const Actuation& a, const Actuation& b) {
      return std::tie(a.channel, a.header.sender) < std::tie(b.channel, b.header.sender);
    });
    for (Actuation& a : set.actuations) {
      LinkSample sample{LinkId{LinkKind::kActuation, a.header.sender, node_id::kPlant, a.channel}, a.channel, false,
                        a.header.step, a.header.sim_time, a.values, a.header.delivery_step};
      if (!decide(sample)) continue;
      a.values = sample.values;
      a.header.delivery_step = sample.delivery_step;
      transport_.write(Topic::kActuationDelivered, a);
      count_delivery(a.header.delivery_step, node_id::kPlant, 2);
    }
    send_report(k + 1, node_id::kPlant, k);
  }

  void write_stats() const {
    nlohmann::json links = nlohmann::json::array();
    for (const auto& [link, c] : counters_) {
      links.push_back({{"from", node_name_of_id(link.from)},
                       {"to", node_name_of_id(link.to)},
                       {"kind", kind_name(link.kind)},
                       {"sent", c.sent},
                       {"delivered", c.delivered},
                       {"dropped", c.dropped},
                       {"altered", c.altered},
                       {"delayed", c.delayed},
                       {"acks_sent", c.acks_sent},
                       {"acks_delivered", c.acks_delivered},
                       {"acks_dropped", c.acks_dropped}});
    }
    nlohmann::json attacks = nlohmann::json::array();
    for (const auto& attack : pipeline_.attacks()) {
      const AttackCounts& counts = attack_counts_.at(attack->name());
      nlohmann::json windows = nlohmann::json::array();
      for (const auto& [start, end] : attack->active_windows()) windows.push_back({start, end});
      attacks.push_back({{"name", attack->name()},
                         {"kind", attack->kind()},
                         {"dropped", counts.dropped},
                         {"altered", counts.altered},
                         {"replayed", counts.replayed},
                         {"delayed", counts.delayed},
                         {"active_windows", windows}});
    }
    make_directories(paths_.stats());
    // Checked and atomic (output_file.hpp); invalid UTF-8 cannot abort the dump.
    write_file_atomically(paths_.stats() + "/attacker.json",
                          nlohmann::json{{"links", links}, {"attacks", attacks}}.dump(
                              2, ' ', false, nlohmann::json::error_handler_t::replace));
  }

  const Scenario& scenario_;
  Transport& transport_;
  RunPaths paths_;
  AttackPipeline pipeline_;
  int agents_;
  bool stop_ = false;
  std::map<uint32_t, std::map<int32_t, uint32_t>> acks_;        // step -> sender -> samples announced
  std::map<uint32_t, SentSet> sent_;                            // step written -> samples
  std::map<uint32_t, std::map<int32_t, std::array<uint32_t, 3>>> owed_;  // delivery step -> receiver -> counts
  std::map<LinkId, LinkCounters> counters_;
  struct AttackCounts {
    uint64_t dropped = 0, altered = 0, replayed = 0, delayed = 0;  ///< altered includes replayed
  };
  std::map<std::string, AttackCounts> attack_counts_;
  std::unique_ptr<CsvTrace> attack_log_;
  std::unique_ptr<CsvTrace> transmissions_;
};

}  // namespace

std::unique_ptr<Node> make_attacker_node(const NodeContext& context) {
  return std::make_unique<AttackerNode>(context);
}

}  // namespace resbed
