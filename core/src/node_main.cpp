#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <exception>
#include <new>
#include <spdlog/spdlog.h>

#include "resbed/errors.hpp"
#include "resbed/fault_injection.hpp"
#include "resbed/lockstep.hpp"
#include "resbed/node.hpp"
#include "resbed/security_material.hpp"
#include "resbed/registry.hpp"
#include "resbed/signals.hpp"
#include "resbed/transport_factory.hpp"

namespace resbed {

namespace {
/// The process log's record of whom discovery found (deployment.discovery,
/// discovery_plan.hpp): how many, and the first kNamed names.
void log_discovered(const Transport& transport) {
  if (transport.backend_name() == "inproc") return;
  constexpr std::size_t kNamed = 16;
  const std::vector<std::string> names = transport.discovered_participants();
  std::string text;
  for (std::size_t k = 0; k < std::min(names.size(), kNamed); ++k) text += (k == 0 ? "" : ", ") + names[k];
  if (names.size() > kNamed) text += ", and " + std::to_string(names.size() - kNamed) + " more";
  spdlog::info("discovered {} participants: {}", names.size(), text);
}
}  // namespace

int node_main(int argc, char** argv, Role role, const NodeFactory& factory) {
  // Signals from the first line on. Until the transport exists there is
  // nothing to stop in order: a signal ends the process at once (exit 1).
  SignalWatcher::block_signals();
  SignalWatcher watcher([](int signo) {
    std::fprintf(stderr, "interrupted by %s while starting\n", signal_name(signo).c_str());
    std::fflush(stderr);
    ::_exit(1);
  });
  std::string scenario_path, out_dir = ".", backend = "cyclone";
  int domain = 0, agent_id = 0;
  std::vector<std::string> overrides;
  NetworkOptions network;
  std::string multicast = "auto";
  RealtimeOptions realtime;
  std::string overrun = "continue";
  CLI::App app{"resbed " + node_name(role) + " process"};
  app.add_option("--scenario", scenario_path, "scenario YAML (the run's resolved scenario)")->required();
  app.add_option("--out", out_dir, "run output directory");
  app.add_option("--transport", backend, "fastdds | cyclone")->check(CLI::IsMember({"fastdds", "cyclone"}));
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--set", overrides, "scenario override key=value");
  app.add_option("--interface", network.interface, "network interface (name or IPv4 address; default lo)");
  app.add_option("--peer", network.peers, "unicast discovery peer address (repeatable)");
  app.add_option("--multicast", multicast, "auto | on | off")->check(CLI::IsMember({"auto", "on", "off"}));
  // The plant paces itself; the middlebox must know that it does (a paced
  // plant does not run ahead: lockstep.hpp plant_runs_ahead).
  if (role == Role::kPlant || role == Role::kAttacker) {
    app.add_option("--realtime", realtime.factor, "pace the run at FACTOR x real time (docs/hosts.md)")
        ->check(CLI::PositiveNumber);
    app.add_option("--overrun", overrun, "continue | fail | fail:N (real-time deadline misses)");
  }
  int group = 0, middlebox = 1;
  if (role == Role::kAttacker)
    app.add_option("--middlebox", middlebox, "which middlebox of deployment.middleboxes M this is (1..M; default 1)");
  if (role == Role::kAgent) {
    // One agent (--id), or a process hosting a group of them (--group, with
    // deployment.agents_per_process; process_layout.hpp).
    auto* id_option = app.add_option("--id", agent_id, "agent id (1..N)");
    auto* group_option = app.add_option("--group", group, "agent process group (1..ceil(N/K)), for deployment.agents_per_process K");
    id_option->excludes(group_option);
    group_option->excludes(id_option);
  }
  std::vector<std::string> plugin_paths;
  app.add_option("--plugin", plugin_paths, "load a plugin before the scenario (repeatable; also RESBED_PLUGIN_PATH)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (role == Role::kAgent && agent_id == 0 && group == 0) {
    std::fprintf(stderr, "--id or --group is required\n");
    return 2;
  }
  std::string name = group > 0 ? "agent group " + std::to_string(group) : node_name(role, agent_id);
  spdlog::set_pattern(std::string("[%H:%M:%S.%e] [") + name + "] [%l] %v");
  // A bad interface or peer is bad input: named, exit 2, before anything starts.
  try {
    network.multicast = parse_multicast_mode(multicast);
    resolve_network(network);
  } catch (const NetworkConfigError& e) {
    spdlog::error("network: {}", e.what());
    return 2;
  }
  try {
    parse_overrun_policy(overrun, realtime);
  } catch (const std::invalid_argument& e) {
    spdlog::error("--overrun: {}", e.what());
    return 2;
  }

  std::unique_ptr<Scenario> scenario;
  try {
    // Plugins before the scenario: its kinds may come from them (plugin.hpp).
    for (const std::string& p : plugin_paths) {
      try {
        load_plugin(registry(), p);
      } catch (const PluginError& e) {
        throw PluginError(std::string("--plugin: ") + e.what());
      }
    }
    load_plugins_from_environment(registry());
    scenario = std::make_unique<Scenario>(load_scenario(scenario_path, overrides));
    if (role == Role::kAgent && group == 0 && (agent_id < 1 || agent_id > scenario->agent_count()))
      throw ScenarioError("--id", 1, "id", "agent " + std::to_string(agent_id) + " is not in the scenario (1.." +
                                               std::to_string(scenario->agent_count()) + ")");
    if (role == Role::kAgent) {
      const ProcessLayout layout(scenario->agent_count(), scenario->deployment.processes);
      if (group == 0 && layout.agents_per_process() > 1)
        throw ScenarioError("--id", 1, "id", "agent " + std::to_string(agent_id) + " is hosted by process " +
                                                 layout.process_of_agent(agent_id) + " (deployment.agents_per_process: " +
                                                 std::to_string(layout.agents_per_process()) + "): start it with --group " +
                                                 std::to_string(layout.group_of(agent_id)));
      if (group == 0) group = agent_id;  // a group of one
      if (group < 1 || group > layout.agent_processes())
        throw ScenarioError("--group", 1, "group", "agent process group " + std::to_string(group) +
                                                       " is not in the scenario (1.." +
                                                       std::to_string(layout.agent_processes()) + ")");
      name = layout.group_name(group);
      spdlog::set_pattern(std::string("[%H:%M:%S.%e] [") + name + "] [%l] %v");
    }
    if (role == Role::kAttacker) {
      const ProcessLayout layout(scenario->agent_count(), scenario->deployment.processes);
      if (middlebox < 1 || middlebox > layout.middleboxes())
        throw ScenarioError("--middlebox", 1, "middlebox", "middlebox " + std::to_string(middlebox) +
                                                               " is not in the scenario (1.." +
                                                               std::to_string(layout.middleboxes()) +
                                                               ", deployment.middleboxes)");
      name = ProcessLayout::middlebox_name(middlebox);
      spdlog::set_pattern(std::string("[%H:%M:%S.%e] [") + name + "] [%l] %v");
    }
    // The launcher checks this too; a process started by hand checks it here.
    if (realtime.enabled())
      if (const std::string why = realtime_problem(realtime.factor, scenario->step, scenario->steps(),
                                                   scenario->lockstep.step_timeout_s);
          !why.empty())
        throw ScenarioError("--realtime", 1, "realtime", why);
  } catch (const ScenarioError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const PluginError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("cannot load {}: {}", scenario_path, e.what());
    return 1;
  }
  // The launcher checks this too; a process started by hand checks it here.
  const int participants = dds_participant_count(*scenario);
  if (const std::string why = participant_port_problem(domain, participants); !why.empty()) {
    spdlog::error("--domain: {}", why);
    return 2;
  }

  std::unique_ptr<Transport> transport;
  // Resets the watcher's callback before `transport` goes (declared after it).
  struct CallbackReset {
    SignalWatcher& watcher;
    ~CallbackReset() { watcher.set_callback([](int) {}); }
  } reset{watcher};
  try {
    TransportOptions options;
    options.domain_id = domain;
    options.participant = name;
    options.network = network;
    // A forged sample must be visible (with security off nothing else stops
    // it): every sample is checked against the role that writes its topic.
    const ProcessLayout layout(scenario->agent_count(), scenario->deployment.processes);
    options.legitimate_writer = legitimate_writer_of(layout);
    // Only the run's own endpoints count as its matches: an outsider's reader
    // or writer on a run topic must not let this process declare itself ready
    // before its link's partner is matched (docs/security.md).
    options.run_participants = run_participant_names(layout);
    // A secured run: the launcher wrote this participant's identity and
    // permissions into the run directory (security.hpp).
    if (scenario->security.mode != SecurityMode::kNone) {
      options.security = security_files(security_dir(out_dir), name, scenario->security.mode);
      options.security->log_file = dds_security_log_path(out_dir, name);
      // A bad file (changed after signing, expired) is refused here by name
      // (exit 2), before the vendor's plugins would fail on it.
      try {
        verify_security_files(*options.security, std::chrono::system_clock::now());
      } catch (const SecurityError& e) {
        spdlog::error("{}", e.what());
        return 2;
      }
    }
    options.participant_index_limit = participant_index_limit(participants);
    options.run_nodes = lockstep_node_count(*scenario);
    // Whom this process announces itself to (deployment.discovery).
    options.discovery = discovery_plan(layout, name, options.participant_index_limit);
    transport = make_transport(backend, options);
    // A test's deliberate stall of a secured discovery (fault_injection.hpp).
    if (options.security) play_authentication_stall(name);
    // From here a signal stops the node in order: its inbox closes, the wait
    // in progress (discovery included) returns, traces and stats are kept.
    watcher.set_callback([t = transport.get()](int) { t->inbox().close(); });
    RunPaths paths{out_dir};
    try {
      // An agent process is given its group (for K = 1: the agent's id).
      std::unique_ptr<Node> node =
          factory(NodeContext{*scenario, *transport, paths, realtime},
                  role == Role::kAgent ? group : role == Role::kAttacker ? middlebox : agent_id);
      node->run();
    } catch (const StopRequested&) {
      // Stopped before the node's own loop began (during discovery).
    }
    if (watcher.received()) spdlog::info("stopped by {}", signal_name(watcher.signal()));
    log_discovered(*transport);
    return 0;
  } catch (const std::bad_alloc&) {
    std::fputs("out of memory\n", stderr);  // spdlog itself may need memory
    return 1;
  } catch (const std::exception& e) {
    // resbed::Error and anything unexpected (a bug) end the process with a
    // message and exit code 1, never with an abort.
    spdlog::error("{}", e.what());
    if (transport) log_discovered(*transport);
    return 1;
  } catch (...) {
    spdlog::error("unknown exception");
    return 1;
  }
}

}  // namespace resbed
