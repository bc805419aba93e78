#include "resbed/registry.hpp"

namespace resbed {

void Registry::add_summary_section(SummarySection section) {
  if (section.name.empty() || !section.add) throw Error("registry: a summary section needs a name and a function");
  for (const SummarySection& s : sections_)
    if (s.name == section.name) throw Error("registry: summary section '" + section.name + "' registered twice");
  sections_.push_back(std::move(section));
}

void Registry::keep(std::shared_ptr<PluginLibrary> library, LoadedPlugin loaded) {
  libraries_.push_back(std::move(library));
  loaded_.push_back(std::move(loaded));
}

const std::vector<LoadedPlugin>& Registry::plugins() const { return loaded_; }

const AgentKindEntry* Registry::default_agent() const {
  const AgentKindEntry* found = nullptr;
  for (const AgentKindEntry& e : agents_)
    if (e.is_default) {
      if (found) throw Error("registry: agent kinds '" + found->name + "' and '" + e.name + "' are both the default");
      found = &e;
    }
  return found;
}

namespace {
const spec::Node& no_node() {
  static const spec::Node node;
  return node;
}
const Scenario& no_scenario() {
  static const Scenario scenario;
  return scenario;
}
}  // namespace

PlantParseContext plant_context(const Scenario& sc) {
  return {static_cast<int>(sc.topology.adjacency.rows()), sc.step};
}

AgentParseContext agent_context(const Scenario& sc, const AgentSpec& agent) {
  return {sc, agent.id, sc.plant.descriptor.sensor_of(agent.id), false, agent.algorithm, no_node(), "agents"};
}

DesignParseContext design_context(const Scenario& sc) {
  if (!sc.design) throw Error("design_context: the scenario has no design");
  return {sc, sc.design->kind, no_node()};
}

AgentParseContext agent_listing_context(const std::string& kind) {
  return {no_scenario(), 0, nullptr, false, kind, no_node(), "", true};
}

DesignParseContext design_listing_context(const std::string& kind) { return {no_scenario(), kind, no_node(), true}; }

AttackParseContext attack_context(const Scenario& sc, const AttackSpec& attack) { return {sc, attack, false}; }

AttackParseContext attack_listing_context() {
  static const AttackSpec none;
  return {no_scenario(), none, true};
}

Registry& registry() {
  static Registry instance;
  return instance;
}

}  // namespace resbed
