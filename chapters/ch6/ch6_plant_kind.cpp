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

using spec::Archive;
using spec::field;

void fields(Archive& a, PendulumGroupSpec& s, const PlantParseContext& ctx) {
  const int N = ctx.agent_count > 0 ? ctx.agent_count : 1000000;
  std::set<int> agents;
  a.visit_list("bodies", s.bodies, [&](Archive& a, DoublePendulumParams& p, std::size_t) {
    a.visit("agent", p.sensor, field("the follower that measures and drives this body").required().in_range(1, N, "1..N"));
    a.check(agents.insert(p.sensor).second, "agent", "agent " + std::to_string(p.sensor) + " already has a body");
    a.visit("M1", p.m1, field("M~_1 of (6.77) [1/s^2]"));
    a.visit("M2", p.m2, field("M~_2 of (6.77), the input gain (nonzero)"));
    a.check(p.m2 != 0.0, "M2", "must be nonzero (the input gain of (6.77))");
    a.visit("M3", p.m3, field("M~_3 of (6.77) [1/s^2]"));
    a.visit("x0", p.x0, field("x(0) = [y1, y2, y1dot, y2dot]").entries(4, "4 entries [y1, y2, y1dot, y2dot]"));
  }, field("one body per follower; body b drives input channel b").required());
  a.check(!s.bodies.empty(), "bodies", "needs at least one body");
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
  PlantKind<PendulumGroupSpec> kind;
  kind.name = "double_pendulum_group";
  kind.summary = "coupled inverted double pendulums (6.77), one body per follower, input channel b = body b's two torques";
  kind.fields = fields;
  kind.describe = describe;
  kind.make_model = [](const PendulumGroupSpec& s, const PlantSetup&) -> std::shared_ptr<const PlantModel> {
    return make_group(s);
  };
  registry.add_plant(std::move(kind));
}

}  // namespace resbed::ch6
