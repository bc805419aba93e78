/// @file registry.hpp
/// The kind registry: every plant kind, agent kind, design kind and summary
/// section is registered once, with its name, its allowed keys, its parse and
/// write functions and its factory. The scenario loader, the process shells,
/// `resbed design` and the run summary dispatch through it; every
/// "supported: ..." message, kind list and gains-file whitelist comes from
/// it. Registration is typed (a template over the kind's spec type), so a
/// kind's functions receive their own spec type and never cast.
///
/// Chapter modules register their kinds from a `register_kinds(Registry&)`
/// function; the executables' mains call chapters/all.hpp's register_all()
/// once before anything reads a scenario (docs/architecture.md).
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "resbed/agent_algorithm.hpp"
#include "resbed/agent_setup.hpp"
#include "resbed/continuous_law.hpp"
#include "resbed/design_outcome.hpp"
#include "resbed/plant_descriptor.hpp"
#include "resbed/plant_model.hpp"
#include "resbed/scenario.hpp"
#include "resbed/spec/reader.hpp"
#include "resbed/spec/writer.hpp"

namespace resbed {

// ------------------------------------------------------------------ plants

/// What a plant kind's parse may know: the agent count N from the topology
/// and the sample period.
struct PlantParseContext {
  int agent_count = 0;
  double step = 0.0;
};

/// What a plant kind's factory gets.
struct PlantSetup {
  double step = 0.0;       ///< h [s]
  double duration = 0.0;   ///< [s]
  uint64_t root_seed = 0;  ///< derive every seed from it (derive_seed), and list the names in the descriptor
};

template <class Spec>
struct PlantKind {
  std::string name;
  std::string summary;            ///< one line: what it models (equations)
  std::vector<std::string> keys;  ///< keys of `plant:` besides `model` and `integrator`
  std::function<Spec(const spec::MapReader&, const PlantParseContext&)> parse;
  std::function<void(spec::Writer&, const Spec&)> write;  ///< the keys, inside the plant map
  std::function<PlantDescriptor(const Spec&)> describe;
  std::function<std::shared_ptr<const PlantModel>(const Spec&, const PlantSetup&)> make_model;
};

// ------------------------------------------------------------------ agents

/// What an agent kind's parse may know: the scenario as parsed so far
/// (timing, topology, the plant with its descriptor, the agents before this
/// one), the agent's id and sensor.
struct AgentParseContext {
  const Scenario& scenario;
  int id = 0;
  const SensorDescriptor* sensor = nullptr;  ///< nullptr: the agent has no sensor
  /// Loading for a design (load_scenario_for_design): designed gains may be absent.
  bool gains_optional = false;
  std::string kind;                 ///< the agent's kind name
  const spec::Node& kind_node;      ///< the `estimator:` entry (or the agent map), for errors about the kind
  std::string kind_path;            ///< its key path

  /// m_i: the agent's stacked measurement size (0 without a sensor).
  int measurement_size() const { return sensor ? sensor->output_size() : 0; }
  /// The plant spec, if the plant is of kind `plant_kind`; else a
  /// ScenarioError at the `estimator:` entry:
  /// "estimator '<kind>' needs plant.model <plant_kind>, got '<model>'".
  template <class T>
  const T& plant(const std::string& plant_kind) const {
    if (scenario.plant.model != plant_kind)
      fail("estimator '" + kind + "' needs plant.model " + plant_kind + ", got '" + scenario.plant.model + "'");
    return scenario.plant.as<T>();
  }
  [[noreturn]] void fail(const std::string& reason) const { spec::fail(kind_node, kind_path, reason); }
};

template <class Spec>
struct AgentKind {
  std::string name;
  std::string summary;                 ///< one line: what it runs (equations)
  std::vector<std::string> keys;       ///< keys of its section `agents[k].<name>`
  std::vector<std::string> gain_keys;  ///< keys a gains file (`section: <name>`) may set
  bool needs_sensor = true;            ///< false: no sensor, no measurement link
  bool section_required = true;        ///< false: the section may be left out (all defaults)
  /// record()'s first n_x entries estimate the plant's compared state (mse metrics).
  bool estimates_plant_state = true;
  bool is_default = false;             ///< the kind of an agent without `estimator:`
  std::function<Spec(const spec::MapReader&, const AgentParseContext&)> parse;
  std::function<void(spec::Writer&, const Spec&)> write;  ///< the keys, inside the section map
  std::function<int(const Spec&, const AgentParseContext&)> record_size;
  std::function<std::unique_ptr<AgentAlgorithm>(const Spec&, const AgentSetup&)> make;
  /// Its continuous-time law for `resbed reference` (continuous_law.hpp);
  /// empty: the kind has none, and a reference of a scenario that uses it is
  /// refused naming the kind.
  std::function<std::unique_ptr<ContinuousLaw>(const Spec&, const AgentSetup&)> continuous;
};

// ----------------------------------------------------------------- designs

struct DesignParseContext {
  const Scenario& scenario;    ///< loaded for the design (agents and plant parsed)
  std::string kind;
  const spec::Node& kind_node; ///< `design.kind`
  [[noreturn]] void fail(const std::string& reason) const { spec::fail(kind_node, "design.kind", reason); }
};

template <class Spec>
struct DesignKind {
  std::string name;
  std::string summary;            ///< one line: which theorem's LMIs
  std::vector<std::string> keys;  ///< keys of `design:` besides `kind`
  std::function<Spec(const spec::MapReader&, const DesignParseContext&)> parse;
  std::function<void(spec::Writer&, const Spec&)> write;  ///< the keys, inside the design map
  /// Solves and verifies the design; never throws for an infeasible problem.
  std::function<DesignOutcome(const Scenario&, const Spec&)> run;
};

// ---------------------------------------------------------------- summaries

/// Adds a section's fields to summary.json (after the generic fields:
/// digests, links, agents, mse metrics). A section decides itself whether
/// the scenario concerns it (e.g. by the agents' kinds) and does nothing
/// otherwise. `out_dir` holds the run's traces/ and stats/.
struct SummarySection {
  std::string name;
  std::function<void(const Scenario&, const std::string& out_dir, nlohmann::json& summary)> add;
};

// ---------------------------------------------------------- erased entries

struct PlantKindEntry {
  std::string name, summary;
  std::vector<std::string> keys;
  std::function<AnySpec(const spec::MapReader&, const PlantParseContext&)> parse;
  std::function<void(spec::Writer&, const AnySpec&)> write;
  std::function<PlantDescriptor(const AnySpec&)> describe;
  std::function<std::shared_ptr<const PlantModel>(const AnySpec&, const PlantSetup&)> make_model;
};

struct AgentKindEntry {
  std::string name, summary;
  std::vector<std::string> keys, gain_keys;
  bool needs_sensor = true, section_required = true, estimates_plant_state = true, is_default = false;
  std::function<AnySpec(const spec::MapReader&, const AgentParseContext&)> parse;
  std::function<void(spec::Writer&, const AnySpec&)> write;
  std::function<int(const AnySpec&, const AgentParseContext&)> record_size;
  std::function<std::unique_ptr<AgentAlgorithm>(const AnySpec&, const AgentSetup&)> make;
  std::function<std::unique_ptr<ContinuousLaw>(const AnySpec&, const AgentSetup&)> continuous;  ///< empty: none
};

struct DesignKindEntry {
  std::string name, summary;
  std::vector<std::string> keys;
  std::function<AnySpec(const spec::MapReader&, const DesignParseContext&)> parse;
  std::function<void(spec::Writer&, const AnySpec&)> write;
  std::function<DesignOutcome(const Scenario&, const AnySpec&)> run;
};

class Registry {
 public:
  template <class Spec>
  void add_plant(PlantKind<Spec> k) {
    PlantKindEntry e{k.name, k.summary, k.keys, {}, {}, {}, {}};
    e.parse = [f = k.parse](const spec::MapReader& r, const PlantParseContext& c) { return AnySpec(f(r, c)); };
    e.write = [f = k.write](spec::Writer& w, const AnySpec& s) { f(w, s.as<Spec>()); };
    e.describe = [f = k.describe](const AnySpec& s) { return f(s.as<Spec>()); };
    e.make_model = [f = k.make_model](const AnySpec& s, const PlantSetup& p) { return f(s.as<Spec>(), p); };
    insert(plants_, std::move(e), "plant kind");
  }
  template <class Spec>
  void add_agent(AgentKind<Spec> k) {
    AgentKindEntry e{k.name, k.summary, k.keys, k.gain_keys, k.needs_sensor, k.section_required,
                     k.estimates_plant_state, k.is_default, {}, {}, {}, {}, {}};
    e.parse = [f = k.parse](const spec::MapReader& r, const AgentParseContext& c) { return AnySpec(f(r, c)); };
    e.write = [f = k.write](spec::Writer& w, const AnySpec& s) { f(w, s.as<Spec>()); };
    e.record_size = [f = k.record_size](const AnySpec& s, const AgentParseContext& c) { return f(s.as<Spec>(), c); };
    e.make = [f = k.make](const AnySpec& s, const AgentSetup& a) { return f(s.as<Spec>(), a); };
    if (k.continuous)
      e.continuous = [f = k.continuous](const AnySpec& s, const AgentSetup& a) { return f(s.as<Spec>(), a); };
    insert(agents_, std::move(e), "agent kind");
  }
  template <class Spec>
  void add_design(DesignKind<Spec> k) {
    DesignKindEntry e{k.name, k.summary, k.keys, {}, {}, {}};
    e.parse = [f = k.parse](const spec::MapReader& r, const DesignParseContext& c) { return AnySpec(f(r, c)); };
    e.write = [f = k.write](spec::Writer& w, const AnySpec& s) { f(w, s.as<Spec>()); };
    e.run = [f = k.run](const Scenario& sc, const AnySpec& s) { return f(sc, s.as<Spec>()); };
    insert(designs_, std::move(e), "design kind");
  }
  void add_summary_section(SummarySection section);

  /// nullptr if not registered.
  const PlantKindEntry* plant(const std::string& name) const { return find(plants_, name); }
  const AgentKindEntry* agent(const std::string& name) const { return find(agents_, name); }
  const DesignKindEntry* design(const std::string& name) const { return find(designs_, name); }
  /// The kind of an agent without `estimator:` (nullptr: none registered).
  const AgentKindEntry* default_agent() const;

  /// Names in registration order.
  std::vector<std::string> plant_kinds() const { return names(plants_); }
  std::vector<std::string> agent_kinds() const { return names(agents_); }
  std::vector<std::string> design_kinds() const { return names(designs_); }
  const std::vector<SummarySection>& summary_sections() const { return sections_; }

 private:
  template <class Entry>
  static const Entry* find(const std::vector<Entry>& v, const std::string& name) {
    for (const Entry& e : v)
      if (e.name == name) return &e;
    return nullptr;
  }
  template <class Entry>
  static std::vector<std::string> names(const std::vector<Entry>& v) {
    std::vector<std::string> out;
    for (const Entry& e : v) out.push_back(e.name);
    return out;
  }
  template <class Entry>
  void insert(std::vector<Entry>& v, Entry e, const char* what) {
    if (e.name.empty()) throw Error(std::string("registry: a ") + what + " needs a name");
    if (find(v, e.name)) throw Error(std::string("registry: ") + what + " '" + e.name + "' registered twice");
    v.push_back(std::move(e));
  }

  std::vector<PlantKindEntry> plants_;
  std::vector<AgentKindEntry> agents_;
  std::vector<DesignKindEntry> designs_;
  std::vector<SummarySection> sections_;
};

/// The process-wide registry (filled by the mains before anything reads a scenario).
Registry& registry();

}  // namespace resbed
