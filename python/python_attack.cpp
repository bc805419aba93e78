/// @file python_attack.cpp
#include "python/python_attack.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cstring>
#include <map>

#include "python/python_objects.hpp"

namespace resbed {

namespace py = python::py;

namespace {

const char* link_kind(LinkKind k) {
  switch (k) {
    case LinkKind::kMeasurement: return "measurement";
    case LinkKind::kEstimate: return "estimate";
    case LinkKind::kActuation: return "actuation";
  }
  return "?";
}

struct SampleNames {
  py::str step{"step"}, t{"t"}, link{"link"}, kind{"kind"}, sender{"sender"}, receiver{"receiver"},
      channel{"channel"}, is_ack{"is_ack"}, values{"values"};
};
const SampleNames& sample_names() {
  static const SampleNames* n = new SampleNames();  // never destroyed (the interpreter is never finalised)
  return *n;
}

/// The Python objects one attack spec names: its module and its function or class.
struct Resolved {
  py::module_ module;
  py::object target;
  std::string name;  ///< "module.function" / "module.Class"
};

Resolved resolve(const PythonAttackSpec& spec) {
  Resolved r;
  r.module = python::import_module(spec.module, spec.python_path);
  const std::string& attr = spec.function.empty() ? spec.class_name : spec.function;
  r.name = spec.module + "." + attr;
  if (!py::hasattr(r.module, attr.c_str()))
    throw python::PythonProblem("module '" + spec.module + "' (" + py::str(r.module.attr("__file__")).cast<std::string>() +
                                ") has no " + (spec.function.empty() ? "class" : "function") + " '" + attr + "'");
  r.target = r.module.attr(attr.c_str());
  return r;
}


}  // namespace

std::string python_attack_problem(const PythonAttackSpec& spec, std::string& key) {
  python::GilHold gil;
  key = spec.function.empty() ? "class" : "function";
  Resolved r;
  try {
    r = resolve(spec);
  } catch (const python::PythonProblem& e) {
    key = std::string(e.what()).rfind("cannot import", 0) == 0 ? "module" : key;
    return e.what();
  }
  try {
    if (!spec.function.empty()) {
      if (!PyCallable_Check(r.target.ptr())) return "'" + r.name + "' is not callable";
      if (const std::string why = python::binding_problem(r.target, 1); !why.empty())
        return r.name + " cannot be called as " + spec.function + "(sample): " + why;
      return "";
    }
    if (!PyType_Check(r.target.ptr())) return "'" + r.name + "' is not a class";
    if (const std::string why = python::binding_problem(r.target, 2); !why.empty())
      return r.name + " cannot be constructed as " + spec.class_name + "(setup, params): " + why;
    if (!py::hasattr(r.target, "apply") || !PyCallable_Check(r.target.attr("apply").ptr()))
      return r.name + " has no method apply(self, sample)";
    if (const std::string why = python::binding_problem(r.target.attr("apply"), 2); !why.empty())
      return r.name + ": apply cannot be called as apply(self, sample): " + why;
    return "";
  } catch (py::error_already_set& e) {
    return "checking " + r.name + " failed: " + python::describe(e);
  }
}

PythonAttack::PythonAttack(const PythonAttackSpec& spec, const AttackSetup& setup)
    : Attack(setup.name, setup.target), windows_(setup.windows), step_(setup.step), duration_(setup.duration) {
  python::GilHold gil;
  try {
    Resolved r = resolve(spec);
    if (!spec.function.empty()) {
      callable_name_ = r.name;
      apply_ = r.target;
    } else {
      callable_name_ = r.name + ".apply";
      py::list links;
      for (const LinkId& l : target_.links) links.append(to_string(l));
      py::list windows;
      for (const auto& [start, end] : active_windows()) windows.append(py::make_tuple(start, end));
      py::dict a;
      a["name"] = name_;
      a["step"] = setup.step;
      a["duration"] = setup.duration;
      a["seed"] = py::int_(setup.seed);
      a["links"] = links;
      a["windows"] = windows;
      const py::object instance = r.target(python::namespace_object(a), python::to_python(spec.params));
      apply_ = instance.attr("apply");
    }
    sample_ = python::namespace_object(py::dict());
  } catch (py::error_already_set& e) {
    const std::string why = python::describe(e);
    apply_ = sample_ = py::object();  // before the GIL goes
    fail("constructing it failed: " + why);
  } catch (const python::PythonProblem& e) {
    apply_ = sample_ = py::object();
    fail(e.what());
  }
}

PythonAttack::~PythonAttack() {
  python::GilHold gil;
  apply_ = sample_ = py::object();
  link_attributes_.clear();
}

void PythonAttack::fail(const std::string& what) const {
  throw Error("attack '" + name_ + "' (python " + (callable_name_.empty() ? std::string("?") : callable_name_) + "): " + what);
}

Action PythonAttack::apply(LinkSample& sample) {
  if (!target_.matches(sample) || !windows_.active_at_step(sample.step, step_)) return Action::kNone;
  python::GilHold gil;
  const SampleNames& n = sample_names();
  try {
    python::set_attribute(sample_, n.step, py::int_(sample.step));
    python::set_attribute(sample_, n.t, py::float_(sample.time));
    auto [it, fresh] = link_attributes_.try_emplace({sample.link, sample.is_ack});
    if (fresh)
      it->second = {py::str(to_string(sample.link)), py::str(link_kind(sample.link.kind)),
                    py::int_(sample.is_ack ? sample.link.to : sample.link.from),
                    py::int_(sample.is_ack ? sample.link.from : sample.link.to)};
    python::set_attribute(sample_, n.link, it->second[0]);
    python::set_attribute(sample_, n.kind, it->second[1]);
    python::set_attribute(sample_, n.sender, it->second[2]);
    python::set_attribute(sample_, n.receiver, it->second[3]);
    python::set_attribute(sample_, n.channel, py::int_(sample.channel));
    python::set_attribute(sample_, n.is_ack, py::bool_(sample.is_ack));
    python::set_attribute(sample_, n.values, py::array_t<double>(static_cast<py::ssize_t>(sample.values.size()), sample.values.data()));
    const py::object result = apply_(sample_);
    if (result.is_none()) return Action::kNone;
    static const py::object* drop = new py::object(py::module_::import("resbed").attr("DROP"));
    if (result.is(*drop)) return Action::kDrop;
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(result);
    if (!a) {
      PyErr_Clear();
      fail("returned " + py::str(py::type::handle_of(result).attr("__name__")).cast<std::string>() +
           "; expected None (unchanged), resbed.DROP or the sample's new values");
    }
    if (a.ndim() > 1 || static_cast<std::size_t>(a.size()) != sample.values.size())
      fail("returned " + std::to_string(a.size()) + " values for a sample of " + std::to_string(sample.values.size()) +
           " on " + to_string(sample.link));
    if (sample.is_ack && sample.values.empty()) return Action::kNone;  // an ack has no values to alter
    if (!sample.values.empty()) std::memcpy(sample.values.data(), a.data(), sample.values.size() * sizeof(double));
    return Action::kAlter;
  } catch (py::error_already_set& e) {
    fail(python::describe(e));
  }
}

std::vector<std::pair<double, double>> PythonAttack::active_windows() const {
  return clip_windows(windows_.windows(), duration_);
}

}  // namespace resbed
