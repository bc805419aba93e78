#include "plant/plant_node.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

#include "plant/noise_source.hpp"
#include "plant/plant_simulator.hpp"
#include "resbed/csv_trace.hpp"
#include "resbed/errors.hpp"
#include "resbed/registry.hpp"
#include "resbed/rng.hpp"

namespace resbed {

std::shared_ptr<const PlantModel> make_plant_model(const Scenario& scenario) {
  const PlantSpec& spec = scenario.plant;
  const PlantKindEntry* kind = registry().plant(spec.model);
  if (kind == nullptr) throw Error("plant: plant kind '" + spec.model + "' is not registered");
  std::shared_ptr<const PlantModel> model =
      kind->make_model(spec.spec, PlantSetup{scenario.step, scenario.duration, scenario.seed});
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

class PlantNode final : public Node {
 public:
  explicit PlantNode(const NodeContext& context)
      : scenario_(context.scenario),
        transport_(context.transport),
        paths_(context.paths),
        model_(make_plant_model(context.scenario)),
        simulator_(model_, context.scenario.plant.integrator, 0.0),
        noise_(context.scenario.plant.descriptor.noise, model_->noise_size(),
               derive_seed(context.scenario.seed, "plant.noise")),
        u_(Eigen::VectorXd::Zero(model_->input_size())),
        w_(Eigen::VectorXd::Zero(model_->noise_size())),
        collector_(node_id::kPlant) {
    int offset = 0;
    for (int size : context.scenario.plant.descriptor.input_channel_sizes) {
      input_offsets_.push_back(offset);
      input_sizes_.push_back(size);
      offset += size;
    }
  }

  void run() override {
    join_run(transport_, Role::kPlant, 0, scenario_.agent_count(), discovery_timeout(scenario_.lockstep));
    make_directories(paths_.traces());
    std::vector<std::string> columns{"step", "time"};
    for (const std::string& name : model_->state_names()) columns.push_back(name);
    trace_ = std::make_unique<CsvTrace>(paths_.traces() + "/true_state.csv", columns);
    try {
      loop();
    } catch (const StopRequested&) {
    }
    make_directories(paths_.stats());
    std::ofstream(paths_.stats() + "/plant.json")
        << nlohmann::json{{"steps_completed", completed_}, {"sim_time_s", simulator_.time()}}.dump(2);
  }

 private:
  void loop() {
    const auto timeout = step_timeout(scenario_.lockstep);
    const uint32_t steps = scenario_.steps();
    const int every = scenario_.recording.every;
    for (uint32_t k = 0; k < steps; ++k) {
      const std::string where = "plant: step " + std::to_string(k) + ": ";
      wait_for_command(k, timeout, where);
      const double t_k = k * scenario_.step;
      if (k > 0) {
        const auto deadline = std::chrono::steady_clock::now() + timeout;
        while (!collector_.complete(k)) file(receive_or_fail(transport_, deadline, where + "waiting for actuation from attacker"));
        apply_actuation(collector_.take(k));
        simulator_.advance(t_k, u_, w_);
      }
      if (k % every == 0 || k + 1 == steps) trace_->row(k, t_k, simulator_.state());
      uint32_t sent = 0;
      for (int sensor : model_->sensor_ids()) {
        const std::vector<int> sizes = model_->channel_sizes(sensor);
        for (int channel = 0; channel < static_cast<int>(sizes.size()); ++channel) {
          Measurement m;
          m.header = header(k);
          m.sensor = sensor;
          m.channel = channel;
          const Eigen::VectorXd y = simulator_.measure(sensor, channel);
          m.values.assign(y.data(), y.data() + y.size());
          transport_.write(Topic::kMeasurementSent, m);
          ++sent;
        }
      }
      w_ = noise_.draw();
      StepAck ack;
      ack.header = header(k);
      ack.sent = sent;
      transport_.write(Topic::kAck, ack);
      completed_ = k + 1;
    }
    wait_for_command(steps, timeout, "plant: waiting for the stop command: ");
  }

  Header header(uint32_t k) const { return make_header(k, scenario_.step, node_id::kPlant, k); }

  /// Files samples until the coordinator opens step k; throws StopRequested
  /// on the stop command.
  void wait_for_command(uint32_t k, std::chrono::milliseconds timeout, const std::string& where) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (opened_ < static_cast<int64_t>(k)) file(receive_or_fail(transport_, deadline, where + "waiting for the coordinator"));
  }

  void file(const Received& received) {
    if (received.topic == Topic::kControl) {
      const auto& command = std::get<StepCommand>(received.message);
      if (command.stop) throw StopRequested{};
      opened_ = std::max<int64_t>(opened_, command.header.step);
      return;
    }
    collector_.accept(received);
  }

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

  const Scenario& scenario_;
  Transport& transport_;
  RunPaths paths_;
  std::shared_ptr<const PlantModel> model_;
  PlantSimulator simulator_;
  NoiseSource noise_;
  Eigen::VectorXd u_, w_;
  DeliveryCollector collector_;
  std::vector<int> input_offsets_, input_sizes_;
  std::unique_ptr<CsvTrace> trace_;
  int64_t opened_ = -1;
  uint32_t completed_ = 0;
};

}  // namespace

std::unique_ptr<Node> make_plant_node(const NodeContext& context) { return std::make_unique<PlantNode>(context); }

}  // namespace resbed
