/// @file registry.hpp
/// The kind registry: every plant kind, agent kind, design kind, attack kind
/// and summary section is registered once, with its name, its one field list
/// (spec/archive.hpp: its keys, reading, writing and comparison all come
/// from it) and its factory. The scenario loader, the process shells,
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
#include "resbed/attack.hpp"
#include "resbed/continuous_law.hpp"
#include "resbed/design_outcome.hpp"
#include "resbed/plant_descriptor.hpp"
#include "resbed/plant_model.hpp"
#include "resbed/plugin.hpp"
#include "resbed/scenario.hpp"
#include "resbed/spec/archives.hpp"
#include "resbed/spec/reader.hpp"
#include "resbed/spec/writer.hpp"

namespace resbed {

namespace detail {
/// The plant spec of `scenario` for a kind that needs plant kind
/// `plant_kind`: a default T while listing, nullptr for another plant kind.
template <class T>
const T* plant_spec(const Scenario& scenario, bool listing, const std::string& plant_kind) {
  static const T none{};
  if (listing) return &none;
  if (scenario.plant.model == plant_kind) return &scenario.plant.as<T>();
  // A plant the agents do not know (an FMU) with the model they are designed with (plant.agents_model).
  if (scenario.plant.agents_model == plant_kind) return &scenario.plant.agents_model_spec.as<T>();
  return nullptr;
}
}  // namespace detail

// ------------------------------------------------------------------ plants

/// What a plant kind's field list may know: the agent count N from the
/// topology and the sample period (both 0 while the registry lists it).
struct PlantParseContext {
  int agent_count = 0;
  double step = 0.0;
};

/// What a plant kind's factory gets.
struct PlantSetup {
  double step = 0.0;       ///< h [s]
  double duration = 0.0;   ///< [s]
  uint64_t root_seed = 0;  ///< derive every seed from it (derive_seed), and list the names in the descriptor
  std::string work_directory;  ///< the run directory, where a kind may unpack files ("": none, pick a temporary one)
};

template <class Spec>
struct PlantKind {
  std::string name;
  std::string summary;  ///< one line: what it models (equations)
  /// The one field list of `plant:` (besides `model` and `integrator`): its
  /// keys, reading, canonical YAML, comparison and `resbed kinds` all come
  /// from it (spec/archive.hpp).
  std::function<void(spec::Archive&, Spec&, const PlantParseContext&)> fields;
  /// Optional: after reading, the checks across fields (errors at their keys
  /// through `at`) and the members the fields imply.
  std::function<void(Spec&, const PlantParseContext&, const spec::FieldOrigins& at)> validate;
  std::function<PlantDescriptor(const Spec&)> describe;
  std::function<std::shared_ptr<const PlantModel>(const Spec&, const PlantSetup&)> make_model;
};

// ------------------------------------------------------------------ agents

/// What an agent kind's field list may know: the scenario as parsed so far
/// (timing, topology, the plant with its descriptor, the agents before this
/// one), the agent's id and sensor. While the registry lists the field list
/// (`listing`) there is no scenario: plant<T>() is a default T and the agent
/// has no sensor.
struct AgentParseContext {
  const Scenario& scenario;
  int id = 0;
  const SensorDescriptor* sensor = nullptr;  ///< nullptr: the agent has no sensor
  /// Loading for a design (load_scenario_for_design): designed gains may be absent.
  bool gains_optional = false;
  std::string kind;                 ///< the agent's kind name
  const spec::Node& kind_node;      ///< the `algorithm:` entry (or the agent map), for errors about the kind
  std::string kind_path;            ///< its key path
  bool listing = false;

  /// m_i: the agent's stacked measurement size (0 without a sensor).
  int measurement_size() const { return sensor ? sensor->output_size() : 0; }
  /// N, from the topology (the agents after this one are not parsed yet).
  int agent_count() const { return static_cast<int>(scenario.topology.adjacency.rows()); }
  /// The plant spec, if the plant is of kind `plant_kind`; else a
  /// ScenarioError at the `algorithm:` entry:
  /// "algorithm '<kind>' needs plant.model <plant_kind>, got '<model>'".
  template <class T>
  const T& plant(const std::string& plant_kind) const {
    if (const T* p = detail::plant_spec<T>(scenario, listing, plant_kind)) return *p;
    fail("algorithm '" + kind + "' needs plant.model " + plant_kind + ", got '" + scenario.plant.model + "'");
  }
  [[noreturn]] void fail(const std::string& reason) const { spec::fail(kind_node, kind_path, reason); }
};

template <class Spec>
struct AgentKind {
  std::string name;
  std::string summary;  ///< one line: what it runs (equations)
  /// The one field list of its section `agents[k].<name>`: keys, reading,
  /// canonical YAML, comparison, `resbed kinds` and the keys a gains file
  /// (`section: <name>`) may set all come from it (spec/archive.hpp).
  std::function<void(spec::Archive&, Spec&, const AgentParseContext&)> fields;
  /// Optional: after reading, the checks across fields (errors at their keys
  /// through `at`, or at the kind with ctx.fail) and the members the fields imply.
  std::function<void(Spec&, const AgentParseContext&, const spec::FieldOrigins& at)> validate;
  bool needs_sensor = true;            ///< false: no sensor, no measurement link
  bool section_required = true;        ///< false: the section may be left out (all defaults)
  /// record()'s first n_x entries estimate the plant's compared state (mse metrics).
  bool estimates_plant_state = true;
  bool is_default = false;             ///< the kind of an agent without `algorithm:`
  std::function<int(const Spec&, const AgentParseContext&)> record_size;
  std::function<std::unique_ptr<AgentAlgorithm>(const Spec&, const AgentSetup&)> make;
  /// Its continuous-time law for `resbed reference` (continuous_law.hpp);
  /// empty: the kind has none, and a reference of a scenario that uses it is
  /// refused naming the kind.
  std::function<std::unique_ptr<ContinuousLaw>(const Spec&, const AgentSetup&)> continuous;
};

// ----------------------------------------------------------------- designs

/// What a design kind's field list may know: the scenario loaded for the
/// design (agents and plant parsed). While listing there is no scenario.
struct DesignParseContext {
  const Scenario& scenario;    ///< loaded for the design (agents and plant parsed)
  std::string kind;
  const spec::Node& kind_node; ///< `design.kind`
  bool listing = false;

  /// The plant spec, if the plant is of kind `plant_kind`; else a
  /// ScenarioError at design.kind: "design kind '<kind>' needs plant.model <plant_kind>, got '<model>'".
  template <class T>
  const T& plant(const std::string& plant_kind) const {
    if (const T* p = detail::plant_spec<T>(scenario, listing, plant_kind)) return *p;
    fail("design kind '" + kind + "' needs plant.model " + plant_kind + ", got '" + scenario.plant.model + "'");
  }
  [[noreturn]] void fail(const std::string& reason) const { spec::fail(kind_node, "design.kind", reason); }
};

template <class Spec>
struct DesignKind {
  std::string name;
  std::string summary;  ///< one line: which theorem's LMIs
  /// The one field list of `design:` (besides `kind`) (spec/archive.hpp).
  std::function<void(spec::Archive&, Spec&, const DesignParseContext&)> fields;
  /// Optional: after reading, the checks across fields and the members the fields imply.
  std::function<void(Spec&, const DesignParseContext&, const spec::FieldOrigins& at)> validate;
  /// Solves and verifies the design; never throws for an infeasible problem.
  std::function<DesignOutcome(const Scenario&, const Spec&)> run;
};

// ----------------------------------------------------------------- attacks

/// What an attack kind's field list may know: the scenario as parsed so far
/// (timing, topology, the plant with its descriptor, the agents) and the
/// attack's shared keys (name, links, channels, activation), read before the
/// kind's own. While listing there is no scenario and the shared keys are empty.
struct AttackParseContext {
  const Scenario& scenario;
  const AttackSpec& attack;
  bool listing = false;
};

/// An attack kind: besides the shared keys (name, kind, links, channels and
/// the activation keys it takes), its own field list; its factory builds the
/// pure transform (attack.hpp), its optional continuous form acts in
/// `resbed reference` (continuous_attack.hpp).
template <class Spec>
struct AttackKind {
  std::string name;
  std::string summary;  ///< one line: what it does to a sample
  /// The one field list of its own keys in `attacks[k]` (spec/archive.hpp).
  std::function<void(spec::Archive&, Spec&, const AttackParseContext&)> fields;
  /// Optional: after reading, the checks across fields and the members the fields imply.
  std::function<void(Spec&, const AttackParseContext&, const spec::FieldOrigins& at)> validate;
  /// The activation keys it takes (at most one of them in a scenario; none: always active).
  std::vector<ActivationSpec::Mode> activations{ActivationSpec::Mode::kIntervals, ActivationSpec::Mode::kFrom};
  /// The kinds of link it may target (empty: any), and the sentence that says
  /// so when a selector picks another ("an actuator fault targets actuation links only").
  std::vector<LinkKind> link_kinds;
  std::string link_kinds_reason;
  /// Non-empty: `channels` is required, for this reason ("a sparse attack acts on a fixed subset of channels").
  std::string channels_required;
  std::function<std::unique_ptr<Attack>(const Spec&, const AttackSetup&)> make;
  /// An outsider (rogue_participant): not a transform of the middlebox but
  /// a separate program the launcher starts on the run's domain; it has no
  /// factory (`make` stays empty) and the middlebox skips it.
  bool outsider = false;
  /// Its continuous-time form for `resbed reference`; empty: none, and a
  /// reference of a scenario that uses it is refused naming the attack.
  std::function<std::unique_ptr<ContinuousAttack>(const Spec&, const AttackSetup&)> continuous;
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

/// A kind's field list on its erased spec: reading a section (`extra_keys`:
/// keys of the section its caller reads, such as plant.model), and running
/// it on a copy of a spec (writing, comparing).
template <class Ctx>
struct KindFields {
  spec::FieldInfo schema;         ///< listed once, at registration
  std::vector<std::string> keys;  ///< the schema's keys
  std::function<AnySpec(const spec::Node& section, const std::string& path, const Ctx&,
                        const std::vector<std::string>& extra_keys)>
      read;
  std::function<void(spec::Archive&, const AnySpec&, const Ctx&)> visit;
};

struct PlantKindEntry {
  std::string name, summary;
  std::string origin;  ///< "built-in", or the path of the plugin that registered it
  KindFields<PlantParseContext> fields;
  std::function<PlantDescriptor(const AnySpec&)> describe;
  std::function<std::shared_ptr<const PlantModel>(const AnySpec&, const PlantSetup&)> make_model;
};

struct AgentKindEntry {
  std::string name, summary;
  std::string origin;  ///< "built-in", or the path of the plugin that registered it
  KindFields<AgentParseContext> fields;
  std::vector<std::string> gain_keys;  ///< the fields a gains file may set
  bool needs_sensor = true, section_required = true, estimates_plant_state = true, is_default = false;
  std::function<int(const AnySpec&, const AgentParseContext&)> record_size;
  std::function<std::unique_ptr<AgentAlgorithm>(const AnySpec&, const AgentSetup&)> make;
  std::function<std::unique_ptr<ContinuousLaw>(const AnySpec&, const AgentSetup&)> continuous;  ///< empty: none
};

struct DesignKindEntry {
  std::string name, summary;
  std::string origin;  ///< "built-in", or the path of the plugin that registered it
  KindFields<DesignParseContext> fields;
  std::function<DesignOutcome(const Scenario&, const AnySpec&)> run;
};

struct AttackKindEntry {
  std::string name, summary;
  std::string origin;  ///< "built-in", or the path of the plugin that registered it
  KindFields<AttackParseContext> fields;
  std::vector<ActivationSpec::Mode> activations;
  std::vector<LinkKind> link_kinds;
  std::string link_kinds_reason, channels_required;
  bool outsider = false;  ///< AttackKind::outsider: no factory, the launcher starts it as its own program
  std::function<std::unique_ptr<Attack>(const AnySpec&, const AttackSetup&)> make;
  std::function<std::unique_ptr<ContinuousAttack>(const AnySpec&, const AttackSetup&)> continuous;  ///< empty: none
};

/// The contexts of a loaded scenario's kinds, for writing and comparing.
PlantParseContext plant_context(const Scenario& sc);
AgentParseContext agent_context(const Scenario& sc, const AgentSpec& agent);
DesignParseContext design_context(const Scenario& sc);
AttackParseContext attack_context(const Scenario& sc, const AttackSpec& attack);
/// The contexts a field list is listed with (no scenario).
AgentParseContext agent_listing_context(const std::string& kind);
DesignParseContext design_listing_context(const std::string& kind);
AttackParseContext attack_listing_context();

class Registry {
 public:
  template <class Spec>
  void add_plant(PlantKind<Spec> k) {
    PlantKindEntry e;
    e.name = k.name;
    e.summary = k.summary;
    e.fields = erase<Spec>(k.name, k.fields, k.validate, PlantParseContext{}, [](const PlantParseContext&) { return false; });
    e.describe = [f = k.describe](const AnySpec& s) { return f(s.as<Spec>()); };
    e.make_model = [f = k.make_model](const AnySpec& s, const PlantSetup& p) { return f(s.as<Spec>(), p); };
    insert(plants_, std::move(e), "plant kind");
  }
  template <class Spec>
  void add_agent(AgentKind<Spec> k) {
    AgentKindEntry e;
    e.name = k.name;
    e.summary = k.summary;
    e.fields = erase<Spec>(k.name, k.fields, k.validate, agent_listing_context(k.name),
                           [](const AgentParseContext& c) { return c.gains_optional; });
    e.gain_keys = e.fields.schema.gain_keys();
    e.needs_sensor = k.needs_sensor;
    e.section_required = k.section_required;
    e.estimates_plant_state = k.estimates_plant_state;
    e.is_default = k.is_default;
    e.record_size = [f = k.record_size](const AnySpec& s, const AgentParseContext& c) { return f(s.as<Spec>(), c); };
    e.make = [f = k.make](const AnySpec& s, const AgentSetup& a) { return f(s.as<Spec>(), a); };
    if (k.continuous)
      e.continuous = [f = k.continuous](const AnySpec& s, const AgentSetup& a) { return f(s.as<Spec>(), a); };
    insert(agents_, std::move(e), "agent kind");
  }
  template <class Spec>
  void add_design(DesignKind<Spec> k) {
    DesignKindEntry e;
    e.name = k.name;
    e.summary = k.summary;
    e.fields = erase<Spec>(k.name, k.fields, k.validate, design_listing_context(k.name),
                           [](const DesignParseContext&) { return false; });
    e.run = [f = k.run](const Scenario& sc, const AnySpec& s) { return f(sc, s.as<Spec>()); };
    insert(designs_, std::move(e), "design kind");
  }
  template <class Spec>
  void add_attack(AttackKind<Spec> k) {
    AttackKindEntry e;
    e.name = k.name;
    e.summary = k.summary;
    if (!k.make && !k.outsider) throw Error("registry: attack kind '" + k.name + "' has no factory");
    if (k.make && k.outsider) throw Error("registry: attack kind '" + k.name + "' is an outsider with a factory");
    e.fields = erase<Spec>(k.name, k.fields, k.validate, attack_listing_context(),
                           [](const AttackParseContext&) { return false; });
    e.activations = k.activations;
    e.link_kinds = k.link_kinds;
    e.link_kinds_reason = k.link_kinds_reason;
    e.channels_required = k.channels_required;
    e.outsider = k.outsider;
    if (k.make) e.make = [f = k.make](const AnySpec& s, const AttackSetup& a) { return f(s.as<Spec>(), a); };
    if (k.continuous)
      e.continuous = [f = k.continuous](const AnySpec& s, const AttackSetup& a) { return f(s.as<Spec>(), a); };
    insert(attacks_, std::move(e), "attack kind");
  }
  void add_summary_section(SummarySection section);

  /// The origin the kinds registered from now on get ("built-in" until a
  /// plugin loader sets a plugin's path, plugin.hpp).
  void set_origin(std::string origin) { origin_ = std::move(origin); }
  /// Keeps a plugin's library loaded as long as the registry (its kinds' code).
  void keep(std::shared_ptr<PluginLibrary> library, LoadedPlugin loaded);
  /// The plugins loaded into this registry, in loading order.
  const std::vector<LoadedPlugin>& plugins() const;

  /// nullptr if not registered.
  const PlantKindEntry* plant(const std::string& name) const { return find(plants_, name); }
  const AgentKindEntry* agent(const std::string& name) const { return find(agents_, name); }
  const DesignKindEntry* design(const std::string& name) const { return find(designs_, name); }
  const AttackKindEntry* attack(const std::string& name) const { return find(attacks_, name); }
  /// The kind of an agent without `algorithm:` (nullptr: none registered).
  const AgentKindEntry* default_agent() const;

  /// Names in registration order.
  std::vector<std::string> plant_kinds() const { return names(plants_); }
  std::vector<std::string> agent_kinds() const { return names(agents_); }
  std::vector<std::string> design_kinds() const { return names(designs_); }
  std::vector<std::string> attack_kinds() const { return names(attacks_); }
  const std::vector<SummarySection>& summary_sections() const { return sections_; }

 private:
  /// A kind's field list, listed now (without a scenario) and erased.
  template <class Spec, class Ctx, class Fields, class Validate, class Designing>
  static KindFields<Ctx> erase(const std::string& name, Fields fields, Validate validate, const Ctx& listing,
                               Designing designing) {
    if (!fields) throw Error("registry: kind '" + name + "' has no field list");
    KindFields<Ctx> out;
    try {
      spec::SchemaArchive a;
      Spec probe{};
      fields(a, probe, listing);
      out.schema = a.schema();
    } catch (const std::exception& e) {
      throw Error("registry: kind '" + name + "': listing its fields failed: " + e.what());
    }
    out.keys = out.schema.keys();
    out.read = [fields, validate, designing, schema = out.schema](const spec::Node& n, const std::string& path,
                                                                   const Ctx& c, const std::vector<std::string>& extra) {
      spec::ReadArchive a(n, path, schema, designing(c), extra);
      Spec s{};
      fields(a, s, c);
      if (validate) validate(s, c, a.origins());
      return AnySpec(std::move(s));
    };
    out.visit = [fields](spec::Archive& a, const AnySpec& s, const Ctx& c) {
      Spec copy = s.as<Spec>();
      fields(a, copy, c);
    };
    return out;
  }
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
    if (const Entry* taken = find(v, e.name))
      throw Error(std::string("registry: ") + what + " '" + e.name + "' registered twice (first by " + taken->origin + ")");
    e.origin = origin_;
    v.push_back(std::move(e));
  }

  // Declared first, destroyed last: the entries below hold the plugins' code.
  std::vector<std::shared_ptr<PluginLibrary>> libraries_;
  std::vector<LoadedPlugin> loaded_;
  std::string origin_ = "built-in";
  std::vector<PlantKindEntry> plants_;
  std::vector<AgentKindEntry> agents_;
  std::vector<DesignKindEntry> designs_;
  std::vector<AttackKindEntry> attacks_;
  std::vector<SummarySection> sections_;
};

/// The process-wide registry (filled by the mains before anything reads a scenario).
Registry& registry();

}  // namespace resbed
