/// @file ch6_agent_kinds.cpp
/// Agent kinds of chapter 6 (containment_agents.hpp):
///
///   containment_nussbaum (followers): keys sigma, lambda, kbar, c1, c2,
///     gamma1, gamma2, gamma_bar, g, Gamma1, Xi, Lambda, gain (nussbaum |
///     fixed), fixed_sign, communication (event | continuous), beta_limit,
///     integrator; defaults: §6.5 (ContainmentNussbaumParams::thesis_section_6_5).
///     Needs plant.model double_pendulum_group (the regressors f_{i,p} of
///     (6.77) are the follower's model knowledge) and one actuation channel.
///   containment_leader (leaders, no sensor): keys amplitude, frequency,
///     phase_pi (r̃_{j,c} = A_c sin(ω_c t + π φ_c), required), lambda, sigma,
///     communication, start (zero | steady_state), integrator.
#include <cmath>
#include <numbers>

#include "chapters/ch6/ch6_specs.hpp"
#include "chapters/ch6/containment_agents.hpp"
#include "chapters/ch6/containment_continuous_laws.hpp"
#include "chapters/ch6/kinds.hpp"
#include "resbed/registry.hpp"

namespace resbed::ch6 {

namespace {

using namespace spec;

EventTrigger::Mode communication(const MapReader& r) {
  return r.choice_or("communication", {"event", "continuous"}, "event", "communication") == "event"
             ? EventTrigger::Mode::kEvent
             : EventTrigger::Mode::kContinuous;
}

const char* communication_name(EventTrigger::Mode m) { return m == EventTrigger::Mode::kEvent ? "event" : "continuous"; }

ContainmentFollowerSpec parse_follower(const MapReader& r, const AgentParseContext& ctx) {
  ctx.plant<PendulumGroupSpec>("double_pendulum_group");
  if (ctx.measurement_size() != 2)
    ctx.fail("containment_nussbaum needs a sensor of q = 2 outputs (a body of the double pendulum group), got m_i = " +
             std::to_string(ctx.measurement_size()));
  ContainmentFollowerSpec s;
  ContainmentNussbaumParams& p = s.params;
  constexpr int q = 2, qbar = 6;
  p.sigma = r.positive_or("sigma", p.sigma);
  p.lambda = r.positive_or("lambda", p.lambda);
  if (r.has("kbar")) {
    p.kbar = vector(r.req("kbar"), r.path("kbar"), 2, "k̄_{i,1..n_i}, n_i = 2");
    // A_c = [[-k̄_1, 1], [-k̄_2, 0]] must be Hurwitz (6.30): k̄_1, k̄_2 > 0.
    if (!(p.kbar[0] > 0.0 && p.kbar[1] > 0.0))
      r.fail_at("kbar", "needs k̄_1 > 0 and k̄_2 > 0 (A_c of (6.30) Hurwitz), got [" + fmt(p.kbar[0]) + ", " +
                            fmt(p.kbar[1]) + "]");
  }
  p.c1 = r.positive_or("c1", p.c1);
  p.c2 = r.positive_or("c2", p.c2);
  p.gamma1 = r.positive_or("gamma1", p.gamma1);
  p.gamma2 = r.positive_or("gamma2", p.gamma2);
  if (r.has("gamma_bar")) {
    p.gamma_bar = vector(r.req("gamma_bar"), r.path("gamma_bar"), q, "γ̄_{i,1..q}, q = 2");
    if (!(p.gamma_bar.minCoeff() > 0.0)) r.fail_at("gamma_bar", "every γ̄_{i,j} must be > 0");
  }
  p.g = r.positive_or("g", p.g);
  p.Gamma = {Eigen::MatrixXd::Constant(1, 1, r.positive_or("Gamma1", p.Gamma.front()(0, 0)))};
  auto spd = [&](const char* key, std::vector<Eigen::MatrixXd>& out) {
    if (!r.has(key)) return;
    const Eigen::MatrixXd M = matrix(r.req(key), r.path(key), qbar, qbar, "q̄ x q̄, q̄ = q (ν_i + 1) = 6");
    if (!M.isApprox(M.transpose(), 0.0) || Eigen::LLT<Eigen::MatrixXd>(M).info() != Eigen::Success)
      r.fail_at(key, "must be symmetric positive definite");
    out.assign(q, M);
  };
  spd("Xi", p.Xi);
  spd("Lambda", p.Lambda);
  p.gain_mode = r.choice_or("gain", {"nussbaum", "fixed"}, "nussbaum", "gain") == "nussbaum" ? GainMode::kNussbaum
                                                                                           : GainMode::kFixedSign;
  if (r.has("fixed_sign")) {
    if (p.gain_mode != GainMode::kFixedSign) r.fail_at("fixed_sign", "is only used with gain: fixed");
    p.fixed_sign = vector(r.req("fixed_sign"), r.path("fixed_sign"), q, "one sign per output, q = 2");
    for (int j = 0; j < q; ++j)
      if (p.fixed_sign[j] != 1.0 && p.fixed_sign[j] != -1.0)
        r.fail_at("fixed_sign", "entries must be +1 or -1, got " + fmt(p.fixed_sign[j]));
  }
  p.communication = communication(r);
  p.beta_limit = r.positive_or("beta_limit", p.beta_limit);
  if (const Node* v = r.opt("integrator")) parse_integrator(*v, r.path("integrator"), p.integrator);
  return s;
}

void write_follower(Writer& w, const ContainmentFollowerSpec& s) {
  const ContainmentNussbaumParams& p = s.params;
  w.number("sigma", p.sigma);
  w.number("lambda", p.lambda);
  w.vector("kbar", p.kbar);
  w.number("c1", p.c1);
  w.number("c2", p.c2);
  w.number("gamma1", p.gamma1);
  w.number("gamma2", p.gamma2);
  w.vector("gamma_bar", p.gamma_bar);
  w.number("g", p.g);
  w.number("Gamma1", p.Gamma.front()(0, 0));
  w.matrix("Xi", p.Xi.front());
  w.matrix("Lambda", p.Lambda.front());
  w.text("gain", p.gain_mode == GainMode::kNussbaum ? "nussbaum" : "fixed");
  if (p.gain_mode == GainMode::kFixedSign) w.vector("fixed_sign", p.fixed_sign);
  w.text("communication", communication_name(p.communication));
  w.number("beta_limit", p.beta_limit);
  w.integrator("integrator", p.integrator);
}

ContainmentLeaderSpec parse_leader(const MapReader& r, const AgentParseContext&) {
  ContainmentLeaderSpec s;
  const Eigen::VectorXd a = vector(r.req("amplitude"), r.path("amplitude"), -1, "A_{j,c}, one per output");
  const Eigen::Index q = a.size();
  if (q < 1) r.fail_at("amplitude", "needs at least one output");
  const Eigen::VectorXd w = vector(r.req("frequency"), r.path("frequency"), q, "ω_{j,c} [rad/s], one per amplitude");
  const Eigen::VectorXd phi = vector(r.req("phase_pi"), r.path("phase_pi"), q, "φ_{j,c} [π rad], one per amplitude");
  for (Eigen::Index c = 0; c < q; ++c) {
    s.reference.amplitude.push_back(a[c]);
    s.reference.frequency.push_back(w[c]);
    s.phase_pi.push_back(phi[c]);
    s.reference.phase.push_back(phi[c] * std::numbers::pi);
  }
  s.lambda = r.positive_or("lambda", s.lambda);
  s.sigma = r.positive_or("sigma", s.sigma);
  s.communication = communication(r);
  s.start = r.choice_or("start", {"zero", "steady_state"}, "zero", "start") == "zero" ? LeaderStart::kZero
                                                                                      : LeaderStart::kSteadyState;
  if (const Node* v = r.opt("integrator")) parse_integrator(*v, r.path("integrator"), s.integrator);
  return s;
}

Eigen::VectorXd to_vector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

void write_leader(Writer& w, const ContainmentLeaderSpec& s) {
  w.vector("amplitude", to_vector(s.reference.amplitude));
  w.vector("frequency", to_vector(s.reference.frequency));
  w.vector("phase_pi", to_vector(s.phase_pi));
  w.number("lambda", s.lambda);
  w.number("sigma", s.sigma);
  w.text("communication", communication_name(s.communication));
  w.text("start", s.start == LeaderStart::kZero ? "zero" : "steady_state");
  w.integrator("integrator", s.integrator);
}

}  // namespace

void register_containment_agents(Registry& registry) {
  AgentKind<ContainmentFollowerSpec> follower;
  follower.name = "containment_nussbaum";
  follower.summary =
      "event-triggered containment follower: auxiliary filter (6.11)-(6.16), K-filters (6.29)-(6.33), Nussbaum "
      "backstepping (6.36)-(6.65) (chapter 6)";
  follower.keys = {"sigma",  "lambda", "kbar", "c1", "c2",     "gamma1", "gamma2",     "gamma_bar", "g",
                   "Gamma1", "Xi",     "Lambda", "gain", "fixed_sign", "communication", "beta_limit", "integrator"};
  follower.section_required = false;
  follower.estimates_plant_state = false;
  follower.parse = parse_follower;
  follower.write = write_follower;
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
  leader.keys = {"amplitude", "frequency", "phase_pi", "lambda", "sigma", "communication", "start", "integrator"};
  leader.needs_sensor = false;
  leader.estimates_plant_state = false;
  leader.parse = parse_leader;
  leader.write = write_leader;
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
