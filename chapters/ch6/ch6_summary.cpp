/// @file ch6_summary.cpp
/// Summary section `ch6`: the chapter-6 fields of summary.json for a run
/// with `containment_nussbaum` followers and `containment_leader` leaders on
/// a `double_pendulum_group` plant. From the traces (recorded steps):
/// the followers' true outputs y_i (traces/true_state.csv, columns
/// f<i>.y1, f<i>.y2), the leaders' outputs y_j (their records' first q
/// entries), r = (W ⊗ I_q) Y with W = −L1⁻¹L2 of the scenario's graph
/// (6.10), and the leaders' convex hull Z(t_k) (6.7) with a 1e-9 rad tolerance
/// (thesis-notes row 216). Per follower in agents[]:
///   containment_error_tail    max ||y_i − r_i|| over the last 20 % of the run [rad]
///   containment_error_final   ||y_i − r_i|| at the last recorded step [rad]
///   in_hull_fraction_tail     fraction of the tail's recorded steps with y_i ∈ Z
///   hull_distance_tail        max distance of y_i outside Z in the tail [rad]
///   time_to_enter_hull_s      the first recorded t after which y_i stays in Z to
///                             the end (null: outside at the last step)
/// and summary.ch6: tail_start_s, the containment weights W, the follower
/// and leader ids, the fault instants of the actuator_fault attacks, and
/// transmissions_fraction (the followers' and the leaders' transmissions
/// over their continuous equivalent, from the agents' final stats).
/// The agents' own statistics (transmissions, continuous_equivalent,
/// min_inter_event_s, inter_event_bound_estimated_s, max_abs_u, beta_*) come
/// from their final_stats (containment_agents.hpp).
#include "attacker/attack_kinds.hpp"
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "chapters/ch6/containment_graph.hpp"
#include "chapters/ch6/containment_metrics.hpp"
#include "chapters/ch6/kinds.hpp"
#include "resbed/registry.hpp"

namespace resbed::ch6 {

namespace {

struct Table {
  std::vector<std::string> columns;      // after step, time
  std::vector<double> times;
  std::vector<long> steps;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const {
    for (std::size_t c = 0; c < columns.size(); ++c)
      if (columns[c] == name) return static_cast<int>(c);
    return -1;
  }
};

Table read_table(const std::string& path) {
  Table t;
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) return t;
  {
    std::stringstream ss(line);
    std::string cell;
    int c = 0;
    while (std::getline(ss, cell, ','))
      if (c++ >= 2) t.columns.push_back(cell);
  }
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> row;
    int c = 0;
    long step = 0;
    double time = 0.0;
    while (std::getline(ss, cell, ',')) {
      const double v = std::strtod(cell.c_str(), nullptr);
      if (c == 0) step = std::lround(v);
      else if (c == 1) time = v;
      else row.push_back(v);
      ++c;
    }
    if (row.size() != t.columns.size()) break;  // a torn last line of a failed run
    t.steps.push_back(step);
    t.times.push_back(time);
    t.rows.push_back(std::move(row));
  }
  return t;
}

nlohmann::json null_or(bool ok, double v) { return ok && std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

void add(const Scenario& sc, const std::string& out_dir, nlohmann::json& summary) {
  if (sc.plant.model != "double_pendulum_group") return;
  std::vector<int> followers, leaders;
  for (const AgentSpec& a : sc.agents) {
    if (a.algorithm == "containment_nussbaum") followers.push_back(a.id);
    if (a.algorithm == "containment_leader") leaders.push_back(a.id);
  }
  if (followers.empty() || leaders.empty()) return;
  nlohmann::json& ch6 = summary["ch6"];
  ch6["followers"] = followers;
  ch6["leaders"] = leaders;
  const double t_end = summary.value("sim_time_s", sc.duration);
  const double tail_start = 0.8 * sc.duration;
  ch6["tail_start_s"] = tail_start;
  // Faults as ground truth (the middlebox applies them; agents never see them).
  nlohmann::json faults = nlohmann::json::array();
  for (const AttackSpec& a : sc.attacks) {
    if (a.kind != "actuator_fault") continue;
    for (const LinkId& l : a.links)
      faults.push_back({{"attack", a.name}, {"agent", l.from}, {"channel", l.channel}, {"from_s", a.activation.from},
                        {"delta", a.as<ActuatorFaultAttackSpec>().delta}, {"elements", a.as<ActuatorFaultAttackSpec>().elements}});
  }
  ch6["faults"] = faults;

  // W = −L1⁻¹ L2 needs followers 1..N and leaders N+1..N+M (Assumption 6.2.2).
  const int n = static_cast<int>(followers.size()), m = static_cast<int>(leaders.size());
  bool ordered = true;
  for (int i = 0; i < n; ++i) ordered = ordered && followers[static_cast<size_t>(i)] == i + 1;
  for (int j = 0; j < m; ++j) ordered = ordered && leaders[static_cast<size_t>(j)] == n + j + 1;
  if (!ordered || sc.agent_count() != n + m) {
    ch6["error"] = "containment metrics need followers 1..N and leaders N+1..N+M";
    return;
  }
  Eigen::MatrixXd W;
  try {
    W = ContainmentGraph(n, m, sc.topology.adjacency).containment_weights();
  } catch (const Error& e) {
    ch6["error"] = e.what();
    return;
  }
  nlohmann::json wj = nlohmann::json::array();
  for (int i = 0; i < n; ++i) {
    std::vector<double> row(static_cast<size_t>(m));
    for (int j = 0; j < m; ++j) row[static_cast<size_t>(j)] = W(i, j);
    wj.push_back(row);
  }
  ch6["containment_weights"] = wj;

  const std::string traces = out_dir + "/traces";
  const Table truth = read_table(traces + "/true_state.csv");
  std::vector<Table> lead;
  for (int id : leaders) lead.push_back(read_table(traces + "/estimate_agent_" + std::to_string(id) + ".csv"));
  std::vector<std::array<int, 2>> ycol;
  for (int id : followers)
    ycol.push_back({truth.column("f" + std::to_string(id) + ".y1"), truth.column("f" + std::to_string(id) + ".y2")});
  std::size_t rows = truth.rows.size();
  for (const Table& l : lead) rows = std::min(rows, l.rows.size());
  for (const auto& c : ycol)
    if (c[0] < 0 || c[1] < 0) rows = 0;

  struct Acc {
    double err_tail = 0, err_final = NAN, dist_tail = 0, last_outside = -1;
    long tail = 0, inside = 0;
  };
  std::vector<Acc> acc(static_cast<size_t>(n));
  for (std::size_t r = 0; r < rows; ++r) {
    std::vector<Eigen::Vector2d> points;
    Eigen::VectorXd Y(2 * m);
    for (int j = 0; j < m; ++j) {
      const auto& v = lead[static_cast<size_t>(j)].rows[r];
      Y.segment(2 * j, 2) << v[0], v[1];
      points.emplace_back(v[0], v[1]);
    }
    const std::vector<Eigen::Vector2d> hull = convex_hull(points);
    const Eigen::VectorXd ref = containment_reference(W, Y, 2);
    const double t = truth.times[r];
    const bool in_tail = t >= tail_start - 1e-9;
    for (int i = 0; i < n; ++i) {
      Acc& a = acc[static_cast<size_t>(i)];
      const Eigen::Vector2d y(truth.rows[r][static_cast<size_t>(ycol[static_cast<size_t>(i)][0])],
                              truth.rows[r][static_cast<size_t>(ycol[static_cast<size_t>(i)][1])]);
      const double err = containment_error(y, ref.segment(2 * i, 2));
      const double dist = distance_to_hull(hull, y);
      const bool inside = dist <= 1e-9;
      if (!inside) a.last_outside = t;
      a.err_final = err;
      if (in_tail) {
        ++a.tail;
        if (inside) ++a.inside;
        a.err_tail = std::max(a.err_tail, err);
        a.dist_tail = std::max(a.dist_tail, dist);
      }
    }
  }
  const bool reached_end = rows > 0 && truth.times[rows - 1] >= t_end - 1e-9;
  for (auto& agent : summary["agents"]) {
    const int id = agent.value("id", 0);
    if (id < 1 || id > n) continue;
    const Acc& a = acc[static_cast<size_t>(id - 1)];
    agent["containment_error_tail"] = null_or(a.tail > 0, a.err_tail);
    agent["containment_error_final"] = null_or(rows > 0, a.err_final);
    agent["in_hull_fraction_tail"] = null_or(a.tail > 0, static_cast<double>(a.inside) / std::max(1L, a.tail));
    agent["hull_distance_tail"] = null_or(a.tail > 0, a.dist_tail);
    // First recorded t after which y_i stays inside Z to the end of the run.
    nlohmann::json enter = nullptr;
    if (rows > 0 && reached_end && a.last_outside < truth.times[rows - 1]) {
      enter = 0.0;
      if (a.last_outside >= 0)
        for (std::size_t r = 0; r < rows; ++r)
          if (truth.times[r] > a.last_outside) {
            enter = truth.times[r];
            break;
          }
    }
    agent["time_to_enter_hull_s"] = enter;
  }
  ch6["recorded_steps"] = rows;
  // Communication: measured fraction of continuous communication.
  auto fraction = [&](const std::vector<int>& ids) -> nlohmann::json {
    double tx = 0, cont = 0;
    for (const auto& agent : summary["agents"]) {
      const int id = agent.value("id", 0);
      if (std::find(ids.begin(), ids.end(), id) == ids.end()) continue;
      if (!agent.contains("transmissions") || !agent["transmissions"].is_number() ||
          !agent.contains("continuous_equivalent"))
        return nullptr;
      tx += agent["transmissions"].get<double>();
      cont += agent["continuous_equivalent"].get<double>();
    }
    return cont > 0 ? nlohmann::json(tx / cont) : nlohmann::json(nullptr);
  };
  ch6["transmissions_fraction"] = {{"followers", fraction(followers)}, {"leaders", fraction(leaders)}};
}

}  // namespace

void register_ch6_summary(Registry& registry) { registry.add_summary_section({"ch6", add}); }

}  // namespace resbed::ch6
