/// @file test_toy_chapter.cpp
/// The toy chapter (toy_kinds.hpp) registered with one line and run end to
/// end through the real process shells on the inproc bus (resbed run
/// --transport inproc): the plant, the middlebox and both agents. The traces
/// must equal the sampled-data recursion derived by hand from the lockstep
/// rules: a measurement of t_k is used at t_k; u_k is held by the plant on
/// [t_k, t_{k+1}); a message written in step k is used in step k + 1; a DoS
/// window drops what is written in it, the receiver keeps its last value, and
/// a transmission whose message or acknowledgement was dropped counts as
/// blocked. An agent without a sensor gets no measurement link. And the toy
/// kinds' field lists keep every field through load -> write -> load.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "resbed/registry.hpp"
#include "resbed/scenario.hpp"
#include "run_command.hpp"
#include "tests/toy_chapter/toy_kinds.hpp"

namespace resbed {
namespace {

std::vector<std::vector<double>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

bool in_window(double t, double start, double end) { return t >= start && t < end; }

void register_toy_chapter() {
  static const bool registered = (toy::register_kinds(registry()), true);  // the one registration line
  (void)registered;
}

const std::string kToyScenario = std::string(RESBED_SOURCE_DIR) + "/tests/toy_chapter/toy.yaml";

TEST(ToyChapter, RegisteredWithOneLineAndRunThroughTheShells) {
  register_toy_chapter();

  RunOptions options;
  options.scenario_path = kToyScenario;
  options.transport = "inproc";
  options.out_dir = ::testing::TempDir() + "/resbed_toy_run";
  std::filesystem::remove_all(options.out_dir);  // a fresh run directory: resbed refuses a foreign one
  options.progress = false;
  ASSERT_EQ(run_scenario(options), 0);

  const double h = 0.01, gain = 4.0;
  const int K = 30;
  auto r = [](double t) { return 1.0 + 2.0 * t; };
  auto reference_dropped = [&](int k) { return in_window(k * h, 0.045, 0.075); };
  auto actuation_dropped = [&](int k) { return in_window(k * h, 0.095, 0.115); };

  // The recursion of the lockstep rules.
  std::vector<double> x(K + 1), u(K + 1), rk(K + 1);
  double r_held = 0.0, u_held = 0.0;
  x[0] = 0.5;
  for (int k = 0; k <= K; ++k) {
    if (k > 0) {
      if (!actuation_dropped(k - 1)) u_held = u[k - 1];
      x[k] = x[k - 1] + h * u_held;
      if (!reference_dropped(k - 1)) r_held = r(k * h);  // sent in step k-1: r(t_k)
    }
    rk[k] = r_held;
    u[k] = gain * (rk[k] - x[k]);
  }

  const std::string traces = options.out_dir + "/traces/";
  const auto truth = read_csv(traces + "true_state.csv");
  const auto tracker = read_csv(traces + "estimate_agent_1.csv");
  const auto leader = read_csv(traces + "estimate_agent_2.csv");
  ASSERT_EQ(truth.size(), static_cast<size_t>(K + 1));
  ASSERT_EQ(tracker.size(), static_cast<size_t>(K + 1));
  for (int k = 0; k <= K; ++k) {
    SCOPED_TRACE("step " + std::to_string(k));
    EXPECT_NEAR(truth[k][2], x[k], 1e-9);    // CVODE on x' = u (held): exact up to its tolerances
    EXPECT_NEAR(tracker[k][2], u[k], 4e-8);  // u = 4 (r - y), y the sampled x
    EXPECT_EQ(tracker[k][3], rk[k]);
    EXPECT_EQ(leader[k][2], r(k * h));
  }
  EXPECT_FALSE(std::ifstream(traces + "measurements_agent_2.csv").good());  // no sensor, no measurement trace

  nlohmann::json summary;
  std::ifstream(options.out_dir + "/summary.json") >> summary;
  ASSERT_EQ(summary["links"].size(), 3u);  // measurement:plant->1, estimate:2->1, actuation:1->plant#0
  for (const auto& link : summary["links"]) {
    EXPECT_NE(link["to"], "agent-2") << link;
    if (link["kind"] == "estimate") {
      EXPECT_EQ(link["dropped"], 3) << link;
    } else if (link["kind"] == "actuation") {
      EXPECT_EQ(link["dropped"], 2) << link;
    } else {
      EXPECT_EQ(link["kind"], "measurement") << link;
      EXPECT_EQ(link["dropped"], 0) << link;
    }
  }
  // Transmissions of agent 2 whose message (steps 5..7) or ack (written in 5..7) was dropped.
  int blocked = 0;
  for (int s = 0; s + 2 <= K; ++s) blocked += reference_dropped(s) || reference_dropped(s + 1);
  EXPECT_EQ(summary["agents"][1]["blocked"], blocked);
  EXPECT_EQ(summary["agents"][1]["transmissions"], K + 1);
  EXPECT_EQ(summary["agents"][0]["transmissions"], 0);
  EXPECT_TRUE(summary["metrics"]["mse_tail"].is_null());  // nobody estimates the plant state
}

TEST(ToyChapter, TheWrittenScenarioKeepsEveryFieldOfTheToyKinds) {
  register_toy_chapter();
  const Scenario a = load_scenario(kToyScenario);
  const std::string written = ::testing::TempDir() + "/resbed_toy_written.yaml";
  std::ofstream(written) << scenario_to_yaml(a);
  EXPECT_EQ(scenario_differences(a, load_scenario(written)), std::vector<std::string>{});
  // The comparison reaches the toy kinds' fields through their field lists.
  Scenario b = a;
  b.agents[0].spec.as_mut<toy::TrackerSpec>().reference_from = 0;
  b.plant.spec.as_mut<toy::IntegratorsSpec>().x0(0) = 0.25;
  EXPECT_EQ(scenario_differences(a, b), (std::vector<std::string>{"plant.x0: [0.5] != [0.25]",
                                                                  "agents[0].toy_tracker.reference_from: 2 != 0"}));
}

}  // namespace
}  // namespace resbed
