/// @file ch3_agent_kinds.cpp
/// Agent kinds `three_stage` (three_stage_estimator.hpp) and `hinf_baseline`
/// (hinf_baseline_estimator.hpp) of chapter 3: their field lists, record
/// sizes and factories. Both need plant.model
/// ch3_multi_disturbance (their model knowledge, ch3_agent_model.hpp).
#include "chapters/ch3/hinf_baseline_estimator.hpp"
#include "chapters/ch3/kinds.hpp"
#include "chapters/ch3/three_stage_estimator.hpp"
#include "resbed/registry.hpp"

namespace resbed::ch3 {

namespace {

using spec::Archive;
using spec::field;

constexpr const char* kPlant = "ch3_multi_disturbance";

/// The sensor of the agent (an empty one while listing, which has no plant).
const Ch3SensorSpec& sensor_of(const Ch3PlantSpec& plant, const AgentParseContext& ctx) {
  static const Ch3SensorSpec none;
  return ctx.listing ? none : plant.sensor(ctx.id);
}

/// Gains are optional in the loader (resbed design loads the scenario before
/// they exist, and a gains file sets them); the estimators refuse to start
/// without them. Absent gains stay absent in the written scenario.
spec::FieldOptions gain(const std::string& doc, const Eigen::MatrixXd& value, int rows, int cols, const std::string& what) {
  return field(doc).gain_key().shape(rows, cols, what).omit_if(value.size() == 0);
}

std::string dims(int nx, int m) { return " with n_x = " + std::to_string(nx) + ", m_i = " + std::to_string(m); }

void three_stage_fields(Archive& a, ThreeStageSpec& t, const AgentParseContext& ctx) {
  const Ch3PlantSpec& plant = ctx.plant<Ch3PlantSpec>(kPlant);
  const Ch3SensorSpec& sensor = sensor_of(plant, ctx);
  const int nx = plant.state_size(), m = ctx.measurement_size();
  const int pi = static_cast<int>(sensor.S.rows()), nf = static_cast<int>(sensor.D2.cols());
  const std::string d = dims(nx, m);
  const std::string pd = ", p_i = " + std::to_string(pi) + " (size of the sensor's S)",
                    fd = ", n_f = " + std::to_string(nf) + " (columns of D2)";
  a.visit("K", t.K, gain("K_i of (3.6), Theorem 3.3.1", t.K, nx, m, "n_x x m_i" + d));
  a.visit("M", t.M, gain("M_i of (3.6)", t.M, nx, nx, "n_x x n_x" + d));
  a.visit("L", t.L, gain("L_i of (3.7)", t.L, pi, m, "p_i x m_i" + d + pd));
  a.visit("Kn", t.Kn, gain("K_i of (3.25), Theorem 3.5.1", t.Kn, nx, m, "n_x x m_i" + d));
  a.visit("Mn", t.Mn, gain("M_i of (3.25)", t.Mn, nx, nx, "n_x x n_x" + d));
  a.visit("J", t.J, gain("J_i of (3.26)", t.J, nf, m, "n_f x m_i" + d + fd));
  a.visit("threshold", t.threshold,
          field("beta of (3.23), Theorem 3.4.1 (absent: not designed yet)").gain_key().positive().omit_if(t.threshold == 0.0));
  a.visit("epsilon", t.epsilon, field("epsilon of Theorem 3.4.1 (recorded, not used)").gain_key().non_negative());
  a.visit("M2", t.M2, field("residue rho_i = |M2 delta_i|").positive());
  a.visit("switch_window", t.switch_window, field("window of the switch criterion [s]").positive());
  a.visit("switch_level", t.switch_level, field("switch when the RMS of delta_i over the window <= this").positive());
  a.visit("switch_min_time", t.switch_min_time, field("no switch before this time [s]").non_negative());
  a.visit("alarm_hold", t.alarm_hold, field("the alarm stays up this long after rho <= beta [s] (0: as written)").non_negative());
  a.visit("substeps", t.substeps, field("RK4 substeps per step").in_range(1, 1000));
  if (a.reading()) t.x0 = Eigen::VectorXd::Zero(nx), t.d0 = Eigen::VectorXd::Zero(pi);
  a.visit("x0", t.x0, field("xhat_i(0) (default zero)").entries(nx, "n_x"));
  a.visit("d0", t.d0, field("dhat_i(0) (default zero)").entries(pi, "p_i"));
}

void hinf_baseline_fields(Archive& a, HinfBaselineSpec& b, const AgentParseContext& ctx) {
  const Ch3PlantSpec& plant = ctx.plant<Ch3PlantSpec>(kPlant);
  const int nx = plant.state_size(), m = ctx.measurement_size();
  a.visit("K", b.K, gain("K_i of the baseline", b.K, nx, m, "n_x x m_i" + dims(nx, m)));
  a.visit("M", b.M, gain("M_i of the baseline", b.M, nx, nx, "n_x x n_x" + dims(nx, m)));
  a.visit("substeps", b.substeps, field("RK4 substeps per step").in_range(1, 1000));
  if (a.reading()) b.x0 = Eigen::VectorXd::Zero(nx);
  a.visit("x0", b.x0, field("xhat_i(0) (default zero)").entries(nx, "n_x"));
}

}  // namespace

void register_agents(Registry& registry) {
  AgentKind<ThreeStageSpec> three;
  three.name = "three_stage";
  three.summary = "three-stage resilient estimator (3.6)-(3.7), detector (3.23), (3.25)-(3.26) (chapter 3)";
  three.fields = three_stage_fields;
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
  baseline.fields = hinf_baseline_fields;
  baseline.record_size = [](const HinfBaselineSpec&, const AgentParseContext& ctx) {
    return ctx.plant<Ch3PlantSpec>(kPlant).state_size();
  };
  baseline.make = [](const HinfBaselineSpec& spec, const AgentSetup& setup) -> std::unique_ptr<AgentAlgorithm> {
    return std::make_unique<HinfBaselineEstimator>(ch3_agent_model(setup.plant<Ch3PlantSpec>(), setup.id), spec, setup);
  };
  registry.add_agent(std::move(baseline));
}

}  // namespace resbed::ch3
