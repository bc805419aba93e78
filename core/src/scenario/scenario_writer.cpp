/// @file scenario_writer.cpp
/// Canonical YAML of a validated Scenario: every default explicit,
/// agent_defaults merged in, topology as adjacency, attack selectors
/// expanded to explicit links; the plant, each agent's section and the
/// design written by their kinds' field lists. Doubles are written in shortest
/// round-trip form, so loading the output again reproduces the Scenario bit
/// for bit.
#include "loader_parts.hpp"
#include "resbed/errors.hpp"
#include "resbed/registry.hpp"

namespace resbed {

namespace {

template <class Entry>
const Entry& kind_or_throw(const Entry* e, const std::string& what, const std::string& name) {
  if (e == nullptr) throw Error("scenario_to_yaml: " + what + " '" + name + "' is not registered");
  return *e;
}

void write_agent(spec::Writer& w, const Scenario& sc, const AgentSpec& a) {
  const AgentKindEntry& kind = kind_or_throw(registry().agent(a.algorithm), "agent kind", a.algorithm);
  w.begin_map();
  w.integer("id", a.id);
  w.text("algorithm", a.algorithm);
  w.key(a.algorithm);
  w.begin_map();
  spec::WriteArchive fields(w);
  kind.fields.visit(fields, a.spec, agent_context(sc, a));
  w.end_map();
  w.key("actuations");
  w.begin_seq(a.actuations.empty());
  for (const auto& act : a.actuations) {
    w.begin_map(true);
    w.integer("channel", act.channel);
    w.vector("nominal", act.nominal);
    w.end_map();
  }
  w.end_seq();
  w.end_map();
}

}  // namespace

std::string scenario_to_yaml(const Scenario& sc) {
  spec::Writer w;
  w.begin_map();
  w.text("name", sc.name);
  if (!sc.description.empty()) w.text("description", sc.description);
  w.number("duration", sc.duration);
  w.number("step", sc.step);
  w.text("seed", std::to_string(sc.seed));
  if (!sc.plugins.empty()) {
    w.key("plugins");
    w.begin_seq();
    for (const std::string& p : sc.plugins) w.quoted(p);
    w.end_seq();
  }

  const PlantKindEntry& plant = kind_or_throw(registry().plant(sc.plant.model), "plant kind", sc.plant.model);
  w.key("plant");
  w.begin_map();
  w.text("model", sc.plant.model);
  {
    spec::WriteArchive fields(w);
    plant.fields.visit(fields, sc.plant.spec, plant_context(sc));
  }
  w.integrator("integrator", sc.plant.integrator);
  if (!sc.plant.agents_model.empty()) {
    const PlantKindEntry& am = kind_or_throw(registry().plant(sc.plant.agents_model), "plant kind", sc.plant.agents_model);
    w.key("agents_model");
    w.begin_map();
    w.text("model", sc.plant.agents_model);
    spec::WriteArchive fields(w);
    am.fields.visit(fields, sc.plant.agents_model_spec, plant_context(sc));
    w.end_map();
  }
  w.end_map();

  w.key("topology");
  w.begin_map();
  w.matrix("adjacency", sc.topology.adjacency);
  w.end_map();

  w.key("agents");
  w.begin_seq();
  for (const auto& a : sc.agents) write_agent(w, sc, a);
  w.end_seq();

  loader::write_attacks(w, sc);

  w.key("recording");
  w.begin_map();
  w.integer("every", sc.recording.every);
  w.end_map();
  w.key("lockstep");
  w.begin_map();
  w.number("step_timeout", sc.lockstep.step_timeout_s);
  w.number("discovery_timeout", sc.lockstep.discovery_timeout_s);
  w.end_map();
  w.key("metrics");
  w.begin_map();
  w.key("windows");
  w.begin_map(sc.metric_windows.empty());
  for (const auto& win : sc.metric_windows) {
    w.key(win.name);
    w.interval(win.start, win.end);
  }
  w.end_map();
  w.end_map();
  loader::write_deployment(w, sc.deployment);
  if (sc.security.mode != SecurityMode::kNone) {  // an unsecured scenario is written as before
    w.key("security");
    w.begin_map();
    w.text("mode", security_mode_name(sc.security.mode));
    w.text("mixed_vendors", sc.security.attempt_mixed_vendors ? "attempt" : "refuse");
    w.integer("authentication_attempts", sc.security.authentication_attempts);
    w.end_map();
  }
  if (sc.design) {
    const DesignKindEntry& design = kind_or_throw(registry().design(sc.design->kind), "design kind", sc.design->kind);
    w.key("design");
    w.begin_map();
    w.text("kind", sc.design->kind);
    spec::WriteArchive fields(w);
    design.fields.visit(fields, sc.design->spec, design_context(sc));
    w.end_map();
  }
  w.end_map();
  return w.str() + "\n";
}

}  // namespace resbed
