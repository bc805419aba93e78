/// @file loader.cpp
/// The scenario loader: YAML tree -> validated Scenario. The generic parts
/// (timing, topology, agents' ids and actuations, attacks, recording,
/// lockstep, metrics) are read here and in the other files of this folder;
/// the plant, each agent's algorithm section and the design are read by
/// their kinds (registry.hpp). Every problem becomes a
/// ScenarioError(file, line, key.path, reason) naming the offending node.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include "loader_parts.hpp"
#include "resbed/registry.hpp"
#include "resbed/spec/limits.hpp"
#include "resbed/spec/reader.hpp"

namespace resbed {

using namespace spec;

namespace {

constexpr double kDesignMagnitude = 1e100;

/// "[2, 1]" of channel sizes.
std::string sizes_text(const std::vector<int>& sizes) {
  std::string t = "[";
  for (std::size_t i = 0; i < sizes.size(); ++i) t += (i ? ", " : "") + std::to_string(sizes[i]);
  return t + "]";
}

/// `plant.agents_model: {model: <kind>, ...}`: the model the agents are
/// designed with, read by its kind's field list; its inputs and sensors must
/// be the plant's (what the agents expect is what the plant delivers).
void parse_agents_model(const Node& n, const Node& plant_node, const PlantParseContext& ctx, PlantSpec& plant) {
  if (!n.is_map()) fail(n, "plant.agents_model", "expected a map {model: <plant kind>, ...}, got " + n.describe());
  const Node* mn = n.find("model");
  if (mn == nullptr) fail(n, "plant.agents_model.model", "missing required key 'model'");
  plant.agents_model = nonempty_text(*mn, "plant.agents_model.model");
  const Registry& reg = registry();
  const PlantKindEntry* kind = reg.plant(plant.agents_model);
  if (kind == nullptr || plant.agents_model == plant.model)
    fail(*mn, "plant.agents_model.model",
         "expected a plant kind other than the plant's own, got '" + printable(plant.agents_model) + "'" +
             suggestion(plant.agents_model, reg.plant_kinds()) + " (supported: " + join(reg.plant_kinds()) + ")");
  plant.agents_model_spec = kind->fields.read(n, "plant.agents_model", ctx, {"model"});
  const PlantDescriptor d = kind->describe(plant.agents_model_spec);
  // Reported at the plant's own sensors/inputs, where the scenario says what the plant delivers.
  const Node* sensors = plant_node.find("sensors");
  const Node* inputs = plant_node.find("inputs");
  if (d.input_channel_sizes != plant.descriptor.input_channel_sizes)
    fail(inputs ? *inputs : n, inputs ? "plant.inputs" : "plant.agents_model", "plant.agents_model's input channels have sizes " + sizes_text(d.input_channel_sizes) +
                                      ", the plant's " + sizes_text(plant.descriptor.input_channel_sizes));
  for (const SensorDescriptor& s : plant.descriptor.sensors) {
    const SensorDescriptor* expected = d.sensor_of(s.agent);
    if (expected == nullptr || expected->channel_sizes != s.channel_sizes)
      fail(sensors ? *sensors : n, sensors ? "plant.sensors" : "plant.agents_model",
           "agent " + std::to_string(s.agent) + " expects channels of sizes " +
               (expected ? sizes_text(expected->channel_sizes) : std::string("[] (no sensor)")) +
               " (its sensor in plant.agents_model), the plant's sensors give it " + sizes_text(s.channel_sizes));
  }
  for (const SensorDescriptor& s : d.sensors)
    if (plant.descriptor.sensor_of(s.agent) == nullptr)
      fail(sensors ? *sensors : n, sensors ? "plant.sensors" : "plant.agents_model", "agent " + std::to_string(s.agent) + " expects a sensor of sizes " +
                                        sizes_text(s.channel_sizes) + ", the plant has none for it");
}

void parse_plant(const Node& n, const PlantParseContext& ctx, PlantSpec& plant) {
  if (n.is_null()) fail(n, "plant", "expected a map, got nothing (null)");
  if (!n.is_map()) fail(n, "plant", "expected a map, got " + n.describe());
  const Node* mn = n.find("model");
  if (mn == nullptr) fail(n, "plant.model", "missing required key 'model'");
  plant.model = nonempty_text(*mn, "plant.model");
  const Registry& reg = registry();
  const PlantKindEntry* kind = reg.plant(plant.model);
  if (kind == nullptr)
    fail(*mn, "plant.model",
         "unknown plant model '" + printable(plant.model) + "'" + suggestion(plant.model, reg.plant_kinds()) +
             " (supported: " + join(reg.plant_kinds()) + ")");
  plant.spec = kind->fields.read(n, "plant", ctx, {"model", "integrator", "agents_model"});
  if (const Node* in = n.find("integrator")) parse_integrator(*in, "plant.integrator", plant.integrator);
  plant.descriptor = kind->describe(plant.spec);
  if (const Node* am = n.find("agents_model")) parse_agents_model(*am, n, ctx, plant);
}

/// The agent map's keys: id, algorithm (and its deprecated spelling
/// estimator), every agent kind's section, actuations.
std::vector<std::string> agent_keys() {
  std::vector<std::string> keys{"id", "algorithm", "estimator"};
  for (const std::string& k : registry().agent_kinds()) keys.push_back(k);
  keys.push_back("actuations");
  return keys;
}

void parse_actuations(const MapReader& ar, const PlantDescriptor& plant, std::map<int, int>& channel_owner,
                      AgentSpec& agent) {
  const Node* acts = ar.opt("actuations");
  if (acts == nullptr) return;
  seq(*acts, ar.path("actuations"), true);
  const int channels = static_cast<int>(plant.input_channel_sizes.size());
  for (size_t c = 0; c < acts->items.size(); ++c) {
    const std::string cp = index(ar.path("actuations"), c);
    MapReader cr(acts->items[c], cp, {"channel", "nominal"});
    if (acts->items[c].is_null()) fail(acts->items[c], cp, "expected a map, got nothing (null)");
    const Node& chn = cr.req("channel");
    const long long ch = integer(chn, cr.path("channel"));
    if (channels == 0) fail(chn, cr.path("channel"), "the plant has no inputs (no actuation channels)");
    if (ch < 0 || ch >= channels)
      fail(chn, cr.path("channel"),
           "input channel must be in 0.." + std::to_string(channels - 1) + " (n_u = " + std::to_string(channels) +
               " input channels), got " + std::to_string(ch));
    if (auto it = channel_owner.find(static_cast<int>(ch)); it != channel_owner.end())
      fail(chn, cr.path("channel"),
           "input channel " + std::to_string(ch) + " is already driven by agent " + std::to_string(it->second));
    channel_owner[static_cast<int>(ch)] = agent.id;
    ActuationSpec act;
    act.channel = static_cast<int>(ch);
    const int size = plant.input_channel_sizes[static_cast<size_t>(ch)];
    act.nominal = cr.vector_or_zero("nominal", size,
                                    size == 1 ? "one input channel"
                                              : "input channel " + std::to_string(ch) + " has " + std::to_string(size) + " entries");
    agent.actuations.push_back(std::move(act));
  }
  std::sort(agent.actuations.begin(), agent.actuations.end(),
            [](const ActuationSpec& a, const ActuationSpec& b) { return a.channel < b.channel; });
}

void parse_agents(const Node* defaults, const Node& list, bool gains_optional, Scenario& sc) {
  const int N = static_cast<int>(sc.topology.adjacency.rows());
  const Registry& reg = registry();
  const std::vector<std::string> keys = agent_keys();
  Node def;  // null: no defaults
  if (defaults != nullptr) {
    MapReader dr(*defaults, "agent_defaults", keys);
    if (const Node* id = dr.opt("id")) fail(*id, "agent_defaults.id", "an agent id cannot have a default");
    // A section that is not a map would be replaced by the agent's own map
    // in the merge, without a word: reject it here.
    for (const std::string& k : reg.agent_kinds())
      if (const Node* v = dr.opt(k); v && !v->is_map())
        fail(*v, dr.path(k), "expected a map, got " + v->describe());
    if (const Node* v = dr.opt("actuations"); v && !v->is_seq())
      fail(*v, dr.path("actuations"), "expected a list, got " + v->describe());
    def = *defaults;
  }
  seq(list, "agents");
  if (static_cast<int>(list.items.size()) != N)
    fail(list, "agents", "expected " + std::to_string(N) + " agents (N from topology), got " + std::to_string(list.items.size()));
  std::map<int, size_t> seen;
  std::map<int, int> channel_owner;
  for (size_t k = 0; k < list.items.size(); ++k) {
    const std::string ap = index("agents", k);
    const Node& raw = list.items[k];
    if (!raw.is_map()) fail(raw, ap, "expected a map, got " + raw.describe());
    const Node merged = def.is_map() ? deep_merge(def, raw) : raw;
    MapReader ar(merged, ap, keys);
    AgentSpec agent;
    const Node& idn = ar.req("id");
    const long long id = integer(idn, ar.path("id"));
    if (id < 1 || id > N)
      fail(idn, ar.path("id"), "agent id must be in 1.." + std::to_string(N) + " (N from topology), got " + std::to_string(id));
    if (auto it = seen.find(static_cast<int>(id)); it != seen.end())
      fail(idn, ar.path("id"), "duplicate agent id " + std::to_string(id) + " (also agents[" + std::to_string(it->second) + "])");
    seen[static_cast<int>(id)] = k;
    agent.id = static_cast<int>(id);

    // The kind, and no section of another kind. `estimator:` is the
    // deprecated spelling of `algorithm:` (controllers and leaders are no estimators).
    const Node* en = ar.opt("algorithm");
    std::string kind_key = "algorithm";
    if (const Node* old = ar.opt("estimator")) {
      if (en != nullptr)
        fail(*old, ar.path("estimator"),
             "give either algorithm (line " + std::to_string(en->line) + ") or its deprecated spelling estimator, not both");
      sc.warnings.push_back({old->file, old->line, ar.path("estimator"),
                             "'estimator' is the deprecated spelling of 'algorithm'; write algorithm: " +
                                 printable(old->scalar)});
      en = old;
      kind_key = "estimator";
    }
    const std::string kind_path = ar.path(kind_key);
    const AgentKindEntry* kind = en ? nullptr : reg.default_agent();
    if (en != nullptr) {
      agent.algorithm = nonempty_text(*en, kind_path);
      kind = reg.agent(agent.algorithm);
      if (kind == nullptr)
        fail(*en, kind_path,
             "unknown algorithm '" + printable(agent.algorithm) + "'" + suggestion(agent.algorithm, reg.agent_kinds()) +
                 " (supported: " + join(reg.agent_kinds()) + ")");
    } else if (kind == nullptr) {
      fail(merged, kind_path, "missing required key 'algorithm'");
    } else {
      agent.algorithm = kind->name;
    }
    for (const std::string& other : reg.agent_kinds())
      if (other != agent.algorithm)
        if (const Node* o = ar.opt(other))
          fail(*o, ar.path(other), "section '" + other + "' does not belong to algorithm '" + agent.algorithm + "'");

    // Its sensor.
    const SensorDescriptor* sensor = sc.plant.descriptor.sensor_of(agent.id);
    const Node& kind_node = en ? *en : merged;
    if (kind->needs_sensor && sensor == nullptr)
      fail(kind_node, kind_path,
           "algorithm '" + agent.algorithm + "' needs a sensor, but plant model '" + sc.plant.model +
               "' has none for agent " + std::to_string(agent.id));
    if (!kind->needs_sensor && sensor != nullptr)
      fail(kind_node, kind_path,
           "algorithm '" + agent.algorithm + "' takes no measurements, but plant model '" + sc.plant.model +
               "' has a sensor for agent " + std::to_string(agent.id));

    // Its section, read by the kind's field list.
    const Node* sec = ar.opt(agent.algorithm);
    if (sec == nullptr && kind->section_required) ar.req(agent.algorithm);
    if (sec != nullptr && sec->is_null() && kind->section_required)
      fail(*sec, ar.path(agent.algorithm), "expected a map, got nothing (null)");
    Node absent;  // an absent optional section: all defaults, errors at the agent
    absent.file = merged.file;
    absent.line = merged.line;
    const AgentParseContext ctx{sc, agent.id, sensor, gains_optional, agent.algorithm, kind_node, kind_path};
    agent.spec = kind->fields.read(sec ? *sec : absent, ar.path(agent.algorithm), ctx, {});
    agent.record_size = kind->record_size(agent.spec, ctx);

    parse_actuations(ar, sc.plant.descriptor, channel_owner, agent);
    sc.agents.push_back(std::move(agent));
  }
  std::sort(sc.agents.begin(), sc.agents.end(), [](const AgentSpec& a, const AgentSpec& b) { return a.id < b.id; });
}

/// The numbers of a design: section enter the LMI data in products (Theta I
/// + P A, ...): beyond 1e100 in magnitude such a product is no longer a
/// finite double and the solver could only say "non-finite data" without
/// naming the key. Such a number is rejected here, at its key.
void check_design_magnitudes(const Node& n, const std::string& path) {
  if (n.is_plain_scalar()) {
    double v = 0.0;
    const std::string& s = n.scalar;
    const char* begin = s.data() + (!s.empty() && s[0] == '+' ? 1 : 0);
    const auto res = std::from_chars(begin, s.data() + s.size(), v);
    if (res.ec == std::errc() && res.ptr == s.data() + s.size() && std::isfinite(v) && std::abs(v) > kDesignMagnitude)
      fail(n, path, "must be at most " + fmt(kDesignMagnitude) + " in magnitude (the design's LMI data must stay finite), got " +
                        fmt(v));
    return;
  }
  for (std::size_t i = 0; i < n.items.size(); ++i) check_design_magnitudes(n.items[i], index(path, i));
  for (std::size_t i = 0; i < n.keys.size(); ++i) check_design_magnitudes(n.values[i], child(path, n.keys[i]));
}

void parse_design(const Node* n, Scenario& sc) {
  // `design: ~` is no design: a scenario that extends a base drops the base's
  // (e.g. for agents of another kind than the design's).
  if (n == nullptr || n->is_null()) return;
  if (!n->is_map()) fail(*n, "design", "expected a map, got " + n->describe());
  const Node* kn = n->find("kind");
  if (kn == nullptr) fail(*n, "design.kind", "missing required key 'kind'");
  DesignSpec d;
  d.kind = nonempty_text(*kn, "design.kind");
  const Registry& reg = registry();
  const DesignKindEntry* kind = reg.design(d.kind);
  if (kind == nullptr)
    fail(*kn, "design.kind",
         "unknown design kind '" + printable(d.kind) + "'" + suggestion(d.kind, reg.design_kinds()) + " (supported: " +
             join(reg.design_kinds()) + ")");
  std::vector<std::string> allowed{"kind"};
  allowed.insert(allowed.end(), kind->fields.keys.begin(), kind->fields.keys.end());
  const MapReader unknown_keys_first(*n, "design", allowed);  // a misspelt key is reported as such
  check_design_magnitudes(*n, "design");
  d.spec = kind->fields.read(*n, "design", DesignParseContext{sc, d.kind, *kn}, {"kind"});
  d.file = n->file;
  d.line = n->line;
  sc.design = std::move(d);
}

void parse_timing(const MapReader& top, Scenario& sc) {
  const Node& dn = top.req("duration");
  sc.duration = positive(dn, "duration");
  const Node& stn = top.req("step");
  sc.step = positive(stn, "step");
  if (sc.step > sc.duration) fail(stn, "step", "step " + fmt(sc.step) + " exceeds duration " + fmt(sc.duration));
  const double ratio = sc.duration / sc.step;
  const double k = std::round(ratio);
  if (std::abs(k * sc.step - sc.duration) > 1e-9 * sc.duration)
    fail(dn, "duration", "duration " + fmt(sc.duration) + " is not a whole multiple of step " + fmt(sc.step) +
                             " (ratio " + fmt(ratio) + ")");
  if (k + 1.0 > static_cast<double>(std::numeric_limits<uint32_t>::max()))
    fail(dn, "duration", "too many steps (" + fmt(k) + "); at most 2^32 - 2");
}

/// DDS Security of the run (docs/security.md): the launcher makes the
/// material, every process configures its vendor's plugins from it. Read
/// before the attacks: a rogue_participant's `expect` depends on it.
void parse_security(const MapReader& top, Scenario& sc) {
  if (const Node* s = top.opt("security")) {
    MapReader sr(*s, "security", {"mode", "mixed_vendors", "authentication_attempts"});
    const std::string mode = sr.choice_or("mode", {"none", "sign", "encrypt"}, "none", "security mode");
    sc.security.mode = *parse_security_mode(mode);
    sc.security.attempt_mixed_vendors =
        sr.choice_or("mixed_vendors", {"refuse", "attempt"}, "refuse", "mixed_vendors policy") == "attempt";
    sc.security.authentication_attempts = static_cast<int>(
        sr.integer_in("authentication_attempts", 1, SecuritySpec::kMaxAuthenticationAttempts,
                      SecuritySpec::kDefaultAuthenticationAttempts));
  }
}

void parse_run_settings(const MapReader& top, Scenario& sc) {
  if (const Node* r = top.opt("recording")) {
    MapReader rr(*r, "recording", {"every"});
    sc.recording.every = static_cast<int>(rr.integer_in("every", 1, std::numeric_limits<int>::max(), 1));
  }
  if (const Node* l = top.opt("lockstep")) {
    MapReader lr(*l, "lockstep", {"step_timeout", "discovery_timeout"});
    // The timeouts become millisecond counts and wall-clock deadlines: an
    // hour per step (ten minutes for discovery) is the most that is not a hang.
    auto timeout = [&](const char* key, double fallback, double max) {
      const Node* v = lr.opt(key);
      if (v == nullptr) return fallback;
      const double t = number(*v, lr.path(key));
      if (!(t > 0.0 && t <= max)) fail(*v, lr.path(key), "must be in (0, " + fmt(max) + "] s, got " + fmt(t));
      return t;
    };
    sc.lockstep.step_timeout_s = timeout("step_timeout", sc.lockstep.step_timeout_s, limits::kStepTimeoutSeconds);
    sc.lockstep.discovery_timeout_s =
        timeout("discovery_timeout", sc.lockstep.discovery_timeout_s, limits::kDiscoveryTimeoutSeconds);
  }
  if (const Node* m = top.opt("metrics")) {
    MapReader mr(*m, "metrics", {"windows"});
    if (const Node* w = mr.opt("windows")) {
      if (!w->is_map() && !w->is_null()) fail(*w, "metrics.windows", "expected a map {name: [start, end]}, got " + w->describe());
      for (size_t i = 0; i < w->keys.size(); ++i) {
        const std::string wp = child("metrics.windows", printable(w->keys[i], limits::kNameBytes));
        require_identifier(w->keys[i], w->values[i], wp);  // a window name is written to summary.json
        const auto iv = interval(w->values[i], wp);
        sc.metric_windows.push_back({w->keys[i], iv.first, iv.second});
      }
    }
  }
}

/// `plugins:`: loaded before anything else is parsed, each relative to the
/// file that names it; a plugin that cannot be used fails at its entry.
void load_plugins(const Node* n, const std::string& source, Scenario& sc) {
  if (n != nullptr) {
    const Node& list = seq(*n, "plugins", true);
    for (size_t i = 0; i < list.items.size(); ++i) {
      const std::string pp = index("plugins", i);
      const Node& item = list.items[i];
      const std::string path = loader::referenced_path(item, pp, item.file.empty() ? source : item.file);
      try {
        load_plugin(registry(), path);
      } catch (const PluginError& e) {
        fail(item, pp, e.what());
      }
    }
  }
  for (const LoadedPlugin& p : registry().plugins()) sc.plugins.push_back(p.path);
}

Scenario build(const Node& root, const std::string& source, bool gains_optional = false) {
  if (!root.is_map()) fail(root, "", "a scenario must be a YAML map of top-level keys, got " + root.describe());
  MapReader top(root, "", {"name", "description", "duration", "step", "seed", "plant", "topology", "agent_defaults",
                           "agents", "attacks", "recording", "lockstep", "metrics", "design", "network", "hosts",
                           "deployment", "security", "plugins"});
  Scenario sc;
  sc.source_file = source;
  load_plugins(top.opt("plugins"), source, sc);
  sc.name = identifier(top.req("name"), "name");
  if (const Node* d = top.opt("description")) sc.description = text(*d, "description");
  parse_timing(top, sc);
  sc.seed = unsigned64(top.req("seed"), "seed");
  sc.topology.adjacency = loader::parse_topology(top.req("topology"));
  const int N = static_cast<int>(sc.topology.adjacency.rows());
  parse_plant(top.req("plant"), PlantParseContext{N, sc.step}, sc.plant);
  parse_agents(top.opt("agent_defaults"), top.req("agents"), gains_optional, sc);
  parse_security(top, sc);
  loader::parse_attacks(top.opt("attacks"), sc);
  parse_run_settings(top, sc);
  parse_design(top.opt("design"), sc);
  loader::parse_deployment(top.opt("network"), top.opt("hosts"), top.opt("deployment"), sc);
  return sc;
}

}  // namespace

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  Node root = loader::merged_tree(path, overrides);
  loader::apply_gains_file(root, path);
  return build(root, path);
}

std::optional<std::string> missing_gains_file(const std::string& path, const std::vector<std::string>& overrides) {
  const Node root = loader::merged_tree(path, overrides);
  const Node* gf = root.is_map() ? root.find("gains_file") : nullptr;
  if (gf == nullptr) return std::nullopt;
  // A value that is no usable path is reported here, as by load_scenario().
  const std::string gpath = loader::referenced_path(*gf, "gains_file", gf->file.empty() ? path : gf->file);
  std::error_code ec;
  const bool exists = std::filesystem::symlink_status(gpath, ec).type() != std::filesystem::file_type::not_found;
  if (exists || (ec && ec != std::errc::no_such_file_or_directory)) return std::nullopt;
  return gpath;
}

Scenario load_scenario_for_design(const std::string& path, const std::vector<std::string>& overrides) {
  Node root = loader::merged_tree(path, overrides);
  loader::remove_key(root, "gains_file");
  return build(root, path, /*gains_optional=*/true);
}

spec::Node scenario_tree(const std::string& path, const std::vector<std::string>& overrides) {
  return loader::merged_tree(path, overrides);
}

std::string resolved_scenario_yaml(const std::string& path, const std::vector<std::string>& overrides) {
  const Scenario sc = load_scenario(path, overrides);
  std::string out = "# resolved scenario (canonical form, every default explicit)\n# source: " + path + "\n";
  for (const auto& o : overrides) out += "# --set " + o + "\n";
  return out + scenario_to_yaml(sc);
}

}  // namespace resbed
