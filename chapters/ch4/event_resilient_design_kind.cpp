/// @file event_resilient_design_kind.cpp
/// Design kind `event_resilient` (Theorem 4.5.1; event_resilient_design.hpp
/// states the LMI): the field list of `design:`, the model of a scenario, and the run that `resbed design` prints and writes as a gains
/// file (section event_resilient).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "chapters/ch4/event_resilient_design_kind.hpp"
#include "chapters/ch4/event_resilient_spec.hpp"
#include "chapters/ch4/kinds.hpp"
#include "plant/linear_exosystem/linear_exosystem_spec.hpp"
#include "resbed/lmi/design_report.hpp"
#include "resbed/lmi/sdp_export.hpp"
#include "resbed/registry.hpp"

namespace resbed {

namespace lmi {

EventResilientModel event_resilient_model(const Scenario& sc) {
  if (!sc.design || sc.design->kind != "event_resilient") throw Error("design: the scenario has no design of kind event_resilient");
  const EventResilientDesignSpec& spec = sc.design->as<EventResilientDesignSpec>();
  if (sc.plant.model != "linear_exosystem") throw Error("design: the plant model must be linear_exosystem");
  if (sc.agents.empty()) throw Error("design: the scenario has no agents");
  const LinearExosystemSpec& pl = sc.plant.as<LinearExosystemSpec>();
  EventResilientModel m;
  m.A = pl.A;
  m.B = pl.B;
  m.S = pl.S;
  m.F = pl.F;
  if (m.F.cols() != 1)
    throw Error("design: kind event_resilient needs plant.F of shape n_x x 1 (the deception input matrix), got " +
                std::to_string(m.F.rows()) + "x" + std::to_string(m.F.cols()));
  const int N = static_cast<int>(sc.agents.size());
  m.adjacency = Eigen::MatrixXd::Zero(N, N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) m.adjacency(i, j) = sc.topology.adjacency(sc.agents[i].id - 1, sc.agents[j].id - 1);
  const bool design_W = spec.params.design_W;
  for (int k = 0; k < N; ++k) {
    const auto& a = sc.agents[k];
    const SensorSpec* s = nullptr;
    for (const auto& ss : pl.sensors)
      if (ss.agent == a.id) s = &ss;
    if (!s) throw Error("design: agent " + std::to_string(a.id) + " has no sensor");
    Eigen::MatrixXd Ci(s->output_size(), pl.state_size()), Di(s->output_size(), pl.disturbance_size());
    int r = 0;
    for (const auto& ch : s->channels) {
      const int mr = static_cast<int>(ch.C.rows());
      Ci.middleRows(r, mr) = ch.C;
      if (Di.cols() > 0) Di.middleRows(r, mr) = ch.D;
      r += mr;
    }
    m.ids.push_back(a.id);
    m.C.push_back(Ci);
    m.D.push_back(Di);
    if (!design_W) {
      if (spec.W.size() != static_cast<size_t>(N))
        throw Error("design: kind event_resilient needs design.W (one row W_i per agent) or design_W: true");
      m.W.push_back(spec.W[static_cast<size_t>(a.id - 1)].transpose());
    }
  }
  return m;
}

}  // namespace lmi

namespace ch4 {

namespace {

using spec::Archive;
using spec::field;

void event_resilient_design_fields(Archive& a, EventResilientDesignSpec& spec, const DesignParseContext& ctx) {
  lmi::EventResilientDesignParams& d = spec.params;
  a.visit("margin", d.margin, field("strictness margin of the main LMI").positive());
  a.visit("bound", d.bound, field("P_i <= bound I (> p_min)"));
  a.visit("Theta", d.Theta, field("Theta of (4.23) [1/s]").positive());
  a.visit("theta1_max", d.theta1_max, field("upper bound on the unknown theta1").positive());
  a.visit("theta3_min", d.theta3_min, field("lower bound on theta3 = 1/tau3").positive());
  a.visit("theta2", d.theta2, field("theta2 of (4.27)").positive());
  a.visit("p_min", d.p_min, field("P_i >= p_min I").positive());
  a.visit("design_W", d.design_W, field("the W_i are unknowns of the LMI too"));
  a.visit_as<double>("rho", [&] { return d.rho.front(); }, [&](double v) { d.rho = {v}; },
                     field("rho_i of (4.25), every agent").positive());
  a.visit_as<double>("q", [&] { return d.q.front(); }, [&](double v) { d.q = {v}; },
                     field("q_i of (4.25), every agent").non_negative());
  a.visit("sigma", d.sigma, field("sigma of (4.26) [s]").positive());
  a.visit("a1", d.a1, field("abar_1 of (4.22) [1/s]").positive());
  a.visit("varrho0_ratio", d.varrho0_ratio,
          field("varrho_0 = ratio varrho_1").greater_than(0.0).less_than(1.0).why("(0 < varrho_0 < varrho_1)"));
  a.check(!(d.design_W && a.present("W")), "W", "must be absent with design_W: true (the W_i are then unknowns of the LMI)");
  const Scenario& sc = ctx.scenario;
  const int N = sc.agent_count();
  a.visit_list("W", spec.W, [&](Archive& a, Eigen::VectorXd& w, std::size_t i) {
    const SensorDescriptor* s = sc.plant.descriptor.sensor_of(static_cast<int>(i) + 1);
    const int mi = s ? s->output_size() : 0;
    a.visit("", w, field("W_i").entries(mi, "m_i = " + std::to_string(mi) + " sensor rows of agent " + std::to_string(i + 1)));
  }, field("one row W_i (1 x m_i) per agent, by id; absent: the event_resilient agents' own W_i")
         .entries(N, "", "expected one row W_i per agent (N = " + std::to_string(N) + ")")
         .null_reads_absent()
         .omit_if(d.design_W));
}

/// The plant the LMI needs, the bound above p_min, and W from the agents when not given.
void event_resilient_design_validate(EventResilientDesignSpec& spec, const DesignParseContext& ctx, const spec::FieldOrigins& at) {
  const lmi::EventResilientDesignParams& d = spec.params;
  const LinearExosystemSpec& pl = ctx.plant<LinearExosystemSpec>("linear_exosystem");
  if (pl.F.cols() != 1)
    ctx.fail("kind event_resilient needs plant.F of shape n_x x 1 (the deception input matrix of (4.1)), got " +
             spec::shape(pl.F.rows(), pl.F.cols()));
  if (pl.disturbance_size() == 0) ctx.fail("kind event_resilient needs an exosystem (n_d > 0)");
  if (!(d.bound > d.p_min)) {
    if (at.has("bound"))
      at.fail("bound", "must be > p_min " + spec::fmt(d.p_min) + " (p_min I <= P_i <= bound I), got " + spec::fmt(d.bound));
    at.fail("p_min", "must be < bound " + spec::fmt(d.bound) + " (p_min I <= P_i <= bound I)");
  }
  if (d.design_W || at.has("W")) return;
  const std::vector<AgentSpec>& agents = ctx.scenario.agents;
  if (!std::all_of(agents.begin(), agents.end(), [](const AgentSpec& a) { return a.algorithm == "event_resilient"; }))
    at.fail("W", "missing required key 'W' (one row W_i, 1 x m_i, per agent; or design_W: true; event_resilient agents "
                 "give their own W)");
  for (const AgentSpec& a : agents) spec.W.push_back(a.as<EventResilientSpec>().W.row(0).transpose());  // their own W_i
}

/// Theorem 4.5.1's SDP plus y = y0 + N z (the equality (4.24) is eliminated),
/// the variable layouts and the closed-loop ingredients Atil, Ctil, Ltil.
nlohmann::json sdp_json(const lmi::EventResilientModel& m, const lmi::EventResilientDesign& d) {
  const lmi::CompiledProblem& cp = d.compiled;
  nlohmann::json j = lmi::compiled_json(cp);
  j["kind"] = "event_resilient";
  j["ny"] = cp.unknowns();
  j["y0"] = std::vector<double>(cp.y0.data(), cp.y0.data() + cp.y0.size());
  nlohmann::json Nt = nlohmann::json::array();  // [y index, z index, value]
  for (Eigen::Index r = 0; r < cp.N.rows(); ++r)
    for (Eigen::Index c = 0; c < cp.N.cols(); ++c)
      if (const double v = cp.N(r, c); v != 0.0) Nt.push_back({r, c, v});
  j["N"] = std::move(Nt);
  const int N = static_cast<int>(m.ids.size()), nx = static_cast<int>(m.A.rows()), nd = static_cast<int>(m.S.rows());
  int mt = 0;
  for (const auto& C : m.C) mt += static_cast<int>(C.rows());
  auto var = [&](lmi::Var v, bool sym, int rows, int cols) {
    nlohmann::json l = nlohmann::json::array();
    for (const auto& [r, c, k] : d.problem.layout(v)) l.push_back({r, c, k});
    return nlohmann::json{{"symmetric", sym}, {"rows", rows}, {"cols", cols}, {"layout", std::move(l)}};
  };
  j["variables"]["P1"] = var(d.P1, true, N * nx, N * nx);
  j["variables"]["P2"] = var(d.P2, true, N * nd, N * nd);
  j["variables"]["Q1"] = var(d.Q1, false, N * nx, mt);
  j["variables"]["Q2"] = var(d.Q2, false, N * nd, mt);
  j["variables"]["R1"] = var(d.R1, false, N * nx, N * nx);
  j["variables"]["R2"] = var(d.R2, false, N * nd, N * nx);
  const lmi::EventResilientStacked st = lmi::event_resilient_stacked(m);
  j["closed_loop"]["Atil"] = lmi::matrix_json(st.Atil);
  j["closed_loop"]["Ctil"] = lmi::matrix_json(st.Ctil);
  j["closed_loop"]["Ltil"] = lmi::matrix_json(st.Ltil);
  j["decay"] = 0.0;  // required: max Re lambda(A_cl) < 0
  j["csdp"] = {{"status", lmi::to_string(d.solution.status)},
               {"code", d.solution.solver_code},
               {"objective", d.solution.objective},
               {"seconds", d.solution.seconds},
               {"max_real_eigenvalue", d.max_real_eigenvalue}};
  return j;
}

DesignOutcome run(const Scenario& sc, const EventResilientDesignSpec& spec) {
  const lmi::EventResilientDesignParams& p = spec.params;
  const lmi::EventResilientModel model = lmi::event_resilient_model(sc);
  const lmi::EventResilientDesign d = lmi::design_event_resilient(model, p);
  const int N = static_cast<int>(model.ids.size());
  std::ostringstream os;
  os << "design " << sc.name << ": event_resilient (Theorem 4.5.1; Theta " << p.Theta << ", theta1 <= "
            << p.theta1_max << ", theta3 >= " << p.theta3_min << ", margin " << p.margin << ", P_i in [" << p.p_min
            << ", " << p.bound << "], W " << (p.design_W ? "designed" : "fixed from design.W") << ")\n"
            << "  problem:      " << N << " agents, n_x = " << model.A.rows() << ", n_d = " << model.S.rows() << ", "
            << d.unknowns << " unknowns (" << d.reduced << " after " << d.equalities << " equalities (4.24)), " << d.lmis
            << " LMIs, largest block " << d.largest_block << "\n";
  if (!d.failure.empty()) os << "  not solved:   " << d.failure << "\n";
  os << "  CSDP:         " << lmi::to_string(d.solution.status) << " (code " << d.solution.solver_code << ": "
            << d.solution.solver_message << ") in " << d.solution.seconds << " s\n";
  if (!d.params.design_W)
    for (const auto& g : d.agents)
      os << "  agent " << g.id << ":      F^T C_i^T W_i^T = " << g.FtCtWt
                << (g.FtCtWt > 0 ? " > 0" : " <= 0: (4.24) has no solution with P1_i > 0") << "\n";
  if (d.solution.status == lmi::SolveStatus::kInfeasible || d.solution.status == lmi::SolveStatus::kUnbounded) {
    os << "  objective:    none (" << lmi::to_string(d.solution.status) << ")\n";
  } else {
    const auto& b = d.bounds;
    os << "  objective:    kappa = " << d.solution.objective << " (theta1 = " << d.theta1 << ", theta3 = " << d.theta3
              << ", Theta = " << d.Theta << ")\n"
              << "  verification: " << (d.verification.passed ? "passed" : "FAILED") << ", min slack over required "
              << d.verification.min_slack_over_required() << "\n";
    for (const auto& g : d.agents)
      os << "  (4.25) agent " << g.id << ": rho = " << g.condition_425_lhs << (g.condition_425 ? " > " : " <= ")
                << g.condition_425_rhs << " = theta1 ||Lap||^2 - q" << (g.condition_425 ? "" : "  VIOLATED") << "; |K| "
                << g.K.norm() << ", |G| " << g.G.norm() << ", |M| " << g.M.norm() << ", |J| " << g.J.norm()
                << ", residual (4.24) " << g.equality_residual << "\n";
    os << "  (4.26):       ||Lap|| = " << b.lap_norm << ", lambda(P) in [" << b.lambda_min_P << ", "
              << b.lambda_max_P << "], lambda_max(H1) = " << b.lambda_max_H1 << ", Lambda = " << b.Lambda << "\n"
              << "                varrho1 = " << b.varrho1 << ", varrho2 = " << b.varrho2 << ", varrho0 = " << b.varrho0
              << " -> DoS frequency bound ell(j) <= " << b.ell_max << " 1/s (sigma " << p.sigma << " s)\n"
              << "  closed loop:  max Re lambda(Atil - Ktil Ctil + Mtil Ltil) = " << d.max_real_eigenvalue
              << " (required < 0)\n";
  }
  DesignOutcome out;
  out.ok = d.ok();
  out.report = os.str();
  if (!out.ok)
    out.failure = lmi::design_failure(d.describe(), d.solution, d.verification, d.closed_loop_ok, d.max_real_eigenvalue);
  out.title = "gains of the chapter-4 event-triggered resilient estimator (4.17)-(4.18), Theorem 4.5.1";
  out.comments = {d.describe()};
  out.section = "event_resilient";
  out.facts["design"] = {{"kind", "event_resilient"}, {"Theta", p.Theta},       {"theta1_max", p.theta1_max},
                         {"theta3_min", p.theta3_min}, {"theta2", p.theta2},     {"margin", p.margin},
                         {"p_min", p.p_min},           {"bound", p.bound},       {"design_W", p.design_W},
                         {"rho", p.rho.front()},       {"q", p.q.front()},       {"sigma", p.sigma},
                         {"a1", p.a1},                 {"varrho0_ratio", p.varrho0_ratio}};
  out.facts["solver"] = lmi::solver_facts(d.solution);
  out.facts["objective"] = {{"name", "kappa"}, {"value", d.solution.objective}};
  out.facts["problem"] = {{"unknowns", d.unknowns}, {"reduced", d.reduced}, {"lmis", d.lmis},
                          {"largest_block", d.largest_block}, {"equalities", d.equalities}};
  out.facts["lmi_values"] = {{"Theta", d.Theta}, {"theta1", d.theta1}, {"theta3", d.theta3}, {"kappa", d.kappa}};
  const auto& b = d.bounds;
  out.facts["theorem_4_5_1"] = {{"lap_norm", b.lap_norm},         {"conditions_4_25", d.conditions_425},
                                {"lambda_min_P", b.lambda_min_P}, {"lambda_max_P", b.lambda_max_P},
                                {"lambda_max_H1", b.lambda_max_H1}, {"Lambda", b.Lambda},
                                {"varrho1", b.varrho1},           {"varrho2", b.varrho2},
                                {"varrho0", b.varrho0},           {"dos_frequency_bound", b.ell_max}};
  out.facts["margins"] = lmi::margin_facts(d.verification, d.max_real_eigenvalue, 0);
  for (const auto& g : d.agents)
    out.agents.push_back({g.id,
                          {{"K", GainValue::matrix(g.K)},
                           {"G", GainValue::matrix(g.G)},
                           {"M", GainValue::matrix(g.M)},
                           {"J", GainValue::matrix(g.J)},
                           {"W", GainValue::matrix(g.W)}}});
  if (d.failure.empty()) out.sdp = sdp_json(model, d);
  return out;
}

}  // namespace

void register_event_resilient_design(Registry& registry) {
  DesignKind<EventResilientDesignSpec> kind;
  kind.name = "event_resilient";
  kind.summary = "Theorem 4.5.1: K_i, G_i, M_i, J_i (and W_i) of the event-triggered resilient estimator (chapter 4)";
  kind.fields = event_resilient_design_fields;
  kind.validate = event_resilient_design_validate;
  kind.run = run;
  registry.add_design(std::move(kind));
}

}  // namespace ch4
}  // namespace resbed
