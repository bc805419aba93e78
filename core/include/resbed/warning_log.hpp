/// @file warning_log.hpp
/// The warnings of loaded scenarios (Scenario::warnings: deprecated
/// spellings), printed once per file:line however often a scenario is loaded
/// (`resbed run` loads it twice, a sweep once per grid cell).
#pragma once

#include <ostream>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "resbed/scenario.hpp"

namespace resbed {

class WarningLog {
 public:
  /// Writes "<prefix>warning: file:line: key: reason" for each warning whose
  /// file:line was not written before; returns how many lines it wrote.
  int print(const std::vector<ScenarioWarning>& warnings, std::ostream& out, const std::string& prefix = "resbed: ");

 private:
  std::set<std::pair<std::string, int>> printed_;
};

/// The process' log (the launcher's commands share it).
WarningLog& warning_log();

}  // namespace resbed
