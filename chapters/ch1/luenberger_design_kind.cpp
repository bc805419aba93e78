/// @file luenberger_design_kind.cpp
/// Design kinds `luenberger_decay` and `luenberger_hinf` (luenberger_design.hpp
/// states the LMIs): the field list of `design:`, and the run that `resbed
/// design` prints and writes as a gains file (section luenberger).
#include <cmath>
#include <sstream>

#include "agents/luenberger/luenberger_spec.hpp"
#include "chapters/ch1/design_kinds.hpp"
#include "chapters/ch1/network_model.hpp"
#include "plant/linear_exosystem/linear_exosystem_spec.hpp"
#include "resbed/lmi/design_report.hpp"
#include "resbed/lmi/sdp_export.hpp"
#include "resbed/registry.hpp"

namespace resbed::ch1 {

namespace {

using spec::Archive;
using spec::field;

void fields(Archive& a, lmi::LuenbergerDesignParams& d, const DesignParseContext&) {
  a.visit("decay", d.decay, field("alpha: the required decay rate [1/s]").non_negative());
  a.visit("margin", d.margin, field("delta: the strictness margin").positive());
  a.visit("bound", d.bound, field("mu: I <= P_i <= mu I").greater_than(1.0).why("(I <= P_i <= bound I)"));
  a.visit("design_L", d.design_L, field("design L_i too (else the scenario's L_ij)"));
}

/// The agents the design is for, and the objective its kind names.
void validate(lmi::LuenbergerDesignParams& d, const DesignParseContext& ctx, const spec::FieldOrigins&) {
  const Scenario& sc = ctx.scenario;
  d.objective = lmi::kLuenbergerObjectives.value(ctx.kind);
  for (const auto& a : sc.agents)
    if (a.algorithm != "luenberger")
      ctx.fail("a luenberger design needs luenberger agents; agent " + std::to_string(a.id) + " runs '" + a.algorithm + "'");
  const bool aug = !sc.agents.empty() && sc.agents.front().as<LuenbergerSpec>().augmented;
  if (d.objective == lmi::LuenbergerObjective::kHinf &&
      (!aug || sc.plant.model != "linear_exosystem" || sc.plant.as<LinearExosystemSpec>().disturbance_size() == 0))
    ctx.fail("luenberger_hinf needs augmented estimators and an exosystem (n_d > 0)");
  for (const auto& a : sc.agents)
    if (a.as<LuenbergerSpec>().augmented != aug)
      ctx.fail("a luenberger design needs all agents to agree on luenberger.augmented");
}

/// The SDP in CSDP's dual form plus what is needed to rebuild the closed loop
/// (tools/lmi_crosscheck.py).
nlohmann::json sdp_json(const lmi::NetworkEstimatorModel& m, const lmi::LuenbergerDesign& d) {
  const lmi::CompiledProblem& cp = d.compiled;
  nlohmann::json j = lmi::compiled_json(cp);
  j["kind"] = "luenberger";
  // Without equalities N = I and y0 = 0 (the only case of this design).
  const bool identity = cp.N.rows() == cp.N.cols() && cp.N.isIdentity(0.0) && cp.y0.isZero(0.0);
  if (!identity) return nlohmann::json();
  auto layout = [&](lmi::Var v) {
    nlohmann::json l = nlohmann::json::array();
    for (const auto& [r, c, k] : d.problem.layout(v)) l.push_back({r, c, k});
    return l;
  };
  const int N = static_cast<int>(m.ids.size()), n = static_cast<int>(m.A.rows());
  j["variables"]["P"] = {{"symmetric", true}, {"rows", N * n}, {"cols", N * n}, {"layout", layout(d.P)}};
  int mt = 0;
  for (const auto& C : m.C) mt += static_cast<int>(C.rows());
  j["variables"]["Q"] = {{"symmetric", false}, {"rows", N * n}, {"cols", mt}, {"layout", layout(d.Q)}};
  if (d.params.design_L)
    j["variables"]["R"] = {{"symmetric", false}, {"rows", N * n}, {"cols", N * n}, {"layout", layout(d.R)}};
  // A_cl = A0 - P^-1 Q Cbar (+ P^-1 R T when L is designed).
  std::vector<Eigen::MatrixXd> K0;
  for (const auto& C : m.C) K0.push_back(Eigen::MatrixXd::Zero(n, C.rows()));
  const std::vector<Eigen::MatrixXd> L0(N, Eigen::MatrixXd::Zero(n, n)), L1(N, Eigen::MatrixXd::Identity(n, n));
  const Eigen::MatrixXd A0 = lmi::closed_loop_matrix(m, K0, {});
  Eigen::MatrixXd Cbar = Eigen::MatrixXd::Zero(mt, N * n);
  int r = 0;
  for (int i = 0; i < N; ++i) {
    Cbar.block(r, i * n, m.C[i].rows(), n) = m.C[i];
    r += static_cast<int>(m.C[i].rows());
  }
  j["closed_loop"]["A0"] = lmi::matrix_json(d.params.design_L ? lmi::closed_loop_matrix(m, K0, L0) : A0);
  j["closed_loop"]["Cbar"] = lmi::matrix_json(Cbar);
  if (d.params.design_L)
    j["closed_loop"]["T"] = lmi::matrix_json(lmi::closed_loop_matrix(m, K0, L1) - lmi::closed_loop_matrix(m, K0, L0));
  j["decay"] = d.params.decay;
  j["csdp"] = {{"status", lmi::to_string(d.solution.status)},
               {"code", d.solution.solver_code},
               {"objective", d.solution.objective},
               {"seconds", d.solution.seconds},
               {"max_real_eigenvalue", d.max_real_eigenvalue}};
  return j;
}

DesignOutcome run(const Scenario& sc, const lmi::LuenbergerDesignParams& p) {
  const lmi::NetworkEstimatorModel model = lmi::network_model(sc);
  const lmi::LuenbergerDesign d = lmi::design_luenberger(model, p);
  const int N = static_cast<int>(model.ids.size()), n = static_cast<int>(model.A.rows());
  std::ostringstream os;
  os << "design " << sc.name << ": " << lmi::kLuenbergerObjectives.name(p.objective) << " (alpha " << p.decay << ", delta " << p.margin << ", mu " << p.bound
     << ", L " << (p.design_L ? "designed" : "fixed from the scenario") << ")\n"
     << "  problem:      " << N << " agents, n = " << n << ", " << d.unknowns << " unknowns (" << d.reduced
     << " after equalities), " << d.lmis << " LMIs, largest block " << d.largest_block << "\n"
     << "  CSDP:         " << lmi::to_string(d.solution.status) << " (code " << d.solution.solver_code << ": "
     << d.solution.solver_message << ") in " << d.solution.seconds << " s\n";
  if (d.solution.status == lmi::SolveStatus::kInfeasible || d.solution.status == lmi::SolveStatus::kUnbounded) {
    os << "  objective:    none (" << lmi::to_string(d.solution.status) << ")\n";
  } else {
    os << "  objective:    " << d.objective_name << " = " << d.solution.objective << "\n"
       << "  verification: " << (d.verification.passed ? "passed" : "FAILED") << ", min slack over required "
       << d.verification.min_slack_over_required() << "\n"
       << "  closed loop:  max Re lambda(A_cl) = " << d.max_real_eigenvalue << " (required <= " << -p.decay << ")\n";
  }
  DesignOutcome out;
  out.ok = d.ok();
  out.report = os.str();
  if (!out.ok)
    out.failure = lmi::design_failure(d.describe(), d.solution, d.verification, d.closed_loop_ok, d.max_real_eigenvalue);
  out.title = "gains of the distributed Luenberger estimator (1.3)";
  out.comments = {d.describe()};
  out.section = "luenberger";
  out.facts["design"] = {{"kind", lmi::kLuenbergerObjectives.name(p.objective)}, {"decay", p.decay}, {"margin", p.margin}, {"bound", p.bound},
                         {"design_L", p.design_L}};
  out.facts["solver"] = lmi::solver_facts(d.solution);
  out.facts["objective"] = {{"name", d.objective_name}, {"value", d.solution.objective}};
  out.facts["problem"] = {{"unknowns", d.unknowns}, {"reduced", d.reduced}, {"lmis", d.lmis},
                          {"largest_block", d.largest_block}};
  out.facts["margins"] = lmi::margin_facts(d.verification, d.max_real_eigenvalue, -p.decay);
  for (const auto& g : d.agents) {
    AgentGainSet a{g.id, {{"K", GainValue::matrix(g.K)}}};
    if (g.L.size()) a.gains.push_back({"L", GainValue::matrix(g.L)});
    out.agents.push_back(std::move(a));
  }
  out.sdp = sdp_json(model, d);
  return out;
}

DesignKind<lmi::LuenbergerDesignParams> kind(const std::string& name, const std::string& summary) {
  DesignKind<lmi::LuenbergerDesignParams> k;
  k.name = name;
  k.summary = summary;
  k.fields = fields;
  k.validate = validate;
  k.run = run;
  return k;
}

}  // namespace

void register_luenberger_designs(Registry& registry) {
  registry.add_design(kind("luenberger_decay", "LMI decay-rate design of K_i (and L_i) of the Luenberger estimator (1.3)"));
  registry.add_design(kind("luenberger_hinf", "LMI H-infinity design of K_i (and L_i) of the Luenberger estimator (1.3)"));
}

}  // namespace resbed::ch1
