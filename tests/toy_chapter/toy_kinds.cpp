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

using namespace spec;

IntegratorsSpec parse_plant(const MapReader& r, const PlantParseContext& ctx) {
  IntegratorsSpec s;
  s.x0 = vector(r.req("x0"), r.path("x0"), -1, "one entry per body");
  const Node& sb = seq(r.req("sensed_by"), r.path("sensed_by"));
  if (sb.items.size() != static_cast<size_t>(s.x0.size())) r.fail_at("sensed_by", "expected one agent id per body");
  for (size_t b = 0; b < sb.items.size(); ++b) {
    const long long id = integer(sb.items[b], index(r.path("sensed_by"), b));
    if (id < 0 || id > ctx.agent_count) fail(sb.items[b], index(r.path("sensed_by"), b), "not an agent id (or 0)");
    s.sensed_by.push_back(static_cast<int>(id));
  }
  return s;
}

void write_plant(Writer& w, const IntegratorsSpec& s) {
  w.vector("x0", s.x0);
  w.key("sensed_by");
  w.begin_seq(true);
  for (int id : s.sensed_by) w.integer(id);
  w.end_seq();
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
  registry.add_plant(PlantKind<IntegratorsSpec>{
      "toy_integrators", "x_b' = u_b, y = x_b", {"x0", "sensed_by"}, parse_plant, write_plant, describe,
      [](const IntegratorsSpec& s, const PlantSetup&) { return std::make_shared<IntegratorsModel>(s); }});

  AgentKind<TrackerSpec> tracker;
  tracker.name = "toy_tracker";
  tracker.summary = "u = gain (r - y)";
  tracker.keys = {"gain", "reference_from"};
  tracker.estimates_plant_state = false;
  tracker.parse = [](const MapReader& r, const AgentParseContext&) {
    return TrackerSpec{r.number_or("gain", 1.0), static_cast<int>(r.integer_in("reference_from", 0, 1000, 0))};
  };
  tracker.write = [](Writer& w, const TrackerSpec& s) {
    w.number("gain", s.gain);
    w.integer("reference_from", s.reference_from);
  };
  tracker.record_size = [](const TrackerSpec&, const AgentParseContext&) { return 2; };
  tracker.make = [](const TrackerSpec& s, const AgentSetup& setup) -> std::unique_ptr<AgentAlgorithm> {
    return std::make_unique<Tracker>(s, setup);
  };
  registry.add_agent(std::move(tracker));

  AgentKind<ReferenceSpec> reference;
  reference.name = "toy_reference";
  reference.summary = "r(t) = value + slope t, transmitted every step";
  reference.keys = {"value", "slope"};
  reference.needs_sensor = false;
  reference.section_required = false;
  reference.estimates_plant_state = false;
  reference.parse = [](const MapReader& r, const AgentParseContext&) {
    return ReferenceSpec{r.number_or("value", 0.0), r.number_or("slope", 0.0)};
  };
  reference.write = [](Writer& w, const ReferenceSpec& s) {
    w.number("value", s.value);
    w.number("slope", s.slope);
  };
  reference.record_size = [](const ReferenceSpec&, const AgentParseContext&) { return 1; };
  reference.make = [](const ReferenceSpec& s, const AgentSetup& setup) -> std::unique_ptr<AgentAlgorithm> {
    return std::make_unique<Reference>(s, setup);
  };
  registry.add_agent(std::move(reference));
}

}  // namespace resbed::toy
