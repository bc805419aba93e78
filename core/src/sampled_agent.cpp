#include "resbed/sampled_agent.hpp"

#include <algorithm>
#include <set>

#include "resbed/errors.hpp"
#include "resbed/graph.hpp"
#include "resbed/rng.hpp"

namespace resbed {

const char* to_string(InternalRole role) {
  switch (role) {
    case InternalRole::kSignal: return "signal";
    case InternalRole::kThreshold: return "threshold";
    case InternalRole::kFlag: return "flag";
    case InternalRole::kLevel: return "level";
  }
  return "?";
}

AgentSetup AgentSetup::of(const Scenario& scenario, int id) {
  const AgentSpec& spec = scenario.agent(id);
  AgentSetup setup;
  setup.id = id;
  setup.step = scenario.step;
  setup.in_weights = graph::in_neighbour_weights(scenario.topology.adjacency, id);
  setup.out_neighbours = graph::out_neighbours(scenario.topology.adjacency, id);
  if (const SensorDescriptor* sensor = scenario.plant.descriptor.sensor_of(id)) setup.channel_sizes = sensor->channel_sizes;
  setup.actuations = spec.actuations;
  setup.seed = derive_seed(scenario.seed, "agent-" + std::to_string(id));
  setup.plant_spec = &scenario.plant;
  return setup;
}

SampledAgent::SampledAgent(const AgentSetup& setup, int message_size, std::string who)
    : id_(setup.id),
      h_(setup.step),
      message_size_(message_size),
      who_(std::move(who)),
      channels_(setup.channel_sizes),
      actuations_(setup.actuations) {
  require(h_ > 0.0, "the step must be positive");
  for (const auto& [j, a] : setup.in_weights) {
    if (!(a > 0.0)) continue;
    require(j != id_, "an agent cannot be its own neighbour");
    neighbours_[j].a = a;
  }
}

void SampledAgent::require(bool ok, const std::string& what) const {
  if (!ok) throw Error(who_ + ": " + what);
}

void SampledAgent::update(const StepInputs& inputs) {
  channels_.file(inputs.measurements, who_);
  for (auto& [j, nb] : neighbours_) nb.delivered_now = false;
  for (const NeighbourSample& m : inputs.messages) {
    auto it = neighbours_.find(m.from);
    require(it != neighbours_.end(), "value from agent " + std::to_string(m.from) + ", which is not an in-neighbour");
    require(message_size_ < 0 || m.values.size() == message_size_,
            "neighbour value has " + std::to_string(m.values.size()) + " entries, expected " +
                std::to_string(message_size_));
    it->second.value = m.values;
    it->second.delivered_now = true;
  }
  for (const TransmissionOutcome& outcome : inputs.outcomes) on_outcome(outcome);
  on_sample(inputs.k, inputs.t);
}

std::vector<ActuationOutput> SampledAgent::actuation() const {
  std::vector<ActuationOutput> out = driven_actuation();
  std::set<int> driven;
  for (const ActuationOutput& a : out) {
    const bool declared = std::any_of(actuations_.begin(), actuations_.end(),
                                      [&](const ActuationSpec& s) { return s.channel == a.channel; });
    require(declared, "drives input channel " + std::to_string(a.channel) + ", which it does not declare in actuations");
    driven.insert(a.channel);
  }
  for (const ActuationSpec& s : actuations_)
    if (!driven.count(s.channel)) out.push_back({s.channel, s.nominal});
  std::sort(out.begin(), out.end(), [](const ActuationOutput& a, const ActuationOutput& b) { return a.channel < b.channel; });
  return out;
}

void SampledAgent::use_cvode(int size, const IntegratorSpec& spec) { cvode_ = std::make_unique<CvodeIntegrator>(size, spec); }

void SampledAgent::integrate(const OdeSystem& ode, double t0, double t1, Eigen::VectorXd& state) {
  require(cvode_ != nullptr, "integrate() without use_cvode()");
  cvode_->reset(t0, state);
  Eigen::VectorXd out;
  cvode_->advance_to(ode, t1, out);
  if (!out.allFinite()) throw SolverError(who_ + ": the filter state is not finite at t = " + std::to_string(t1) + " s");
  state = out;
}

}  // namespace resbed
