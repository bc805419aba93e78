/// @file event_resilient_kind.cpp
/// Agent kind `event_resilient` (chapter 4; event_resilient_estimator.hpp):
/// section keys, parse, canonical YAML, record size and factory.
#include "chapters/ch4/event_resilient_estimator.hpp"
#include "chapters/ch4/kinds.hpp"
#include "resbed/registry.hpp"

namespace resbed::ch4 {

namespace {

using namespace spec;

EventResilientSpec parse(const MapReader& r, const AgentParseContext& ctx) {
  const LinearExosystemSpec& lin = ctx.plant<LinearExosystemSpec>("linear_exosystem");
  const int m = ctx.measurement_size(), nu = lin.input_size();
  const bool gains_optional = ctx.gains_optional;
  const Node& n = r.node();
  const std::string& path = r.path();
  EventResilientSpec est;
  const int nx = lin.state_size(), nd = lin.disturbance_size();
  const std::string ms = "m_i = " + std::to_string(m) + " sensor rows";
  if (nd == 0) fail(n, path, "the event_resilient estimator needs an exosystem disturbance (plant S with n_d > 0)");
  if (nu != 1)
    fail(n, path, "the event_resilient estimator needs a scalar deception input: plant F must be n_x x 1 (got n_u = " +
                      std::to_string(nu) + ")");
  // The designed gains (zero when a design is about to compute them).
  auto gain = [&](const char* key, int rows, int cols, const std::string& what) -> Eigen::MatrixXd {
    if (gains_optional && !r.has(key)) return Eigen::MatrixXd::Zero(rows, cols);
    return matrix(r.req(key), r.path(key), rows, cols, what);
  };
  est.K = gain("K", nx, m, "n_x x m_i, " + ms);
  est.G = gain("G", nd, m, "n_d x m_i, " + ms);
  est.M = gain("M", nx, nx, "n_x x n_x");
  est.J = gain("J", nd, nx, "n_d x n_x");
  est.W = matrix(r.req("W"), r.path("W"), 1, m, "1 x m_i, " + ms);
  est.x0 = r.has("x0") ? vector(*r.opt("x0"), r.path("x0"), nx, "n_x") : Eigen::VectorXd::Zero(nx);
  est.d0 = r.has("d0") ? vector(*r.opt("d0"), r.path("d0"), nd, "n_d") : Eigen::VectorXd::Zero(nd);
  if (const Node* v = r.opt("eps_hat0")) est.eps_hat0 = non_negative(*v, r.path("eps_hat0"));
  if (const Node* v = r.opt("compensation")) {
    est.compensation = nonempty_text(*v, r.path("compensation"));
    if (est.compensation != "adaptive" && est.compensation != "none" && est.compensation != "oracle")
      fail(*v, r.path("compensation"), "unknown compensation '" + est.compensation + "' (supported: adaptive, none, oracle)");
  }
  if (const Node* v = r.opt("compensation_sign")) {
    est.compensation_sign = number(*v, r.path("compensation_sign"));
    if (est.compensation_sign != 1.0 && est.compensation_sign != -1.0)
      fail(*v, r.path("compensation_sign"), "must be -1 (as printed in (4.21)) or 1, got " + fmt(est.compensation_sign));
  }
  if (const Node* v = r.opt("a1")) est.a1 = positive(*v, r.path("a1"));
  if (const Node* v = r.opt("a2")) est.a2 = positive(*v, r.path("a2"));
  if (const Node* v = r.opt("epsilon")) est.epsilon = positive(*v, r.path("epsilon"));
  if (const Node* v = r.opt("phi")) {
    est.phi = nonempty_text(*v, r.path("phi"));
    check_expression(*v, r.path("phi"), est.phi);
  }
  if (const Node* v = r.opt("oracle_signal")) {
    est.oracle_signal = nonempty_text(*v, r.path("oracle_signal"));
    check_expression(*v, r.path("oracle_signal"), est.oracle_signal);
  }
  if (const Node* v = r.opt("oracle_from")) est.oracle_from = non_negative(*v, r.path("oracle_from"));
  if (est.compensation == "oracle" && est.oracle_signal.empty())
    fail(r.req("compensation"), r.path("compensation"), "compensation 'oracle' needs oracle_signal (the true f(t))");
  if (est.compensation != "oracle" && !est.oracle_signal.empty())
    fail(*r.opt("oracle_signal"), r.path("oracle_signal"), "oracle_signal is only used with compensation: oracle");
  if (const Node* v = r.opt("disturbance_observer")) est.disturbance_observer = boolean(*v, r.path("disturbance_observer"));
  if (const Node* v = r.opt("trigger")) {
    est.trigger = nonempty_text(*v, r.path("trigger"));
    if (est.trigger != "event" && est.trigger != "periodic")
      fail(*v, r.path("trigger"), "unknown trigger '" + est.trigger + "' (supported: event, periodic)");
  }
  if (const Node* v = r.opt("rho")) est.rho = positive(*v, r.path("rho"));
  if (const Node* v = r.opt("q")) est.q = positive(*v, r.path("q"));
  if (const Node* v = r.opt("varsigma")) est.varsigma = positive(*v, r.path("varsigma"));
  if (const Node* v = r.opt("varpi0")) est.varpi0 = positive(*v, r.path("varpi0"));
  if (!(est.varpi0 > est.varsigma / est.rho))
    fail(r.has("varpi0") ? *r.opt("varpi0") : n, r.path("varpi0"),
         "(4.8) needs varpi0 > varsigma / rho = " + fmt(est.varsigma / est.rho) + ", got " + fmt(est.varpi0));
  if (const Node* v = r.opt("sigma")) est.sigma = positive(*v, r.path("sigma"));
  if (const Node* v = r.opt("integrator")) parse_integrator(*v, r.path("integrator"), est.integrator);
  return est;
}

void write(Writer& w, const EventResilientSpec& er) {
  w.matrix("K", er.K);
  w.matrix("G", er.G);
  w.matrix("M", er.M);
  w.matrix("J", er.J);
  w.matrix("W", er.W);
  w.vector("x0", er.x0);
  w.vector("d0", er.d0);
  w.number("eps_hat0", er.eps_hat0);
  w.text("compensation", er.compensation);
  w.number("compensation_sign", er.compensation_sign);
  w.number("a1", er.a1);
  w.number("a2", er.a2);
  w.number("epsilon", er.epsilon);
  w.text("phi", er.phi);
  if (er.compensation == "oracle") {
    w.text("oracle_signal", er.oracle_signal);
    w.number("oracle_from", er.oracle_from);
  }
  w.boolean("disturbance_observer", er.disturbance_observer);
  w.text("trigger", er.trigger);
  w.number("rho", er.rho);
  w.number("q", er.q);
  w.number("varsigma", er.varsigma);
  w.number("varpi0", er.varpi0);
  w.number("sigma", er.sigma);
  w.integrator("integrator", er.integrator);
}

}  // namespace

void register_event_resilient(Registry& registry) {
  AgentKind<EventResilientSpec> kind;
  kind.name = "event_resilient";
  kind.summary = "event-triggered resilient estimator (4.17)-(4.22) with (4.4)-(4.8), (4.13) (chapter 4)";
  kind.keys = {"K", "G", "M", "J", "W", "x0", "d0", "eps_hat0", "compensation", "compensation_sign", "a1",
               "a2", "epsilon", "phi", "oracle_signal", "oracle_from", "disturbance_observer", "trigger",
               "rho", "q", "varsigma", "varpi0", "sigma", "integrator"};
  kind.gain_keys = {"K", "G", "M", "J", "W"};
  kind.parse = parse;
  kind.write = write;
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
