#include "plant/plant_node.hpp"

#include <chrono>
#include <fstream>
#include <optional>
#include <nlohmann/json.hpp>

#include "plant/noise_source.hpp"
#include "plant/plant_simulator.hpp"
#include "resbed/csv_trace.hpp"
#include "resbed/errors.hpp"
#include "resbed/finite_values.hpp"
#include "resbed/output_file.hpp"
#include "resbed/registry.hpp"
#include "resbed/rng.hpp"
#include "resbed/spec/reader.hpp"

namespace resbed {

std::shared_ptr<const PlantModel> make_plant_model(const Scenario& scenario, const std::string& work_directory) {
  const PlantSpec& spec = scenario.plant;
  const PlantKindEntry* kind = registry().plant(spec.model);
  if (kind == nullptr) throw Error("plant: plant kind '" + spec.model + "' is not registered");
  std::shared_ptr<const PlantModel> model =
      kind->make_model(spec.spec, PlantSetup{scenario.step, scenario.duration, scenario.seed, work_directory});
  // The descriptor is what the rest of the run was told: the model must match it.
  const PlantDescriptor& d = spec.descriptor;
  auto mismatch = [&](const std::string& what) {
    throw Error("plant: model '" + spec.model + "' does not match its descriptor: " + what);
  };
  if (model->state_names() != d.state_names) mismatch("state names");
  if (model->input_size() != d.input_size()) mismatch("input size");
  std::vector<int> ids;
  for (const SensorDescriptor& s : d.sensors) {
    ids.push_back(s.agent);
    if (model->channel_sizes(s.agent) != s.channel_sizes) mismatch("channels of sensor " + std::to_string(s.agent));
  }
  if (model->sensor_ids() != ids) mismatch("sensor ids");
  return model;
}

namespace {

class PlantNode final : public LockstepNode {
 public:
  explicit PlantNode(const NodeContext& context)
      : LockstepNode(context, Role::kPlant, 0),
        model_(make_plant_model(context.scenario, context.paths.out_dir)),
        simulator_(make_plant_stepper(model_, context.scenario.plant.integrator)),
        noise_(context.scenario.plant.descriptor.noise, model_->noise_size(),
               derive_seed(context.scenario.seed, "plant.noise")),
        u_(Eigen::VectorXd::Zero(model_->input_size())),
        w_(Eigen::VectorXd::Zero(model_->noise_size())),
        collector_(node_id::kPlant),
        realtime_(context.realtime) {
    if (realtime_.enabled()) schedule_.emplace(context.scenario.step, realtime_.factor);
    runs_ahead_ = plant_runs_ahead(context.scenario, realtime_.enabled());
    int offset = 0;
    for (int size : context.scenario.plant.descriptor.input_channel_sizes) {
      input_offsets_.push_back(offset);
      input_sizes_.push_back(size);
      offset += size;
    }
    for (int sensor : model_->sensor_ids()) channels_.emplace_back(sensor, static_cast<int>(model_->channel_sizes(sensor).size()));
  }

  void begin() override {
    make_directories(paths_.traces());
    std::vector<std::string> columns{"step", "time"};
    for (const std::string& name : model_->state_names()) columns.push_back(name);
    trace_ = std::make_unique<CsvTrace>(paths_.traces() + "/true_state.csv", columns);
  }

  void on_receive(const Received& received) override {
    if (received.topic == Topic::kControl) {
      if (std::get<StepCommand>(received.message).stop) throw StopRequested{};
      if (!started_) start_time_ = std::chrono::steady_clock::now();
      started_ = true;
    } else {
      collector_.accept(received);
    }
    advance();
  }

  /// Real-time mode: the release of the step whose inputs are here.
  std::optional<std::chrono::steady_clock::time_point> wakeup_at() const override { return due_; }
  void on_wakeup() override { advance(); }

  /// Every step whose inputs are here (in real-time mode: and whose release
  /// has come, else due_ says when), then the frame of what it measured;
  /// then, while the next inputs are on their way, a speculation.
  void advance() {
    due_.reset();
    while (started_ && completed_ < steps_ && inputs_ready(completed_)) {
      if (schedule_ && !released(completed_)) break;
      step(completed_);
    }
    // It cannot take its next step now: what it measured goes out.
    send_batch();
    if (started_ && completed_ < steps_ && !inputs_ready(completed_)) speculate(completed_);
  }

  /// Step k > 0 needs the actuation the middlebox delivered for it. A plant
  /// that runs ahead (no inputs, not paced: plant_runs_ahead()) needs
  /// nothing of the agents, so it runs up to kPlantLookahead steps ahead of
  /// the frames it is delivered (every frame is still consumed, and must be
  /// empty): its numbers cannot depend on them, and the lockstep's critical
  /// path loses the plant's two hops.
  bool inputs_ready(uint32_t k) const {
    if (k == 0) return true;
    if (!runs_ahead_) return collector_.complete(k);
    return k <= kPlantLookahead || collector_.complete(k - kPlantLookahead);
  }

  uint32_t completed() const override { return completed_; }
  uint32_t deadline_misses() const override { return static_cast<uint32_t>(deadlines_.misses()); }

  std::string waiting_for() const override {
    if (!started_) return "the coordinator's start";
    if (completed_ >= steps_) return "the stop command";
    const uint32_t needed = runs_ahead_ ? completed_ - kPlantLookahead : completed_;
    return "the attacker's actuation frame of step " + std::to_string(needed);
  }

  void write_completed_rows() override {
    if (trace_) trace_->write_committed();
  }

  void end() override {
    write_completed_rows();
    make_directories(paths_.stats());
    nlohmann::json stats{{"steps_completed", completed_},
                         {"sim_time_s", simulator_->time()},
                         {"early_frames", {{"sent", early_frames_sent_}, {"taken", early_frames_taken_}}}};
    if (schedule_) {
      const LatenessSummary late = deadlines_.summary();
      stats["realtime"] = {{"factor", realtime_.factor},
                           {"overrun", overrun_policy_text(realtime_)},
                           {"steps_timed", late.steps},
                           {"deadline_misses", late.misses},
                           {"longest_miss_run", late.longest_miss_run},
                           {"lateness_p50_s", late.p50_s},
                           {"lateness_p99_s", late.p99_s},
                           {"lateness_max_s", late.max_s}};
    }
    write_file_atomically(paths_.stats() + "/plant.json", stats.dump(2));
  }

 private:
  /// Real-time mode: the inputs of step k are here, so step k-1's work has
  /// ended: its lateness is now - d_{k-1} (filed once). Then whether the
  /// release r_k (an absolute deadline: no drift) has come; if not, due_ is
  /// r_k and the driver wakes the node then (lockstep_node.hpp), in a wait
  /// that a signal or the stop command ends. Only when, never what: a paced
  /// run's numbers are the unpaced ones.
  bool released(uint32_t k) {
    const auto now = std::chrono::steady_clock::now();
    if (k > 0 && timed_ < k) {
      const auto late = now - (start_time_ + schedule_->deadline_offset(k - 1));
      deadlines_.record(k - 1, std::chrono::duration_cast<std::chrono::nanoseconds>(late));
      timed_ = k;
      if (deadlines_.must_fail(realtime_))
        throw RunError("plant: real time at factor " + spec::fmt(realtime_.factor) + " not held: " +
                       std::to_string(deadlines_.misses()) + " deadline misses by step " + std::to_string(k - 1) +
                       " (t = " + spec::fmt((k - 1) * scenario_.step) + " s; --overrun " +
                       overrun_policy_text(realtime_) + ")");
    }
    const auto release = start_time_ + schedule_->release_offset(k);
    if (now >= release) return true;
    due_ = release;
    return false;
  }

  /// While the actuation of step k is on its way (the agents are at work on
  /// the measurements of step k - 1), the interval [t_{k-1}, t_k] is
  /// integrated on the guess that u has not changed, when it did not change
  /// at the last step either. A right guess takes the plant's integration
  /// off the step's critical path (agent -> middlebox -> plant ->
  /// middlebox -> agent); a wrong one costs the work and nothing else
  /// (PlantSimulator::speculate): the numbers are those of a run without it.
  void speculate(uint32_t k) {
    if (input_sizes_.empty() || !input_held_ || simulator_->speculating()) return;
    if (simulator_->speculate(k * scenario_.step, w_) && simulator_->speculation_ready() && !schedule_)
      send_early_frame(k);
  }

  /// The measurements of step k from the speculated interval, sent before
  /// the actuation of step k is here, with the inputs they assume (u, one
  /// Actuation per input channel). The middlebox takes them as the plant's
  /// frame of step k if every actuation it delivers for step k carries
  /// exactly those values (then u is unchanged and the speculation is the
  /// interval, bit for bit), and the plant then sends no other frame for k;
  /// otherwise both drop it and the plant sends its frame of step k as
  /// usual. The step's pace loses the middlebox -> plant -> middlebox hops.
  /// Not in real time: a paced plant's measurements wait for their release.
  void send_early_frame(uint32_t k) {
    StepFrame frame;
    frame.header = header(k);
    frame.receiver = node_id::kAttacker;
    frame.steps = 1;
    bool finite = true;
    append_measurements(frame, k, [&](int sensor, int channel) {
      Eigen::VectorXd y = simulator_->measure_speculated(sensor, channel);
      finite = finite && y.allFinite();
      return y;
    });
    if (!finite) return;  // the step itself, if it comes out so, fails naming the value
    for (std::size_t c = 0; c < input_sizes_.size(); ++c) {
      Actuation& a = frame.actuations.emplace_back();
      a.header = header(k);
      a.channel = static_cast<int32_t>(c);
      a.values.assign(u_.data() + input_offsets_[c], u_.data() + input_offsets_[c] + input_sizes_[c]);
    }
    early_assumed_ = frame.actuations;  // for delivery_keeps_inputs() when its actuation is here
    transport_.write(Topic::kFrameSent, AnyMessage(std::move(frame)));  // moved: no copy of the frame
    early_step_ = k;
    ++early_frames_sent_;
  }

  /// Appends the measurements of step k, every sensor and channel in order,
  /// as `measure(sensor, channel)` gives them.
  template <typename Measure>
  void append_measurements(StepFrame& frame, uint32_t k, Measure measure) const {
    for (const auto& [sensor, channels] : channels_) {
      for (int channel = 0; channel < channels; ++channel) {
        Measurement& m = frame.measurements.emplace_back();
        m.header = header(k);
        m.sensor = sensor;
        m.channel = channel;
        const Eigen::VectorXd y = measure(sensor, channel);
        m.values.assign(y.data(), y.data() + y.size());
      }
    }
  }

  void step(uint32_t k) {
    const double t_k = k * scenario_.step;
    bool early_taken = false;  // the middlebox has this step's measurements (send_early_frame())
    if (k > 0) {
      if (!runs_ahead_) {
        const DeliveryCollector::StepSet set = collector_.take(k);
        early_taken = early_step_ == k && delivery_keeps_inputs(set.actuations, early_assumed_);
        const Eigen::VectorXd last_u = u_;
        apply_actuation(set);
        input_held_ = u_ == last_u;
      } else if (k > kPlantLookahead) {
        apply_actuation(collector_.take(k - kPlantLookahead));  // throws for any actuation: there are no channels
      }
      early_step_.reset();
      simulator_->advance(t_k, u_, w_);
    }
    require_finite(simulator_->state(), model_->state_names(), "state", "plant", k);
    const bool record = k % scenario_.recording.every == 0 || k + 1 == steps_;
    if (record) trace_->stage(k, t_k, simulator_->state());  // written once the frame is out
    if (early_taken) {
      ++early_frames_taken_;
      trace_->commit();  // its frame went out early
    } else {
      if (batch_open_) {
        ++batch_.steps;
      } else {
        batch_.header = header(k);
        batch_.steps = 1;
        batch_open_ = true;
      }
      append_measurements(batch_, k, [&](int sensor, int channel) {
        Eigen::VectorXd y = simulator_->measure(sensor, channel);
        require_finite(y, {}, "measurement of sensor " + std::to_string(sensor) + " channel " + std::to_string(channel) + ",",
                       "plant", k);
        return y;
      });
      // One frame per step, but for a plant that runs ahead: up to
      // kPlantBatch steps, and whatever it has when it must wait (on_receive).
      if (!runs_ahead_ || batch_.steps == kPlantBatch || k + 1 == steps_) send_batch();
    }
    w_ = noise_.draw();
    completed_ = k + 1;
  }

  /// Writes the measurements of the steps since the last frame, then their rows.
  void send_batch() {
    if (!batch_open_) return;
    batch_.receiver = node_id::kAttacker;
    transport_.write(Topic::kFrameSent, AnyMessage(std::move(batch_)));  // moved: no copy of the frame
    trace_->commit();
    batch_ = StepFrame{};
    batch_open_ = false;
  }

  Header header(uint32_t k) const { return make_header(k, scenario_.step, node_id::kPlant, k); }

  void apply_actuation(const DeliveryCollector::StepSet& set) {
    // u stacks the input channels in channel order (PlantDescriptor::input_channel_sizes).
    for (const Actuation& a : set.actuations) {
      const int channels = static_cast<int>(input_sizes_.size());
      if (a.channel < 0 || a.channel >= channels ||
          static_cast<int>(a.values.size()) != input_sizes_[static_cast<std::size_t>(a.channel)])
        throw RunError("plant: actuation on channel " + std::to_string(a.channel) + " with " +
                       std::to_string(a.values.size()) + " values does not fit the plant's " +
                       std::to_string(channels) + " input channels");
      const int offset = input_offsets_[static_cast<std::size_t>(a.channel)];
      for (std::size_t r = 0; r < a.values.size(); ++r) u_[offset + static_cast<Eigen::Index>(r)] = a.values[r];
    }
  }

  std::shared_ptr<const PlantModel> model_;
  std::unique_ptr<PlantStepper> simulator_;  ///< PlantSimulator, or the model's own (an FMU)
  NoiseSource noise_;
  Eigen::VectorXd u_, w_;
  DeliveryCollector collector_;
  std::vector<int> input_offsets_, input_sizes_;
  std::vector<std::pair<int, int>> channels_;  ///< (sensor, channel count), in sensor order
  std::unique_ptr<CsvTrace> trace_;
  bool started_ = false;
  bool runs_ahead_ = false;  ///< plant_runs_ahead(): lookahead, and frames of several steps
  StepFrame batch_;          ///< the frame being filled: steps measured, not yet sent
  bool batch_open_ = false;  ///< batch_ holds at least one step
  bool input_held_ = false;  ///< the last actuation left u as it was (speculate() guesses it again)
  std::optional<uint32_t> early_step_;  ///< the step whose early frame is out (send_early_frame())
  std::vector<Actuation> early_assumed_;  ///< the inputs that early frame assumed
  uint64_t early_frames_sent_ = 0, early_frames_taken_ = 0;
  uint32_t completed_ = 0;
  RealtimeOptions realtime_;
  std::optional<RealtimeSchedule> schedule_;  ///< set in real-time mode
  DeadlineRecord deadlines_;
  std::chrono::steady_clock::time_point start_time_{};
  uint32_t timed_ = 0;  ///< real time: the lateness of the steps before this one is filed
  std::optional<std::chrono::steady_clock::time_point> due_;  ///< real time: the release it waits for
};

}  // namespace

std::unique_ptr<LockstepNode> make_plant_node(const NodeContext& context) { return std::make_unique<PlantNode>(context); }

}  // namespace resbed
