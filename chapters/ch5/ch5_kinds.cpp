/// @file ch5_kinds.cpp
/// Chapter 5's kinds: plant `robot_arm`, agent `secure_kfilter`, design
/// `kfilter_constants` (ch5_specs.hpp): section keys, parse with
/// `file:line: key: reason` errors, canonical YAML, descriptor and factories.
#include <cmath>
#include <sstream>

#include "chapters/ch5/ch5_specs.hpp"
#include "chapters/ch5/high_gain_kfilters.hpp"
#include "chapters/ch5/kfilter_design.hpp"
#include "chapters/ch5/kinds.hpp"
#include "chapters/ch5/secure_kfilter_agent.hpp"
#include "chapters/ch5/secure_kfilter_law.hpp"
#include "resbed/registry.hpp"

namespace resbed::ch5 {

namespace {

using namespace spec;

// ------------------------------------------------------------------ plant

RobotArmSpec parse_plant(const MapReader& r, const PlantParseContext& ctx) {
  RobotArmSpec s;
  RobotArmParameters& a = s.arm;
  a.J = r.positive_or("J", a.J);
  a.m = r.positive_or("m", a.m);
  a.phi = r.non_negative_or("phi", a.phi);
  a.g = r.non_negative_or("g", a.g);
  a.disturbance_scale = disturbance_scale_from_string(
      r.choice_or("disturbance_scale", {"per_unit_inertia", "torque"}, "per_unit_inertia", "disturbance scale"));
  a.disturbance_bound = r.non_negative_or("disturbance_bound", a.disturbance_bound);
  if (r.has("x0")) a.x0 = vector(r.req("x0"), r.path("x0"), 2, "[x1(0) rad, x2(0) rad/s]");
  a.encoder_count = static_cast<int>(r.integer_in("encoders", 1, 16, a.encoder_count));
  a.sensor_agent = static_cast<int>(r.integer_in("sensor_agent", 1, std::max(ctx.agent_count, 1), 1));
  a.true_angle_channel = r.boolean_or("true_angle_channel", false);
  return s;
}

void write_plant(Writer& w, const RobotArmSpec& s) {
  const RobotArmParameters& a = s.arm;
  w.number("J", a.J);
  w.number("m", a.m);
  w.number("phi", a.phi);
  w.number("g", a.g);
  w.text("disturbance_scale", to_string(a.disturbance_scale));
  w.number("disturbance_bound", a.disturbance_bound);
  w.vector("x0", a.x0);
  w.integer("encoders", a.encoder_count);
  w.integer("sensor_agent", a.sensor_agent);
  w.boolean("true_angle_channel", a.true_angle_channel);
}

PlantDescriptor describe_plant(const RobotArmSpec& s) {
  const RobotArmModel model(s.arm);
  PlantDescriptor d;
  d.state_names = model.state_names();
  d.compared_state_size = 2;
  d.input_channel_sizes = {1};
  d.sensors.push_back({s.arm.sensor_agent, model.channel_sizes(s.arm.sensor_agent)});
  // gamma of (5.4): w uniform on [-bound, bound] (the ball of radius bound in R^1),
  // one draw per step from derive_seed(root, "plant.noise"), held on [t_k, t_{k+1}).
  if (s.arm.disturbance_bound > 0.0) d.noise = {"uniform_ball", s.arm.disturbance_bound * s.arm.disturbance_bound};
  return d;
}

// ------------------------------------------------------------------ agent

Sinusoid parse_sinusoid(const MapReader& parent, const std::string& key, Sinusoid s) {
  const Node* n = parent.opt(key);
  if (!n) return s;
  const MapReader r(*n, parent.path(key), {"offset", "amplitude", "omega", "phase"});
  s.offset = r.number_or("offset", s.offset);
  s.amplitude = r.number_or("amplitude", s.amplitude);
  s.angular_frequency = r.number_or("omega", s.angular_frequency);
  s.phase = r.number_or("phase", s.phase);
  return s;
}

void write_sinusoid(Writer& w, const std::string& key, const Sinusoid& s) {
  w.key(key);
  w.begin_map(true);
  w.number("offset", s.offset);
  w.number("amplitude", s.amplitude);
  w.number("omega", s.angular_frequency);
  w.number("phase", s.phase);
  w.end_map();
}

SecureKFilterSpec parse_agent(const MapReader& r, const AgentParseContext& ctx) {
  const RobotArmSpec& plant = ctx.plant<RobotArmSpec>("robot_arm");
  const int l = plant.arm.encoder_count;
  SecureKFilterSpec spec;
  SecureArmAgentConfig& c = spec.config;
  SecureEstimatorConfig& e = c.estimator;
  e.sensors = l;
  e.attacked = static_cast<int>(r.integer_in("attacked", 0, l - 1, std::min(2, l - 1)));
  e.order = r.choice_or("order", {"lexicographic", "colexicographic"}, "lexicographic", "mode order") == "lexicographic"
                ? ModeOrder::kLexicographic
                : ModeOrder::kColexicographic;
  if (const Node* n = r.opt("explicit_order")) {
    const std::string path = r.path("explicit_order");
    const Node& modes = seq(*n, path);
    for (std::size_t q = 0; q < modes.items.size(); ++q) {
      const std::string mp = index(path, q);
      const Node& set = seq(modes.items[q], mp, true);
      if (static_cast<int>(set.items.size()) != e.attacked)
        fail(modes.items[q], mp, "a mode excludes s = " + std::to_string(e.attacked) + " sensors, got " +
                                     std::to_string(set.items.size()));
      std::vector<int> ids;
      for (std::size_t j = 0; j < set.items.size(); ++j) {
        const long long id = integer(set.items[j], index(mp, j));
        if (id < 1 || id > l) fail(set.items[j], index(mp, j), "not an encoder id (1.." + std::to_string(l) + ")");
        ids.push_back(static_cast<int>(id));
      }
      e.explicit_order.push_back(ids);
    }
    try {
      AttackModes check(l, e.attacked, e.explicit_order);
      (void)check;
    } catch (const Error& err) {
      fail(*n, path, err.what());
    }
  }
  e.mu = r.number_or("mu", e.mu);
  if (!(e.mu >= 1.0)) r.fail_at("mu", "must be >= 1 (the high-gain K-filters of section 5.3 need mu >= 1), got " + fmt(e.mu));
  if (r.has("k")) {
    e.K0 = vector(r.req("k"), r.path("k"), 2, "[k1, k2]");
    if (!(e.K0(0) > 0 && e.K0(1) > 0)) r.fail_at("k", "k1, k2 must be > 0 (A0 Hurwitz)");
  }
  // What the design needs of mu beyond mu >= 1: K-filters whose sampled
  // form at the lockstep step is finite (mu = 1e30 overflows it), at the key.
  try {
    const ChainFormSystem system = robot_arm_chain_form(plant.arm);
    const HighGainKFilters filters(system, KFilterDesign(system, e.K0, e.mu), ctx.scenario.step);
    (void)filters;
  } catch (const Error& err) {
    r.fail_at(r.has("mu") || !r.has("k") ? "mu" : "k",
              "the K-filters cannot be built for mu = " + fmt(e.mu) + " at step " + fmt(ctx.scenario.step) + ": " +
                  err.what());
  }
  e.beta = r.positive_or("beta", e.beta);
  e.switching_enabled = r.boolean_or("switching", true);
  MonitoringParameters& m = e.monitoring;
  m.quantity = monitoring_quantity_from_string(
      r.choice_or("monitoring", {"model_residual", "output_residual_printed_floor", "true_state_diagnostic"},
                  "model_residual", "monitoring quantity"));
  m.alpha_offset = r.positive_or("alpha_offset", m.alpha_offset);
  m.alpha_slope = r.non_negative_or("alpha_slope", m.alpha_slope);
  m.velocity_bound = r.non_negative_or("velocity_bound", m.velocity_bound);
  m.kept_set_consistency = r.boolean_or("kept_set_consistency", m.kept_set_consistency);
  m.encoder_noise_bound = r.non_negative_or("encoder_noise_bound", m.encoder_noise_bound);
  m.step = ctx.scenario.step;
  const bool diagnostic = m.quantity == MonitoringQuantity::kTrueStateDiagnostic;
  if (diagnostic && !plant.arm.true_angle_channel)
    fail(r.req("monitoring"), r.path("monitoring"),
         "true_state_diagnostic reads the true angle: it needs plant.true_angle_channel: true");
  if (!diagnostic && plant.arm.true_angle_channel)
    ctx.fail("plant.true_angle_channel is only for monitoring: true_state_diagnostic (no agent may read the true angle)");
  c.law = control_law_from_string(
      r.choice_or("control", {"open_loop", "feedforward", "backstepping"}, "open_loop", "control law"));
  c.open_loop_input = parse_sinusoid(r, "input", c.open_loop_input);
  c.desired = parse_sinusoid(r, "desired", c.desired);
  c.gains.c1 = r.positive_or("c1", c.gains.c1);
  c.gains.c2 = r.positive_or("c2", c.gains.c2);
  c.gains.z1_source = z1_source_from_string(
      r.choice_or("z1_source", {"switched_measurement", "estimate"}, "switched_measurement", "z1 source"));
  try {
    const SecureArmAgent check(plant.arm, c);  // the remaining preconditions (K0, s < l, ...)
    (void)check;
  } catch (const Error& err) {
    ctx.fail(err.what());
  }
  return spec;
}

void write_agent(Writer& w, const SecureKFilterSpec& s) {
  const SecureArmAgentConfig& c = s.config;
  const SecureEstimatorConfig& e = c.estimator;
  w.integer("attacked", e.attacked);
  w.text("order", to_string(e.order));
  if (!e.explicit_order.empty()) {
    w.key("explicit_order");
    w.begin_seq(true);
    for (const auto& set : e.explicit_order) {
      w.begin_seq(true);
      for (int id : set) w.integer(id);
      w.end_seq();
    }
    w.end_seq();
  }
  w.number("mu", e.mu);
  w.vector("k", e.K0);
  w.number("beta", e.beta);
  w.boolean("switching", e.switching_enabled);
  w.text("monitoring", to_string(e.monitoring.quantity));
  w.number("alpha_offset", e.monitoring.alpha_offset);
  w.number("alpha_slope", e.monitoring.alpha_slope);
  w.number("velocity_bound", e.monitoring.velocity_bound);
  w.boolean("kept_set_consistency", e.monitoring.kept_set_consistency);
  w.number("encoder_noise_bound", e.monitoring.encoder_noise_bound);
  w.text("control", to_string(c.law));
  write_sinusoid(w, "input", c.open_loop_input);
  write_sinusoid(w, "desired", c.desired);
  w.number("c1", c.gains.c1);
  w.number("c2", c.gains.c2);
  w.text("z1_source", to_string(c.gains.z1_source));
}

// ----------------------------------------------------------------- design

const SecureKFilterSpec* first_secure_kfilter(const Scenario& sc) {
  for (const AgentSpec& a : sc.agents)
    if (a.estimator == "secure_kfilter") return &a.spec.as<SecureKFilterSpec>();
  return nullptr;
}

DesignOutcome run_design(const Scenario& sc, const KFilterConstantsSpec& d) {
  DesignOutcome out;
  const SecureKFilterSpec* agent = first_secure_kfilter(sc);
  if (!agent) {
    out.failure = "kfilter_constants: the scenario has no secure_kfilter agent";
    return out;
  }
  const RobotArmSpec& plant = sc.plant.as<RobotArmSpec>();
  const SecureEstimatorConfig& e = agent->config.estimator;
  const KFilterDesign kd(robot_arm_chain_form(plant.arm), e.K0, e.mu);
  const double mu_min = kd.minimal_mu(d.beta);
  std::ostringstream report;
  report << "K-filter constants (5.11)-(5.14), (5.24), (5.25) for mu = " << fmt(e.mu) << ", k = [" << fmt(e.K0(0))
         << ", " << fmt(e.K0(1)) << "], beta = " << fmt(d.beta) << " rad\n"
         << "  P0 (A0^T P0 + P0 A0 = -2 I) = [[" << fmt(kd.P0()(0, 0)) << ", " << fmt(kd.P0()(0, 1)) << "], ["
         << fmt(kd.P0()(1, 0)) << ", " << fmt(kd.P0()(1, 1)) << "]]\n"
         << "  lambda_min(P0) = " << fmt(kd.lambda_min()) << ", lambda_max(P0) = " << fmt(kd.lambda_max()) << "\n"
         << "  f (5.14) = " << fmt(kd.f()) << "\n"
         << "  (5.24): mu >= " << fmt(mu_min) << ": " << (e.mu >= mu_min ? "holds" : "violated") << "\n"
         << "  (5.25): lim sup ||x~|| <= " << fmt(kd.asymptotic_error_bound()) << "\n";
  out.report = report.str();
  out.ok = e.mu >= mu_min;
  if (!out.ok) out.failure = "(5.24) violated: mu = " + fmt(e.mu) + " < " + fmt(mu_min) + " for beta = " + fmt(d.beta);
  out.title = "chapter 5 K-filter constants (5.11)-(5.14), (5.24), (5.25)";
  out.section = "secure_kfilter";
  out.facts["mu"] = e.mu;
  out.facts["k"] = {e.K0(0), e.K0(1)};
  out.facts["beta"] = d.beta;
  out.facts["P0"] = {{kd.P0()(0, 0), kd.P0()(0, 1)}, {kd.P0()(1, 0), kd.P0()(1, 1)}};
  out.facts["lambda_min_P0"] = kd.lambda_min();
  out.facts["lambda_max_P0"] = kd.lambda_max();
  out.facts["f"] = kd.f();
  out.facts["mu_min_524"] = mu_min;
  out.facts["mu_condition_524"] = out.ok;
  out.facts["error_bound_525"] = kd.asymptotic_error_bound();
  return out;
}

}  // namespace

void register_robot_arm(Registry& registry) {
  registry.add_plant(PlantKind<RobotArmSpec>{
      "robot_arm",
      "single-link arm J x1'' + m g phi sin x1 + gamma = u (5.4), four encoders y_i = x1 (5.2) (chapter 5)",
      {"J", "m", "phi", "g", "disturbance_scale", "disturbance_bound", "x0", "encoders", "sensor_agent",
       "true_angle_channel"},
      parse_plant, write_plant, describe_plant,
      [](const RobotArmSpec& s, const PlantSetup&) { return std::make_shared<RobotArmModel>(s.arm); }});
}

void register_secure_kfilter(Registry& registry) {
  AgentKind<SecureKFilterSpec> kind;
  kind.name = "secure_kfilter";
  kind.summary =
      "secure estimator: high-gain K-filters (5.7)-(5.10), modes (5.5), monitoring (5.21)-(5.22), switching (5.23); "
      "input open loop, feedforward or backstepping (5.32)-(5.36) (chapter 5)";
  kind.keys = {"attacked", "order", "explicit_order", "mu", "k", "beta", "switching", "monitoring", "alpha_offset",
               "alpha_slope", "velocity_bound", "kept_set_consistency", "encoder_noise_bound", "control", "input",
               "desired", "c1", "c2", "z1_source"};
  kind.section_required = false;
  kind.parse = parse_agent;
  kind.write = write_agent;
  kind.record_size = [](const SecureKFilterSpec&, const AgentParseContext&) { return 5; };
  kind.make = [](const SecureKFilterSpec& spec, const AgentSetup& setup) -> std::unique_ptr<AgentAlgorithm> {
    return std::make_unique<SecureKFilterAgent>(setup.plant<RobotArmSpec>(), spec, setup);
  };
  kind.continuous = [](const SecureKFilterSpec& spec, const AgentSetup& setup) -> std::unique_ptr<ContinuousLaw> {
    return std::make_unique<SecureKFilterLaw>(setup.plant<RobotArmSpec>(), spec, setup);
  };
  registry.add_agent(std::move(kind));
}

void register_kfilter_constants(Registry& registry) {
  registry.add_design(DesignKind<KFilterConstantsSpec>{
      "kfilter_constants", "K-filter constants P0, f (5.14), the mu condition (5.24) and the bound (5.25) (chapter 5)",
      {"beta"},
      [](const MapReader& r, const DesignParseContext&) { return KFilterConstantsSpec{r.positive_or("beta", 0.1)}; },
      [](Writer& w, const KFilterConstantsSpec& s) { w.number("beta", s.beta); }, run_design});
}

}  // namespace resbed::ch5
