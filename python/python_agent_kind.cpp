/// @file python_agent_kind.cpp
/// Agent kind `python` (python_agent.hpp): its field list, the validation
/// that imports the user's module before anything starts, and its factory.
#include <pybind11/stl.h>

#include <set>

#include "python/python_agent.hpp"
#include "python/python_fields.hpp"
#include "python/python_objects.hpp"
#include "python/register.hpp"
#include "resbed/registry.hpp"

namespace resbed {

namespace {

namespace py = python::py;
using spec::Archive;
using spec::field;

void python_agent_fields(Archive& a, PythonAgentSpec& s, const AgentParseContext&) {
  python::visit_module(a, s.module, s.python_path);
  a.visit("class", s.class_name,
          field("its class: __init__(self, setup, params), step(self, inputs) -> dict, recorded").required().not_empty());
  python::visit_params(a, s.params, "given to the class as Python values (dict, list, int, float, bool, str)");
}

/// "file.py:12", or "" when Python cannot tell.
std::string where(py::handle object) {
  try {
    const py::module_ inspect = py::module_::import("inspect");
    const std::string file = inspect.attr("getsourcefile")(object).cast<std::string>();
    const int line = inspect.attr("getsourcelines")(object).attr("__getitem__")(1).cast<int>();
    return file + ":" + std::to_string(line);
  } catch (const std::exception&) {
    PyErr_Clear();
    return "";
  }
}


/// Imports the module and checks the class against the API without running
/// it: a class, __init__(setup, params) and step(inputs) that bind, and its
/// recorded names (a list, or recorded(plant, params), the one call made).
void python_agent_validate(PythonAgentSpec& s, const AgentParseContext& ctx, const spec::FieldOrigins& at) {
  python::GilHold gil;
  py::module_ module;
  try {
    module = python::import_module(s.module, s.python_path);
  } catch (const python::PythonProblem& e) {
    at.fail("module", e.what());
  }
  const std::string name = s.module + "." + s.class_name;
  try {
    if (!py::hasattr(module, s.class_name.c_str()))
      at.fail("class", "module '" + s.module + "' (" + py::str(module.attr("__file__")).cast<std::string>() +
                           ") has no class '" + s.class_name + "'");
    const py::object cls = module.attr(s.class_name.c_str());
    const std::string at_line = where(cls);
    const std::string described = name + (at_line.empty() ? "" : " (" + at_line + ")");
    if (!PyType_Check(cls.ptr())) at.fail("class", "'" + name + "' is not a class");
    if (const std::string why = python::binding_problem(cls, 2); !why.empty())
      at.fail("class", described + " cannot be constructed as " + s.class_name + "(setup, params): " + why);
    if (!py::hasattr(cls, "step") || !PyCallable_Check(cls.attr("step").ptr()))
      at.fail("class", described + " has no method step(self, inputs)");
    if (const std::string why = python::binding_problem(cls.attr("step"), 2); !why.empty())
      at.fail("class", described + ": step cannot be called as step(self, inputs): " + why);
    if (!py::hasattr(cls, "recorded"))
      at.fail("class", described + " declares no 'recorded' (the names of the values step() returns in 'record', "
                                   "a list or recorded(plant, params))");
    py::object recorded = cls.attr("recorded");
    if (PyCallable_Check(recorded.ptr())) {
      try {
        recorded = recorded(python::plant_object(ctx.scenario.plant, ctx.scenario.step), python::to_python(s.params));
      } catch (py::error_already_set& e) {
        at.fail("class", name + ".recorded(plant, params) failed: " + python::describe(e));
      }
    }
    std::vector<std::string> names;
    try {
      if (py::isinstance<py::str>(recorded)) throw py::cast_error();
      names = recorded.cast<std::vector<std::string>>();
    } catch (const py::cast_error&) {
      at.fail("class", name + ".recorded must be a list of names (str), got " +
                           py::str(py::type::handle_of(recorded).attr("__name__")).cast<std::string>());
    }
    if (names.empty()) at.fail("class", name + ".recorded names no value (a recorded vector needs at least one)");
    std::set<std::string> seen;
    for (const std::string& n : names)
      if (!seen.insert(n).second) at.fail("class", name + ".recorded names '" + n + "' twice");
    const int nx = ctx.scenario.plant.descriptor.compared_state_size;
    if (static_cast<int>(names.size()) < nx)
      at.fail("class", name + ".recorded has " + std::to_string(names.size()) + " names; its first n_x = " +
                           std::to_string(nx) + " values are the agent's estimate of the plant state");
    s.recorded = std::move(names);
  } catch (py::error_already_set& e) {
    at.fail("class", "checking " + name + " failed: " + python::describe(e));
  }
}

}  // namespace

void register_python_agent(Registry& registry) {
  AgentKind<PythonAgentSpec> kind;
  kind.name = "python";
  kind.summary = "an agent algorithm written as a Python class (module, class, params), run by the embedded interpreter";
  kind.fields = python_agent_fields;
  kind.validate = python_agent_validate;
  kind.record_size = [](const PythonAgentSpec& s, const AgentParseContext&) { return static_cast<int>(s.recorded.size()); };
  kind.make = [](const PythonAgentSpec& spec, const AgentSetup& setup) -> std::unique_ptr<AgentAlgorithm> {
    return std::make_unique<PythonAgent>(spec, setup);
  };
  registry.add_agent(std::move(kind));
}

}  // namespace resbed
