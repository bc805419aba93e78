/// @file ch6_agent_kinds.cpp
/// Agent kinds of chapter 6 (containment_agents.hpp), their field lists
/// (`resbed kinds` prints them), record sizes and factories:
///
///   containment_nussbaum (followers): defaults of §6.5
///     (ContainmentNussbaumParams::thesis_section_6_5). Needs plant.model
///     double_pendulum_group (the regressors f_{i,p} of (6.77) are the
///     follower's model knowledge) and one actuation channel.
///   containment_leader (leaders, no sensor): r̃_{j,c} = A_c sin(ω_c t + π φ_c).
#include <cmath>
#include <numbers>

#include "chapters/ch6/ch6_specs.hpp"
#include "chapters/ch6/containment_agents.hpp"
#include "chapters/ch6/containment_continuous_laws.hpp"
#include "chapters/ch6/kinds.hpp"
#include "resbed/registry.hpp"

namespace resbed::ch6 {

namespace {

using spec::Archive;
using spec::field;
using spec::fmt;

constexpr int kOutputs = 2;  ///< q of §6.5's followers (a body's [y_1, y_2])

bool symmetric_positive_definite(const Eigen::MatrixXd& M) {
  return M.isApprox(M.transpose(), 0.0) && Eigen::LLT<Eigen::MatrixXd>(M).info() == Eigen::Success;
}

/// Ξ_{i,j} or Λ_{i,j}: one q̄ x q̄ matrix for every j = 1..q.
void per_output_matrix(Archive& a, const std::string& key, std::vector<Eigen::MatrixXd>& out, const std::string& doc) {
  constexpr int qbar = 6;
  Eigen::MatrixXd M = out.front();
  a.visit(key, M, field(doc + " (one q̄ x q̄ matrix for every output)").shape(qbar, qbar, "q̄ x q̄, q̄ = q (ν_i + 1) = 6"));
  a.check(symmetric_positive_definite(M), key, "must be symmetric positive definite");
  if (a.reading()) out.assign(kOutputs, M);
}

void follower_fields(Archive& a, ContainmentFollowerSpec& s, const AgentParseContext& ctx) {
  ctx.plant<PendulumGroupSpec>("double_pendulum_group");
  ContainmentNussbaumParams& p = s.params;
  a.visit("sigma", p.sigma, field("σ of the event rule (6.13) [1/s]").positive());
  a.visit("lambda", p.lambda, field("λ_i of the own event rule (6.13)").positive());
  a.visit("kbar", p.kbar, field("k̄_{i,1..n_i} of the K-filters").entries(2, "k̄_{i,1..n_i}, n_i = 2"));
  a.check(p.kbar.size() == 2 && p.kbar[0] > 0.0 && p.kbar[1] > 0.0, "kbar",
          "needs k̄_1 > 0 and k̄_2 > 0 (A_c of (6.30) Hurwitz), got [" + (p.kbar.size() == 2 ? fmt(p.kbar[0]) + ", " + fmt(p.kbar[1]) : "") + "]");
  a.visit("c1", p.c1, field("c_{i,1}").positive());
  a.visit("c2", p.c2, field("c_{i,2}").positive());
  a.visit("gamma1", p.gamma1, field("γ_{i,1}").positive());
  a.visit("gamma2", p.gamma2, field("γ_{i,2}").positive());
  a.visit("gamma_bar", p.gamma_bar, field("γ̄_{i,1..q}").entries(kOutputs, "γ̄_{i,1..q}, q = 2"));
  a.check(p.gamma_bar.size() > 0 && p.gamma_bar.minCoeff() > 0.0, "gamma_bar", "every γ̄_{i,j} must be > 0");
  a.visit("g", p.g, field("g_i").positive());
  a.visit_as<double>("Gamma1", [&] { return p.Gamma.front()(0, 0); },
                     [&](double v) { p.Gamma = {Eigen::MatrixXd::Constant(1, 1, v)}; }, field("Γ_{i,1}").positive());
  per_output_matrix(a, "Xi", p.Xi, "Ξ_{i,j}");
  per_output_matrix(a, "Lambda", p.Lambda, "Λ_{i,j}");
  a.visit("gain", p.gain_mode, kGainModes, field("the control direction: Nussbaum gains, or a known fixed sign (ablation)"));
  const bool fixed = p.gain_mode == GainMode::kFixedSign;
  a.check(!a.present("fixed_sign") || fixed, "fixed_sign", "is only used with gain: fixed");
  a.visit("fixed_sign", p.fixed_sign, field("gain fixed: s_j = +1 or -1 per output").entries(kOutputs, "one sign per output, q = 2").omit_if(!fixed));
  for (Eigen::Index j = 0; j < p.fixed_sign.size(); ++j)
    a.check(p.fixed_sign[j] == 1.0 || p.fixed_sign[j] == -1.0, "fixed_sign", "entries must be +1 or -1, got " + fmt(p.fixed_sign[j]));
  a.visit("communication", p.communication, kCommunications, field("event-triggered (6.13)-(6.14) or continuous"));
  a.visit("beta_limit", p.beta_limit, field("|β_{i,j}| above this ends the run with a SolverError").positive());
  a.visit("integrator", p.integrator, field("CVODE for the controller state between samples"));
}

void validate_follower(ContainmentFollowerSpec&, const AgentParseContext& ctx, const spec::FieldOrigins&) {
  if (ctx.measurement_size() != 2)
    ctx.fail("containment_nussbaum needs a sensor of q = 2 outputs (a body of the double pendulum group), got m_i = " +
             std::to_string(ctx.measurement_size()));
}

void leader_fields(Archive& a, ContainmentLeaderSpec& s, const AgentParseContext&) {
  LeaderReference& r = s.reference;
  a.visit("amplitude", r.amplitude, field("A_{j,c}, one per output: r~_{j,c} = A_{j,c} sin(ω_{j,c} t + π φ_{j,c})").required().entries(-1, "A_{j,c}, one per output"));
  a.check(!r.amplitude.empty(), "amplitude", "needs at least one output");
  const long long q = static_cast<long long>(r.amplitude.size());
  a.visit("frequency", r.frequency, field("ω_{j,c} [rad/s], one per amplitude").required().entries(q, "ω_{j,c} [rad/s], one per amplitude"));
  a.visit("phase_pi", s.phase_pi, field("φ_{j,c} [π rad], one per amplitude").required().entries(q, "φ_{j,c} [π rad], one per amplitude"));
  a.visit("lambda", s.lambda, field("λ_j of the event rule").positive());
  a.visit("sigma", s.sigma, field("σ of the event rule [1/s]").positive());
  a.visit("communication", s.communication, kCommunications, field("event-triggered or continuous"));
  a.visit("start", s.start, kLeaderStarts, field("y(0): zero, or the steady state of the filter"));
  a.visit("integrator", s.integrator, field("CVODE settings of the leader's filter"));
}

/// phase = π phase_pi (kept as written, so that it is written back without dividing by π).
void validate_leader(ContainmentLeaderSpec& s, const AgentParseContext&, const spec::FieldOrigins&) {
  s.reference.phase.clear();
  for (double phi : s.phase_pi) s.reference.phase.push_back(phi * std::numbers::pi);
}

}  // namespace

void register_containment_agents(Registry& registry) {
  AgentKind<ContainmentFollowerSpec> follower;
  follower.name = "containment_nussbaum";
  follower.summary =
      "event-triggered containment follower: auxiliary filter (6.11)-(6.16), K-filters (6.29)-(6.33), Nussbaum "
      "backstepping (6.36)-(6.65) (chapter 6)";
  follower.fields = follower_fields;
  follower.validate = validate_follower;
  follower.section_required = false;
  follower.estimates_plant_state = false;
  follower.record_size = [](const ContainmentFollowerSpec&, const AgentParseContext&) { return 5 * 2 + 1; };
  follower.make = [](const ContainmentFollowerSpec& s, const AgentSetup& setup) -> std::unique_ptr<AgentAlgorithm> {
    return std::make_unique<ContainmentFollowerAgent>(s, setup);
  };
  follower.continuous = [](const ContainmentFollowerSpec& s, const AgentSetup& setup) -> std::unique_ptr<ContinuousLaw> {
    return std::make_unique<ContainmentFollowerLaw>(s, setup);
  };
  registry.add_agent(std::move(follower));

  AgentKind<ContainmentLeaderSpec> leader;
  leader.name = "containment_leader";
  leader.summary = "containment leader: y'' + 2y' + y = r~(t), transmits psi = y + y' under (6.13) (chapter 6, no sensor)";
  leader.fields = leader_fields;
  leader.validate = validate_leader;
  leader.needs_sensor = false;
  leader.estimates_plant_state = false;
  leader.record_size = [](const ContainmentLeaderSpec& s, const AgentParseContext&) {
    return 3 * s.reference.q() + 1;
  };
  leader.make = [](const ContainmentLeaderSpec& s, const AgentSetup& setup) -> std::unique_ptr<AgentAlgorithm> {
    return std::make_unique<ContainmentLeaderAgent>(s, setup);
  };
  leader.continuous = [](const ContainmentLeaderSpec& s, const AgentSetup& setup) -> std::unique_ptr<ContinuousLaw> {
    return std::make_unique<ContainmentLeaderLaw>(s, setup);
  };
  registry.add_agent(std::move(leader));
}

}  // namespace resbed::ch6
