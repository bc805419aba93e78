/// @file python_agent.cpp
#include "python/python_agent.hpp"

#include <pybind11/numpy.h>

#include <cstring>

#include "python/python_objects.hpp"

namespace resbed {

namespace py = python::py;

namespace {

/// Attribute and key names, made once (a lookup by a cached str skips building one per step).
struct Names {
  py::str k{"k"}, t{"t"}, measurement{"measurement"}, measured{"measured"}, neighbours{"neighbours"},
      fresh{"fresh"}, acknowledged{"acknowledged"}, record{"record"}, message{"message"}, actuation{"actuation"};
};
const Names& names() {
  static const Names* n = new Names();  // never destroyed: the interpreter is never finalised
  return *n;
}

py::array_t<double> array_of(const Eigen::VectorXd& v) {
  return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}

}  // namespace

PythonAgent::PythonAgent(const PythonAgentSpec& spec, const AgentSetup& setup)
    : SampledAgent(setup, -1, "agent " + std::to_string(setup.id) + " (python " + spec.module + "." + spec.class_name + ")"),
      class_name_(spec.module + "." + spec.class_name),
      recorded_(spec.recorded),
      declared_(setup.actuations),
      record_(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(spec.recorded.size()))) {
  python::GilHold gil;
  try {
    const py::module_ module = python::import_module(spec.module, spec.python_path);
    const py::object cls = module.attr(spec.class_name.c_str());
    py::object plant = py::none();
    if (setup.plant_spec) plant = python::plant_object(*setup.plant_spec, setup.step);
    instance_ = cls(python::setup_object(setup, plant), python::to_python(spec.params));
    step_ = instance_.attr("step");
    inputs_ = python::namespace_object(py::dict());
    neighbours_ = py::dict();
    fresh_ = py::dict();
    measured_ = py::list();
    const Names& n = names();
    python::set_attribute(inputs_, n.neighbours, neighbours_);
    python::set_attribute(inputs_, n.fresh, fresh_);
    python::set_attribute(inputs_, n.measured, measured_);
    for (int c = 0; c < channels().channel_count(); ++c) py::reinterpret_borrow<py::list>(measured_).append(py::bool_(false));
  } catch (py::error_already_set& e) {
    const std::string why = python::describe(e);
    release_python();  // the members would otherwise go after the GIL
    fail("constructing " + class_name_ + " failed: " + why);
  } catch (const python::PythonProblem& e) {
    release_python();
    fail(e.what());
  }
}

PythonAgent::~PythonAgent() {
  python::GilHold gil;  // the Python objects go while it is held
  release_python();
}

void PythonAgent::release_python() {
  instance_ = step_ = inputs_ = neighbours_ = fresh_ = measured_ = py::object();
}

void PythonAgent::fail(const std::string& what) const { throw Error(who() + ": " + what); }

void PythonAgent::on_sample(uint32_t k, double t) {
  python::GilHold gil;
  const Names& n = names();
  try {
    python::set_attribute(inputs_, n.k, py::int_(k));
    python::set_attribute(inputs_, n.t, py::float_(t));
    if (has_measurement())
      python::set_attribute(inputs_, n.measurement, array_of(measurement()));
    else
      python::set_attribute(inputs_, n.measurement, py::none());
    for (int c = 0; c < channels().channel_count(); ++c)  // PyList_SetItem steals the reference
      PyList_SetItem(measured_.ptr(), c, py::bool_(channels().delivered_now(c)).release().ptr());
    for (const auto& [j, nb] : neighbours())
      if (nb.value) {
        const py::int_ id(j);
        if (PyDict_SetItem(neighbours_.ptr(), id.ptr(), array_of(*nb.value).ptr()) != 0 ||
            PyDict_SetItem(fresh_.ptr(), id.ptr(), nb.delivered_now ? Py_True : Py_False) != 0)
          throw py::error_already_set();
      }
    py::list acknowledged;
    for (const TransmissionOutcome& o : outcomes_) acknowledged.append(py::make_tuple(o.sent_step, o.acknowledged));
    outcomes_.clear();
    python::set_attribute(inputs_, n.acknowledged, acknowledged);
    const py::object result = step_(inputs_);
    take_result(result);
  } catch (py::error_already_set& e) {
    fail(python::describe(e));
  }
}

void PythonAgent::take_result(const py::handle result) {
  const Names& n = names();
  if (!PyDict_Check(result.ptr()))
    fail(class_name_ + ".step() must return a dict {'record': ..., 'message': ..., 'actuation': ...}, got " +
         py::str(py::type::handle_of(result).attr("__name__")).cast<std::string>());
  // Borrowed references; the dict keeps them alive.
  auto entry = [&](const py::str& key) -> py::handle { return PyDict_GetItemWithError(result.ptr(), key.ptr()); };
  auto vector = [&](py::handle value, const std::string& what, Eigen::Index expected, Eigen::VectorXd& out) {
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
    if (!a) {
      PyErr_Clear();
      fail(what + " must be numbers (a numpy array or a list), got " +
           py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>());
    }
    if (a.ndim() > 1 || (expected >= 0 && a.size() != expected))
      fail(what + " has " + (a.ndim() > 1 ? std::to_string(a.ndim()) + " dimensions" : std::to_string(a.size()) + " entries") +
           ", expected " + std::to_string(expected) + " entries");
    if (out.size() != a.size()) out.resize(a.size());
    if (a.size() > 0) std::memcpy(out.data(), a.data(), static_cast<std::size_t>(a.size()) * sizeof(double));
  };
  const py::handle record = entry(n.record);
  if (!record) fail(class_name_ + ".step() returned no 'record' (" + std::to_string(recorded_.size()) + " values)");
  vector(record, "'record'", static_cast<Eigen::Index>(recorded_.size()), record_);

  const py::handle message = entry(n.message);
  if (message && !message.is_none()) {
    if (!message_) message_.emplace();
    vector(message, "'message'", -1, *message_);
  } else {
    message_.reset();
  }

  actuation_.clear();
  const py::handle actuation = entry(n.actuation);
  if (actuation && !actuation.is_none()) {
    if (!PyDict_Check(actuation.ptr())) fail("'actuation' must be a dict {input channel: u}");
    for (const auto& [key, value] : py::reinterpret_borrow<py::dict>(actuation)) {
      if (!PyLong_Check(key.ptr())) fail("'actuation' keys must be input channels (int)");
      const int channel = key.cast<int>();
      const ActuationSpec* declared = nullptr;
      for (const ActuationSpec& s : declared_)
        if (s.channel == channel) declared = &s;
      if (declared == nullptr) fail("'actuation' drives input channel " + std::to_string(channel) + ", which the agent does not declare in actuations");
      ActuationOutput out{channel, {}};
      vector(value, "'actuation' of channel " + std::to_string(channel), declared->nominal.size(), out.value);
      actuation_.push_back(std::move(out));
    }
  }
}

std::optional<Eigen::VectorXd> PythonAgent::transmission(uint32_t) { return message_; }

}  // namespace resbed
