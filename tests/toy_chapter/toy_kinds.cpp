#include "tests/toy_chapter/toy_kinds.hpp"

#include "resbed/registry.hpp"

namespace resbed::toy {

std::vector<std::string> IntegratorsModel::state_names() const {
  std::vector<std::string> names;
  for (int b = 1; b <= state_size(); ++b) names.push_back("x" + std::to_string(b));
  return names;
}

std::vector<int> IntegratorsModel::sensor_ids() const {
  std::vector<int> ids;
  for (int id : spec_.sensed_by)
    if (id > 0) ids.push_back(id);
  std::sort(ids.begin(), ids.end());
  return ids;
}

Eigen::VectorXd IntegratorsModel::measure(double, const Eigen::VectorXd& x, int sensor, int) const {
  for (std::size_t b = 0; b < spec_.sensed_by.size(); ++b)
    if (spec_.sensed_by[b] == sensor) return x.segment(static_cast<Eigen::Index>(b), 1);
  throw Error("toy_integrators: no sensor of agent " + std::to_string(sensor));
}

Tracker::Tracker(const TrackerSpec& spec, const AgentSetup& setup)
    : SampledAgent(setup, 1, "toy tracker of agent " + std::to_string(setup.id)), spec_(spec) {
  require(!setup.actuations.empty(), "declares no actuation channel");
  channel_ = setup.actuations.front().channel;
}

void Tracker::on_sample(uint32_t, double) {
  double r = 0.0;
  if (auto it = neighbours().find(spec_.reference_from); it != neighbours().end() && it->second.value)
    r = (*it->second.value)(0);
  const double y = has_measurement() ? measurement()(0) : 0.0;
  record_ << spec_.gain * (r - y), r;
}

std::vector<ActuationOutput> Tracker::driven_actuation() const {
  return {{channel_, Eigen::VectorXd::Constant(1, record_(0))}};
}

namespace {

using spec::Archive;
using spec::field;

// A kind's one field list: every key of its section, in order, with its
// options. Reading, writing, comparing and `resbed kinds` all run it
// (core/include/resbed/spec/archive.hpp). Options may use the fields read
// before (x0's size) and the context (the agent count).
void plant_fields(Archive& a, IntegratorsSpec& s, const PlantParseContext& ctx) {
  a.visit("x0", s.x0, field("x(0), one entry per body").required());
  a.visit("sensed_by", s.sensed_by,
          field("the agent measuring each body (0: nobody)")
              .required()
              .entries(s.x0.size(), "", "expected one agent id per body")
              .in_range(0, ctx.agent_count, "0..N")
              .why("(an agent id, or 0)"));
}

PlantDescriptor describe(const IntegratorsSpec& s) {
  PlantDescriptor d;
  d.state_names = IntegratorsModel(s).state_names();
  d.input_channel_sizes.assign(static_cast<size_t>(s.x0.size()), 1);
  for (int id : IntegratorsModel(s).sensor_ids()) d.sensors.push_back({id, {1}});
  return d;
}

}  // namespace

void register_kinds(Registry& registry) {
  PlantKind<IntegratorsSpec> integrators;
  integrators.name = "toy_integrators";
  integrators.summary = "x_b' = u_b, y = x_b";
  integrators.fields = plant_fields;
  integrators.describe = describe;
  integrators.make_model = [](const IntegratorsSpec& s, const PlantSetup&) { return std::make_shared<IntegratorsModel>(s); };
  registry.add_plant(std::move(integrators));

  AgentKind<TrackerSpec> tracker;
  tracker.name = "toy_tracker";
  tracker.summary = "u = gain (r - y)";
  tracker.fields = [](Archive& a, TrackerSpec& s, const AgentParseContext& ctx) {
    a.visit("gain", s.gain, field("proportional gain"));
    a.visit("reference_from", s.reference_from,
            field("the in-neighbour whose value is r (0: r = 0)").in_range(0, ctx.agent_count(), "0..N"));
  };
  // Optional: what needs more than one field (or the context), after reading; `at` reports at a key.
  tracker.validate = [](TrackerSpec& s, const AgentParseContext& ctx, const spec::FieldOrigins& at) {
    if (s.reference_from == ctx.id) at.fail("reference_from", "an agent cannot track itself");
  };
  tracker.estimates_plant_state = false;
  tracker.record_size = [](const TrackerSpec&, const AgentParseContext&) { return 2; };
  tracker.make = [](const TrackerSpec& s, const AgentSetup& setup) -> std::unique_ptr<AgentAlgorithm> {
    return std::make_unique<Tracker>(s, setup);
  };
  registry.add_agent(std::move(tracker));

  AgentKind<ReferenceSpec> reference;
  reference.name = "toy_reference";
  reference.summary = "r(t) = value + slope t, transmitted every step";
  reference.fields = [](Archive& a, ReferenceSpec& s, const AgentParseContext&) {
    a.visit("value", s.value, field("r(0)"));
    a.visit("slope", s.slope, field("dr/dt [1/s]"));
  };
  reference.needs_sensor = false;
  reference.section_required = false;
  reference.estimates_plant_state = false;
  reference.record_size = [](const ReferenceSpec&, const AgentParseContext&) { return 1; };
  reference.make = [](const ReferenceSpec& s, const AgentSetup& setup) -> std::unique_ptr<AgentAlgorithm> {
    return std::make_unique<Reference>(s, setup);
  };
  registry.add_agent(std::move(reference));
}

}  // namespace resbed::toy
