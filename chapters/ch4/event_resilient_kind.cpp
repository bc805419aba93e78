/// @file event_resilient_kind.cpp
/// Agent kind `event_resilient` (chapter 4; event_resilient_estimator.hpp):
/// its field list, record size and factory.
#include "chapters/ch4/event_resilient_estimator.hpp"
#include "chapters/ch4/kinds.hpp"
#include "resbed/registry.hpp"

namespace resbed::ch4 {

namespace {

using spec::Archive;
using spec::field;

void event_resilient_fields(Archive& a, EventResilientSpec& s, const AgentParseContext& ctx) {
  const LinearExosystemSpec& lin = ctx.plant<LinearExosystemSpec>("linear_exosystem");
  const int m = ctx.measurement_size(), nu = lin.input_size();
  const int nx = lin.state_size(), nd = lin.disturbance_size();
  a.check(nd > 0, "", "the event_resilient estimator needs an exosystem disturbance (plant S with n_d > 0)");
  a.check(nu == 1, "", "the event_resilient estimator needs a scalar deception input: plant F must be n_x x 1 (got n_u = " +
                           std::to_string(nu) + ")");
  const std::string ms = "m_i = " + std::to_string(m) + " sensor rows";
  a.visit("K", s.K, field("K_i of (4.17)").designed().shape(nx, m, "n_x x m_i, " + ms));
  a.visit("G", s.G, field("G_i of (4.18)").designed().shape(nd, m, "n_d x m_i, " + ms));
  a.visit("M", s.M, field("M_i of (4.17)").designed().shape(nx, nx, "n_x x n_x"));
  a.visit("J", s.J, field("J_i of (4.18)").designed().shape(nd, nx, "n_d x n_x"));
  a.visit("W", s.W, field("W_i of (4.21)").required().gain_key().shape(1, m, "1 x m_i, " + ms));
  if (a.reading()) s.x0 = Eigen::VectorXd::Zero(nx), s.d0 = Eigen::VectorXd::Zero(nd);
  a.visit("x0", s.x0, field("xhat_i(t_0) (default zero)").entries(nx, "n_x"));
  a.visit("d0", s.d0, field("dhat_i(t_0) (default zero)").entries(nd, "n_d"));
  a.visit("eps_hat0", s.eps_hat0, field("epshat_i(t_0)").non_negative());
  a.visit("compensation", s.compensation, kCompensations, field("the deception compensation v_i of (4.21)"));
  a.visit("compensation_sign", s.compensation_sign, field("c in v_i: -1 as printed in (4.21), 1 as the proof of Thm 4.5.1 needs"));
  a.check(s.compensation_sign == 1.0 || s.compensation_sign == -1.0, "compensation_sign",
          "must be -1 (as printed in (4.21)) or 1, got " + spec::fmt(s.compensation_sign));
  a.visit("a1", s.a1, field("abar_1 of (4.22)").positive());
  a.visit("a2", s.a2, field("abar_2 of (4.22)").positive());
  a.visit("epsilon", s.epsilon, field("eps_i of (4.21)").positive());
  a.visit("phi", s.phi, field("phi(t) of Assumption 4.2.1").muparser_expression());
  const bool oracle = s.compensation == Compensation::kOracle;
  a.visit("oracle_signal", s.oracle_signal,
          field("compensation oracle: the true f(t)").muparser_expression().omit_if(s.oracle_signal.empty()));
  a.visit("oracle_from", s.oracle_from, field("compensation oracle: f = 0 before this time [s]").non_negative());
  a.check(!oracle || !s.oracle_signal.empty(), "compensation",
          "compensation 'oracle' needs oracle_signal (the true f(t))");
  a.check(oracle || s.oracle_signal.empty(), "oracle_signal", "oracle_signal is only used with compensation: oracle");
  a.visit("disturbance_observer", s.disturbance_observer, field("false: dhat = 0, G and J unused (ablation of Figure 4.4)"));
  a.visit("trigger", s.trigger, kTriggers, field("when the agent transmits"));
  a.visit("rho", s.rho, field("rho_i of (4.8)").positive());
  a.visit("q", s.q, field("q_i of (4.8)").positive());
  a.visit("varsigma", s.varsigma, field("varsigma_i of (4.8)").positive());
  a.visit("varpi0", s.varpi0, field("varpi_i(t_0) > varsigma_i / rho_i").positive());
  a.check(s.varpi0 > s.varsigma / s.rho, "varpi0",
          "(4.8) needs varpi0 > varsigma / rho = " + spec::fmt(s.varsigma / s.rho) + ", got " + spec::fmt(s.varpi0));
  a.visit("sigma", s.sigma, field("the fixed interval under DoS of (4.7) [s]").positive());
  a.visit("integrator", s.integrator, field("CVODE settings of the agent's integration between steps"));
}

}  // namespace

void register_event_resilient(Registry& registry) {
  AgentKind<EventResilientSpec> kind;
  kind.name = "event_resilient";
  kind.summary = "event-triggered resilient estimator (4.17)-(4.22) with (4.4)-(4.8), (4.13) (chapter 4)";
  kind.fields = event_resilient_fields;
  kind.record_size = [](const EventResilientSpec&, const AgentParseContext& ctx) {
    const LinearExosystemSpec& lin = ctx.plant<LinearExosystemSpec>("linear_exosystem");
    return lin.state_size() + lin.disturbance_size();  // [xhat; dhat]
  };
  kind.make = [](const EventResilientSpec& spec, const AgentSetup& setup) -> std::unique_ptr<AgentAlgorithm> {
    return std::make_unique<EventResilientEstimator>(setup.plant<LinearExosystemSpec>(), spec, setup);
  };
  registry.add_agent(std::move(kind));
}

}  // namespace resbed::ch4
