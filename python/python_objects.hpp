/// @file python_objects.hpp
/// What a Python kind is given about the run, as plain Python objects
/// (types.SimpleNamespace, dicts, lists, numpy arrays): the plant and an
/// agent's setup. Never the true state, the noise or the attack schedule.
///
///   plant.model                 the plant kind ("linear_exosystem")
///   plant.spec                  its section as a dict (matrices as nested lists:
///                               np.array(plant.spec["A"]))
///   plant.state_names           the recorded true-state names
///   plant.compared_state_size   n_x, the entries estimates are compared with
///   plant.input_channel_sizes   [entries of input channel c, ...]
///   plant.sensors               {agent id: [rows of each channel]}
///
///   setup.id, setup.step (h [s]), setup.neighbours ({j: a_ij > 0}),
///   setup.out_neighbours, setup.channel_sizes, setup.measurement_size,
///   setup.actuations ({channel: nominal value, numpy}), setup.seed, setup.plant
#pragma once

#include "python/embedded_python.hpp"
#include "resbed/agent_setup.hpp"
#include "resbed/plant_descriptor.hpp"

namespace resbed::python {

/// `plant` (above); `step` is h (the plant kind's context for writing its section).
py::object plant_object(const PlantSpec& plant, double step);

/// `setup` (above).
py::object setup_object(const AgentSetup& setup, py::object plant);

/// types.SimpleNamespace(**kwargs).
py::object namespace_object(const py::dict& attributes);

/// object.name = value through the C API (an exception raised in Python
/// becomes py::error_already_set): the agents' and attacks' per-step inputs.
inline void set_attribute(py::handle object, const py::str& name, py::handle value) {
  if (PyObject_SetAttr(object.ptr(), name.ptr(), value.ptr()) != 0) throw py::error_already_set();
}

}  // namespace resbed::python
