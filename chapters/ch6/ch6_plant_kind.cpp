/// @file ch6_plant_kind.cpp
/// Plant kind `double_pendulum_group` (chapter 6, §6.5): N followers' coupled
/// inverted double pendulums (6.77) as one CompositePlantModel
/// (plant/composite_plant_model.hpp). Body b (0-based, in `bodies` order):
/// state [y_1, y_2, ẏ_1, ẏ_2] named "f<agent>.<name>", input channel b of
/// size 2 (its two torques, after the actuator faults the middlebox applies),
/// one sensor of agent `agent` with one channel [y_1, y_2]. No process noise
/// and no random numbers: the descriptor lists no derived seeds.
///
///   plant:
///     model: double_pendulum_group
///     bodies:
///       - {agent: 1, M1: 1, M2: 1, M3: 0.25, x0: [0.1, 0.4, 0, 0]}
#include <set>

#include "chapters/ch6/ch6_specs.hpp"
#include "chapters/ch6/kinds.hpp"
#include "plant/composite_plant_model.hpp"
#include "resbed/registry.hpp"

namespace resbed::ch6 {

namespace {

using namespace spec;

PendulumGroupSpec parse(const MapReader& r, const PlantParseContext& ctx) {
  PendulumGroupSpec s;
  const Node& list = seq(r.req("bodies"), r.path("bodies"));
  if (list.items.empty()) r.fail_at("bodies", "needs at least one body");
  std::set<int> agents;
  for (std::size_t b = 0; b < list.items.size(); ++b) {
    const std::string path = index(r.path("bodies"), b);
    const MapReader body(list.items[b], path, {"agent", "M1", "M2", "M3", "x0"});
    DoublePendulumParams p;
    body.req("agent");
    p.sensor = static_cast<int>(body.integer_in("agent", 1, ctx.agent_count > 0 ? ctx.agent_count : 1000000, 0));
    if (!agents.insert(p.sensor).second)
      body.fail_at("agent", "agent " + std::to_string(p.sensor) + " already has a body");
    p.m1 = body.number_or("M1", 1.0);
    p.m2 = body.number_or("M2", 1.0);
    if (p.m2 == 0.0) body.fail_at("M2", "must be nonzero (the input gain of (6.77))");
    p.m3 = body.number_or("M3", 0.25);
    p.x0 = body.vector_or_zero("x0", 4, "4 entries [y1, y2, y1dot, y2dot]");
    s.bodies.push_back(p);
  }
  return s;
}

void write(Writer& w, const PendulumGroupSpec& s) {
  w.key("bodies");
  w.begin_seq();
  for (const DoublePendulumParams& p : s.bodies) {
    w.begin_map(true);
    w.integer("agent", p.sensor);
    w.number("M1", p.m1);
    w.number("M2", p.m2);
    w.number("M3", p.m3);
    w.vector("x0", p.x0);
    w.end_map();
  }
  w.end_seq();
}

std::shared_ptr<const CompositePlantModel> make_group(const PendulumGroupSpec& s) {
  std::vector<CompositePlantModel::Body> bodies;
  for (const DoublePendulumParams& p : s.bodies)
    bodies.push_back({std::make_shared<DoublePendulumModel>(p), "f" + std::to_string(p.sensor), {{p.sensor, p.sensor}}});
  return std::make_shared<CompositePlantModel>(std::move(bodies));
}

PlantDescriptor describe(const PendulumGroupSpec& s) {
  const auto model = make_group(s);
  PlantDescriptor d;
  d.state_names = model->state_names();
  d.compared_state_size = 0;  // no agent estimates the plant state
  d.input_channel_sizes.assign(s.bodies.size(), 2);
  for (int id : model->sensor_ids()) d.sensors.push_back({id, {2}});
  return d;
}

}  // namespace

void register_double_pendulum_group(Registry& registry) {
  registry.add_plant(PlantKind<PendulumGroupSpec>{
      "double_pendulum_group",
      "coupled inverted double pendulums (6.77), one body per follower, input channel b = body b's two torques",
      {"bodies"},
      parse,
      write,
      describe,
      [](const PendulumGroupSpec& s, const PlantSetup&) -> std::shared_ptr<const PlantModel> { return make_group(s); }});
}

}  // namespace resbed::ch6
