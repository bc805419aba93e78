/// @file design_outcome.hpp
/// What a design kind's run returns to `resbed design` (registry.hpp): the
/// report it prints, whether the design is verified, and the gains file it
/// writes (docs/lmi.md). The gains file is emitted by gains_file_yaml() with
/// yaml-cpp, never by hand.
#pragma once

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace resbed {

/// One gain of an agent: a matrix, or a scalar (a threshold).
struct GainValue {
  Eigen::MatrixXd value;
  bool scalar = false;
  static GainValue matrix(Eigen::MatrixXd m) { return {std::move(m), false}; }
  static GainValue number(double v) { return {Eigen::MatrixXd::Constant(1, 1, v), true}; }
};

struct AgentGainSet {
  int id = 0;
  std::vector<std::pair<std::string, GainValue>> gains;  ///< in the order they are written
};

struct DesignOutcome {
  /// Solved, every LMI verified at the solution, closed loop checked.
  bool ok = false;
  /// Printed to stdout: the problem size, solver status, objective, margins.
  std::string report;
  /// !ok: one line naming the LMI, its parameters and what failed.
  std::string failure;
  /// The gains file: a title comment, the agent kind whose section the gains
  /// belong to, design facts (design parameters, solver, objective, problem
  /// size, margins) as an ordered tree, and per-agent gains.
  std::string title;
  std::vector<std::string> comments;  ///< further comment lines (e.g. the printed report)
  std::string section;
  nlohmann::ordered_json facts = nlohmann::ordered_json::object();
  std::vector<AgentGainSet> agents;
  /// The solved SDP for `resbed design --export-sdp` (null: not offered by this kind).
  nlohmann::json sdp;
};

/// The gains file of an outcome (comment lines, `section:`, `scenario:`, the
/// facts, `agents:`), shortest round-trip doubles.
std::string gains_file_yaml(const DesignOutcome& outcome, const std::string& scenario_path,
                            const std::string& scenario_name);

}  // namespace resbed
