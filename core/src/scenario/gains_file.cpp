/// @file gains_file.cpp
/// `gains_file: FILE` (a `resbed design` output, path relative to the folder
/// of the scenario file that names it): each of its agents' gains replace
/// those of agents[...].<section> of the agent with that id, <section> being
/// the file's `section:` (an agent kind; default: the default agent kind).
/// Which keys a gains file may set is the agent kind's gain_keys (registry).
/// The nodes keep the gains file as their origin, so shape errors point into
/// it. The key is consumed here; the resolved scenario carries the gains.
#include <algorithm>

#include "loader_parts.hpp"
#include "resbed/errors.hpp"
#include "resbed/registry.hpp"
#include "resbed/spec/reader.hpp"

namespace resbed::loader {

using spec::Node;

void apply_gains_file(Node& root, const std::string& scenario_path) {
  if (!root.is_map()) return;
  Node* gf = root.find("gains_file");
  if (gf == nullptr) return;
  if (!gf->is_scalar() || gf->scalar.empty())
    throw ScenarioError(gf->file, gf->line, "gains_file", "expected a file name, got " + gf->describe());
  std::string gpath = gf->scalar;
  if (gpath[0] != '/') gpath = folder_of(gf->file.empty() ? scenario_path : gf->file) + gpath;
  const Node g = spec::parse_yaml_file(gpath);
  const Node* gagents = g.is_map() ? g.find("agents") : nullptr;
  if (gagents == nullptr || !gagents->is_seq())
    throw ScenarioError(gpath, g.line, "agents", "a gains file needs an 'agents' list (resbed design output)");
  Node* agents = root.find("agents");
  if (agents == nullptr || !agents->is_seq())
    throw ScenarioError(gf->file, gf->line, "gains_file", "the scenario has no 'agents' list to apply the gains to");
  const Registry& reg = registry();
  const AgentKindEntry* kind = reg.default_agent();
  if (const Node* sec = g.find("section")) {
    kind = sec->is_scalar() ? reg.agent(sec->scalar) : nullptr;
    if (kind == nullptr)
      throw ScenarioError(gpath, sec->line, "section",
                          "expected an agent kind (" + spec::join(reg.agent_kinds()) + "), got " + sec->describe());
  }
  if (kind == nullptr) throw ScenarioError(gpath, g.line, "section", "missing required key 'section' (an agent kind)");
  const std::string& section = kind->name;
  for (size_t k = 0; k < gagents->items.size(); ++k) {
    const Node& ga = gagents->items[k];
    const std::string gp = "agents[" + std::to_string(k) + "]";
    const Node* id = ga.is_map() ? ga.find("id") : nullptr;
    if (id == nullptr || !id->is_scalar()) throw ScenarioError(gpath, ga.line, gp + ".id", "missing agent id");
    for (size_t i = 0; i < ga.keys.size(); ++i)
      if (ga.keys[i] != "id" && std::find(kind->gain_keys.begin(), kind->gain_keys.end(), ga.keys[i]) == kind->gain_keys.end())
        throw ScenarioError(gpath, ga.values[i].line, gp + "." + ga.keys[i],
                            "not a gain of agent kind '" + section + "' (gains: " + spec::join(kind->gain_keys) + ")");
    Node* target = nullptr;
    for (auto& a : agents->items)
      if (const Node* aid = a.is_map() ? a.find("id") : nullptr; aid && aid->is_scalar() && aid->scalar == id->scalar)
        target = &a;
    if (target == nullptr)
      throw ScenarioError(gpath, id->line, gp + ".id", "agent " + id->scalar + " is not an agent of the scenario");
    Node* sec = target->find(section);
    if (sec == nullptr) {
      target->keys.push_back(section);
      Node m;
      m.kind = Node::Kind::kMap;
      m.file = gpath;
      m.line = ga.line;
      target->values.push_back(m);
      sec = &target->values.back();
    }
    if (!sec->is_map()) continue;  // the loader reports it
    for (const std::string& gain : kind->gain_keys) {
      const Node* v = ga.find(gain);
      if (v == nullptr) continue;
      if (Node* old = sec->find(gain)) {
        *old = *v;
      } else {
        sec->keys.push_back(gain);
        sec->values.push_back(*v);
      }
    }
  }
  remove_key(root, "gains_file");
}

}  // namespace resbed::loader
