/// @file ch3_agent_kinds.cpp
/// Agent kinds `three_stage` (three_stage_estimator.hpp) and `hinf_baseline`
/// (hinf_baseline_estimator.hpp) of chapter 3: section keys, parse,
/// canonical YAML, record sizes and factories. Both need plant.model
/// ch3_multi_disturbance (their model knowledge, ch3_agent_model.hpp).
#include "chapters/ch3/hinf_baseline_estimator.hpp"
#include "chapters/ch3/kinds.hpp"
#include "chapters/ch3/three_stage_estimator.hpp"
#include "resbed/registry.hpp"

namespace resbed::ch3 {

namespace {

using namespace spec;

constexpr const char* kPlant = "ch3_multi_disturbance";

/// Gains are optional in the loader (resbed design loads the scenario before
/// they exist); the estimators refuse to start without them.
Eigen::MatrixXd gain(const MapReader& r, const char* key, int rows, int cols, const std::string& what) {
  return r.has(key) ? matrix(*r.opt(key), r.path(key), rows, cols, what) : Eigen::MatrixXd();
}

int substeps(const MapReader& r) { return static_cast<int>(r.integer_in("substeps", 1, 1000, 4)); }

std::string dims(int nx, int m) { return " with n_x = " + std::to_string(nx) + ", m_i = " + std::to_string(m); }

ThreeStageSpec parse_three_stage(const MapReader& r, const AgentParseContext& ctx) {
  const Ch3PlantSpec& plant = ctx.plant<Ch3PlantSpec>(kPlant);
  const Ch3SensorSpec& sensor = plant.sensor(ctx.id);
  const int nx = plant.state_size(), m = ctx.measurement_size();
  const int pi = static_cast<int>(sensor.S.rows()), nf = static_cast<int>(sensor.D2.cols());
  const std::string d = dims(nx, m);
  const std::string pd = ", p_i = " + std::to_string(pi) + " (size of the sensor's S)",
                    fd = ", n_f = " + std::to_string(nf) + " (columns of D2)";
  ThreeStageSpec t;
  t.K = gain(r, "K", nx, m, "n_x x m_i" + d);
  t.M = gain(r, "M", nx, nx, "n_x x n_x" + d);
  t.L = gain(r, "L", pi, m, "p_i x m_i" + d + pd);
  t.Kn = gain(r, "Kn", nx, m, "n_x x m_i" + d);
  t.Mn = gain(r, "Mn", nx, nx, "n_x x n_x" + d);
  t.J = gain(r, "J", nf, m, "n_f x m_i" + d + fd);
  t.threshold = r.positive_or("threshold", t.threshold);
  t.epsilon = r.non_negative_or("epsilon", t.epsilon);
  t.M2 = r.positive_or("M2", t.M2);
  t.switch_window = r.positive_or("switch_window", t.switch_window);
  t.switch_level = r.positive_or("switch_level", t.switch_level);
  t.switch_min_time = r.non_negative_or("switch_min_time", t.switch_min_time);
  t.alarm_hold = r.non_negative_or("alarm_hold", t.alarm_hold);
  t.substeps = substeps(r);
  t.x0 = r.vector_or_zero("x0", nx, "n_x");
  t.d0 = r.vector_or_zero("d0", pi, "p_i");
  return t;
}

void write_three_stage(Writer& w, const ThreeStageSpec& t) {
  // Gains not designed yet stay absent (the loader accepts that; the estimator does not).
  for (const auto& [key, M] : {std::pair<const char*, const Eigen::MatrixXd*>{"K", &t.K}, {"M", &t.M}, {"L", &t.L},
                               {"Kn", &t.Kn}, {"Mn", &t.Mn}, {"J", &t.J}})
    if (M->size()) w.matrix(key, *M);
  if (t.threshold > 0) w.number("threshold", t.threshold);
  w.number("epsilon", t.epsilon);
  w.number("M2", t.M2);
  w.number("switch_window", t.switch_window);
  w.number("switch_level", t.switch_level);
  w.number("switch_min_time", t.switch_min_time);
  w.number("alarm_hold", t.alarm_hold);
  w.integer("substeps", t.substeps);
  w.vector("x0", t.x0);
  w.vector("d0", t.d0);
}

HinfBaselineSpec parse_hinf_baseline(const MapReader& r, const AgentParseContext& ctx) {
  const Ch3PlantSpec& plant = ctx.plant<Ch3PlantSpec>(kPlant);
  const int nx = plant.state_size(), m = ctx.measurement_size();
  HinfBaselineSpec b;
  b.K = gain(r, "K", nx, m, "n_x x m_i" + dims(nx, m));
  b.M = gain(r, "M", nx, nx, "n_x x n_x" + dims(nx, m));
  b.substeps = substeps(r);
  b.x0 = r.vector_or_zero("x0", nx, "n_x");
  return b;
}

void write_hinf_baseline(Writer& w, const HinfBaselineSpec& b) {
  if (b.K.size()) w.matrix("K", b.K);
  if (b.M.size()) w.matrix("M", b.M);
  w.integer("substeps", b.substeps);
  w.vector("x0", b.x0);
}

}  // namespace

void register_agents(Registry& registry) {
  AgentKind<ThreeStageSpec> three;
  three.name = "three_stage";
  three.summary = "three-stage resilient estimator (3.6)-(3.7), detector (3.23), (3.25)-(3.26) (chapter 3)";
  three.keys = {"K", "M", "L", "Kn", "Mn", "J", "threshold", "epsilon", "M2", "switch_window", "switch_level",
                "switch_min_time", "alarm_hold", "substeps", "x0", "d0"};
  three.gain_keys = {"K", "M", "L", "Kn", "Mn", "J", "threshold", "epsilon"};
  three.parse = parse_three_stage;
  three.write = write_three_stage;
  three.record_size = [](const ThreeStageSpec&, const AgentParseContext& ctx) {
    // [xhat; dhat; fhat] (three_stage_estimator.hpp)
    const Ch3PlantSpec& plant = ctx.plant<Ch3PlantSpec>(kPlant);
    const Ch3SensorSpec& s = plant.sensor(ctx.id);
    return plant.state_size() + static_cast<int>(s.S.rows() + s.D2.cols());
  };
  three.make = [](const ThreeStageSpec& spec, const AgentSetup& setup) -> std::unique_ptr<AgentAlgorithm> {
    return std::make_unique<ThreeStageEstimator>(ch3_agent_model(setup.plant<Ch3PlantSpec>(), setup.id), spec, setup);
  };
  registry.add_agent(std::move(three));

  AgentKind<HinfBaselineSpec> baseline;
  baseline.name = "hinf_baseline";
  baseline.summary = "generic distributed H-infinity estimator, the baseline of Figures 3.2 and 3.5 (chapter 3)";
  baseline.keys = {"K", "M", "substeps", "x0"};
  baseline.gain_keys = {"K", "M"};
  baseline.parse = parse_hinf_baseline;
  baseline.write = write_hinf_baseline;
  baseline.record_size = [](const HinfBaselineSpec&, const AgentParseContext& ctx) {
    return ctx.plant<Ch3PlantSpec>(kPlant).state_size();
  };
  baseline.make = [](const HinfBaselineSpec& spec, const AgentSetup& setup) -> std::unique_ptr<AgentAlgorithm> {
    return std::make_unique<HinfBaselineEstimator>(ch3_agent_model(setup.plant<Ch3PlantSpec>(), setup.id), spec, setup);
  };
  registry.add_agent(std::move(baseline));
}

}  // namespace resbed::ch3
