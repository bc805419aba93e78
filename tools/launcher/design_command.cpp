// `resbed design`: see design_command.hpp.
#include "design_command.hpp"

#include "ch3_design_command.hpp"
#include "sdp_export.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "resbed/errors.hpp"
#include "resbed/lmi/event_resilient_design.hpp"
#include "resbed/lmi/luenberger_design.hpp"
#include "resbed/scenario.hpp"

namespace resbed {

namespace {

/// The end of every design: an unverified one exits 1 naming the LMI, its
/// parameters and what failed; a verified one writes its gains to `out`.
template <class Design>
int finish_design(const Design& d, const std::string& out, const std::function<std::string()>& gains_text) {
  if (!d.ok()) {
    std::cerr << "resbed design: no verified design: " << d.describe() << ": solver " << lmi::to_string(d.solution.status)
              << " (CSDP code " << d.solution.solver_code << ": " << d.solution.solver_message << ")";
    if (!d.verification.passed && d.solution.status != lmi::SolveStatus::kInfeasible)
      std::cerr << "; " << d.verification.summary();
    if (!d.closed_loop_ok && d.solution.status != lmi::SolveStatus::kInfeasible)
      std::cerr << "; closed loop max Re lambda " << d.max_real_eigenvalue;
    std::cerr << "\n";
    return 1;
  }
  std::ofstream f(out);
  f << gains_text();
  if (!f) {
    std::cerr << "resbed design: cannot write " << out << "\n";
    return 2;
  }
  std::cout << "  gains written to " << out << "\n";
  return 0;
}

std::string num(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? ".nan" : (v > 0 ? ".inf" : "-.inf");
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

void write_matrix(std::ostream& os, const std::string& indent, const Eigen::MatrixXd& M) {
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    os << indent << "- [";
    for (Eigen::Index j = 0; j < M.cols(); ++j) os << (j ? ", " : "") << num(M(i, j));
    os << "]\n";
  }
}

double min_slack(const lmi::Verification& v) {
  double s = INFINITY;
  for (const auto& c : v.checks) s = std::min(s, c.slack - c.required);
  return s;
}

std::string gains_yaml(const Scenario& sc, const DesignOptions& o, const lmi::LuenbergerDesign& d) {
  std::ostringstream os;
  os << "# resbed design " << o.scenario_path << " -- gains of the distributed Luenberger estimator (1.3)\n"
     << "# " << d.describe() << "\n"
     << "scenario: " << sc.name << "\n"
     << "design: {kind: " << d.params.kind << ", decay: " << num(d.params.decay) << ", margin: "
     << num(d.params.margin) << ", bound: " << num(d.params.bound)
     << ", design_L: " << (d.params.design_L ? "true" : "false") << "}\n"
     << "solver: {name: csdp, status: " << lmi::to_string(d.solution.status) << ", code: " << d.solution.solver_code
     << ", message: \"" << d.solution.solver_message << "\", seconds: " << num(d.solution.seconds) << "}\n"
     << "objective: {name: \"" << d.objective_name << "\", value: " << num(d.solution.objective) << "}\n"
     << "problem: {unknowns: " << d.unknowns << ", reduced: " << d.reduced << ", lmis: " << d.lmis
     << ", largest_block: " << d.largest_block << "}\n"
     << "margins:\n"
     << "  verified: " << (d.verification.passed ? "true" : "false") << "\n"
     << "  min_slack_over_required: " << num(min_slack(d.verification)) << "\n"
     << "  closed_loop_max_real_eigenvalue: " << num(d.max_real_eigenvalue) << "\n"
     << "  required_max_real_eigenvalue: " << num(-d.params.decay) << "\n"
     << "  lmis:\n";
  for (const auto& c : d.verification.checks)
    os << "    - {name: \"" << c.name << "\", slack: " << num(c.slack) << ", required: " << num(c.required) << "}\n";
  os << "agents:\n";
  for (const auto& g : d.agents) {
    os << "  - id: " << g.id << "\n    K:\n";
    write_matrix(os, "      ", g.K);
    if (g.L.size()) {
      os << "    L:\n";
      write_matrix(os, "      ", g.L);
    }
  }
  return os.str();
}

/// The SDP in CSDP's dual form plus what is needed to rebuild the closed loop.
nlohmann::json sdp_json(const lmi::NetworkEstimatorModel& m, const lmi::LuenbergerDesign& d) {
  const lmi::CompiledProblem& cp = d.compiled;
  nlohmann::json j = compiled_json(cp);
  j["kind"] = "luenberger";
  // Without equalities N = I and y0 = 0 (the only case of this design).
  const bool identity = cp.N.rows() == cp.N.cols() && cp.N.isIdentity(0.0) && cp.y0.isZero(0.0);
  if (!identity) throw Error("design: --export-sdp supports problems without equalities only");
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
  const Eigen::MatrixXd A0 = lmi::closed_loop_matrix(m, K0, {});
  Eigen::MatrixXd Cbar = Eigen::MatrixXd::Zero(mt, N * n);
  int r = 0;
  for (int i = 0; i < N; ++i) {
    Cbar.block(r, i * n, m.C[i].rows(), n) = m.C[i];
    r += static_cast<int>(m.C[i].rows());
  }
  j["closed_loop"]["A0"] = matrix_json(d.params.design_L ? Eigen::MatrixXd(lmi::closed_loop_matrix(
                                                               m, K0, std::vector<Eigen::MatrixXd>(N, Eigen::MatrixXd::Zero(n, n))))
                                                         : A0);
  j["closed_loop"]["Cbar"] = matrix_json(Cbar);
  if (d.params.design_L) {
    const Eigen::MatrixXd T = lmi::closed_loop_matrix(m, K0, std::vector<Eigen::MatrixXd>(N, Eigen::MatrixXd::Identity(n, n))) -
                              lmi::closed_loop_matrix(m, K0, std::vector<Eigen::MatrixXd>(N, Eigen::MatrixXd::Zero(n, n)));
    j["closed_loop"]["T"] = matrix_json(T);
  }
  j["decay"] = d.params.decay;
  j["csdp"] = {{"status", lmi::to_string(d.solution.status)},
               {"code", d.solution.solver_code},
               {"objective", d.solution.objective},
               {"seconds", d.solution.seconds},
               {"max_real_eigenvalue", d.max_real_eigenvalue}};
  return j;
}

// ------------------------------------------------------------ event_resilient

/// Theorem 4.5.1's SDP plus y = y0 + N z (the equality (4.24) is eliminated),
/// the variable layouts and the closed-loop ingredients Atil, Ctil, Ltil.
nlohmann::json er_sdp_json(const lmi::EventResilientModel& m, const lmi::EventResilientDesign& d) {
  const lmi::CompiledProblem& cp = d.compiled;
  nlohmann::json j = compiled_json(cp);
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
  j["closed_loop"]["Atil"] = matrix_json(st.Atil);
  j["closed_loop"]["Ctil"] = matrix_json(st.Ctil);
  j["closed_loop"]["Ltil"] = matrix_json(st.Ltil);
  j["decay"] = 0.0;  // required: max Re lambda(A_cl) < 0
  j["csdp"] = {{"status", lmi::to_string(d.solution.status)},
               {"code", d.solution.solver_code},
               {"objective", d.solution.objective},
               {"seconds", d.solution.seconds},
               {"max_real_eigenvalue", d.max_real_eigenvalue}};
  return j;
}

std::string er_gains_yaml(const Scenario& sc, const DesignOptions& o, const lmi::EventResilientDesign& d) {
  const auto& p = d.params;
  std::ostringstream os;
  os << "# resbed design " << o.scenario_path
     << " -- gains of the chapter-4 event-triggered resilient estimator (4.17)-(4.18), Theorem 4.5.1\n"
     << "# " << d.describe() << "\n"
     << "section: event_resilient\n"
     << "scenario: " << sc.name << "\n"
     << "design: {kind: event_resilient, Theta: " << num(p.Theta) << ", theta1_max: " << num(p.theta1_max)
     << ", theta3_min: " << num(p.theta3_min) << ", theta2: " << num(p.theta2) << ", margin: " << num(p.margin)
     << ", p_min: " << num(p.p_min) << ", bound: " << num(p.bound) << ", design_W: " << (p.design_W ? "true" : "false")
     << ", rho: " << num(p.rho.front()) << ", q: " << num(p.q.front()) << ", sigma: " << num(p.sigma)
     << ", a1: " << num(p.a1) << ", varrho0_ratio: " << num(p.varrho0_ratio) << "}\n"
     << "solver: {name: csdp, status: " << lmi::to_string(d.solution.status) << ", code: " << d.solution.solver_code
     << ", message: \"" << d.solution.solver_message << "\", seconds: " << num(d.solution.seconds) << "}\n"
     << "objective: {name: \"kappa\", value: " << num(d.solution.objective) << "}\n"
     << "problem: {unknowns: " << d.unknowns << ", reduced: " << d.reduced << ", lmis: " << d.lmis
     << ", largest_block: " << d.largest_block << ", equalities: " << d.equalities << "}\n"
     << "lmi_values: {Theta: " << num(d.Theta) << ", theta1: " << num(d.theta1) << ", theta3: " << num(d.theta3)
     << ", kappa: " << num(d.kappa) << "}\n"
     << "theorem_4_5_1:\n"
     << "  lap_norm: " << num(d.bounds.lap_norm) << "\n"
     << "  conditions_4_25: " << (d.conditions_425 ? "true" : "false") << "\n"
     << "  lambda_min_P: " << num(d.bounds.lambda_min_P) << "\n"
     << "  lambda_max_P: " << num(d.bounds.lambda_max_P) << "\n"
     << "  lambda_max_H1: " << num(d.bounds.lambda_max_H1) << "\n"
     << "  Lambda: " << num(d.bounds.Lambda) << "\n"
     << "  varrho1: " << num(d.bounds.varrho1) << "\n"
     << "  varrho2: " << num(d.bounds.varrho2) << "\n"
     << "  varrho0: " << num(d.bounds.varrho0) << "\n"
     << "  dos_frequency_bound: " << num(d.bounds.ell_max) << "   # (4.26) rhs [1/s]\n"
     << "margins:\n"
     << "  verified: " << (d.verification.passed ? "true" : "false") << "\n"
     << "  min_slack_over_required: " << num(min_slack(d.verification)) << "\n"
     << "  closed_loop_max_real_eigenvalue: " << num(d.max_real_eigenvalue) << "\n"
     << "  required_max_real_eigenvalue: 0\n"
     << "  lmis:\n";
  for (const auto& c : d.verification.checks)
    os << "    - {name: \"" << c.name << "\", slack: " << num(c.slack) << ", required: " << num(c.required) << "}\n";
  os << "agents:\n";
  for (const auto& g : d.agents) {
    os << "  - id: " << g.id << "\n";
    const std::pair<const char*, const Eigen::MatrixXd*> ms[] = {{"K", &g.K}, {"G", &g.G}, {"M", &g.M}, {"J", &g.J}, {"W", &g.W}};
    for (const auto& [name, M] : ms) {
      os << "    " << name << ":\n";
      write_matrix(os, "      ", *M);
    }
  }
  return os.str();
}

int design_event_resilient_scenario(const Scenario& sc, const DesignOptions& o) {
  const DesignSpec& ds = *sc.design;
  lmi::EventResilientDesignParams p;
  p.Theta = ds.Theta;
  p.theta1_max = ds.theta1_max;
  p.theta3_min = ds.theta3_min;
  p.theta2 = ds.theta2;
  p.margin = ds.margin;
  p.p_min = ds.p_min;
  p.bound = ds.bound;
  p.design_W = ds.design_W;
  p.rho = {ds.rho};
  p.q = {ds.q};
  p.sigma = ds.sigma;
  p.a1 = ds.a1;
  p.varrho0_ratio = ds.varrho0_ratio;
  lmi::EventResilientModel model;
  lmi::EventResilientDesign d;
  try {
    model = lmi::event_resilient_model(sc);
    d = lmi::design_event_resilient(model, p);
  } catch (const Error& e) {
    std::cerr << "resbed design: " << e.what() << "\n";
    return 2;
  }
  const int N = static_cast<int>(model.ids.size());
  std::cout << "design " << sc.name << ": event_resilient (Theorem 4.5.1; Theta " << p.Theta << ", theta1 <= "
            << p.theta1_max << ", theta3 >= " << p.theta3_min << ", margin " << p.margin << ", P_i in [" << p.p_min
            << ", " << p.bound << "], W " << (p.design_W ? "designed" : "fixed from design.W") << ")\n"
            << "  problem:      " << N << " agents, n_x = " << model.A.rows() << ", n_d = " << model.S.rows() << ", "
            << d.unknowns << " unknowns (" << d.reduced << " after " << d.equalities << " equalities (4.24)), " << d.lmis
            << " LMIs, largest block " << d.largest_block << "\n";
  if (!d.failure.empty()) std::cout << "  not solved:   " << d.failure << "\n";
  std::cout << "  CSDP:         " << lmi::to_string(d.solution.status) << " (code " << d.solution.solver_code << ": "
            << d.solution.solver_message << ") in " << d.solution.seconds << " s\n";
  if (!d.params.design_W)
    for (const auto& g : d.agents)
      std::cout << "  agent " << g.id << ":      F^T C_i^T W_i^T = " << g.FtCtWt
                << (g.FtCtWt > 0 ? " > 0" : " <= 0: (4.24) has no solution with P1_i > 0") << "\n";
  if (d.solution.status == lmi::SolveStatus::kInfeasible || d.solution.status == lmi::SolveStatus::kUnbounded) {
    std::cout << "  objective:    none (" << lmi::to_string(d.solution.status) << ")\n";
  } else {
    const auto& b = d.bounds;
    std::cout << "  objective:    kappa = " << d.solution.objective << " (theta1 = " << d.theta1 << ", theta3 = " << d.theta3
              << ", Theta = " << d.Theta << ")\n"
              << "  verification: " << (d.verification.passed ? "passed" : "FAILED") << ", min slack over required "
              << min_slack(d.verification) << "\n";
    for (const auto& g : d.agents)
      std::cout << "  (4.25) agent " << g.id << ": rho = " << g.condition_425_lhs << (g.condition_425 ? " > " : " <= ")
                << g.condition_425_rhs << " = theta1 ||Lap||^2 - q" << (g.condition_425 ? "" : "  VIOLATED") << "; |K| "
                << g.K.norm() << ", |G| " << g.G.norm() << ", |M| " << g.M.norm() << ", |J| " << g.J.norm()
                << ", residual (4.24) " << g.equality_residual << "\n";
    std::cout << "  (4.26):       ||Lap|| = " << b.lap_norm << ", lambda(P) in [" << b.lambda_min_P << ", "
              << b.lambda_max_P << "], lambda_max(H1) = " << b.lambda_max_H1 << ", Lambda = " << b.Lambda << "\n"
              << "                varrho1 = " << b.varrho1 << ", varrho2 = " << b.varrho2 << ", varrho0 = " << b.varrho0
              << " -> DoS frequency bound ell(j) <= " << b.ell_max << " 1/s (sigma " << p.sigma << " s)\n"
              << "  closed loop:  max Re lambda(Atil - Ktil Ctil + Mtil Ltil) = " << d.max_real_eigenvalue
              << " (required < 0)\n";
  }
  if (!o.export_sdp.empty() && d.failure.empty()) {
    std::ofstream(o.export_sdp) << er_sdp_json(model, d).dump() << "\n";
    std::cout << "  SDP written to " << o.export_sdp << "\n";
  }
  return finish_design(d, o.out_path.empty() ? sc.name + ".gains.yaml" : o.out_path,
                       [&] { return er_gains_yaml(sc, o, d); });
}

}  // namespace

int design_scenario(const DesignOptions& o) {
  Scenario sc;
  try {
    sc = load_scenario_for_design(o.scenario_path, o.overrides);
  } catch (const ScenarioError& e) {
    std::cerr << "resbed design: " << e.what() << "\n";
    return 2;
  }
  if (!sc.design) {
    std::cerr << "resbed design: " << o.scenario_path << " has no 'design:' section (docs/lmi.md)\n";
    return 2;
  }
  if (sc.design->kind.rfind("ch3_", 0) == 0) return design_ch3_scenario(sc, o);
  if (sc.design->kind == "event_resilient") return design_event_resilient_scenario(sc, o);
  lmi::LuenbergerDesignParams p;
  p.kind = sc.design->kind;
  p.decay = sc.design->decay;
  p.margin = sc.design->margin;
  p.bound = sc.design->bound;
  p.design_L = sc.design->design_L;
  lmi::NetworkEstimatorModel model;
  lmi::LuenbergerDesign d;
  try {
    model = lmi::network_model(sc);
    d = lmi::design_luenberger(model, p);
  } catch (const Error& e) {
    std::cerr << "resbed design: " << e.what() << "\n";
    return 2;
  }
  const int N = static_cast<int>(model.ids.size()), n = static_cast<int>(model.A.rows());
  std::cout << "design " << sc.name << ": " << p.kind << " (alpha " << p.decay << ", delta " << p.margin << ", mu "
            << p.bound << ", L " << (p.design_L ? "designed" : "fixed from the scenario") << ")\n"
            << "  problem:      " << N << " agents, n = " << n << ", " << d.unknowns << " unknowns (" << d.reduced
            << " after equalities), " << d.lmis << " LMIs, largest block " << d.largest_block << "\n"
            << "  CSDP:         " << lmi::to_string(d.solution.status) << " (code " << d.solution.solver_code << ": "
            << d.solution.solver_message << ") in " << d.solution.seconds << " s\n"
            ;
  if (d.solution.status == lmi::SolveStatus::kInfeasible || d.solution.status == lmi::SolveStatus::kUnbounded) {
    std::cout << "  objective:    none (" << lmi::to_string(d.solution.status) << ")\n";
  } else {
    std::cout << "  objective:    " << d.objective_name << " = " << d.solution.objective << "\n"
              << "  verification: " << (d.verification.passed ? "passed" : "FAILED") << ", min slack over required "
              << min_slack(d.verification) << "\n"
              << "  closed loop:  max Re lambda(A_cl) = " << d.max_real_eigenvalue << " (required <= " << -p.decay
              << ")\n";
  }
  if (!o.export_sdp.empty()) {
    try {
      std::ofstream(o.export_sdp) << sdp_json(model, d).dump() << "\n";
      std::cout << "  SDP written to " << o.export_sdp << "\n";
    } catch (const Error& e) {
      std::cerr << "resbed design: " << e.what() << "\n";
    }
  }
  return finish_design(d, o.out_path.empty() ? sc.name + ".gains.yaml" : o.out_path,
                       [&] { return gains_yaml(sc, o, d); });
}

}  // namespace resbed
