// `resbed design` for the chapter-3 kinds. See ch3_design_command.hpp.
#include "ch3_design_command.hpp"

#include <nlohmann/json.hpp>

#include "sdp_export.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include "resbed/errors.hpp"
#include "resbed/lmi/ch3_design.hpp"

namespace resbed {

namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? ".nan" : (v > 0 ? ".inf" : "-.inf");
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string flow(const Eigen::MatrixXd& M) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    s += i ? ", [" : "[";
    for (Eigen::Index j = 0; j < M.cols(); ++j) s += (j ? ", " : "") + num(M(i, j));
    s += "]";
  }
  return s + "]";
}

double min_slack(const lmi::Verification& v) {
  double s = INFINITY;
  for (const auto& c : v.checks) s = std::min(s, c.slack - c.required);
  return s;
}

void print_hinf(std::ostream& os, const lmi::Ch3HinfDesign& d) {
  os << "  " << d.lmi_name << ", uncertainty " << d.params.uncertainty << ", decay " << d.params.decay << ":\n"
     << "    size:          " << d.unknowns << " unknowns, " << d.lmis << " LMIs, largest block " << d.largest_block << "\n"
     << "    gamma_min:     " << (d.gamma_min_found ? num(d.gamma_min) : std::string("none")) << " (CSDP "
     << lmi::to_string(d.min_solution.status) << ", code " << d.min_solution.solver_code << ", "
     << d.min_solution.seconds << " s)\n";
  if (!d.gamma_min_found) return;
  os << "    gamma " << d.params.gamma << ":     " << (d.requested_feasible ? "feasible" : "INFEASIBLE") << "; designed at gamma = "
     << num(d.gamma_design) << (d.requested_feasible ? "" : " (gamma_factor x gamma_min)") << "\n"
     << "    CSDP:          " << lmi::to_string(d.solution.status) << " (code " << d.solution.solver_code << ") in "
     << d.solution.seconds << " s\n"
     << "    verification:  " << (d.verification.passed ? "passed" : "FAILED") << ", min slack over required "
     << min_slack(d.verification) << "\n"
     << "    error system:  max Re lambda = " << d.max_real_eigenvalue << (d.closed_loop_ok ? " (Hurwitz)" : " (NOT Hurwitz)")
     << "\n";
}

std::string yaml_hinf(const std::string& key, const lmi::Ch3HinfDesign& d) {
  std::ostringstream os;
  os << "  " << key << ": {lmi: \"" << d.lmi_name << "\", uncertainty: " << d.params.uncertainty << ", decay: " << num(d.params.decay)
     << ", gamma_requested: " << num(d.params.gamma) << ", gamma_min: " << num(d.gamma_min)
     << ", requested_feasible: " << (d.requested_feasible ? "true" : "false") << ", gamma_design: " << num(d.gamma_design)
     << ", status: " << lmi::to_string(d.solution.status) << ", verified: " << (d.verification.passed ? "true" : "false")
     << ", min_slack_over_required: " << num(min_slack(d.verification))
     << ", max_real_eigenvalue: " << num(d.max_real_eigenvalue) << "}\n";
  return os.str();
}

lmi::Ch3HinfParams hinf_params(const Scenario& sc, double gamma, Eigen::Index p) {
  const Ch3DesignSpec& c = sc.design->ch3;
  lmi::Ch3HinfParams q;
  q.gamma = gamma;
  q.gamma_factor = c.gamma_factor;
  q.margin = sc.design->margin;
  q.p_min = c.p_min;
  q.bound = sc.design->bound;
  q.uncertainty = c.uncertainty;
  q.decay = c.decay;
  q.M_x = c.M_inf;
  // Reference output on the augmented part: M_inf on d_i (same size as x), ones on f_i.
  if (p > 0) q.M_p = p == c.M_inf.cols() ? c.M_inf : Eigen::MatrixXd(Eigen::MatrixXd::Ones(1, p));
  return q;
}

}  // namespace

int design_ch3_scenario(const Scenario& sc, const DesignOptions& o) {
  const bool three = sc.design->kind == "ch3_three_stage";
  const Ch3DesignSpec& c = sc.design->ch3;
  lmi::Ch3NetworkModel model;
  lmi::Ch3HinfDesign s1, s3;
  lmi::Ch3DetectorDesign det;
  try {
    model = lmi::ch3_network_model(sc);
    const Eigen::Index p = model.S.front().rows(), nf = model.D2.front().cols();
    if (three) {
      s1 = lmi::design_ch3_hinf(model, lmi::Ch3Stage::kAntiDisturbance, hinf_params(sc, c.gamma, p));
      lmi::Ch3DetectorParams dp;
      dp.M2 = c.M2;
      dp.varepsilon = c.varepsilon;
      dp.beta2 = sc.plant.ch3.v_bound;
      dp.margin = sc.design->margin;
      dp.p_min = c.p_min;
      dp.bound = c.detector_bound;
      det = lmi::design_ch3_detector(model, dp);
      s3 = lmi::design_ch3_hinf(model, lmi::Ch3Stage::kAttackResilient, hinf_params(sc, c.gamma_n, nf));
    } else {
      s1 = lmi::design_ch3_hinf(model, lmi::Ch3Stage::kBaseline, hinf_params(sc, c.gamma, 0));
    }
  } catch (const Error& e) {
    std::cerr << "resbed design: " << e.what() << "\n";
    return 2;
  }
  std::ostringstream rep;
  rep << "design " << sc.name << ": " << sc.design->kind << " (" << model.ids.size() << " agents, n_x = " << model.A.rows()
      << ", margin " << sc.design->margin << ", p_min " << c.p_min << ", mu " << sc.design->bound << ")\n";
  print_hinf(rep, s1);
  if (three) {
    rep << "  Omega_1, Theorem 3.4.1 (minimise epsilon, M_2 = " << c.M2 << " I, P_i <= " << c.detector_bound << " I):\n"
        << "    size:          " << det.unknowns << " unknowns, " << det.lmis << " LMIs, largest block " << det.largest_block << "\n"
        << "    CSDP:          " << lmi::to_string(det.solution.status) << " (code " << det.solution.solver_code << ") in "
        << det.solution.seconds << " s; verification " << (det.verification.passed ? "passed" : "FAILED") << "\n"
        << "    epsilon:       " << det.epsilon << "   (thesis: 0.5681)\n"
        << "    lambda_max(P): " << det.lambda_max_P << "\n"
        << "    beta (3.23):   " << det.beta << "   (thesis: 0.748) with varepsilon = " << c.varepsilon
        << ", beta_2 = " << sc.plant.ch3.v_bound << "\n"
        << "    (3.23) with the thesis' epsilon 0.5681 and lambda_max(P) = 0 gives at least "
        << lmi::ch3_threshold(0.0, 0.5681, c.varepsilon, sc.plant.ch3.v_bound) << " > 0.748\n";
    print_hinf(rep, s3);
  }
  std::cout << rep.str();
  if (!o.export_sdp.empty()) {
    // The SDPs with an optimum to compare: the gamma^2 minimisations and Omega_1's epsilon.
    nlohmann::json problems = nlohmann::json::array();
    auto add = [&](const std::string& label, const lmi::CompiledProblem& cp, const lmi::Solution& sol) {
      if (cp.blocks.empty()) return;
      nlohmann::json j = solved_sdp_json(cp, sol);
      j["label"] = label;
      problems.push_back(std::move(j));
    };
    add(three ? "ch3 Omega (3.14), min gamma^2" : "ch3 H-infinity baseline, min gamma^2", s1.min_compiled, s1.min_solution);
    if (three) {
      add("ch3 Omega_1 (Thm 3.4.1), min epsilon", det.compiled, det.solution);
      add("ch3 Omega_2 (3.31), min gamma^2", s3.min_compiled, s3.min_solution);
    }
    std::ofstream(o.export_sdp) << nlohmann::json{{"kind", "ch3"}, {"problems", problems}}.dump() << "\n";
    std::cout << "  SDPs written to " << o.export_sdp << "\n";
  }
  const bool ok = s1.ok() && (!three || (det.ok() && s3.ok()));
  if (!ok) {
    std::cerr << "resbed design: no verified design:";
    if (!s1.ok()) std::cerr << " " << s1.describe() << ": " << lmi::to_string(s1.solution.status) << ";";
    if (three && !det.ok()) std::cerr << " Omega_1 (Theorem 3.4.1): " << lmi::to_string(det.solution.status) << ";";
    if (three && !s3.ok()) std::cerr << " " << s3.describe() << ": " << lmi::to_string(s3.solution.status) << ";";
    std::cerr << "\n";
    return 1;
  }
  std::ostringstream os;
  os << "# resbed design " << o.scenario_path << " -- chapter 3 gains (" << sc.design->kind << ")\n";
  std::istringstream lines(rep.str());
  for (std::string l; std::getline(lines, l);) os << "# " << l << "\n";
  os << "scenario: " << sc.name << "\n"
     << "section: " << (three ? "three_stage" : "hinf_baseline") << "\n"
     << "report:\n"
     << yaml_hinf(three ? "omega" : "baseline", s1);
  if (three) {
    os << "  omega_1: {epsilon: " << num(det.epsilon) << ", lambda_max_P: " << num(det.lambda_max_P) << ", beta: " << num(det.beta)
       << ", status: " << lmi::to_string(det.solution.status) << ", verified: " << (det.verification.passed ? "true" : "false")
       << ", thesis_epsilon: 0.5681, thesis_beta: 0.748}\n"
       << yaml_hinf("omega_2", s3);
  }
  os << "agents:\n";
  for (size_t i = 0; i < model.ids.size(); ++i) {
    os << "  - id: " << model.ids[i] << "\n";
    os << "    K: " << flow(s1.agents[i].K) << "\n"
       << "    M: " << flow(s1.agents[i].M) << "\n";
    if (three)
      os << "    L: " << flow(s1.agents[i].Kp) << "\n"
         << "    Kn: " << flow(s3.agents[i].K) << "\n"
         << "    Mn: " << flow(s3.agents[i].M) << "\n"
         << "    J: " << flow(s3.agents[i].Kp) << "\n"
         << "    threshold: " << num(det.beta) << "\n"
         << "    epsilon: " << num(det.epsilon) << "\n";
  }
  const std::string out = o.out_path.empty() ? sc.name + ".gains.yaml" : o.out_path;
  std::ofstream f(out);
  f << os.str();
  if (!f) {
    std::cerr << "resbed design: cannot write " << out << "\n";
    return 2;
  }
  std::cout << "  gains written to " << out << "\n";
  return 0;
}

}  // namespace resbed
