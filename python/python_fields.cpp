/// @file python_fields.cpp
#include "python/python_fields.hpp"

#include "python/embedded_python.hpp"

namespace resbed::python {

using spec::field;

void visit_module(spec::Archive& a, std::string& module, std::vector<std::string>& python_path) {
  a.visit("module", module, field("the Python module, found on python_path (\"my_estimator\", \"pkg.module\")").required().not_empty());
  a.visit_list("python_path", python_path, [](spec::Archive& a, std::string& dir, std::size_t) {
    a.visit("", dir, field("a directory").not_empty());
  }, field("directories searched first for the module, relative to the scenario file that names them (default: its directory)"));
  if (a.reading()) {
    if (!a.present("python_path")) python_path = {directory_of(a.origin_file("module"))};
    for (std::string& dir : python_path) dir = resolve_against(dir, a.origin_file("python_path"));
  }
}

void visit_params(spec::Archive& a, spec::Node& params, const std::string& doc) {
  a.visit("params", params, field(doc).omit_if(params.is_null()));
}

}  // namespace resbed::python
