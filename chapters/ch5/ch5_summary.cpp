/// @file ch5_summary.cpp
#include "chapters/ch5/ch5_summary.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "chapters/ch5/ch5_specs.hpp"

namespace resbed::ch5 {

namespace {

/// step -> the columns after step,time (empty map if the file is missing).
std::map<uint32_t, std::pair<double, std::vector<double>>> read_trace(const std::string& path) {
  std::map<uint32_t, std::pair<double, std::vector<double>>> rows;
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) return rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<double> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(std::strtod(cell.c_str(), nullptr));
    if (cells.size() < 2) continue;
    rows[static_cast<uint32_t>(cells[0])] = {cells[1], std::vector<double>(cells.begin() + 2, cells.end())};
  }
  return rows;
}

/// Encoders (1-based) touched by sparse/fdi attacks on agent `id`'s measurement link.
std::vector<int> attacked_encoders(const Scenario& sc, int id, int encoders) {
  std::set<int> out;
  for (const AttackSpec& a : sc.attacks) {
    if (a.kind != "sparse" && a.kind != "fdi") continue;
    for (const LinkId& link : a.links) {
      if (link.kind != LinkKind::kMeasurement || link.to != id) continue;
      if (a.channels.empty())
        for (int c = 0; c < encoders; ++c) out.insert(c + 1);
      for (int c : a.channels)
        if (c < encoders) out.insert(c + 1);
    }
  }
  return {out.begin(), out.end()};
}

/// object[key] as a T, or `fallback` when it is missing, null (a failed
/// run's non-finite value is written as null) or of another type.
template <typename T>
T read_or(const nlohmann::json& object, const char* key, T fallback) {
  if (!object.is_object()) return fallback;
  const auto it = object.find(key);
  if (it == object.end() || it->is_null()) return fallback;
  try {
    return it->get<T>();
  } catch (const nlohmann::json::exception&) {
    return fallback;
  }
}

}  // namespace

void add_ch5_summary(const Scenario& sc, const std::string& out_dir, nlohmann::json& summary) {
  int id = 0;
  for (const AgentSpec& a : sc.agents)
    if (a.algorithm == "secure_kfilter") {
      id = a.id;
      break;
    }
  if (id == 0) return;
  const SecureKFilterSpec& spec = sc.agents[static_cast<size_t>(id - 1)].as<SecureKFilterSpec>();
  const RobotArmSpec& plant = sc.plant.as<RobotArmSpec>();
  nlohmann::json stats = nlohmann::json::object();
  for (const auto& agent : summary.value("agents", nlohmann::json::array()))
    if (read_or(agent, "id", 0) == id) stats = agent;
  nlohmann::json& m = summary["metrics"];
  m["ch5_agent"] = id;
  for (const char* key : {"switch_times_s", "switch_count", "final_mode", "final_excluded_sensors", "monitoring",
                          "monitoring_reads_true_state", "control_law", "control_rms", "max_abs_u", "mu_condition_524",
                          "mu_min_524", "residual_floor_rho", "lambda_min_P0", "lambda_max_P0", "f"})
    m[key] = stats.is_object() ? stats.value(key, nlohmann::json(nullptr)) : nlohmann::json(nullptr);
  const double bound = read_or(stats, "error_bound_525", std::nan(""));
  m["error_bound"] = std::isfinite(bound) ? nlohmann::json(bound) : nlohmann::json(nullptr);
  if (read_or(stats, "monitoring_reads_true_state", false))
    m["diagnostic"] = "monitoring true_state_diagnostic reads the true angle x1 (oracle): not an implementable agent";

  const std::vector<int> attacked = attacked_encoders(sc, id, plant.arm.encoder_count);
  m["attacked_sensors"] = attacked;
  const std::vector<int> excluded = read_or(stats, "final_excluded_sensors", std::vector<int>{});
  const bool drops = std::all_of(attacked.begin(), attacked.end(), [&](int i) {
    return std::find(excluded.begin(), excluded.end(), i) != excluded.end();
  });
  m["final_mode_drops_attacked"] = drops;
  const std::vector<double> times = read_or(stats, "switch_times_s", std::vector<double>{});
  m["identified_at_s"] = drops && !attacked.empty() ? nlohmann::json(times.empty() ? 0.0 : times.back())
                                                    : nlohmann::json(nullptr);

  const auto truth = read_trace(out_dir + "/traces/true_state.csv");
  const auto estimate = read_trace(out_dir + "/traces/estimate_agent_" + std::to_string(id) + ".csv");
  double t_end = 0.0;
  for (const auto& [k, row] : truth) t_end = std::max(t_end, row.first);
  const double tail_start = 0.8 * t_end;
  double err = 0.0, track = 0.0, max_x2 = 0.0;
  int tail_rows = 0;
  for (const auto& [k, row] : truth) {
    const auto it = estimate.find(k);
    if (row.second.size() < 2) continue;
    max_x2 = std::max(max_x2, std::abs(row.second[1]));
    if (it == estimate.end() || it->second.second.size() < 5 || row.first < tail_start) continue;
    const std::vector<double>& e = it->second.second;
    err = std::max(err, std::hypot(row.second[0] - e[0], row.second[1] - e[1]));
    track = std::max(track, std::abs(row.second[0] - e[4]));
    ++tail_rows;
  }
  m["tail_start_s"] = tail_start;
  m["tail_rows"] = tail_rows;
  m["max_abs_x2"] = max_x2;
  if (tail_rows > 0) {
    m["error_tail"] = err;
    m["error_within_bound"] = std::isfinite(bound) ? nlohmann::json(err <= bound) : nlohmann::json(nullptr);
    m["tracking_error_tail"] =
        spec.config.law == ControlLaw::kOpenLoop ? nlohmann::json(nullptr) : nlohmann::json(track);
  } else {
    m["error_tail"] = nullptr;
    m["error_within_bound"] = nullptr;
    m["tracking_error_tail"] = nullptr;
  }
}

}  // namespace resbed::ch5
