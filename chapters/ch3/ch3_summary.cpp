// Chapter-3 fields of summary.json. See ch3_summary.hpp.
#include "chapters/ch3/ch3_summary.hpp"

#include "attacker/attack_kinds.hpp"

#include "chapters/ch3/ch3_agent_specs.hpp"
#include "chapters/ch3/ch3_plant_spec.hpp"
#include "chapters/ch3/kinds.hpp"
#include "resbed/registry.hpp"

#include <algorithm>
#include <cmath>

namespace resbed {

namespace {

/// An fdi attack in bias mode (y + b): the attacks chapter 3's detector is designed against.
bool is_bias(const AttackSpec& a) { return a.kind == "fdi" && a.as<FdiAttackSpec>().mode == FdiMode::kBias; }

bool active(const Scenario& sc, const AttackSpec& a, double t) {
  const double tol = 1e-9 * sc.step;
  switch (a.activation.mode) {
    case ActivationSpec::Mode::kAlways: return true;
    case ActivationSpec::Mode::kFrom: return t >= a.activation.from - tol;
    case ActivationSpec::Mode::kIntervals:
      for (const auto& [s, e] : a.activation.intervals)
        if (t >= s - tol && t < e - tol) return true;
      return false;
    default: return false;  // random / periodic windows are not used by chapter 3
  }
}

std::vector<double> onsets(const Scenario& sc, int agent) {
  std::vector<double> out;
  for (const AttackSpec& a : sc.attacks) {
    if (!is_bias(a)) continue;
    for (const LinkId& l : a.links) {
      if (l.kind != LinkKind::kMeasurement || l.to != agent) continue;
      if (a.activation.mode == ActivationSpec::Mode::kFrom) out.push_back(a.activation.from);
      if (a.activation.mode == ActivationSpec::Mode::kAlways) out.push_back(0.0);
      if (a.activation.mode == ActivationSpec::Mode::kIntervals)
        for (const auto& iv : a.activation.intervals) out.push_back(iv.first);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// Times at which the FDI bias on agent's measurement link can change.
std::vector<double> bias_breakpoints(const Scenario& sc, int agent) {
  std::vector<double> out = {0.0};
  for (const AttackSpec& a : sc.attacks) {
    if (!is_bias(a)) continue;
    for (const LinkId& l : a.links) {
      if (l.kind != LinkKind::kMeasurement || l.to != agent) continue;
      if (a.activation.mode == ActivationSpec::Mode::kFrom) out.push_back(a.activation.from);
      if (a.activation.mode == ActivationSpec::Mode::kIntervals)
        for (const auto& [s, e] : a.activation.intervals) {
          out.push_back(s);
          out.push_back(e);
        }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace

nlohmann::json ch3_bias_phases(const Scenario& sc, int agent, double t_end) {
  nlohmann::json phases = nlohmann::json::array();
  const std::vector<double> points = bias_breakpoints(sc, agent);
  for (std::size_t k = 0; k < points.size() && points[k] <= t_end; ++k) {
    const double start = points[k];
    const double end = k + 1 < points.size() ? std::min(points[k + 1], t_end) : t_end;
    const double bias = ch3_injected_bias(sc, agent, start);
    if (!phases.empty() && phases.back()[2].get<double>() == bias) {
      phases.back()[1] = end;
      continue;
    }
    if (end > start || phases.empty()) phases.push_back({start, end, bias});
  }
  return phases;
}

double ch3_injected_bias(const Scenario& sc, int agent, double t) {
  double b = 0.0;
  for (const AttackSpec& a : sc.attacks) {
    if (!is_bias(a) || !active(sc, a, t)) continue;
    for (const LinkId& l : a.links)
      if (l.kind == LinkKind::kMeasurement && l.to == agent) b += a.as<FdiAttackSpec>().value;
  }
  return b;
}

void add_ch3_summary(const Scenario& sc, nlohmann::json& summary) {
  if (sc.plant.model == "ch3_multi_disturbance") {
    // The injected bias of every agent (also the baseline's), for the results script.
    const double t_end = summary.value("sim_time_s", sc.duration);
    for (auto& agent : summary["agents"]) {
      const int id = agent.value("id", 0);
      if (id >= 1 && id <= sc.agent_count()) agent["bias_phases"] = ch3_bias_phases(sc, id, t_end);
    }
  }
  if (std::none_of(sc.agents.begin(), sc.agents.end(), [](const AgentSpec& a) { return a.algorithm == "three_stage"; }))
    return;
  const double t_end = summary.value("sim_time_s", sc.duration);
  nlohmann::json& metrics = summary["metrics"];
  nlohmann::json per_agent = nlohmann::json::array();
  double latest = 0.0;
  bool all_switched = true;
  for (auto& agent : summary["agents"]) {
    const int id = agent.value("id", 0);
    if (id < 1 || id > sc.agent_count() || sc.agents[static_cast<size_t>(id - 1)].algorithm != "three_stage") continue;
    const ThreeStageSpec& spec = sc.agents[static_cast<size_t>(id - 1)].as<ThreeStageSpec>();
    if (id == 1) {
      metrics["epsilon"] = spec.epsilon;
      metrics["beta"] = spec.threshold;
    }
    const nlohmann::json sw = agent.value("stage_switch_s", nlohmann::json());
    per_agent.push_back(sw);
    if (sw.is_number()) latest = std::max(latest, sw.get<double>());
    else all_switched = false;
    int false_alarms = 0;
    for (const auto& t : agent.value("detection_times_s", nlohmann::json::array()))
      if (t.is_number() && ch3_injected_bias(sc, id, t.get<double>()) == 0.0) ++false_alarms;
    agent["false_alarms"] = false_alarms;
    agent["attack_onsets_s"] = onsets(sc, id);
    const double bias = ch3_injected_bias(sc, id, t_end);
    agent["bias_injected_final"] = {bias};
    const Eigen::MatrixXd& D2 = sc.plant.as<Ch3PlantSpec>().sensor(id).D2;
    const Eigen::VectorXd b = Eigen::VectorXd::Constant(D2.rows(), bias);
    const Eigen::VectorXd f = D2.completeOrthogonalDecomposition().solve(b);  // f_i = D2^+ b
    agent["f_injected_final"] = std::vector<double>(f.data(), f.data() + f.size());
  }
  metrics["stage_switch_per_agent_s"] = per_agent;
  metrics["stage_switch_s"] = all_switched ? nlohmann::json(latest) : nlohmann::json(nullptr);
}

namespace ch3 {

void register_summary(Registry& registry) {
  registry.add_summary_section(
      {"ch3", [](const Scenario& sc, const std::string&, nlohmann::json& summary) { add_ch3_summary(sc, summary); }});
}

}  // namespace ch3
}  // namespace resbed
