/// @file model_description.cpp
#include "plant/fmu/model_description.hpp"

#include <pugixml.hpp>

#include <cstdlib>

#include "plant/fmu/fmu_archive.hpp"

namespace resbed::fmu {

const char* interface_name(Interface i) {
  return i == Interface::kModelExchange ? "model_exchange" : "co_simulation";
}

const InterfaceInfo* ModelDescription::offers(Interface i) const {
  const std::optional<InterfaceInfo>& info = i == Interface::kModelExchange ? model_exchange : co_simulation;
  return info ? &*info : nullptr;
}

const ScalarVariable* ModelDescription::find(const std::string& name) const {
  for (const ScalarVariable& v : variables)
    if (v.name == name) return &v;
  return nullptr;
}

std::vector<std::string> ModelDescription::names() const {
  std::vector<std::string> out;
  for (const ScalarVariable& v : variables) out.push_back(v.name);
  return out;
}

namespace {

std::optional<InterfaceInfo> interface_of(const pugi::xml_node& root, const char* element, bool cs) {
  const pugi::xml_node n = root.child(element);
  if (!n) return std::nullopt;
  InterfaceInfo info;
  info.model_identifier = n.attribute("modelIdentifier").as_string();
  if (info.model_identifier.empty()) throw FmuError(std::string("modelDescription.xml: <") + element + "> has no modelIdentifier");
  info.needs_execution_tool = n.attribute("needsExecutionTool").as_bool(false);
  if (cs) info.can_handle_variable_step = n.attribute("canHandleVariableCommunicationStepSize").as_bool(false);
  return info;
}

/// The 1-based variable index of <Unknown index="...">, checked.
int unknown_index(const pugi::xml_node& unknown, std::size_t count, const char* where) {
  const long long index = unknown.attribute("index").as_llong(0);
  if (index < 1 || static_cast<std::size_t>(index) > count)
    throw FmuError(std::string("modelDescription.xml: ") + where + " <Unknown index=\"" +
                   unknown.attribute("index").as_string() + "\"> is not a variable index 1.." + std::to_string(count));
  return static_cast<int>(index - 1);
}

}  // namespace

ModelDescription parse_model_description(const std::string& xml) {
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(xml.data(), xml.size());
  if (!parsed) throw FmuError(std::string("modelDescription.xml is not XML: ") + parsed.description() +
                              " at byte " + std::to_string(parsed.offset));
  const pugi::xml_node root = doc.child("fmiModelDescription");
  if (!root) throw FmuError("modelDescription.xml has no <fmiModelDescription> element");
  ModelDescription md;
  md.fmi_version = root.attribute("fmiVersion").as_string();
  if (md.fmi_version != "2.0")
    throw FmuError("FMI version '" + md.fmi_version + "' is not supported (resbed imports FMI 2.0 FMUs)");
  md.model_name = root.attribute("modelName").as_string();
  md.guid = root.attribute("guid").as_string();
  md.event_indicators = root.attribute("numberOfEventIndicators").as_int(0);
  md.model_exchange = interface_of(root, "ModelExchange", false);
  md.co_simulation = interface_of(root, "CoSimulation", true);
  if (!md.model_exchange && !md.co_simulation)
    throw FmuError("modelDescription.xml offers neither <ModelExchange> nor <CoSimulation>");
  std::vector<pugi::xml_node> nodes;  // the <ScalarVariable> elements, as `variables`
  for (const pugi::xml_node sv : root.child("ModelVariables").children("ScalarVariable")) {
    nodes.push_back(sv);
    ScalarVariable v;
    v.name = sv.attribute("name").as_string();
    if (v.name.empty()) throw FmuError("modelDescription.xml: a <ScalarVariable> has no name");
    const pugi::xml_attribute vr = sv.attribute("valueReference");
    if (!vr) throw FmuError("modelDescription.xml: variable '" + v.name + "' has no valueReference");
    v.value_reference = vr.as_uint();
    if (const pugi::xml_attribute a = sv.attribute("causality")) v.causality = a.as_string();
    if (const pugi::xml_attribute a = sv.attribute("variability")) v.variability = a.as_string();
    v.initial = sv.attribute("initial").as_string();
    if (const pugi::xml_node real = sv.child("Real")) {
      v.real = true;
      if (const pugi::xml_attribute s = real.attribute("start")) v.start = s.as_double();
    }
    md.variables.push_back(v);
  }
  for (const pugi::xml_node u : root.child("ModelStructure").child("Derivatives").children("Unknown")) {
    const int der = unknown_index(u, md.variables.size(), "Derivatives");
    const long long state = nodes[static_cast<std::size_t>(der)].child("Real").attribute("derivative").as_llong(0);
    if (state < 1 || static_cast<std::size_t>(state) > md.variables.size())
      throw FmuError("modelDescription.xml: derivative '" + md.variables[static_cast<std::size_t>(der)].name +
                     "' names no state (its derivative attribute)");
    md.derivatives.push_back(der);
    md.states.push_back(static_cast<int>(state - 1));
  }
  return md;
}

}  // namespace resbed::fmu
