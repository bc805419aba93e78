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

class AttackerNode final : public LockstepNode {
 public:
  explicit AttackerNode(const NodeContext& context)
      : LockstepNode(context, Role::kAttacker, 0),
        pipeline_(context.scenario),
        agents_(context.scenario.agent_count()) {
    for (const LinkId& link : scenario_.links()) counters_[link];
    for (const auto& attack : pipeline_.attacks()) attack_counts_[attack->name()];
  }

  void begin() override {
    make_directories(paths_.traces());
    attack_log_ = std::make_unique<CsvTrace>(
        paths_.traces() + "/attack_log.csv",
        std::vector<std::string>{"step", "time", "attack", "kind", "link", "from", "to", "channel", "ack",
                                 "action", "delivery_step", "original", "delivered"});
    transmissions_ = std::make_unique<CsvTrace>(
        paths_.traces() + "/transmissions.csv",
        std::vector<std::string>{"step", "time", "kind", "from", "to", "channel", "message", "outcome"});
  }

  void on_receive(const Received& received) override {
    if (received.topic == Topic::kControl) {
      if (std::get<StepCommand>(received.message).stop) throw StopRequested{};
      return;
    }
    if (received.topic != Topic::kFrameSent) return;
    const auto& frame = std::get<StepFrame>(received.message);
    const uint32_t k = frame.header.step;
    const bool fresh = frame.header.sender == node_id::kPlant
                           ? plant_frames_.emplace(k, frame).second
                           : agent_frames_[k].emplace(frame.header.sender, frame).second;
    if (!fresh)
      throw RunError("attacker: step " + std::to_string(k) + ": a second frame from " +
                     node_name_of_id(frame.header.sender));
    // Phase (a) of step k needs the plant's frame of k; phase (b) the frames of all N agents.
    while (completed_ < steps_) {
      if (!phase_b_ && plant_frames_.contains(completed_)) {
        forward_measurements(completed_);
        phase_b_ = true;
      } else if (phase_b_ && agent_frames_[completed_].size() == static_cast<std::size_t>(agents_)) {
        forward_agent_samples(completed_);
        phase_b_ = false;
        ++completed_;
      } else {
        break;
      }
    }
  }

  uint32_t completed() const override { return completed_; }

  std::string waiting_for() const override {
    if (completed_ >= steps_) return "the stop command";
    if (!phase_b_) return "the plant's frame of step " + std::to_string(completed_);
    std::string names;
    auto frames = agent_frames_.find(completed_);
    for (int i = 1; i <= agents_; ++i)
      if (frames == agent_frames_.end() || !frames->second.contains(i)) names += (names.empty() ? "" : ", ") + node_name_of_id(i);
    return "the frames of step " + std::to_string(completed_) + " from " + names;
  }

  void end() override { write_stats(); }

 private:
  Header header(uint32_t k) const {
    Header h;
    h.step = k;
    h.sim_time = k * scenario_.step;
    h.sender = node_id::kAttacker;
    h.delivery_step = k;
    return h;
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
      // Written once per phase (flush_transmissions()): one write for a step's rows.
      pending_transmissions_.push_back({std::to_string(sample.step), format_double(sample.time),
                                        kind_name(sample.link.kind),
                                        node_name_of_id(forward ? sample.link.from : sample.link.to),
                                        node_name_of_id(forward ? sample.link.to : sample.link.from),
                                        std::to_string(sample.channel), sample.is_ack ? "ack" : "data", outcome_text});
    }
    return !outcome.dropped;
  }

  /// The frame the middlebox delivers to `receiver` for `delivery_step`
  /// (filled as samples are decided; a delayed sample waits in its frame).
  StepFrame& outbox(uint32_t delivery_step, int32_t receiver) {
    StepFrame& frame = outbox_[delivery_step][receiver];
    frame.receiver = receiver;
    return frame;
  }

  /// Writes the delivered frame of `delivery_step` to `receiver` (empty if
  /// nothing was delivered to it: the frame is still its input set).
  void send_frame(uint32_t delivery_step, int32_t receiver) {
    StepFrame frame;
    if (auto step_it = outbox_.find(delivery_step); step_it != outbox_.end()) {
      if (auto it = step_it->second.find(receiver); it != step_it->second.end()) {
        frame = std::move(it->second);
        step_it->second.erase(it);
      }
      if (step_it->second.empty()) outbox_.erase(step_it);
    }
    frame.header = header(delivery_step);
    frame.receiver = receiver;
    transport_.write(TopicKey(Topic::kFrameDelivered, receiver), frame);
  }

  // Phase (a) of step k: the plant's measurements sampled at t_k.
  void forward_measurements(uint32_t k) {
    auto node = plant_frames_.extract(k);
    std::vector<Measurement>& measurements = node.mapped().measurements;
    std::sort(measurements.begin(), measurements.end(), [](const Measurement& a, const Measurement& b) {
      return std::tie(a.sensor, a.channel) < std::tie(b.sensor, b.channel);
    });
    for (Measurement& m : measurements) {
      LinkSample sample{LinkId{LinkKind::kMeasurement, node_id::kPlant, m.sensor}, m.channel, false, m.header.step,
                        m.header.sim_time, m.values, m.header.delivery_step};
      if (!decide(sample)) continue;
      m.values = sample.values;
      m.header.delivery_step = sample.delivery_step;
      outbox(m.header.delivery_step, m.sensor).measurements.push_back(std::move(m));
    }
    for (int i = 1; i <= agents_; ++i) send_frame(k, i);
  }

  // Phase (b) of step k: the agents' messages and actuation of step k.
  void forward_agent_samples(uint32_t k) {
    std::vector<AgentMessage> messages;
    std::vector<Actuation> actuations;
    {
      auto node = agent_frames_.extract(k);
      for (auto& [sender, frame] : node.mapped()) {
        for (AgentMessage& m : frame.messages) messages.push_back(std::move(m));
        for (Actuation& a : frame.actuations) actuations.push_back(std::move(a));
      }
    }
    std::sort(messages.begin(), messages.end(), [](const AgentMessage& a, const AgentMessage& b) {
      return std::tuple(a.header.sender, a.receiver, static_cast<int>(a.kind), a.acked_step) <
             std::tuple(b.header.sender, b.receiver, static_cast<int>(b.kind), b.acked_step);
    });
    for (AgentMessage& m : messages) {
      const bool is_ack = m.kind == AgentMessageKind::kAck;
      // An ack from j to i travels back on the estimate link i -> j.
      LinkId link = is_ack ? LinkId{LinkKind::kEstimate, m.receiver, m.header.sender}
                           : LinkId{LinkKind::kEstimate, m.header.sender, m.receiver};
      LinkSample sample{link, -1, is_ack, m.header.step, m.header.sim_time, m.values, m.header.delivery_step};
      if (!decide(sample)) continue;
      m.values = sample.values;
      m.header.delivery_step = sample.delivery_step;
      outbox(m.header.delivery_step, m.receiver).messages.push_back(std::move(m));
    }
    std::sort(actuations.begin(), actuations.end(), [](const Actuation& a, const Actuation& b) {
      return std::tie(a.channel, a.header.sender) < std::tie(b.channel, b.header.sender);
    });
    for (Actuation& a : actuations) {
      LinkSample sample{LinkId{LinkKind::kActuation, a.header.sender, node_id::kPlant, a.channel}, a.channel, false,
                        a.header.step, a.header.sim_time, a.values, a.header.delivery_step};
      if (!decide(sample)) continue;
      a.values = sample.values;
      a.header.delivery_step = sample.delivery_step;
      outbox(a.header.delivery_step, node_id::kPlant).actuations.push_back(std::move(a));
    }
    transmissions_->rows(pending_transmissions_);
    pending_transmissions_.clear();
    send_frame(k + 1, node_id::kPlant);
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
                          nlohmann::json{{"steps_completed", completed_}, {"links", links}, {"attacks", attacks}}.dump(
                              2, ' ', false, nlohmann::json::error_handler_t::replace));
  }

  AttackPipeline pipeline_;
  int agents_;
  uint32_t completed_ = 0;
  bool phase_b_ = false;  // false: waiting for the plant's frame of step completed_; true: the agents'
  std::map<uint32_t, StepFrame> plant_frames_;                          // step written -> plant frame
  std::map<uint32_t, std::map<int32_t, StepFrame>> agent_frames_;       // step written -> agent -> frame
  std::map<uint32_t, std::map<int32_t, StepFrame>> outbox_;             // delivery step -> receiver -> frame
  std::map<LinkId, LinkCounters> counters_;
  struct AttackCounts {
    uint64_t dropped = 0, altered = 0, replayed = 0, delayed = 0;  ///< altered includes replayed
  };
  std::map<std::string, AttackCounts> attack_counts_;
  std::unique_ptr<CsvTrace> attack_log_;
  std::unique_ptr<CsvTrace> transmissions_;
  std::vector<std::vector<std::string>> pending_transmissions_;  ///< rows of the phase being decided
};

}  // namespace

std::unique_ptr<LockstepNode> make_attacker_node(const NodeContext& context) {
  return std::make_unique<AttackerNode>(context);
}

}  // namespace resbed
