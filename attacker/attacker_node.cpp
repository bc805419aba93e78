#include "attacker/attacker_node.hpp"

#include <algorithm>
#include <array>
#include <fstream>
#include <iterator>
#include <set>
#include <utility>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "attacker/counter_floor.hpp"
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
  AttackerNode(const NodeContext& context, int middlebox)
      : LockstepNode(context, Role::kAttacker, middlebox),
        layout_(context.scenario.agent_count(), context.scenario.deployment.processes),
        middlebox_(middlebox),
        split_(layout_.middleboxes() > 1),
        pipeline_(context.scenario),
        agents_(context.scenario.agent_count()),
        plant_batch_(plant_runs_ahead(context.scenario, context.realtime.enabled()) ? kPlantBatch : 1) {
    for (const LinkId& link : scenario_.links()) {
      counters_[link];
      if (link.kind == LinkKind::kActuation) pacing_agents_.push_back(link.from);
      if (link.kind != LinkKind::kEstimate) continue;
      senders_to_[link.to].push_back(link.from);  // its estimates
      senders_to_[link.from].push_back(link.to);  // its acks
    }
    std::sort(pacing_agents_.begin(), pacing_agents_.end());
    pacing_agents_.erase(std::unique(pacing_agents_.begin(), pacing_agents_.end()), pacing_agents_.end());
    for (int i = 1; i <= agents_; ++i) {
      all_agents_.push_back(i);
      auto& senders = senders_to_[i];
      std::sort(senders.begin(), senders.end());
      senders.erase(std::unique(senders.begin(), senders.end()), senders.end());
      decided_[i] = 0;
      sent_[i] = 0;
    }
    if (pacing_agents_.empty()) pacing_agents_ = all_agents_;  // a plant without inputs
    all_decided_ = CounterFloor(all_agents_.size());
    pacing_decided_ = CounterFloor(pacing_agents_.size());
    for (int32_t i : pacing_agents_) paces_.insert(i);
    for (int j = 1; j <= agents_; ++j) {
      if (!owns(j)) continue;
      for (int32_t i : senders_to_.at(j)) receivers_of_[i].push_back(j);
      frame_candidates_.insert(j);
    }
    for (const auto& attack : pipeline_.attacks()) attack_counts_[attack->name()];
  }

  void begin() override {
    make_directories(paths_.traces());
    std::vector<std::string> log_columns{"step", "time", "attack", "kind", "link", "from", "to", "channel", "ack",
                                         "action", "delivery_step", "original", "delivered"};
    std::vector<std::string> transmission_columns{"step", "time", "kind", "from", "to", "channel", "message", "outcome"};
    if (split_)
      for (auto* columns : {&log_columns, &transmission_columns}) columns->push_back("order");
    attack_log_ = std::make_unique<CsvTrace>(paths_.traces() + "/" + output_name("attack_log") + ".csv", log_columns);
    transmissions_ =
        std::make_unique<CsvTrace>(paths_.traces() + "/" + output_name("transmissions") + ".csv", transmission_columns);
  }

  void on_receive(const Received& received) override {
    if (received.topic == Topic::kControl) {
      if (std::get<StepCommand>(received.message).stop) throw StopRequested{};
      return;
    }
    if (received.topic != Topic::kFrameSent) return;
    const auto& frame = std::get<StepFrame>(received.message);
    const uint32_t k = frame.header.step;
    const int32_t sender = frame.header.sender;
    if (sender != node_id::kPlant && !known_agent(sender))
      throw RunError("attacker: step " + std::to_string(k) + ": a frame from " + node_name_of_id(sender) +
                     ", which is not in the scenario");
    if (sender == node_id::kPlant && !frame.actuations.empty()) {
      file_early_plant_frame(frame);
    } else if (sender == node_id::kPlant) {
      file_plant_frame(frame);
    } else {
      if (frame.steps != 1)
        throw RunError("attacker: step " + std::to_string(k) + ": a frame from " + node_name_of_id(sender) +
                       " that covers " + std::to_string(frame.steps) + " steps (an agent's covers one)");
      if (k < decided_[sender] || !agent_frames_[sender].emplace(k, frame).second)
        throw RunError("attacker: step " + std::to_string(k) + ": a second frame from " + node_name_of_id(sender));
    }
    // Every sample is decided as soon as its frame is here (each sender's
    // frames in step order); a receiver's frame goes out as soon as every
    // sample it can contain is decided. Decisions do not depend on the order
    // of the links (attack.hpp), and the rows are written per step in
    // canonical order (flush_completed_steps()), so no arrival order reaches
    // any output.
    while (plant_frames_.contains(measured_)) decide_plant_frame();
    if (sender != node_id::kPlant) {
      auto& frames = agent_frames_[sender];
      while (frames.contains(decided_[sender])) decide_agent_frame(sender);
    }
    // Sending the plant its actuation can settle an early frame of the
    // plant, whose measurements then make more frames ready.
    while (send_ready_frames())
      while (plant_frames_.contains(measured_)) decide_plant_frame();
    flush_completed_steps();
  }

  uint32_t completed() const override { return completed_; }

  std::string waiting_for() const override {
    if (completed_ >= steps_) return "the stop command";
    if (measured_ <= completed_) return "the plant's frame of step " + std::to_string(completed_);
    std::string names;
    for (int i = 1; i <= agents_; ++i)
      if (decided_.at(i) <= completed_) names += (names.empty() ? "" : ", ") + node_name_of_id(i);
    return "the frames of step " + std::to_string(completed_) + " from " + names;
  }

  void write_completed_rows() override {
    for (CsvTrace* trace : {attack_log_.get(), transmissions_.get()})
      if (trace) trace->write_committed();
  }

  void end() override {
    write_completed_rows();
    write_stats();
  }

 private:
  /// One row of transmissions.csv: a link sample that is not a measurement,
  /// in the direction it travelled (an ack from the estimate's receiver).
  struct TransmissionRow {
    uint32_t step;
    double time;
    LinkKind kind;
    int32_t from, to;
    int channel;
    bool is_ack;
    const char* outcome;  ///< delivered | dropped | altered | delayed | altered+delayed
  };
  /// The rows one or more decisions produced, not yet written.
  struct DecisionRows {
    std::vector<std::vector<std::string>> attack_log;
    std::vector<TransmissionRow> transmissions;
  };
  /// The rows of one agent sample, with its place in the step's canonical order.
  struct KeyedRows {
    std::array<int64_t, 5> key{};
    DecisionRows rows;
  };
  struct StepRows {
    std::vector<KeyedRows> measurements;  ///< phase (a), already in canonical order (sensor, channel)
    std::vector<KeyedRows> agents;        ///< phase (b), sorted when written
  };

  /// The file name of an output: "attack_log", or its part of a split middlebox.
  std::string output_name(const std::string& base) const {
    return split_ ? base + ".part-" + std::to_string(middlebox_) : base;
  }
  /// Does this middlebox decide the samples delivered to `receiver`?
  bool owns(int32_t receiver) const { return !split_ || layout_.owns(middlebox_, receiver); }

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
  /// as sent and as finally delivered, and the final delivery step; they and
  /// the sample's transmissions row are added to `rows`.
  /// `record` false: a sample another middlebox owns and logs (a split
  /// middlebox follows the plant's actuations): decided, not counted or logged.
  bool decide(LinkSample& sample, DecisionRows& rows, bool record = true) {
    auto counter = counters_.find(sample.link);
    if (counter == counters_.end())
      throw RunError("attacker: sample on a link that is not in the scenario: " + std::string(kind_name(sample.link.kind)) +
                     " " + node_name_of_id(sample.link.from) + "->" + node_name_of_id(sample.link.to));
    const std::vector<double> original = sample.values;
    const PipelineOutcome outcome = pipeline_.process(sample);
    if (!record) return !outcome.dropped;
    LinkCounters& c = counter->second;
    (sample.is_ack ? c.acks_sent : c.sent)++;
    const char* outcome_text = "delivered";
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
        outcome_text = outcome.altered ? "altered+delayed" : "delayed";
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
      rows.attack_log.push_back({std::to_string(sample.step), format_double(sample.time), attack.name(), attack.kind(),
                        kind_name(sample.link.kind), node_name_of_id(sample.link.from),
                        node_name_of_id(sample.link.to), std::to_string(sample.channel), sample.is_ack ? "1" : "0",
                        action_name(action), outcome.dropped ? "" : std::to_string(sample.delivery_step),
                        values_cell(original), outcome.dropped ? "" : values_cell(sample.values)});
    }
    if (sample.link.kind != LinkKind::kMeasurement) {
      const bool forward = !sample.is_ack;
      // Formatted and written with the step's rows (flush_completed_steps()).
      rows.transmissions.push_back({sample.step, sample.time, sample.link.kind,
                                        forward ? sample.link.from : sample.link.to,
                                        forward ? sample.link.to : sample.link.from, sample.channel, sample.is_ack,
                                        outcome_text});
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
  /// nothing was delivered to it: the frame is still its input set), or of
  /// `steps` delivery steps from it in one frame.
  void send_frame(uint32_t delivery_step, int32_t receiver, uint32_t steps = 1) {
    StepFrame frame;
    for (uint32_t d = delivery_step; d < delivery_step + steps; ++d) {
      auto step_it = outbox_.find(d);
      if (step_it == outbox_.end()) continue;
      if (auto it = step_it->second.find(receiver); it != step_it->second.end()) {
        if (steps == 1) {
          frame = std::move(it->second);
        } else {
          auto append = [](auto& to, auto& from) { std::move(from.begin(), from.end(), std::back_inserter(to)); };
          append(frame.measurements, it->second.measurements);
          append(frame.messages, it->second.messages);
          append(frame.actuations, it->second.actuations);
        }
        step_it->second.erase(it);
      }
      if (step_it->second.empty()) outbox_.erase(step_it);
    }
    frame.header = header(delivery_step);
    frame.receiver = receiver;
    frame.steps = steps;
    if (!owns(receiver)) return;  // the plant's frame, followed for its early frames: another middlebox sends it
    transport_.write(TopicKey(Topic::kFrameDelivered, receiver), AnyMessage(std::move(frame)));  // moved: no copy
  }

  bool known_agent(int32_t id) const { return id >= 1 && id <= agents_; }

  /// Files the plant's frame as one frame per step it covers (a plant that
  /// runs ahead sends several steps in one), each with its measurements.
  void file_plant_frame(StepFrame frame) {
    const uint32_t first = frame.header.step;
    const uint64_t end = uint64_t{first} + frame.steps;
    auto fail = [&](uint32_t k, const std::string& what) {
      throw RunError("attacker: step " + std::to_string(k) + ": " + what);
    };
    if (frame.steps == 0 || frame.steps > kPlantBatch)
      fail(first, "a frame from the plant that covers " + std::to_string(frame.steps) + " steps (1 to " +
                      std::to_string(kPlantBatch) + ")");
    if (end > uint64_t{steps_}) fail(first, "a frame from the plant beyond the last step");
    for (uint64_t k = first; k < end; ++k)
      if (k < measured_ || plant_frames_.contains(static_cast<uint32_t>(k)) || early_frames_.contains(static_cast<uint32_t>(k)))
        fail(static_cast<uint32_t>(k), "a second frame from the plant");
    if (frame.steps == 1) {
      plant_frames_.emplace(first, std::move(frame));
      return;
    }
    for (const Measurement& m : frame.measurements)
      if (m.header.step < first || m.header.step >= end)
        fail(first, "a measurement of step " + std::to_string(m.header.step) + " in the plant's frame of steps " +
                        std::to_string(first) + ".." + std::to_string(end - 1));
    for (uint64_t k = first; k < end; ++k) plant_frames_[static_cast<uint32_t>(k)].header.step = static_cast<uint32_t>(k);
    for (Measurement& m : frame.measurements) plant_frames_[m.header.step].measurements.push_back(std::move(m));
  }

  /// An early frame of the plant (PlantNode::send_early_frame()): the
  /// measurements of one step from its speculated interval, and as its
  /// actuations the inputs they assume. It waits until the actuation the
  /// plant gets for that step is decided (settle_early_frame()).
  void file_early_plant_frame(const StepFrame& frame) {
    const uint32_t k = frame.header.step;
    auto fail = [&](const std::string& what) { throw RunError("attacker: step " + std::to_string(k) + ": " + what); };
    if (frame.steps != 1) fail("an early frame from the plant that covers " + std::to_string(frame.steps) + " steps");
    if (plant_batch_ != 1 || k == 0 || k >= steps_) fail("an early frame from a plant that has no actuation for it");
    if (k < measured_ || plant_frames_.contains(k) || early_frames_.contains(k)) fail("a second frame from the plant");
    for (const Measurement& m : frame.measurements)
      if (m.header.step != k) fail("a measurement of step " + std::to_string(m.header.step) + " in the plant's early frame");
    early_frames_.emplace(k, frame);
    settle_early_frame(k);
  }

  /// Once the plant's actuation of step k is decided and its early frame of
  /// k is here: the frame is the plant's frame of step k if every delivered
  /// actuation carries, bit for bit, the value of its channel that the frame
  /// assumed (delivery_keeps_inputs(), the plant's rule too), and is dropped
  /// otherwise (the plant then sends its frame of k). Returns
  /// whether it was taken.
  bool settle_early_frame(uint32_t k) {
    auto early = early_frames_.find(k);
    auto delivered = delivered_to_plant_.find(k);
    if (early == early_frames_.end() || delivered == delivered_to_plant_.end()) return false;
    const bool kept = delivery_keeps_inputs(delivered->second, early->second.actuations);
    StepFrame frame = std::move(early->second);
    early_frames_.erase(early);
    delivered_to_plant_.erase(delivered);
    if (!kept) return false;
    frame.actuations.clear();
    plant_frames_.emplace(k, std::move(frame));
    return true;
  }

  /// Phase (a) of step measured_: the plant's measurements sampled then.
  void decide_plant_frame() {
    const uint32_t k = measured_;
    delivered_to_plant_.erase(delivered_to_plant_.begin(), delivered_to_plant_.upper_bound(k));
    auto node = plant_frames_.extract(k);
    std::vector<Measurement>& measurements = node.mapped().measurements;
    std::sort(measurements.begin(), measurements.end(), [](const Measurement& a, const Measurement& b) {
      return std::tie(a.sensor, a.channel) < std::tie(b.sensor, b.channel);
    });
    StepRows& rows = step_rows_[k];
    for (Measurement& m : measurements) {
      if (!owns(m.sensor)) continue;
      LinkSample sample{LinkId{LinkKind::kMeasurement, node_id::kPlant, m.sensor}, m.channel, false, m.header.step,
                        m.header.sim_time, m.values, m.header.delivery_step};
      KeyedRows& keyed = rows.measurements.emplace_back();
      keyed.key = {m.sensor, m.channel, 0, 0, 0};
      if (!decide(sample, keyed.rows)) continue;
      m.values = sample.values;
      m.header.delivery_step = sample.delivery_step;
      outbox(m.header.delivery_step, m.sensor).measurements.push_back(std::move(m));
    }
    ++measured_;
    for (int j = 1; j <= agents_; ++j)
      if (owns(j)) frame_candidates_.insert(j);
  }

  /// Phase (b), for one agent: its messages and actuation of step
  /// decided_[sender], each with its canonical place among the step's.
  void decide_agent_frame(int32_t sender) {
    const uint32_t k = decided_[sender];
    auto node = agent_frames_[sender].extract(k);
    StepFrame& frame = node.mapped();
    std::vector<KeyedRows>& rows = step_rows_[k].agents;
    for (AgentMessage& m : frame.messages) {
      if (!owns(m.receiver)) continue;
      const bool is_ack = m.kind == AgentMessageKind::kAck;
      // An ack from j to i travels back on the estimate link i -> j.
      LinkId link = is_ack ? LinkId{LinkKind::kEstimate, m.receiver, m.header.sender}
                           : LinkId{LinkKind::kEstimate, m.header.sender, m.receiver};
      LinkSample sample{link, -1, is_ack, m.header.step, m.header.sim_time, m.values, m.header.delivery_step};
      KeyedRows& keyed = rows.emplace_back();
      keyed.key = {0, m.header.sender, m.receiver, static_cast<int64_t>(m.kind), m.acked_step};
      if (!decide(sample, keyed.rows)) continue;
      m.values = sample.values;
      m.header.delivery_step = sample.delivery_step;
      outbox(m.header.delivery_step, m.receiver).messages.push_back(std::move(m));
    }
    const bool plant_owned = owns(node_id::kPlant);
    DecisionRows unlogged;
    for (Actuation& a : frame.actuations) {
      LinkSample sample{LinkId{LinkKind::kActuation, a.header.sender, node_id::kPlant, a.channel}, a.channel, false,
                        a.header.step, a.header.sim_time, a.values, a.header.delivery_step};
      DecisionRows* logged = &unlogged;
      if (plant_owned) {
        KeyedRows& keyed = rows.emplace_back();
        keyed.key = {1, a.channel, a.header.sender, 0, 0};
        logged = &keyed.rows;
      }
      if (!decide(sample, *logged, plant_owned)) continue;
      a.values = sample.values;
      a.header.delivery_step = sample.delivery_step;
      outbox(a.header.delivery_step, node_id::kPlant).actuations.push_back(std::move(a));
    }
    all_decided_.step_up(k);
    if (paces_.contains(sender)) pacing_decided_.step_up(k);
    ++decided_[sender];
    if (auto it = receivers_of_.find(sender); it != receivers_of_.end())
      frame_candidates_.insert(it->second.begin(), it->second.end());
  }

  /// Agent j's frame of delivery step s can hold the measurements of s and
  /// what was sent in steps < s by the agents it shares a link with (their
  /// estimates, or their acks of its own); a delay only moves a sample later.
  /// So it is complete once phase (a) of s and those agents' frames of s - 1
  /// are decided.
  bool agent_frame_ready(int32_t j, uint32_t s) const {
    return s < steps_ && measured_ > s && decided_through(senders_to_.at(j), s);
  }

  /// The plant's frame of delivery step s holds the actuation of s - 1, so
  /// it needs the frames of s - 1 of the agents that actuate. A plant
  /// without inputs gets it once every agent's frame of s - 1 is decided:
  /// its frames are then only the pace that keeps it a few steps ahead.
  bool plant_frame_ready(uint32_t s) const {
    return s <= steps_ && pacing_decided_.floor() >= s;
  }

  bool step_decided(uint32_t k) const { return measured_ > k && all_decided_.floor() >= k + 1; }

  /// Every one of `agents` has its frames of steps < `steps` decided.
  bool decided_through(const std::vector<int32_t>& agents, uint32_t steps) const {
    return std::all_of(agents.begin(), agents.end(), [&](int32_t i) { return decided_.at(i) >= steps; });
  }

  /// Sends every frame that is complete. A plant that waits for its frame
  /// (it has not sent the measurements of that step) gets it first; a plant
  /// that runs ahead waits for nothing, so the agents' frames go first.
  /// Returns whether an early frame of the plant was taken (its
  /// measurements are then to be decided).
  bool send_ready_frames() {
    const bool plant_waits = measured_ <= plant_sent_ && plant_frames_.empty();
    bool taken = plant_waits && send_ready_plant_frames();
    // Only a receiver whose frame a decision since the last pass concerns
    // can have one ready (frame_candidates_), in the order of all of them.
    const std::set<int32_t> candidates = std::exchange(frame_candidates_, {});
    for (int32_t j : candidates)
      while (agent_frame_ready(j, sent_[j])) send_frame(sent_[j]++, j);
    taken = send_ready_plant_frames() || taken;
    return taken;
  }

  /// One frame per delivery step, or, to a plant that runs ahead, one per
  /// kPlantBatch of them (the last may cover fewer), once all are ready.
  /// A frame of one step settles the plant's early frame of that step;
  /// returns whether one was taken.
  bool send_ready_plant_frames() {
    bool taken = false;
    for (;;) {
      const uint32_t last = std::min(steps_, plant_sent_ + plant_batch_ - 1);
      if (plant_sent_ > last || !plant_frame_ready(last)) return taken;
      if (plant_batch_ == 1 && plant_sent_ < steps_) {
        std::vector<Actuation>& delivered = delivered_to_plant_[plant_sent_];
        if (auto step = outbox_.find(plant_sent_); step != outbox_.end())
          if (auto it = step->second.find(node_id::kPlant); it != step->second.end()) delivered = it->second.actuations;
      }
      send_frame(plant_sent_, node_id::kPlant, last - plant_sent_ + 1);
      plant_sent_ = last + 1;
      if (plant_batch_ == 1) taken = settle_early_frame(last) || taken;
    }
  }

  /// Writes the rows of every step whose samples are all decided and whose
  /// frames are all sent, in step order: per step, the measurements' rows
  /// (phase a), then the agents' samples' in canonical order (sender,
  /// receiver, kind, acked step; then actuation by channel and sender), as
  /// if all of them had been decided at once. One write per file and call.
  void flush_completed_steps() {
    while (completed_ < steps_ && step_decided(completed_) && plant_sent_ > completed_ + 1) {
      auto node = step_rows_.extract(completed_);
      if (!node.empty()) {
        StepRows& rows = node.mapped();
        for (const KeyedRows& keyed : rows.measurements) write_rows(keyed, completed_, 0);
        std::sort(rows.agents.begin(), rows.agents.end(),
                  [](const KeyedRows& a, const KeyedRows& b) { return a.key < b.key; });
        for (const KeyedRows& keyed : rows.agents) write_rows(keyed, completed_, 1);
      }
      ++completed_;
    }
    attack_log_->commit();
    transmissions_->commit();
  }

  /// The rows of one sample. A split middlebox adds their place in the
  /// canonical order of the step (`phase` 0: measurements, 1: agent
  /// samples; then the sample's key) as a last cell, by which the launcher
  /// merges the parts (middlebox_merge.hpp).
  void write_rows(const KeyedRows& keyed, uint32_t step, int phase) {
    const DecisionRows& rows = keyed.rows;
    std::string order;
    if (split_) {
      order = std::to_string(step) + " " + std::to_string(phase);
      for (int64_t part : keyed.key) order += " " + std::to_string(part);
    }
    for (const std::vector<std::string>& row : rows.attack_log) {
      if (!split_) {
        attack_log_->stage(row);
        continue;
      }
      std::vector<std::string> cells = row;
      cells.push_back(order);
      attack_log_->stage(cells);
    }
    for (const TransmissionRow& r : rows.transmissions) {
      if (!split_) {
        transmissions_->stage_cells({CellText::integer(r.step).view(), CellText::real(r.time).view(), kind_name(r.kind),
                                     name_of(r.from), name_of(r.to), CellText::integer(r.channel).view(),
                                     r.is_ack ? "ack" : "data", r.outcome});
        continue;
      }
      transmissions_->stage_cells({CellText::integer(r.step).view(), CellText::real(r.time).view(), kind_name(r.kind),
                                   name_of(r.from), name_of(r.to), CellText::integer(r.channel).view(),
                                   r.is_ack ? "ack" : "data", r.outcome, order});
    }
  }

  /// node_name_of_id(), kept for the ids of the run (rows name them often).
  std::string_view name_of(int32_t id) {
    auto it = names_.find(id);
    if (it == names_.end()) it = names_.emplace(id, node_name_of_id(id)).first;
    return it->second;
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
    write_file_atomically(paths_.stats() + "/" + output_name("attacker") + ".json",
                          nlohmann::json{{"steps_completed", completed_}, {"links", links}, {"attacks", attacks}}.dump(
                              2, ' ', false, nlohmann::json::error_handler_t::replace));
  }

  ProcessLayout layout_;
  int middlebox_;  ///< 1..M
  bool split_;     ///< M > 1: decides only its receivers' samples, writes parts
  AttackPipeline pipeline_;
  int agents_;
  /// Delivery steps per frame to the plant: kPlantBatch for a plant that
  /// runs ahead (plant_runs_ahead()), else 1.
  uint32_t plant_batch_;
  /// Agent j -> the agents whose frames can hold samples for j: those with
  /// an estimate link to j, and those j has one to (their acks).
  std::map<int32_t, std::vector<int32_t>> senders_to_;
  std::vector<int32_t> all_agents_;     ///< 1..N
  /// Whose frames of s - 1 the plant's frame of s waits for: the agents with
  /// an actuation link, or every agent for a plant without inputs.
  std::vector<int32_t> pacing_agents_;
  std::set<int32_t> paces_;              ///< pacing_agents_, for lookup
  CounterFloor all_decided_{0};          ///< floor of decided_ over all agents
  CounterFloor pacing_decided_{0};       ///< floor of decided_ over pacing_agents_
  /// Agent i -> the receivers (this middlebox's) whose frames i's can hold
  /// samples for: the inverse of senders_to_.
  std::map<int32_t, std::vector<int32_t>> receivers_of_;
  /// The receivers that may have a frame ready: every one after the plant's
  /// frame of a step is decided, the receivers of i after i's.
  std::set<int32_t> frame_candidates_;
  uint32_t completed_ = 0;  ///< steps whose samples are decided, frames sent and rows written
  uint32_t measured_ = 0;   ///< steps whose plant frame is decided (phase a)
  std::map<int32_t, uint32_t> decided_;  ///< agent -> steps whose frame is decided (phase b)
  std::map<int32_t, uint32_t> sent_;     ///< agent -> next delivery step of its frame
  uint32_t plant_sent_ = 1;               ///< next delivery step of the plant's frame
  std::map<uint32_t, StepFrame> plant_frames_;                     // step written -> plant frame, not yet decided
  std::map<uint32_t, StepFrame> early_frames_;                     // step -> early plant frame, not yet settled
  std::map<uint32_t, std::vector<Actuation>> delivered_to_plant_;  // delivery step -> actuations sent to the plant
  std::map<int32_t, std::map<uint32_t, StepFrame>> agent_frames_;  // agent -> step written -> frame, not yet decided
  std::map<uint32_t, std::map<int32_t, StepFrame>> outbox_;        // delivery step -> receiver -> frame
  std::map<LinkId, LinkCounters> counters_;
  struct AttackCounts {
    uint64_t dropped = 0, altered = 0, replayed = 0, delayed = 0;  ///< altered includes replayed
  };
  std::map<std::string, AttackCounts> attack_counts_;
  std::unique_ptr<CsvTrace> attack_log_;
  std::unique_ptr<CsvTrace> transmissions_;
  std::map<uint32_t, StepRows> step_rows_;  ///< step -> rows not yet written
  std::map<int32_t, std::string> names_;    ///< name_of()
};

}  // namespace

std::unique_ptr<LockstepNode> make_attacker_node(const NodeContext& context, int middlebox) {
  return std::make_unique<AttackerNode>(context, middlebox);
}

}  // namespace resbed
