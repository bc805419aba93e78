/// @file python_fields.hpp
/// The keys both Python kinds share in their field lists: where the module
/// is found, and the free-form params.
#pragma once

#include <string>
#include <vector>

#include "resbed/spec/archive.hpp"
#include "resbed/spec/node.hpp"

namespace resbed::python {

/// `module:` and `python_path:` (directories searched first, relative to the
/// scenario file that names them; default: the directory of the file that
/// names `module:`), resolved to absolute paths when read.
void visit_module(spec::Archive& a, std::string& module, std::vector<std::string>& python_path);

/// `params:` (any YAML value; omitted when absent).
void visit_params(spec::Archive& a, spec::Node& params, const std::string& doc);

}  // namespace resbed::python
