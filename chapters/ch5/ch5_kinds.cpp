/// @file ch5_kinds.cpp
/// Chapter 5's kinds: plant `robot_arm`, agent `secure_kfilter`, design
/// `kfilter_constants` (ch5_specs.hpp): their field lists, descriptor and
/// factories.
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

using spec::Archive;
using spec::field;
using spec::fmt;

// ------------------------------------------------------------------ plant

void plant_fields(Archive& a, RobotArmSpec& s, const PlantParseContext& ctx) {
  RobotArmParameters& p = s.arm;
  a.visit("J", p.J, field("rotational inertia [kg m^2]").positive());
  a.visit("m", p.m, field("link mass [kg]").positive());
  a.visit("phi", p.phi, field("joint axis to centre of mass [m]").non_negative());
  a.visit("g", p.g, field("gravitational acceleration [m/s^2]").non_negative());
  a.visit("disturbance_scale", p.disturbance_scale, kDisturbanceScales,
          field("what disturbance_bound bounds: gamma / J (per_unit_inertia) or gamma (torque)"));
  a.visit("disturbance_bound", p.disturbance_bound, field("|w| <= this, in the unit of the scale").non_negative());
  a.visit("x0", p.x0, field("[x1(0) rad, x2(0) rad/s]").entries(2, "[x1(0) rad, x2(0) rad/s]"));
  a.visit("encoders", p.encoder_count, field("l of (5.2): the encoders, one channel each").in_range(1, 16));
  a.visit("sensor_agent", p.sensor_agent, field("the agent owning the encoders").in_range(1, std::max(ctx.agent_count, 1), "1..N"));
  a.visit("true_angle_channel", p.true_angle_channel,
          field("diagnostic only: one more channel with the true x1 (monitoring: true_state_diagnostic)"));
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
  if (s.arm.disturbance_bound > 0.0)
    d.noise = {NoiseSpec::Kind::kUniformBall, s.arm.disturbance_bound * s.arm.disturbance_bound};
  return d;
}

// ------------------------------------------------------------------ agent

void sinusoid_fields(Archive& a, Sinusoid& s) {
  a.visit("offset", s.offset);
  a.visit("amplitude", s.amplitude);
  a.visit("omega", s.angular_frequency, field("[rad/s]"));
  a.visit("phase", s.phase, field("[rad]"));
}

void agent_fields(Archive& a, SecureKFilterSpec& spec, const AgentParseContext& ctx) {
  const RobotArmSpec& plant = ctx.plant<RobotArmSpec>("robot_arm");
  const int l = plant.arm.encoder_count;
  SecureArmAgentConfig& c = spec.config;
  SecureEstimatorConfig& e = c.estimator;
  if (a.reading()) e.attacked = std::min(2, l - 1);
  a.visit("attacked", e.attacked, field("s: the sensors a mode excludes (default min(2, l - 1))").in_range(0, l - 1, "0..l-1"));
  a.visit("order", e.order, kModeOrders, field("the order of the C(l, s) modes"));
  const std::string s = std::to_string(e.attacked);
  a.visit_list("explicit_order", e.explicit_order, [&](Archive& a, std::vector<int>& mode, std::size_t) {
    a.visit("", mode, field("the encoders a mode excludes")
                          .entries(e.attacked, "", "a mode excludes s = " + s + " sensors")
                          .in_range(1, l, "1..l")
                          .why("(an encoder id)"));
  }, field("the modes in this order instead of `order` (lists of excluded encoders)").omit_if(e.explicit_order.empty()));
  if (a.reading() && a.present("explicit_order")) {
    try {
      const AttackModes check(l, e.attacked, e.explicit_order);
      (void)check;
    } catch (const Error& err) {
      a.check(false, "explicit_order", err.what());
    }
  }
  a.visit("mu", e.mu, field("the high gain mu of the K-filters").at_least(1.0).why("(the high-gain K-filters of section 5.3 need mu >= 1)"));
  a.visit("k", e.K0, field("[k1, k2] of A0 (both > 0)").entries(2, "[k1, k2]"));
  a.check(e.K0.size() == 2 && e.K0(0) > 0 && e.K0(1) > 0, "k", "k1, k2 must be > 0 (A0 Hurwitz)");
  if (a.reading() && e.mu >= 1.0 && e.K0.size() == 2 && e.K0(0) > 0 && e.K0(1) > 0) {
    // What the design needs of mu beyond mu >= 1: K-filters whose sampled
    // form at the lockstep step is finite (mu = 1e30 overflows it), at the key.
    std::string why;
    try {
      const ChainFormSystem system = robot_arm_chain_form(plant.arm);
      const HighGainKFilters filters(system, KFilterDesign(system, e.K0, e.mu), ctx.scenario.step);
      (void)filters;
    } catch (const Error& err) {
      why = "the K-filters cannot be built for mu = " + fmt(e.mu) + " at step " + fmt(ctx.scenario.step) + ": " +
            err.what();
    }
    a.check(why.empty(), a.present("mu") || !a.present("k") ? "mu" : "k", why);
  }
  a.visit("beta", e.beta, field("beta of Assumption 5.3.1 [rad], for the (5.24) check only").positive());
  a.visit("switching", e.switching_enabled, field("false: eta stays 1 (ablation)"));
  MonitoringParameters& m = e.monitoring;
  a.visit("monitoring", m.quantity, kMonitoringQuantities, field("the monitored quantity of (5.21)-(5.22)"));
  a.check(m.quantity != MonitoringQuantity::kTrueStateDiagnostic || plant.arm.true_angle_channel, "monitoring",
          "true_state_diagnostic reads the true angle: it needs plant.true_angle_channel: true");
  a.visit("alpha_offset", m.alpha_offset, field("alpha(j) = alpha_offset + alpha_slope j").positive());
  a.visit("alpha_slope", m.alpha_slope, field("alpha(j) = alpha_offset + alpha_slope j").non_negative());
  a.visit("velocity_bound", m.velocity_bound, field("xbar2 of Assumption 5.3.2 [rad/s]").non_negative());
  a.visit("kept_set_consistency", m.kept_set_consistency, field("also monitor the disagreement of the kept encoders"));
  a.visit("encoder_noise_bound", m.encoder_noise_bound, field("nu: |encoder noise| <= nu [rad]").non_negative());
  a.visit("control", c.law, kControlLaws, field("the agent's input"));
  a.visit_map("input", c.open_loop_input, sinusoid_fields, field("control open_loop: u = offset + amplitude sin(omega t + phase) [N m]"));
  a.visit_map("desired", c.desired, sinusoid_fields, field("the desired angle x1d(t) [rad]"));
  a.visit("c1", c.gains.c1, field("c1 of (5.32)-(5.36)").positive());
  a.visit("c2", c.gains.c2, field("c2 of (5.32)-(5.36)").positive());
  a.visit("z1_source", c.gains.z1_source, kZ1Sources, field("z1 = (switched measurement or estimate) - x1d"));
}

/// The members the scenario implies (l, h), and the agent's remaining preconditions.
void validate_agent(SecureKFilterSpec& spec, const AgentParseContext& ctx, const spec::FieldOrigins&) {
  const RobotArmSpec& plant = ctx.plant<RobotArmSpec>("robot_arm");
  SecureEstimatorConfig& e = spec.config.estimator;
  e.sensors = plant.arm.encoder_count;
  e.monitoring.step = ctx.scenario.step;
  if (e.monitoring.quantity != MonitoringQuantity::kTrueStateDiagnostic && plant.arm.true_angle_channel)
    ctx.fail("plant.true_angle_channel is only for monitoring: true_state_diagnostic (no agent may read the true angle)");
  try {
    const SecureArmAgent check(plant.arm, spec.config);  // K0, s < l, ...
    (void)check;
  } catch (const Error& err) {
    ctx.fail(err.what());
  }
}

// ----------------------------------------------------------------- design

const SecureKFilterSpec* first_secure_kfilter(const Scenario& sc) {
  for (const AgentSpec& a : sc.agents)
    if (a.algorithm == "secure_kfilter") return &a.spec.as<SecureKFilterSpec>();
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
  PlantKind<RobotArmSpec> kind;
  kind.name = "robot_arm";
  kind.summary = "single-link arm J x1'' + m g phi sin x1 + gamma = u (5.4), four encoders y_i = x1 (5.2) (chapter 5)";
  kind.fields = plant_fields;
  kind.describe = describe_plant;
  kind.make_model = [](const RobotArmSpec& s, const PlantSetup&) { return std::make_shared<RobotArmModel>(s.arm); };
  registry.add_plant(std::move(kind));
}

void register_secure_kfilter(Registry& registry) {
  AgentKind<SecureKFilterSpec> kind;
  kind.name = "secure_kfilter";
  kind.summary =
      "secure estimator: high-gain K-filters (5.7)-(5.10), modes (5.5), monitoring (5.21)-(5.22), switching (5.23); "
      "input open loop, feedforward or backstepping (5.32)-(5.36) (chapter 5)";
  kind.fields = agent_fields;
  kind.validate = validate_agent;
  kind.section_required = false;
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
  DesignKind<KFilterConstantsSpec> kind;
  kind.name = "kfilter_constants";
  kind.summary = "K-filter constants P0, f (5.14), the mu condition (5.24) and the bound (5.25) (chapter 5)";
  kind.fields = [](Archive& a, KFilterConstantsSpec& s, const DesignParseContext&) {
    a.visit("beta", s.beta, field("beta of Assumption 5.3.1 [rad]").positive());
  };
  kind.run = run_design;
  registry.add_design(std::move(kind));
}

}  // namespace resbed::ch5
