/// @file python_objects.cpp
#include "python/python_objects.hpp"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "resbed/registry.hpp"
#include "resbed/spec/node.hpp"
#include "resbed/spec/writer.hpp"

namespace resbed::python {

py::object namespace_object(const py::dict& attributes) {
  // Never destroyed: the interpreter is never finalised, and a static's
  // destructor would run without the GIL.
  static const py::object* simple_namespace = new py::object(py::module_::import("types").attr("SimpleNamespace"));
  return (*simple_namespace)(**attributes);
}

py::object plant_object(const PlantSpec& plant, double step) {
  const PlantKindEntry* kind = registry().plant(plant.model);
  if (kind == nullptr) throw Error("plant kind '" + plant.model + "' is not registered");
  // The section's canonical YAML, read back as a tree: the values the plant kind uses.
  spec::Writer w;
  w.begin_map();
  {
    spec::WriteArchive fields(w);
    // Writing uses no option of the context (archive.hpp: only reading does).
    kind->fields.visit(fields, plant.spec, PlantParseContext{0, step});
  }
  w.end_map();
  const spec::Node tree = spec::parse_yaml(w.str(), "plant");
  py::dict sensors;
  for (const SensorDescriptor& s : plant.descriptor.sensors) sensors[py::int_(s.agent)] = py::cast(s.channel_sizes);
  py::dict a;
  a["model"] = plant.model;
  a["spec"] = to_python(tree);
  a["state_names"] = py::cast(plant.descriptor.state_names);
  a["compared_state_size"] = plant.descriptor.compared_state_size;
  a["input_channel_sizes"] = py::cast(plant.descriptor.input_channel_sizes);
  a["sensors"] = sensors;
  return namespace_object(a);
}

py::object setup_object(const AgentSetup& setup, py::object plant) {
  py::dict neighbours;
  for (const auto& [j, w] : setup.in_weights)
    if (w > 0.0) neighbours[py::int_(j)] = w;
  py::dict actuations;
  for (const ActuationSpec& s : setup.actuations) actuations[py::int_(s.channel)] = py::cast(s.nominal);
  int m = 0;
  for (int c : setup.channel_sizes) m += c;
  py::dict a;
  a["id"] = setup.id;
  a["step"] = setup.step;
  a["neighbours"] = neighbours;
  a["out_neighbours"] = py::cast(setup.out_neighbours);
  a["channel_sizes"] = py::cast(setup.channel_sizes);
  a["measurement_size"] = m;
  a["actuations"] = actuations;
  a["seed"] = py::int_(setup.seed);
  a["plant"] = plant;
  return namespace_object(a);
}

}  // namespace resbed::python
