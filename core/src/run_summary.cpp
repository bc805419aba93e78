#include "resbed/run_summary.hpp"

#include "resbed/provenance.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "resbed/csv_trace.hpp"
#include "resbed/errors.hpp"
#include "resbed/registry.hpp"
#include "resbed/rng.hpp"

namespace resbed {
namespace {

struct CsvTable {
  std::vector<uint32_t> steps;
  std::vector<double> times;
  std::vector<std::vector<double>> values;  // per row, columns after step,time
};

CsvTable read_numeric_csv(const std::string& path) {
  CsvTable table;
  std::ifstream in(path);
  if (!in) return table;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<double> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(std::strtod(cell.c_str(), nullptr));
    if (cells.size() < 2) continue;
    table.steps.push_back(static_cast<uint32_t>(cells[0]));
    table.times.push_back(cells[1]);
    table.values.emplace_back(cells.begin() + 2, cells.end());
  }
  return table;
}

}  // namespace

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) return nlohmann::json();
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return nlohmann::json();
  }
}

std::string digest_files(const std::vector<std::string>& paths) {
  uint64_t hash = 0xCBF29CE484222325ULL;
  for (const std::string& path : paths) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw RunError("cannot digest " + path + ": the file is missing or unreadable");
    char buffer[1 << 16];
    while (in) {
      in.read(buffer, sizeof buffer);
      for (std::streamsize i = 0; i < in.gcount(); ++i) {
        hash ^= static_cast<unsigned char>(buffer[i]);
        hash *= 0x100000001B3ULL;
      }
    }
    if (in.bad()) throw RunError("cannot digest " + path + ": read error");
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return hex;
}

namespace {

nlohmann::json summary_of_outputs(const Scenario& scenario, const std::string& out_dir, const RunFacts& facts) {
  const std::string traces = out_dir + "/traces";
  const std::string stats = out_dir + "/stats";
  const int n_agents = scenario.agent_count();
  const int n_x = scenario.plant.descriptor.compared_state_size;
  const double sim_time = facts.steps_completed > 0 ? (facts.steps_completed - 1) * scenario.step : 0.0;

  nlohmann::json summary;
  summary["scenario"] = scenario.name;
  summary["transport"] = facts.transport;
  summary["provenance"] = provenance_json();
  nlohmann::json plugins = nlohmann::json::array();
  for (const LoadedPlugin& p : registry().plugins())
    plugins.push_back({{"name", p.name}, {"path", p.path}, {"sha256", p.sha256}});
  summary["plugins"] = plugins;
  summary["success"] = facts.success;
  if (!facts.success) summary["failure"] = facts.failure;
  summary["steps_planned"] = scenario.steps();
  summary["steps_completed"] = facts.steps_completed;
  summary["step_s"] = scenario.step;
  summary["sim_time_s"] = sim_time;
  summary["wall_time_s"] = facts.wall_time_s;
  summary["real_time_factor"] = facts.wall_time_s > 0 ? sim_time / facts.wall_time_s : 0.0;
  summary["seed"] = scenario.seed;
  summary["derived_seeds"] = {{"plant.noise", derive_seed(scenario.seed, "plant.noise")}};
  for (const std::string& name : scenario.plant.descriptor.derived_seeds)
    summary["derived_seeds"][name] = derive_seed(scenario.seed, name);
  for (const AgentSpec& a : scenario.agents)
    summary["derived_seeds"]["agent-" + std::to_string(a.id)] = derive_seed(scenario.seed, "agent-" + std::to_string(a.id));

  std::vector<std::string> estimate_files;
  for (int i = 1; i <= n_agents; ++i) estimate_files.push_back(traces + "/estimate_agent_" + std::to_string(i) + ".csv");
  // Estimates, plus the estimators' internal diagnostics where they write any.
  std::vector<std::string> digested = estimate_files;
  for (int i = 1; i <= n_agents; ++i)
    if (const std::string p = traces + "/internals_agent_" + std::to_string(i) + ".csv"; std::filesystem::exists(p))
      digested.push_back(p);
  // A missing trace fails its digest (null) and the run (the first failure stays the reported one).
  auto digest_or_fail = [&](const char* key, const std::vector<std::string>& files) {
    try {
      summary[key] = digest_files(files);
    } catch (const RunError& e) {
      summary[key] = nullptr;
      summary["success"] = false;
      if (!summary.contains("failure")) summary["failure"] = e.what();
    }
  };
  digest_or_fail("trace_digest", digested);
  digest_or_fail("true_state_digest", {traces + "/true_state.csv"});
  digest_or_fail("attack_log_digest", {traces + "/attack_log.csv"});

  // Links and attacks from the middlebox.
  const nlohmann::json attacker = read_json(stats + "/attacker.json");
  summary["links"] = attacker.contains("links") ? attacker["links"] : nlohmann::json::array();
  summary["attacks"] = attacker.contains("attacks") ? attacker["attacks"] : nlohmann::json::array();

  // Real-time mode: the plant's lateness record (plant_node.cpp), if it paced the run.
  if (const nlohmann::json plant = read_json(stats + "/plant.json"); plant.contains("realtime") && plant["realtime"].is_object()) {
    summary["realtime"] = plant["realtime"];
    summary["realtime"]["recorded"] = true;
  }

  // Agents.
  nlohmann::json agents = nlohmann::json::array();
  for (int i = 1; i <= n_agents; ++i) {
    nlohmann::json agent = read_json(stats + "/agent-" + std::to_string(i) + ".json");
    if (agent.is_null()) agent = {{"id", i}, {"transmissions", nullptr}, {"min_inter_event_s", nullptr}};
    agent["periodic_equivalent"] = facts.steps_completed;
    agents.push_back(agent);
  }
  summary["agents"] = agents;

  // Metrics from the traces (rows are recorded on the same steps by all), over
  // the agents whose kind estimates the plant state.
  const CsvTable truth = read_numeric_csv(traces + "/true_state.csv");
  std::vector<CsvTable> estimates;
  for (const AgentSpec& a : scenario.agents) {
    const AgentKindEntry* kind = registry().agent(a.algorithm);
    if (kind && kind->estimates_plant_state && n_x > 0)
      estimates.push_back(read_numeric_csv(traces + "/estimate_agent_" + std::to_string(a.id) + ".csv"));
  }
  const int n_estimators = static_cast<int>(estimates.size());
  std::vector<double> times, mse;
  for (std::size_t r = 0; r < truth.steps.size(); ++r) {
    double sum = 0.0;
    bool complete = true;
    for (const CsvTable& est : estimates) {
      if (r >= est.steps.size() || est.steps[r] != truth.steps[r]) {
        complete = false;
        break;
      }
      for (int c = 0; c < n_x; ++c) {
        const double e = truth.values[r][c] - est.values[r][c];
        sum += e * e;
      }
    }
    if (!complete || n_estimators == 0) break;
    times.push_back(truth.times[r]);
    mse.push_back(sum / n_estimators);
  }
  auto mean_over = [&](double start, double end) -> nlohmann::json {
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t r = 0; r < mse.size(); ++r)
      if (times[r] >= start - 1e-12 && times[r] <= end + 1e-12) {
        sum += mse[r];
        ++count;
      }
    return count ? nlohmann::json(sum / count) : nlohmann::json(nullptr);
  };
  nlohmann::json metrics;
  metrics["mse_tail"] = mean_over(scenario.duration - scenario.duration / 3.0, scenario.duration);
  metrics["mse_mean"] = mean_over(0.0, scenario.duration);
  metrics["mse_final"] = mse.empty() ? nlohmann::json(nullptr) : nlohmann::json(mse.back());
  nlohmann::json windows = nlohmann::json::object();
  for (const MetricWindow& w : scenario.metric_windows) windows[w.name] = mean_over(w.start, w.end);
  metrics["mse_windows"] = windows;
  // A mean over recorded rows that is not finite is an estimation error
  // beyond the range of a double: JSON would show it as null, like a metric
  // that has no rows. It fails the run, named, instead.
  auto fail_once = [&](const std::string& why) {
    if (summary.value("success", false)) {
      summary["success"] = false;
      summary["failure"] = why;
    }
  };
  auto check_finite = [&](nlohmann::json& value, const std::string& name) {
    if (value.is_number() && !std::isfinite(value.get<double>())) {
      fail_once("metrics." + name + " is not finite (" + format_double(value.get<double>()) +
                "): the estimation error exceeds the range of a double");
      value = nullptr;
    }
  };
  for (const char* name : {"mse_tail", "mse_mean", "mse_final"}) check_finite(metrics[name], name);
  nlohmann::json& window_means = metrics["mse_windows"];
  for (auto it = window_means.begin(); it != window_means.end(); ++it) check_finite(it.value(), "mse_windows." + it.key());
  summary["metrics"] = metrics;
  // A section (a chapter's summary.cpp) that throws must not turn the run's
  // outcome into an exception: its error is recorded, and fails a run that
  // had succeeded.
  for (const SummarySection& section : registry().summary_sections()) {
    try {
      section.add(scenario, out_dir, summary);
    } catch (const std::exception& e) {
      const std::string why = "summary section " + section.name + ": " + e.what();
      summary["summary_errors"].push_back(why);
      fail_once(why);
    }
  }
  return summary;
}

}  // namespace

nlohmann::json build_summary(const Scenario& scenario, const std::string& out_dir, const RunFacts& facts) {
  try {
    return summary_of_outputs(scenario, out_dir, facts);
  } catch (const std::exception& e) {
    // A bug of the summary (or an output it cannot read) must not hide how
    // the run ended: how it ended, and why there is no more.
    const std::string why = std::string("the summary could not be built: ") + e.what();
    return {{"scenario", scenario.name},
            {"transport", facts.transport},
            {"success", false},
            {"failure", facts.failure.empty() ? why : facts.failure},
            {"summary_error", why},
            {"steps_planned", scenario.steps()},
            {"steps_completed", facts.steps_completed},
            {"wall_time_s", facts.wall_time_s}};
  }
}

}  // namespace resbed
