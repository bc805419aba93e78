#include "resbed/registry.hpp"

namespace resbed {

void Registry::add_summary_section(SummarySection section) {
  if (section.name.empty() || !section.add) throw Error("registry: a summary section needs a name and a function");
  for (const SummarySection& s : sections_)
    if (s.name == section.name) throw Error("registry: summary section '" + section.name + "' registered twice");
  sections_.push_back(std::move(section));
}

const AgentKindEntry* Registry::default_agent() const {
  const AgentKindEntry* found = nullptr;
  for (const AgentKindEntry& e : agents_)
    if (e.is_default) {
      if (found) throw Error("registry: agent kinds '" + found->name + "' and '" + e.name + "' are both the default");
      found = &e;
    }
  return found;
}

Registry& registry() {
  static Registry instance;
  return instance;
}

}  // namespace resbed
