/// @file python_agent_spec.hpp
/// The spec of agent kind `python` (python_agent.hpp runs it): section
/// `agents[k].python`.
#pragma once

#include <string>
#include <vector>

#include "resbed/spec/node.hpp"

namespace resbed {

struct PythonAgentSpec {
  std::string module;                    ///< the module's import name ("my_estimator", "pkg.mod")
  std::string class_name;                ///< `class:` in the module
  /// Absolute directories put first on sys.path: `python_path:` resolved
  /// against the file that names it, by default the directory of the
  /// scenario file that names `module:`.
  std::vector<std::string> python_path;
  spec::Node params;                     ///< `params:`, free-form, given to the class as Python values
  /// Derived when read (the class's `recorded`): the names of the recorded
  /// values, fixed before the run (the trace's columns).
  std::vector<std::string> recorded;
};

}  // namespace resbed
