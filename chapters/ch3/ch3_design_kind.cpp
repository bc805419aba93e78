/// @file ch3_design_kind.cpp
/// Design kinds `ch3_three_stage` (Theorems 3.3.1, 3.4.1, 3.5.1) and
/// `ch3_hinf_baseline` (ch3_design.hpp states the LMIs): the field list of
/// `design:`, the model of a scenario, and the run that
/// `resbed design` prints and writes as a gains file.
#include <cmath>
#include <sstream>

#include "chapters/ch3/ch3_agent_specs.hpp"
#include "chapters/ch3/ch3_design_kind.hpp"
#include "chapters/ch3/kinds.hpp"
#include "resbed/lmi/design_report.hpp"
#include "resbed/lmi/sdp_export.hpp"
#include "resbed/registry.hpp"

namespace resbed {

namespace lmi {

Ch3NetworkModel ch3_network_model(const Scenario& sc) {
  if (sc.plant.model != "ch3_multi_disturbance") throw Error("ch3 design: the plant model must be ch3_multi_disturbance");
  const Ch3PlantSpec& c = sc.plant.as<Ch3PlantSpec>();
  Ch3NetworkModel m;
  m.A = c.A;
  m.Bw = c.Bw;
  m.G = c.G;
  m.U1 = c.U1;
  m.U2 = c.U2;
  m.g_gain = c.g_gain;
  m.h_gain = c.h_gain;
  m.adjacency = sc.topology.adjacency;
  for (const Ch3SensorSpec& s : c.sensors) {
    m.ids.push_back(s.agent);
    m.C.push_back(s.C);
    m.H.push_back(s.H);
    m.Dv.push_back(s.Dv);
    m.D1.push_back(s.D1);
    m.S.push_back(s.S);
    m.D2.push_back(s.D2);
  }
  return m;
}

}  // namespace lmi

namespace ch3 {

namespace {

using spec::Archive;
using spec::field;
using spec::fmt;

void ch3_design_fields(Archive& a, Ch3DesignSpec& c, const DesignParseContext& ctx) {
  const Eigen::Index nx = ctx.plant<Ch3PlantSpec>("ch3_multi_disturbance").A.rows();
  a.visit("gamma", c.gamma, field("gamma of Omega (3.14)").positive());
  a.visit("gamma_n", c.gamma_n, field("gamma_n of Omega_2 (3.31) (thesis: not given)").positive());
  a.visit("gamma_factor", c.gamma_factor, field("an infeasible gamma: design at gamma_factor x gamma_min").at_least(1.0));
  a.visit("uncertainty", c.uncertainty, lmi::kCh3Uncertainties, field("how the LMIs bound g and h: as written, or a variant"));
  a.visit("decay", c.decay, field("alpha: + 2 alpha P (variant; thesis: 0)").non_negative());
  if (a.reading()) c.M_inf = Eigen::MatrixXd::Ones(1, nx);
  a.visit("M_inf", c.M_inf, field("the reference output M_inf (default [1 ... 1])").shape(-1, nx, "r x n_x"));
  a.visit("margin", c.margin, field("strictness margin of the main LMIs").positive());
  a.visit("p_min", c.p_min, field("P blocks >= p_min I").positive());
  a.visit("bound", c.bound, field("mu: P blocks <= mu I, gain-variable norms <= mu (> p_min)"));
  a.check(!a.present("bound") || c.bound > c.p_min, "bound", "must be > p_min " + spec::fmt(c.p_min) + ", got " + spec::fmt(c.bound));
  a.visit("varepsilon", c.varepsilon, field("varepsilon of (3.23)").positive());
  if (a.reading()) c.detector_bound = c.bound;
  a.visit("detector_bound", c.detector_bound, field("P_i <= this in Omega_1 (default: bound)"));
  a.check(!a.present("detector_bound") || c.detector_bound > c.p_min, "detector_bound",
          "must be > p_min " + spec::fmt(c.p_min) + ", got " + spec::fmt(c.detector_bound));
  a.visit("M2", c.M2, field("M_2 = M2 I of the detector").positive());
}

/// Every agent runs the estimator the design is for.
void ch3_design_validate(Ch3DesignSpec&, const DesignParseContext& ctx, const spec::FieldOrigins&) {
  const std::string want = ctx.kind == "ch3_three_stage" ? "three_stage" : "hinf_baseline";
  for (const auto& a : ctx.scenario.agents)
    if (a.algorithm != want)
      ctx.fail("a " + ctx.kind + " design needs " + want + " agents; agent " + std::to_string(a.id) + " runs '" +
               a.algorithm + "'");
}

std::string num(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? ".nan" : (v > 0 ? ".inf" : "-.inf");
  return fmt(v);
}

void print_hinf(std::ostream& os, const lmi::Ch3HinfDesign& d) {
  os << "  " << d.lmi_name << ", uncertainty " << lmi::kCh3Uncertainties.name(d.params.uncertainty) << ", decay " << d.params.decay << ":\n"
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
     << d.verification.min_slack_over_required() << "\n"
     << "    error system:  max Re lambda = " << d.max_real_eigenvalue << (d.closed_loop_ok ? " (Hurwitz)" : " (NOT Hurwitz)")
     << "\n";
}

nlohmann::ordered_json hinf_facts(const lmi::Ch3HinfDesign& d) {
  return {{"lmi", d.lmi_name},
          {"uncertainty", lmi::kCh3Uncertainties.name(d.params.uncertainty)},
          {"decay", d.params.decay},
          {"gamma_requested", d.params.gamma},
          {"gamma_min", d.gamma_min},
          {"requested_feasible", d.requested_feasible},
          {"gamma_design", d.gamma_design},
          {"status", lmi::to_string(d.solution.status)},
          {"verified", d.verification.passed},
          {"min_slack_over_required", d.verification.min_slack_over_required()},
          {"max_real_eigenvalue", d.max_real_eigenvalue}};
}

lmi::Ch3HinfParams hinf_params(const Ch3DesignSpec& c, double gamma, Eigen::Index p) {
  lmi::Ch3HinfParams q;
  q.gamma = gamma;
  q.gamma_factor = c.gamma_factor;
  q.margin = c.margin;
  q.p_min = c.p_min;
  q.bound = c.bound;
  q.uncertainty = c.uncertainty;
  q.decay = c.decay;
  q.M_x = c.M_inf;
  // Reference output on the augmented part: M_inf on d_i (same size as x), ones on f_i.
  if (p > 0) q.M_p = p == c.M_inf.cols() ? c.M_inf : Eigen::MatrixXd(Eigen::MatrixXd::Ones(1, p));
  return q;
}

DesignOutcome run(const Scenario& sc, const Ch3DesignSpec& c, bool three) {
  const std::string kind = three ? "ch3_three_stage" : "ch3_hinf_baseline";
  const double v_bound = sc.plant.as<Ch3PlantSpec>().v_bound;
  const lmi::Ch3NetworkModel model = lmi::ch3_network_model(sc);
  lmi::Ch3HinfDesign s1, s3;
  lmi::Ch3DetectorDesign det;
  const Eigen::Index p = model.S.front().rows(), nf = model.D2.front().cols();
  if (three) {
    s1 = lmi::design_ch3_hinf(model, lmi::Ch3Stage::kAntiDisturbance, hinf_params(c, c.gamma, p));
    lmi::Ch3DetectorParams dp;
    dp.M2 = c.M2;
    dp.varepsilon = c.varepsilon;
    dp.beta2 = v_bound;
    dp.margin = c.margin;
    dp.p_min = c.p_min;
    dp.bound = c.detector_bound;
    det = lmi::design_ch3_detector(model, dp);
    s3 = lmi::design_ch3_hinf(model, lmi::Ch3Stage::kAttackResilient, hinf_params(c, c.gamma_n, nf));
  } else {
    s1 = lmi::design_ch3_hinf(model, lmi::Ch3Stage::kBaseline, hinf_params(c, c.gamma, 0));
  }
  std::ostringstream rep;
  rep << "design " << sc.name << ": " << kind << " (" << model.ids.size() << " agents, n_x = " << model.A.rows()
      << ", margin " << c.margin << ", p_min " << c.p_min << ", mu " << c.bound << ")\n";
  print_hinf(rep, s1);
  if (three) {
    rep << "  Omega_1, Theorem 3.4.1 (minimise epsilon, M_2 = " << c.M2 << " I, P_i <= " << c.detector_bound << " I):\n"
        << "    size:          " << det.unknowns << " unknowns, " << det.lmis << " LMIs, largest block " << det.largest_block << "\n"
        << "    CSDP:          " << lmi::to_string(det.solution.status) << " (code " << det.solution.solver_code << ") in "
        << det.solution.seconds << " s; verification " << (det.verification.passed ? "passed" : "FAILED") << "\n"
        << "    epsilon:       " << det.epsilon << "   (thesis: 0.5681)\n"
        << "    lambda_max(P): " << det.lambda_max_P << "\n"
        << "    beta (3.23):   " << det.beta << "   (thesis: 0.748) with varepsilon = " << c.varepsilon
        << ", beta_2 = " << v_bound << "\n"
        << "    (3.23) with the thesis' epsilon 0.5681 and lambda_max(P) = 0 gives at least "
        << lmi::ch3_threshold(0.0, 0.5681, c.varepsilon, v_bound) << " > 0.748\n";
    print_hinf(rep, s3);
  }
  DesignOutcome out;
  out.report = rep.str();
  out.ok = s1.ok() && (!three || (det.ok() && s3.ok()));
  if (!out.ok) {
    if (!s1.ok()) out.failure += s1.describe() + ": " + std::string(lmi::to_string(s1.solution.status)) + "; ";
    if (three && !det.ok()) out.failure += std::string("Omega_1 (Theorem 3.4.1): ") + lmi::to_string(det.solution.status) + "; ";
    if (three && !s3.ok()) out.failure += s3.describe() + ": " + std::string(lmi::to_string(s3.solution.status)) + "; ";
  }
  // The SDPs with an optimum to compare: the gamma^2 minimisations and Omega_1's epsilon.
  nlohmann::json problems = nlohmann::json::array();
  auto add = [&](const std::string& label, const lmi::CompiledProblem& cp, const lmi::Solution& sol) {
    if (cp.blocks.empty()) return;
    nlohmann::json j = lmi::solved_sdp_json(cp, sol);
    j["label"] = label;
    problems.push_back(std::move(j));
  };
  add(three ? "ch3 Omega (3.14), min gamma^2" : "ch3 H-infinity baseline, min gamma^2", s1.min_compiled, s1.min_solution);
  if (three) {
    add("ch3 Omega_1 (Thm 3.4.1), min epsilon", det.compiled, det.solution);
    add("ch3 Omega_2 (3.31), min gamma^2", s3.min_compiled, s3.min_solution);
  }
  out.sdp = nlohmann::json{{"kind", "ch3"}, {"problems", problems}};
  out.title = "chapter 3 gains (" + kind + ")";
  std::istringstream lines(rep.str());
  for (std::string l; std::getline(lines, l);) out.comments.push_back(l);
  out.section = three ? "three_stage" : "hinf_baseline";
  nlohmann::ordered_json report;
  report[three ? "omega" : "baseline"] = hinf_facts(s1);
  if (three) {
    report["omega_1"] = {{"epsilon", det.epsilon},           {"lambda_max_P", det.lambda_max_P},
                         {"beta", det.beta},                 {"status", lmi::to_string(det.solution.status)},
                         {"verified", det.verification.passed}, {"thesis_epsilon", 0.5681},
                         {"thesis_beta", 0.748}};
    report["omega_2"] = hinf_facts(s3);
  }
  out.facts["report"] = report;
  if (out.ok)
    for (size_t i = 0; i < model.ids.size(); ++i) {
      AgentGainSet a{model.ids[i], {{"K", GainValue::matrix(s1.agents[i].K)}, {"M", GainValue::matrix(s1.agents[i].M)}}};
      if (three) {
        a.gains.push_back({"L", GainValue::matrix(s1.agents[i].Kp)});
        a.gains.push_back({"Kn", GainValue::matrix(s3.agents[i].K)});
        a.gains.push_back({"Mn", GainValue::matrix(s3.agents[i].M)});
        a.gains.push_back({"J", GainValue::matrix(s3.agents[i].Kp)});
        a.gains.push_back({"threshold", GainValue::number(det.beta)});
        a.gains.push_back({"epsilon", GainValue::number(det.epsilon)});
      }
      out.agents.push_back(std::move(a));
    }
  return out;
}

}  // namespace

void register_designs(Registry& registry) {
  auto kind = [](std::string name, std::string summary, bool three) {
    DesignKind<Ch3DesignSpec> k;
    k.name = std::move(name);
    k.summary = std::move(summary);
    k.fields = ch3_design_fields;
    k.validate = ch3_design_validate;
    k.run = [three](const Scenario& sc, const Ch3DesignSpec& c) { return run(sc, c, three); };
    return k;
  };
  registry.add_design(kind(
      "ch3_three_stage",
      "Theorems 3.3.1 (Omega), 3.4.1 (Omega_1, beta of (3.23)) and 3.5.1 (Omega_2) for the three-stage estimator", true));
  registry.add_design(
      kind("ch3_hinf_baseline", "the H-infinity LMI of the generic distributed baseline estimator (chapter 3)", false));
}

}  // namespace ch3
}  // namespace resbed
