/// @file deployment.cpp
/// `network:`, `hosts:` and `deployment:` (docs/hosts.md): checked here
/// against the scenario (process names, addresses, templates, groups); the
/// interface itself is looked up on the machine that runs the process
/// (resolve_network).
#include <algorithm>
#include <filesystem>
#include <regex>
#include <set>
#include <stdexcept>

#include "loader_parts.hpp"
#include "resbed/spec/archives.hpp"
#include "resbed/spec/reader.hpp"

namespace resbed::loader {

using namespace spec;

namespace {

void parse_network(const Node& n, DeploymentSpec& deployment) {
  NetworkOptions& network = deployment.network;
  MapReader r(n, "network", {"interface", "peers", "multicast"});
  if (const Node* m = r.opt("multicast")) deployment.multicast_origin = {m->file, m->line};
  if (const Node* i = r.opt("interface")) {
    deployment.interface_origin = {i->file, i->line};
    network.interface = nonempty_text(*i, "network.interface");
    if (network.interface.size() > 64)
      fail(*i, "network.interface", "longer than 64 characters");
  }
  if (const Node* p = r.opt("peers")) {
    const Node& list = seq(*p, "network.peers", true);
    for (size_t k = 0; k < list.items.size(); ++k) {
      const std::string path = index("network.peers", k);
      const std::string peer = text(list.items[k], path);
      if (!is_ipv4_address(peer)) fail(list.items[k], path, "'" + peer + "' is not an IPv4 address");
      network.peers.push_back(peer);
    }
  }
  network.multicast = parse_multicast_mode(
      r.choice_or("multicast", {"auto", "on", "off"}, "auto", "multicast mode"));
}

/// Checks that `value` expands with `known` placeholders and contains every
/// one of `required`.
void check_template(const Node& n, const std::string& path, const std::string& value,
                    const std::vector<std::string>& known, const std::vector<std::string>& required) {
  std::vector<std::pair<std::string, std::string>> dummy;
  for (const auto& name : known) dummy.emplace_back(name, "x");
  try {
    expand_template(value, dummy);
  } catch (const std::invalid_argument& e) {
    fail(n, path, e.what());
  }
  for (const auto& name : required)
    if (value.find("{" + name + "}") == std::string::npos)
      fail(n, path, "'" + value + "' has no {" + name + "}");
}

std::vector<std::string> process_names(int agent_count) {
  std::vector<std::string> names{"plant", "attacker"};
  for (int i = 1; i <= agent_count; ++i) names.push_back("agent-" + std::to_string(i));
  return names;
}

HostSpec parse_host(const std::string& name, const Node& n, const std::string& path, int agent_count) {
  MapReader r(n, path, {"address", "spawn", "copy", "out_dir", "bin_dir", "processes"});
  HostSpec host;
  host.name = name;
  const Node& address = r.req("address");
  host.address = text(address, r.path("address"));
  if (!is_ipv4_address(host.address))
    fail(address, r.path("address"), "'" + host.address + "' is not an IPv4 address");
  const Node& spawn = r.req("spawn");
  host.spawn = nonempty_text(spawn, r.path("spawn"));
  check_template(spawn, r.path("spawn"), host.spawn, {"cmd", "host", "address"}, {"cmd"});
  if (const Node* c = r.opt("copy")) {
    host.copy = nonempty_text(*c, r.path("copy"));
    check_template(*c, r.path("copy"), host.copy, {"remote", "local", "host", "address"}, {"remote", "local"});
  }
  if (const Node* o = r.opt("out_dir")) {
    host.out_dir = nonempty_text(*o, r.path("out_dir"));
    if (host.out_dir[0] != '/') fail(*o, r.path("out_dir"), "'" + host.out_dir + "' is not an absolute path");
    // The host's out_dir becomes a run directory (resbed empties its logs/,
    // traces/ and stats/): never the root (the host refuses its home, and
    // any non-empty directory that is no run directory, when the run starts).
    if (std::filesystem::path(host.out_dir).lexically_normal() == "/")
      fail(*o, r.path("out_dir"), "'" + host.out_dir + "' is the root directory; give the host a directory of its own (e.g. /tmp/resbed-run)");
  }
  if (const Node* b = r.opt("bin_dir")) {
    host.bin_dir = nonempty_text(*b, r.path("bin_dir"));
    if (host.bin_dir[0] != '/') fail(*b, r.path("bin_dir"), "'" + host.bin_dir + "' is not an absolute path");
  }
  if (host.copy.empty() != host.out_dir.empty())
    r.fail_at(host.copy.empty() ? "out_dir" : "copy",
              "copy and out_dir go together (a host with its own out_dir needs a copy command; "
              "without both, the host shares the run directory)");
  const Node& processes = seq(r.req("processes"), r.path("processes"));
  if (processes.items.empty()) r.fail_at("processes", "a host needs at least one process");
  const auto names = process_names(agent_count);
  for (size_t k = 0; k < processes.items.size(); ++k) {
    const std::string item_path = index(r.path("processes"), k);
    const std::string process = text(processes.items[k], item_path);
    if (std::find(names.begin(), names.end(), process) == names.end())
      fail(processes.items[k], item_path,
           "unknown process '" + process + "' (processes are plant, attacker, agent-1..agent-" +
               std::to_string(agent_count) + ")" + suggestion(process, names));
    host.processes.push_back(process);
  }
  return host;
}

const FieldInfo& process_options_schema() {
  static const FieldInfo schema = [] {
    SchemaArchive a;
    ProcessOptions o;
    process_option_fields(a, o);
    return a.schema();
  }();
  return schema;
}

/// A group of agents is one process, so it runs on one host: its agents are
/// all placed on the same host, or none of them is (docs/hosts.md).
void check_groups_on_one_host(const Node& hosts, const Scenario& sc, const std::map<std::string, std::string>& placed) {
  const ProcessLayout layout(sc.agent_count(), sc.deployment.processes);
  if (layout.agents_per_process() == 1) return;
  for (std::size_t h = 0; h < hosts.keys.size(); ++h) {
    const Node& processes = *hosts.values[h].find("processes");
    for (std::size_t k = 0; k < processes.items.size(); ++k) {
      const std::string& process = sc.deployment.hosts[h].processes[k];
      if (process.rfind("agent-", 0) != 0) continue;
      const int id = std::stoi(process.substr(6));
      const int group = layout.group_of(id);
      for (int other : layout.agents_of(group)) {
        const auto it = placed.find("agent-" + std::to_string(other));
        const std::string there = it == placed.end() ? "" : it->second;
        if (there == hosts.keys[h]) continue;
        fail(processes.items[k], index(child(child("hosts", hosts.keys[h]), "processes"), k),
             process + " is hosted by process " + layout.group_name(group) + " (deployment.agents_per_process: " +
                 std::to_string(layout.agents_per_process()) + "), whose agent-" + std::to_string(other) + " is " +
                 (there.empty() ? "not placed on a host" : "placed on host " + there) +
                 ": a group's agents run on one host; place all of them there");
      }
    }
  }
}

}  // namespace

void parse_deployment(const Node* network, const Node* hosts, const Node* processes, Scenario& sc) {
  DeploymentSpec& deployment = sc.deployment;
  if (network != nullptr) parse_network(*network, deployment);
  if (processes != nullptr) {
    ReadArchive a(*processes, "deployment", process_options_schema(), false);
    process_option_fields(a, deployment.processes);
  }
  if (hosts == nullptr || hosts->is_null()) return;
  if (!hosts->is_map()) fail(*hosts, "hosts", "expected a map {host name: {address, spawn, processes}}, got " + hosts->describe());
  static const std::regex name_re(R"(^[A-Za-z0-9_][A-Za-z0-9_.-]{0,62}$)");
  std::map<std::string, std::string> placed;  // process -> host
  std::set<std::string> addresses;
  for (size_t i = 0; i < hosts->keys.size(); ++i) {
    const std::string& name = hosts->keys[i];
    const std::string path = child("hosts", name);
    const Node& value = hosts->values[i];
    if (!std::regex_match(name, name_re))
      fail(value, path, "host name '" + name + "' must be letters, digits, '_', '-' or '.' (at most 63)");
    HostSpec host = parse_host(name, value, path, sc.agent_count());
    if (!addresses.insert(host.address).second)
      fail(*value.find("address"), child(path, "address"), "address " + host.address + " is given to two hosts");
    const Node& processes = *value.find("processes");
    for (size_t k = 0; k < host.processes.size(); ++k) {
      const auto [it, fresh] = placed.emplace(host.processes[k], name);
      if (!fresh)
        fail(processes.items[k], index(child(path, "processes"), k),
             "process '" + host.processes[k] + "' is already placed on host " + it->second);
    }
    deployment.hosts.push_back(std::move(host));
  }
  check_groups_on_one_host(*hosts, sc, placed);
}

void write_deployment(Writer& w, const DeploymentSpec& deployment) {
  if (!deployment.processes.is_default()) {  // a scenario without it is written as before
    w.key("deployment");
    w.begin_map();
    WriteArchive a(w);
    ProcessOptions copy = deployment.processes;
    process_option_fields(a, copy);
    w.end_map();
  }
  if (deployment.is_default()) return;
  w.key("network");
  w.begin_map();
  w.text("interface", deployment.network.interface);
  w.key("peers");
  w.begin_seq(true);
  for (const auto& peer : deployment.network.peers) w.text(peer);
  w.end_seq();
  w.text("multicast", multicast_mode_name(deployment.network.multicast));
  w.end_map();
  if (deployment.hosts.empty()) return;
  w.key("hosts");
  w.begin_map();
  for (const auto& host : deployment.hosts) {
    w.key(host.name);
    w.begin_map();
    w.text("address", host.address);
    w.quoted("spawn", host.spawn);
    if (!host.copy.empty()) {
      w.quoted("copy", host.copy);
      w.text("out_dir", host.out_dir);
    }
    if (!host.bin_dir.empty()) w.text("bin_dir", host.bin_dir);
    w.key("processes");
    w.begin_seq(true);
    for (const auto& p : host.processes) w.text(p);
    w.end_seq();
    w.end_map();
  }
  w.end_map();
}

}  // namespace resbed::loader
