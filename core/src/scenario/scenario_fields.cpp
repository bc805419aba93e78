/// @file scenario_fields.cpp
/// scenario_differences() (scenario.hpp): a loaded Scenario flattened into
/// (key path, value) pairs, field by field. The kinds' specs are flattened
/// by their own field lists (registry.hpp); the generic parts, which keep
/// their hand-written readers and writers (loader.cpp, scenario_writer.cpp),
/// are listed here member by member, so that nothing a process reads can be
/// lost between a scenario and its written form unnoticed.
#include "resbed/errors.hpp"
#include "resbed/registry.hpp"
#include "resbed/spec/archives.hpp"

namespace resbed {

namespace {

using spec::Archive;

/// A list of strings: each item the string itself.
void strings(Archive& a, const std::string& key, std::vector<std::string>& v) {
  a.visit_list(key, v, [](Archive& a, std::string& s, std::size_t) { a.visit("", s); });
}

void descriptor_fields(Archive& a, PlantDescriptor& d) {
  strings(a, "state_names", d.state_names);
  a.visit("compared_state_size", d.compared_state_size);
  a.visit("input_channel_sizes", d.input_channel_sizes);
  a.visit_list("sensors", d.sensors, [](Archive& a, SensorDescriptor& s, std::size_t) {
    a.visit("agent", s.agent);
    a.visit("channel_sizes", s.channel_sizes);
  });
  a.visit("noise.kind", d.noise.kind, kNoiseKinds);
  a.visit("noise.bound_sq", d.noise.bound_sq);
  strings(a, "derived_seeds", d.derived_seeds);
}

const spec::Choices<ActivationSpec::Mode> kActivationModes{"activation",
                                                           {{"always", ActivationSpec::Mode::kAlways},
                                                            {"intervals", ActivationSpec::Mode::kIntervals},
                                                            {"from", ActivationSpec::Mode::kFrom},
                                                            {"random", ActivationSpec::Mode::kRandom},
                                                            {"periodic", ActivationSpec::Mode::kPeriodic}}};

void interval_fields(Archive& a, std::pair<double, double>& iv, std::size_t) {
  a.visit("start", iv.first);
  a.visit("end", iv.second);
}

void attack_fields(Archive& a, AttackSpec& s, std::size_t) {
  a.visit("name", s.name);
  a.visit("kind", s.kind);
  a.visit_list("links", s.links, [](Archive& a, LinkId& link, std::size_t) {
    a.visit_as<std::string>("", [&] { return to_string(link); }, [](const std::string&) {});
  });
  a.visit("channels", s.channels);
  ActivationSpec& act = s.activation;
  a.visit("activation.mode", act.mode, kActivationModes);
  for (auto [key, value] : {std::pair<const char*, double*>{"from", &act.from}, {"min_duration", &act.min_duration},
                            {"max_duration", &act.max_duration}, {"min_gap", &act.min_gap}, {"max_gap", &act.max_gap},
                            {"period", &act.period}, {"on", &act.on}, {"phase", &act.phase}, {"start", &act.start},
                            {"end", &act.end}})
    a.visit(std::string("activation.") + key, *value);
  a.visit_list("intervals", act.intervals, interval_fields);
}

void network_fields(Archive& a, NetworkOptions& n) {
  a.visit("interface", n.interface);
  strings(a, "peers", n.peers);
  a.visit_as<std::string>("multicast", [&] { return std::string(multicast_mode_name(n.multicast)); },
                          [](const std::string&) {});
}

void host_fields(Archive& a, HostSpec& h, std::size_t) {
  a.visit("name", h.name);
  a.visit("address", h.address);
  a.visit("spawn", h.spawn);
  a.visit("copy", h.copy);
  a.visit("out_dir", h.out_dir);
  a.visit("bin_dir", h.bin_dir);
  strings(a, "processes", h.processes);
}

/// Every field of `sc`, the kinds' specs through their field lists.
std::vector<spec::FieldValue> flatten(Scenario sc) {
  const Registry& reg = registry();
  std::vector<spec::FieldValue> out;
  auto append = [&](const spec::FieldListArchive& a) { out.insert(out.end(), a.values().begin(), a.values().end()); };
  auto kind_or_throw = [](const auto* entry, const std::string& name) -> const auto& {
    if (entry == nullptr) throw Error("scenario_differences: kind '" + name + "' is not registered");
    return *entry;
  };

  spec::FieldListArchive top;
  top.visit("name", sc.name);
  top.visit("description", sc.description);
  top.visit("duration", sc.duration);
  top.visit("step", sc.step);
  top.visit_as<std::string>("seed", [&] { return std::to_string(sc.seed); }, [](const std::string&) {});
  top.visit_list("plugins", sc.plugins, [](Archive& a, std::string& p, std::size_t) { a.visit("", p); });
  top.visit("plant.model", sc.plant.model);
  top.visit("plant.integrator", sc.plant.integrator);
  top.visit_map("plant.descriptor", sc.plant.descriptor, descriptor_fields);
  top.visit("topology.adjacency", sc.topology.adjacency);
  append(top);

  spec::FieldListArchive plant("plant");
  kind_or_throw(reg.plant(sc.plant.model), sc.plant.model).fields.visit(plant, sc.plant.spec, plant_context(sc));
  append(plant);
  spec::FieldListArchive agents_model_kind;
  agents_model_kind.visit("plant.agents_model.model", sc.plant.agents_model);
  append(agents_model_kind);
  if (!sc.plant.agents_model.empty()) {
    spec::FieldListArchive agents_model("plant.agents_model");
    kind_or_throw(reg.plant(sc.plant.agents_model), sc.plant.agents_model)
        .fields.visit(agents_model, sc.plant.agents_model_spec, plant_context(sc));
    append(agents_model);
  }

  for (std::size_t i = 0; i < sc.agents.size(); ++i) {
    AgentSpec& agent = sc.agents[i];
    const std::string path = "agents[" + std::to_string(i) + "]";
    spec::FieldListArchive common(path);
    common.visit("id", agent.id);
    common.visit("algorithm", agent.algorithm);
    common.visit("record_size", agent.record_size);
    common.visit_list("actuations", agent.actuations, [](Archive& a, ActuationSpec& act, std::size_t) {
      a.visit("channel", act.channel);
      a.visit("nominal", act.nominal);
    });
    append(common);
    spec::FieldListArchive section(path + "." + agent.algorithm);
    kind_or_throw(reg.agent(agent.algorithm), agent.algorithm).fields.visit(section, agent.spec, agent_context(sc, agent));
    append(section);
  }

  spec::FieldListArchive rest;
  rest.visit_list("attacks", sc.attacks, attack_fields);
  rest.visit("recording.every", sc.recording.every);
  rest.visit("lockstep.step_timeout", sc.lockstep.step_timeout_s);
  rest.visit("lockstep.discovery_timeout", sc.lockstep.discovery_timeout_s);
  rest.visit_list("metrics.windows", sc.metric_windows, [](Archive& a, MetricWindow& w, std::size_t) {
    a.visit("name", w.name);
    a.visit("start", w.start);
    a.visit("end", w.end);
  });
  rest.visit_map("network", sc.deployment.network, network_fields);
  rest.visit_list("hosts", sc.deployment.hosts, host_fields);
  rest.visit_map("deployment", sc.deployment.processes, process_option_fields);
  std::string security_mode = security_mode_name(sc.security.mode);
  rest.visit("security.mode", security_mode);
  bool attempt_mixed_vendors = sc.security.attempt_mixed_vendors;
  rest.visit("security.mixed_vendors", attempt_mixed_vendors);
  rest.visit("security.authentication_attempts", sc.security.authentication_attempts);
  std::string design_kind = sc.design ? sc.design->kind : "";
  rest.visit("design.kind", design_kind);
  append(rest);
  for (std::size_t i = 0; i < sc.attacks.size(); ++i) {
    const AttackSpec& attack = sc.attacks[i];
    spec::FieldListArchive section("attacks[" + std::to_string(i) + "]." + attack.kind);
    kind_or_throw(reg.attack(attack.kind), attack.kind).fields.visit(section, attack.spec, attack_context(sc, attack));
    append(section);
  }
  if (sc.design) {
    spec::FieldListArchive design("design");
    kind_or_throw(reg.design(sc.design->kind), sc.design->kind).fields.visit(design, sc.design->spec, design_context(sc));
    append(design);
  }
  return out;
}

}  // namespace

std::vector<std::string> scenario_differences(const Scenario& a, const Scenario& b) {
  return spec::differences(flatten(a), flatten(b));
}

}  // namespace resbed
