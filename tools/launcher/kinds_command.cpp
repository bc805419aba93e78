// `resbed kinds`: see kinds_command.hpp.
#include "kinds_command.hpp"

#include <iostream>

#include "resbed/registry.hpp"

namespace resbed {

namespace {
/// " [from plugin PATH]" for a plugin's kind, "" for a built-in one.
std::string origin(const std::string& o) { return o == "built-in" ? "" : " [from plugin " + o + "]"; }
}  // namespace

int print_kinds() {
  const Registry& reg = registry();
  if (!reg.plugins().empty()) {
    std::cout << "plugins:\n";
    for (const LoadedPlugin& p : reg.plugins()) std::cout << "  " << p.name << ": " << p.path << " (sha256 " << p.sha256 << ")\n";
  }
  std::cout << "plant kinds (plant.model; every plant also takes integrator):\n";
  for (const std::string& name : reg.plant_kinds()) {
    const PlantKindEntry& k = *reg.plant(name);
    std::cout << "  " << k.name << origin(k.origin) << ": " << k.summary << "\n" << spec::describe_fields(k.fields.schema, "    ");
  }
  std::cout << "agent kinds (agents[k].algorithm; the section agents[k].<kind>):\n";
  for (const std::string& name : reg.agent_kinds()) {
    const AgentKindEntry& k = *reg.agent(name);
    std::cout << "  " << k.name << (k.is_default ? " (default)" : "") << origin(k.origin) << ": " << k.summary << "\n    "
              << (k.needs_sensor ? "needs a sensor" : "takes no measurements")
              << (k.estimates_plant_state ? ", estimates the plant state" : "") << "; gains file keys: "
              << (k.gain_keys.empty() ? "none" : spec::join(k.gain_keys)) << "\n"
              << spec::describe_fields(k.fields.schema, "    ");
  }
  std::cout << "design kinds (design.kind):\n";
  for (const std::string& name : reg.design_kinds()) {
    const DesignKindEntry& k = *reg.design(name);
    std::cout << "  " << k.name << origin(k.origin) << ": " << k.summary << "\n" << spec::describe_fields(k.fields.schema, "    ");
  }
  std::cout << "attack kinds (attacks[k].kind; every attack also takes name, links, channels):\n";
  for (const std::string& name : reg.attack_kinds()) {
    const AttackKindEntry& k = *reg.attack(name);
    std::vector<std::string> activation;
    for (ActivationSpec::Mode m : k.activations) activation.push_back(activation_key(m));
    std::cout << "  " << k.name << origin(k.origin) << ": " << k.summary << "\n    activation: "
              << (activation.empty() ? "none (its own keys say when)" : "one of " + spec::join(activation))
              << (k.continuous ? "; has a continuous form (resbed reference)" : "; no continuous form") << "\n"
              << spec::describe_fields(k.fields.schema, "    ");
  }
  std::cout << "summary sections:";
  for (const SummarySection& s : reg.summary_sections()) std::cout << " " << s.name;
  std::cout << "\n";
  return 0;
}

}  // namespace resbed
