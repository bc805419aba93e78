/// @file python_attack_spec.hpp
/// The spec of attack kind `python` (python_attack.hpp runs it): the keys of
/// an `attacks:` entry of kind python besides the generic ones (name, links,
/// channels, the activation).
#pragma once

#include <string>
#include <vector>

#include "resbed/spec/node.hpp"

namespace resbed {

struct PythonAttackSpec {
  std::string module;
  std::string function;    ///< `function:`: f(sample) per sample; or
  std::string class_name;  ///< `class:`: C(setup, params), its apply(self, sample) per sample
  std::vector<std::string> python_path;  ///< absolute (as PythonAgentSpec::python_path)
  spec::Node params;       ///< a class's params (a function takes none)
};

}  // namespace resbed
