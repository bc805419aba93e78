#include "run_command.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>
#include <variant>

#include <nlohmann/json.hpp>

#include "agents/agent_group_node.hpp"
#include "attacker/attacker_node.hpp"
#include "attacker/rogue_participant.hpp"
#include "design_command.hpp"
#include "domain_claim.hpp"
#include "inproc/inproc_scheduler.hpp"
#include "middlebox_merge.hpp"
#include "inproc/inproc_transport.hpp"
#include "plant/plant_node.hpp"
#include "authentication_restart.hpp"
#include "bounded_teardown.hpp"
#include "process_supervisor.hpp"
#include "progress.hpp"
#include "rogue_outcome.hpp"
#include "run_directory.hpp"
#include "resbed/csv_trace.hpp"
#include "resbed/errors.hpp"
#include "resbed/lockstep.hpp"
#include "resbed/output_file.hpp"
#include "resbed/run_permissions.hpp"
#include "resbed/run_summary.hpp"
#include "resbed/security_material.hpp"
#include "resbed/signals.hpp"
#include "resbed/spec/node.hpp"
#include "resbed/transport_factory.hpp"
#include "resbed/warning_log.hpp"

namespace resbed {
namespace {

/// The node a process of the run plays, and its backend. An agent process
/// hosts a group of agents (process_layout.hpp; with K = 1 one agent).
struct Member {
  Role role;
  int group;          ///< agent process group (1..), middlebox (1..), 0 for the plant
  std::string name;   ///< process and participant name: "plant", "agent-3", "agents-1-8"
  std::string placed_as;  ///< the name `hosts:` places it by: a group goes where its first agent is
  std::string backend;
};

std::vector<Member> members_of(const Scenario& scenario, const std::string& transport) {
  const ProcessLayout layout(scenario.agent_count(), scenario.deployment.processes);
  std::vector<Member> members;
  auto backend_for = [&](Role role, int group) -> std::string {
    if (transport != "mixed") return transport;
    // mixed: plant and attacker on Fast DDS, agent processes alternating (odd
    // groups, i.e. odd ids with one agent per process, on Cyclone) so that
    // agent links cross vendors too.
    if (role == Role::kAgent) return group % 2 == 1 ? "cyclone" : "fastdds";
    return "fastdds";
  };
  members.push_back({Role::kPlant, 0, "plant", "plant", backend_for(Role::kPlant, 0)});
  // A split middlebox: every part runs where `hosts:` places "attacker".
  for (int m = 1; m <= layout.middleboxes(); ++m)
    members.push_back({Role::kAttacker, m, ProcessLayout::middlebox_name(m), "attacker", backend_for(Role::kAttacker, 0)});
  for (int g = 1; g <= layout.agent_processes(); ++g)
    members.push_back({Role::kAgent, g, layout.group_name(g), node_name(Role::kAgent, layout.agents_of(g).front()),
                       backend_for(Role::kAgent, g)});
  return members;
}

std::unique_ptr<LockstepNode> make_node(const Member& member, const NodeContext& context) {
  switch (member.role) {
    case Role::kPlant: return make_plant_node(context);
    case Role::kAttacker: return make_attacker_node(context, member.group);
    case Role::kAgent: return make_agent_group_node(context, member.group);
    case Role::kCoordinator: break;
  }
  throw Error("no node for the coordinator role");
}

std::string default_out_dir(const Scenario& scenario, const std::string& transport) {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  return "runs/" + scenario.name + "-" + transport + "-" + stamp;
}

/// Cuts every trace back to whole rows of the completed steps (no row of
/// the step a failure or Ctrl-C interrupted, no row cut short); returns the
/// first error, or "".
std::string cut_traces(const std::string& out_dir, uint32_t steps_completed) {
  std::error_code ec;
  std::string error;
  for (std::filesystem::directory_iterator it(out_dir + "/traces", ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().extension() != ".csv") continue;
    try {
      cut_trace_to_steps(it->path().string(), steps_completed);
    } catch (const OutputError& e) {
      if (error.empty()) error = e.what();
    }
  }
  return error;
}

/// The last step every process is known to have completed once they have
/// all exited: for each process the later of the coordinator's last report
/// from it and the `steps_completed` of the stats it wrote on its way out
/// (a process that was killed wrote none); the least over the processes.
/// Every process writes a step's trace rows before it completes the step,
/// so each trace holds whole rows up to this step (csv_trace.hpp). The
/// coordinator's own count lags the processes by a progress interval.
uint32_t steps_known_completed(const std::string& out_dir, const Coordinator& coordinator, const ProcessLayout& layout) {
  uint32_t least = std::numeric_limits<uint32_t>::max();
  for (int32_t id : process_ids(layout)) {
    uint32_t known = coordinator.completed_by(id);
    // A split middlebox writes its stats as a part (middlebox_merge.hpp).
    const bool part = layout.middleboxes() > 1 && id >= node_id::kAttacker;
    const std::string name =
        part ? "attacker.part-" + std::to_string(id - node_id::kAttacker + 1) : node_name_of_id(id);
    const nlohmann::json stats = read_json(out_dir + "/stats/" + name + ".json");
    if (stats.is_object() && stats.contains("steps_completed") && stats["steps_completed"].is_number_unsigned())
      known = std::max(known, stats["steps_completed"].get<uint32_t>());
    least = std::min(least, known);
  }
  return std::max(least, coordinator.completed_steps());
}

/// Space kept for summary.json from the start, so it can be written even
/// when the run has filled the disk (a summary is a few kB per agent).
std::size_t summary_reservation(const Scenario& scenario) {
  return 64 * 1024 + 8 * 1024 * static_cast<std::size_t>(scenario.agent_count()) +
         512 * scenario.attacks.size();
}

/// First failure wins; later ones are consequences.
class FailureLatch {
 public:
  void set(const std::string& message) {
    std::lock_guard lock(mutex_);
    if (message_.empty()) message_ = message;
  }
  std::string get() const {
    std::lock_guard lock(mutex_);
    return message_;
  }
  /// Forgets the failure: the run starts again.
  void clear() {
    std::lock_guard lock(mutex_);
    message_.clear();
  }
  /// Names the cause in front of the failure already set: "<cause>: <failure>".
  void blame(const std::string& cause) {
    std::lock_guard lock(mutex_);
    message_ = cause + ": " + message_;
  }

 private:
  mutable std::mutex mutex_;
  std::string message_;
};

}  // namespace

namespace {
/// The first port of this kernel's ephemeral range
/// (net.ipv4.ip_local_port_range); unreadable: Linux's default.
int kernel_first_ephemeral_port() {
  std::ifstream in("/proc/sys/net/ipv4/ip_local_port_range");
  int first = 0;
  if (in >> first && first > 0) return first;
  return kDefaultFirstEphemeralPort;
}

bool discovery_is_star(const Scenario& scenario) {
  return scenario.deployment.processes.discovery == DiscoveryMode::kStar;
}

/// This kernel's net.core.rmem_max in bytes; unreadable: the largest value
/// (no warning can be given then).
long long kernel_rmem_max() {
  std::ifstream in("/proc/sys/net/core/rmem_max");
  long long bytes = 0;
  if (!(in >> bytes)) return std::numeric_limits<long long>::max();
  return bytes;
}

/// Claims the run directory `out_dir` into `lock` (run_directory.hpp);
/// returns 0, or the exit code after printing why not (2: refused or in
/// use, nothing written; 1: it cannot be created).
int claim_out_dir(const std::string& out_dir, const std::string& command_line, std::optional<RunDirectoryLock>& lock) {
  try {
    lock.emplace(claim_run_directory(out_dir, command_line));
    return 0;
  } catch (const DirectoryRefused& e) {
    std::fprintf(stderr, "resbed: --out: %s\n", e.what());
    return 2;
  } catch (const OutputError& e) {
    std::fprintf(stderr, "resbed: cannot prepare %s: %s\n", spec::printable(out_dir, 4096).c_str(), e.what());
    return 1;
  }
}

/// Designing on the fly: when the scenario names a gains file that does not
/// exist and has a design: section, the design runs first (resbed design),
/// its gains go to <out_dir>/gains.yaml, and the run uses them. Returns the
/// options to run with, or an exit code (1 infeasible, 2 bad input).
std::variant<RunOptions, int> with_designed_gains(const RunOptions& options, std::optional<RunDirectoryLock>& lock) {
  std::optional<std::string> missing;
  Scenario for_design;
  try {
    missing = missing_gains_file(options.scenario_path, options.overrides);
    if (!missing) return options;
    for_design = load_scenario_for_design(options.scenario_path, options.overrides);
    warning_log().print(for_design.warnings, std::cerr);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "resbed: %s\n", e.what());
    return 2;
  }
  if (!for_design.design) {
    std::fprintf(stderr, "resbed: %s:0: gains_file: %s does not exist, and the scenario has no design: section to compute it\n",
                 spec::printable(options.scenario_path, 4096).c_str(), spec::printable(*missing, 4096).c_str());
    return 2;
  }
  RunOptions designed = options;
  if (designed.out_dir.empty()) designed.out_dir = default_out_dir(for_design, options.transport);
  // The gains go into the run directory: it is claimed first (run_directory.hpp).
  if (const int code = claim_out_dir(designed.out_dir, options.command_line, lock); code != 0) return code;
  DesignOptions design;
  design.scenario_path = options.scenario_path;
  design.overrides = options.overrides;
  std::error_code ec;
  design.out_path = std::filesystem::absolute(designed.out_dir + "/gains.yaml", ec).string();
  if (ec) design.out_path = designed.out_dir + "/gains.yaml";
  std::fprintf(stderr, "resbed: %s does not exist: designing the gains first (%s)\n",
               spec::printable(*missing, 4096).c_str(), spec::printable(design.out_path, 4096).c_str());
  if (const int code = design_scenario(design); code != 0) return code;
  designed.overrides.push_back("gains_file=" + design.out_path);
  return designed;
}

/// How long a run's certificates and permissions are valid.
constexpr int kSecurityValidityDays = 30;

/// Why a secured run cannot be made as asked, or "" (docs/security.md):
/// inproc has no DDS to secure; processes on other hosts would need the
/// material copied there, which resbed does not do yet.
std::string security_refusal(const Scenario& scenario, const std::string& transport, const DeploymentSpec& deployment) {
  if (scenario.security.mode == SecurityMode::kNone) return "";
  const std::string mode = security_mode_name(scenario.security.mode);
  if (transport == "inproc") return mode + " needs a DDS transport (cyclone, fastdds or mixed); inproc has no DDS to secure";
  if (!deployment.hosts.empty())
    return mode + " with hosts: is not supported (the run's keys are made in the local run directory only)";
  if (transport == "mixed" && !scenario.security.attempt_mixed_vendors)
    return mode + " with --transport mixed is refused: Fast DDS 2.9.1 begins a handshake with DH+MODP, whose key "
                  "Cyclone 0.10 cannot parse, and offers no property to choose ECDH; with every cross-vendor "
                  "handshake left to Cyclone (ECDH) Cyclone 0.10 still rejects a peer in about half of the runs "
                  "(docs/security.md). Use cyclone or fastdds, or security.mixed_vendors: attempt to try";
  return "";
}

/// The run's grants; in a mixed run every Cyclone participant's GUID lies
/// below every Fast DDS participant's, so Cyclone begins each cross-vendor
/// handshake, with ECDH (security_material.hpp KeyHalf).
std::vector<ParticipantGrant> secured_grants(const Scenario& scenario, const std::string& transport) {
  std::vector<ParticipantGrant> grants =
      run_grants(ProcessLayout(scenario.agent_count(), scenario.deployment.processes));
  for (ParticipantGrant& rogue : unpermitted_rogue_grants(scenario)) grants.push_back(std::move(rogue));
  if (transport != "mixed") return grants;
  std::map<std::string, std::string> backend_of{{"coordinator", "cyclone"}};
  for (const Member& member : members_of(scenario, transport)) backend_of[member.name] = member.backend;
  for (ParticipantGrant& grant : grants)
    if (const auto it = backend_of.find(grant.name); it != backend_of.end())  // a rogue: any half
      grant.key_half = it->second == "cyclone" ? KeyHalf::kLow : KeyHalf::kHigh;
  return grants;
}

/// The plant alone is paced (realtime_pacing.hpp); the rest follows the
/// lockstep. The middlebox is told too: a paced plant does not run ahead,
/// so the middlebox sends it a frame per step (lockstep.hpp plant_runs_ahead).
bool told_about_realtime(Role role) { return role == Role::kPlant || role == Role::kAttacker; }
RealtimeOptions node_realtime(const Member& member, const RealtimeOptions& realtime) {
  return told_about_realtime(member.role) ? realtime : RealtimeOptions{};
}

std::vector<std::string> realtime_arguments(const RealtimeOptions& realtime) {
  return {"--realtime", format_double(realtime.factor), "--overrun", overrun_policy_text(realtime)};
}

int run_one(const RunOptions& requested, SignalWatcher& watcher) {
  // The one writer of the run directory, from before anything is written
  // there to the end of the run (run_directory.hpp).
  std::optional<RunDirectoryLock> directory_lock;
  const std::variant<RunOptions, int> prepared = with_designed_gains(requested, directory_lock);
  if (const int* code = std::get_if<int>(&prepared)) return *code;
  const RunOptions& options = std::get<RunOptions>(prepared);
  // 1. Validate everything before anything starts.
  Scenario scenario;
  std::string resolved;
  try {
    scenario = load_scenario(options.scenario_path, options.overrides);
    warning_log().print(scenario.warnings, std::cerr);
    resolved = resolved_scenario_yaml(options.scenario_path, options.overrides);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "resbed: %s\n", e.what());
    return 2;
  }
  // Every process loads the resolved scenario, every default written out:
  // it must stay within the loader's limits too (spec/limits.hpp), or no
  // process could start.
  try {
    spec::parse_yaml(resolved, "scenario.yaml (resolved from " + options.scenario_path + ")");
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "resbed: %s: the resolved scenario that every process loads is too large: %s\n",
                 spec::printable(options.scenario_path, 4096).c_str(), e.what());
    return 2;
  }
  if (!options.spawn && options.transport == "inproc") {
    std::fprintf(stderr, "resbed: --no-spawn needs a DDS transport (cyclone, fastdds or mixed), not inproc\n");
    return 2;
  }
  DeploymentSpec deployment;
  try {
    deployment = effective_deployment(scenario, options.network);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "resbed: %s\n", e.what());
    return 2;
  } catch (const NetworkConfigError& e) {
    std::fprintf(stderr, "resbed: %s: network: %s\n", spec::printable(options.scenario_path, 4096).c_str(), e.what());
    return 2;
  }
  if (options.realtime.enabled())
    if (const std::string why = realtime_problem(options.realtime.factor, scenario.step, scenario.steps(),
                                                 scenario.lockstep.step_timeout_s);
        !why.empty()) {
      std::fprintf(stderr, "resbed: %s\n", why.c_str());
      return 2;
    }
  if (!deployment.hosts.empty() && options.transport == "inproc") {
    std::fprintf(stderr, "resbed: %s: hosts: a run split across hosts needs a DDS transport (cyclone, fastdds or mixed), not inproc\n",
                 spec::printable(options.scenario_path, 4096).c_str());
    return 2;
  }
  if (const std::string why = security_refusal(scenario, options.transport, deployment); !why.empty()) {
    std::fprintf(stderr, "resbed: %s:0: security.mode: %s\n", spec::printable(options.scenario_path, 4096).c_str(),
                 why.c_str());
    return 2;
  }
  if (const std::string why = rogue_refusal(scenario, options.transport, deployment); !why.empty()) {
    std::fprintf(stderr, "resbed: %s:0: attacks: %s\n", spec::printable(options.scenario_path, 4096).c_str(), why.c_str());
    return 2;
  }
  const std::string out_dir = options.out_dir.empty() ? default_out_dir(scenario, options.transport) : options.out_dir;
  // A run on DDS claims its domain for as long as it runs, so no concurrent
  // run can share it (domain_claim.hpp); inproc uses none.
  std::optional<DomainClaim> claim;
  // Every participant of the run must have its ports below 65536
  // (participant_budget.hpp): a requested domain is checked, a claimed one
  // is chosen among those that fit.
  const int participants = dds_participant_count(scenario);
  if (options.transport != "inproc") {
    const std::string why = options.domain >= 0 ? participant_port_problem(options.domain, participants)
                                                : participant_port_problem(1, participants);
    if (!why.empty()) {
      std::fprintf(stderr, "resbed: --domain: %s\n", why.c_str());
      return 2;
    }
    if (const std::string why = socket_buffer_shortfall(lockstep_node_count(scenario), kernel_rmem_max()); !why.empty())
      std::fprintf(stderr, "resbed: warning: %s\n", why.c_str());
    // Every participant on this host when the run names no hosts; a star's
    // discovery (the default) grows with the participants, not their square.
    if (deployment.hosts.empty() && !discovery_is_star(scenario))
      if (const std::string why = discovery_load_warning(participants, std::thread::hardware_concurrency()); !why.empty())
        std::fprintf(stderr, "resbed: warning: %s\n", why.c_str());
    // Fixed participant indices (deployment.discovery star) need ports no
    // other socket can take: below the kernel's ephemeral range.
    const int first_ephemeral = kernel_first_ephemeral_port();
    if (options.domain >= 0 && discovery_is_star(scenario))
      if (const std::string why = ephemeral_port_overlap(options.domain, participants, first_ephemeral); !why.empty())
        std::fprintf(stderr, "resbed: warning: %s\n", why.c_str());
    int highest = highest_domain_below_ephemeral(participants, first_ephemeral);
    if (highest < 1) {
      highest = highest_domain_for(participants);
      if (options.domain < 0 && discovery_is_star(scenario))
        std::fprintf(stderr, "resbed: warning: %s\n", ephemeral_port_overlap(highest, participants, first_ephemeral).c_str());
    }
    try {
      claim.emplace(DomainClaim::claim(options.domain, highest, domains_spanned(participants)));
    } catch (const DomainInUse& e) {
      std::fprintf(stderr, "resbed: %s\n", e.what());
      return 2;
    } catch (const Error& e) {
      std::fprintf(stderr, "resbed: %s\n", e.what());
      return 1;
    }
  }
  const int domain = claim ? claim->id() : options.domain >= 0 ? options.domain : 100 + static_cast<int>(::getpid() % 100);
  if (!directory_lock)
    if (const int code = claim_out_dir(out_dir, options.command_line, directory_lock); code != 0) return code;
  // A host with its own out_dir checks and marks it like the local one
  // (run_directory.hpp): a refusal is bad input, before anything starts.
  if (options.spawn && options.transport != "inproc") {
    try {
      for (const HostSpec& host : deployment.hosts)
        if (!host.out_dir.empty()) push_scenario(host, resolved);
    } catch (const DirectoryRefused& e) {
      std::fprintf(stderr, "resbed: %s\n", e.what());
      return 2;
    } catch (const Error& e) {
      std::fprintf(stderr, "resbed: %s\n", e.what());
      return 1;
    }
  }
  // Space for summary.json, kept until it is written (or given back).
  std::optional<FileReservation> summary_space;
  try {
    directory_lock->empty_previous_run();
    write_file(out_dir + "/scenario.yaml", resolved);
    summary_space.emplace(out_dir + "/summary.json", summary_reservation(scenario));
    // A secured run's CA, identities and signed documents (security_material.hpp).
    if (scenario.security.mode != SecurityMode::kNone)
      write_security_material(security_dir(out_dir), domain, scenario.security.mode,
                              secured_grants(scenario, options.transport), Validity::from_now(kSecurityValidityDays));
  } catch (const OutputError& e) {
    std::fprintf(stderr, "resbed: cannot prepare %s: %s\n", spec::printable(out_dir, 4096).c_str(), e.what());
    return 1;
  } catch (const SecurityError& e) {
    std::fprintf(stderr, "resbed: cannot prepare %s: %s\n", spec::printable(out_dir, 4096).c_str(), e.what());
    return 1;
  }
  const std::string scenario_file = out_dir + "/scenario.yaml";
  const std::vector<Member> members = members_of(scenario, options.transport);
  const ProcessLayout layout(scenario.agent_count(), scenario.deployment.processes);
  const auto barrier_timeout = discovery_timeout(scenario.lockstep);

  FailureLatch failure;
  std::atomic<bool> run_over{false};
  const auto wall_start = std::chrono::steady_clock::now();

  // 2. The coordinator's transport (inproc: the shared bus).
  InprocBus bus;
  TransportOptions coordinator_options{domain, "coordinator", {}, {}};
  coordinator_options.network = deployment.network_of("coordinator");
  coordinator_options.run_participants = run_participant_names(ProcessLayout(scenario.agent_count(), scenario.deployment.processes));
  if (scenario.security.mode != SecurityMode::kNone) {
    coordinator_options.security = security_files(security_dir(out_dir), "coordinator", scenario.security.mode);
    std::error_code ec;  // the log's folder; the children's logs come later
    std::filesystem::create_directories(out_dir + "/logs", ec);
    coordinator_options.security->log_file = dds_security_log_path(out_dir, "coordinator");
  }
  coordinator_options.participant_index_limit = participant_index_limit(participants);
  coordinator_options.discovery = discovery_plan(layout, "coordinator", coordinator_options.participant_index_limit);
  coordinator_options.run_nodes = lockstep_node_count(scenario);
  const std::string coordinator_backend =
      options.transport == "mixed" ? "cyclone" : options.transport;
  std::unique_ptr<Transport> coordinator_transport;
  // An attempt that is started again replaces the transport while the
  // signal callback may use it.
  std::mutex coordinator_transport_mutex;
  auto close_coordinator_inbox = [&] {
    std::lock_guard lock(coordinator_transport_mutex);
    if (coordinator_transport) coordinator_transport->inbox().close();
  };
  // The launcher's last DDS act: closed within a limit (bounded_teardown.hpp,
  // a Fast DDS 2.9.1 deadlock), after every object declared below that uses
  // it and before the bus it uses.
  struct CloseWithinLimit {
    std::unique_ptr<Transport>& transport;
    ~CloseWithinLimit() { close_coordinator_transport(std::move(transport)); }
  } close_within_limit{coordinator_transport};
  // From here a signal stops the run in order (the previous callback, the
  // start-up one, comes back when this run is over).
  struct CallbackRestore {
    SignalWatcher& watcher;
    std::function<void(int)> previous;
    ~CallbackRestore() { watcher.set_callback(std::move(previous)); }
  } restore{watcher, watcher.set_callback([&](int signo) {
              failure.set("interrupted by " + signal_name(signo));
              close_coordinator_inbox();
            })};

  // The outsiders (rogue_participant): on the run's domain, not in the
  // lockstep (nobody waits for them), started with the run's processes or
  // once the run passed its barrier (RogueParticipantSpec::joins).
  std::unique_ptr<ProcessSupervisor> supervisor;
  auto spawn_rogues = [&](RogueJoin when) {
    for (const AttackSpec* rogue : outsider_attacks(scenario.attacks))
      if (rogue->as<RogueParticipantSpec>().joins == when)
        supervisor->spawn(rogue_child(*rogue, options.bin_dir, scenario_file, out_dir,
                                      options.transport == "mixed" ? "cyclone" : options.transport, domain));
  };
  std::vector<std::unique_ptr<Transport>> inproc_transports;
  std::vector<std::unique_ptr<LockstepNode>> inproc_nodes;
  std::optional<Coordinator> coordinator;
  std::optional<ProgressDisplay> progress;
  std::chrono::steady_clock::time_point stepping_start{}, stepping_end{};
  bool barrier_passed = false;
  // The attempts whose discovery ended in an authentication that never
  // completed, each started again with new participants (summary.json).
  nlohmann::json authentication_restarts = nlohmann::json::array();
  for (int attempt = 1;; ++attempt) {
    try {
      std::unique_ptr<Transport> made = make_transport(coordinator_backend, coordinator_options, &bus);
      std::lock_guard lock(coordinator_transport_mutex);
      coordinator_transport = std::move(made);
    } catch (const Error& e) {
      if (attempt == 1) {
        std::fprintf(stderr, "resbed: %s\n", e.what());
        return 1;
      }
      failure.set("attempt " + std::to_string(attempt) + " could not start: " + e.what());
      break;  // no coordinator: nothing was stepped (summary.json says why)
    }

    // 3. Start the nodes: cooperative tasks on the bus (inproc_scheduler.hpp), or child processes.
    if (options.transport == "inproc") {
      for (const Member& member : members) {
        const std::string& name = member.name;
        inproc_transports.push_back(make_transport("inproc", {domain, name, {}, {}}, &bus));
        try {
          inproc_nodes.push_back(make_node(member, NodeContext{scenario, *inproc_transports.back(), RunPaths{out_dir},
                                                                  node_realtime(member, options.realtime)}));
        } catch (const std::exception& e) {
          failure.set(name + " failed: " + e.what());
          break;
        }
      }
    } else {
      supervisor = std::make_unique<ProcessSupervisor>([&](const ChildExit& exit) {
        if (run_over.load() && exit.exit_code == 0) return;
        // The child's own last error line (it reaches the launcher through a
        // pipe, so even a full disk cannot swallow it).
        failure.set(exit.describe() + (exit.last_message.empty() ? "" : ": " + exit.last_message) + " (see " + out_dir +
                    "/logs/" + exit.name + ".log)");
        close_coordinator_inbox();
      });
      try {
        const bool grouped = scenario.deployment.processes.agents_per_process > 1;
        for (const Member& member : members) {
          const std::string& name = member.name;
          const std::string executable = options.bin_dir + "/resbed-" +
                                         (member.role == Role::kAgent      ? std::string("agent")
                                          : member.role == Role::kAttacker ? std::string("attacker")
                                                                           : name);
          // A process on a host with its own out_dir reads its scenario there
          // and writes there; the launcher copies the outputs back at the end.
          const std::string process_dir = process_out_dir(deployment, member.placed_as, out_dir);
          ChildSpec spec{name, executable,
                         {"--scenario", process_dir == out_dir ? scenario_file : process_dir + "/scenario.yaml", "--out",
                          process_dir, "--transport", member.backend, "--domain", std::to_string(domain)},
                         out_dir + "/logs/" + name + ".log"};
          if (member.role == Role::kAgent) {
            // One agent per process keeps the command line it always had.
            spec.args.push_back(grouped ? "--group" : "--id");
            spec.args.push_back(std::to_string(member.group));
          }
          if (member.role == Role::kAttacker && layout.middleboxes() > 1) {
            spec.args.push_back("--middlebox");
            spec.args.push_back(std::to_string(member.group));
          }
          if (told_about_realtime(member.role) && options.realtime.enabled())
            for (std::string& arg : realtime_arguments(options.realtime)) spec.args.push_back(std::move(arg));
          if (!deployment.is_default())
            for (std::string& arg : network_arguments(deployment.network_of(member.placed_as))) spec.args.push_back(std::move(arg));
          if (const HostSpec* host = deployment.host_of(member.placed_as)) spec = remote_child(*host, spec);
          if (options.spawn) {
            if (!failure.get().empty()) break;  // a signal (or a child's exit) ended the attempt already
            supervisor->spawn(spec);
            continue;
          }
          std::string line = spec.executable;
          for (const std::string& arg : spec.args) line += " " + arg;
          std::fprintf(stderr, "resbed: start %s: %s\n", name.c_str(), line.c_str());
        }
        // The outsiders: on the run's domain, not in the lockstep (nobody waits for them).
        if (options.spawn && failure.get().empty()) spawn_rogues(RogueJoin::kDiscovery);
      } catch (const Error& e) {
        failure.set(e.what());
      }
      supervisor->start_reaping();
    }

    // 4. Coordinate.
    coordinator.emplace(*coordinator_transport, scenario.agent_count(), scenario.step, scenario.steps(),
                        step_timeout(scenario.lockstep), layout.middleboxes());
    progress.emplace(scenario.name + " [" + options.transport + "]", scenario.steps(), scenario.step, options.progress,
                     options.realtime.enabled());
    if (failure.get().empty()) {
      try {
        const Coordinator::ProgressFn on_progress = [&](const Coordinator::Progress& p) {
          progress->update(p.step, p.deadline_misses);
        };
        if (options.transport == "inproc") {
          std::vector<LockstepNode*> nodes;
          for (const auto& node : inproc_nodes) nodes.push_back(node.get());
          InprocScheduler scheduler(nodes, *coordinator_transport, *coordinator);
          try {
            scheduler.run(layout, on_progress);
          } catch (...) {
            stepping_start = scheduler.started_at();
            throw;
          }
          stepping_start = scheduler.started_at();
        } else {
          const Endpoints coordinator_endpoints = endpoints_in(layout, Role::kCoordinator, 0);
          coordinator_transport->open(coordinator_endpoints.writes, coordinator_endpoints.reads);
          finish_join(*coordinator_transport, coordinator_endpoints, std::vector<int32_t>{}, barrier_timeout);
          coordinator->wait_ready(barrier_timeout);
          barrier_passed = true;
          if (options.spawn) spawn_rogues(RogueJoin::kStepping);
          stepping_start = std::chrono::steady_clock::now();
          coordinator->run(on_progress);
        }
        stepping_end = std::chrono::steady_clock::now();
      } catch (const StopRequested&) {
        failure.set("stopped");
      } catch (const std::exception& e) {
        failure.set(e.what());
      }
    }
    run_over.store(true);
    // A run that stepped ends here (it is never started again): its last
    // progress line before the shutdown, as it always was.
    if (barrier_passed || options.transport == "inproc")
      progress->finish(coordinator->completed_steps(), coordinator->deadline_misses());
    // A stopped process (SIGSTOP, a debugger) is the cause of whatever timed
    // out while it could not take part: it is named first (the signals below
    // end its stop).
    bool process_stopped = false;
    if (supervisor && !failure.get().empty() && !watcher.received())
      if (const std::vector<std::string> stopped = supervisor->stopped(); !stopped.empty()) {
        process_stopped = true;
        std::string names;
        for (const std::string& name : stopped) names += (names.empty() ? "" : ", ") + name;
        failure.blame(names + (stopped.size() == 1 ? " was" : " were") + " stopped (SIGSTOP or a debugger)");
      }

    // 5. Shut down in order: stop command, grace period, SIGTERM, SIGKILL.
    try {
      coordinator->stop();  // a closed inbox does not stop the writer
    } catch (const Error&) {
      // The transport may be unusable after a failure; the signals below still work.
    }
    if (supervisor) {
      // An outsider cannot read the stop command of a secured run: it is told
      // by a signal, and writes its ground truth.
      for (const AttackSpec* rogue : outsider_attacks(scenario.attacks))
        supervisor->signal(rogue_participant_name(rogue->name), SIGTERM);
      // Past the barrier every child has the stop command and exits at once
      // (writing its stats); before it, a child may still be in discovery,
      // where only a signal reaches it (it then stops within 100 ms). Each
      // process' DDS teardown tells every other one, so the time all of them
      // need grows with their number: 3 s, and 50 ms a process beyond 60 (a
      // 96-agent run one per process on 2 cores once needed more than 5 s).
      const auto process_count = static_cast<long>(supervisor->running().size());
      const auto extra = std::chrono::milliseconds(50) * std::max(0L, process_count - 60);
      if (!supervisor->wait_all(barrier_passed ? std::chrono::milliseconds(3000) + extra : std::chrono::milliseconds(0))) {
        supervisor->signal_all(SIGTERM);
        supervisor->signal_all(SIGCONT);  // a stopped child handles its SIGTERM too
        if (!supervisor->wait_all(std::chrono::milliseconds(2000) + extra)) {
          supervisor->signal_all(SIGKILL);
          supervisor->wait_all(std::chrono::seconds(3));
        }
      }
      for (const ChildExit& exit : supervisor->exits())
        if (exit.exit_code != 0 && failure.get().empty())
          failure.set(exit.describe() + (exit.last_message.empty() ? "" : ": " + exit.last_message));
      if (const std::string log = supervisor->log_failure(); !log.empty() && failure.get().empty()) failure.set(log);
    }

    // A secured run whose discovery ended because an authentication never
    // completed (Fast DDS 2.9.1, docs/security.md) starts again with new
    // participants: no step was taken, so nothing of the run is lost, and
    // the failed attempt's outputs are kept in attempts/<attempt>/.
    AttemptEnd end;
    end.attempt = attempt;
    end.attempts_allowed = scenario.security.authentication_attempts;
    end.secured = scenario.security.mode != SecurityMode::kNone;
    end.fastdds = options.transport == "fastdds";
    end.spawned = options.spawn;
    end.barrier_passed = barrier_passed;
    end.interrupted = watcher.received();
    end.process_stopped = process_stopped;
    if (supervisor) {
      std::vector<std::string> child_messages;
      for (const ChildExit& exit : supervisor->exits()) child_messages.push_back(exit.last_message);
      end.never_authenticated = never_authenticated_in(failure.get(), child_messages);
    }
    const bool stepped = barrier_passed || options.transport == "inproc";
    if (!start_again(end)) {
      if (!stepped) progress->finish(coordinator->completed_steps(), coordinator->deadline_misses());
      break;
    }
    std::string pair;
    for (const std::string& name : end.never_authenticated) pair += (pair.empty() ? "" : ", ") + name;
    const std::string kept = "attempts/" + std::to_string(attempt);
    // The failure names the logs where they will be: attempts/<attempt>/logs/.
    std::string failure_text = failure.get();
    const std::string logs = out_dir + "/logs/", kept_logs = out_dir + "/" + kept + "/logs/";
    for (std::size_t at = failure_text.find(logs); at != std::string::npos;
         at = failure_text.find(logs, at + kept_logs.size()))
      failure_text.replace(at, logs.size(), kept_logs);
    // Said before the restart's own work (closing, moving the outputs), which
    // can still fail: the run then ends "not started again (why)".
    std::fprintf(stderr,
                 "resbed: attempt %d of %d: discovery ended: DDS Security authentication never completed with %s "
                 "(docs/security.md \"Fast DDS: a handshake that never completes\"); starting the run's processes "
                 "again, this attempt's outputs in %s/%s\n",
                 attempt, scenario.security.authentication_attempts, pair.c_str(), spec::printable(out_dir, 4096).c_str(),
                 kept.c_str());
    coordinator.reset();
    supervisor.reset();  // every child has exited (SIGKILL above at the latest)
    std::unique_ptr<Transport> closing;
    {
      std::lock_guard lock(coordinator_transport_mutex);
      closing = std::move(coordinator_transport);
    }
    const int abandoned_before = abandoned_teardowns();
    close_coordinator_transport(std::move(closing));
    std::string not_again;
    if (abandoned_teardowns() > abandoned_before) {
      not_again = "the launcher's DDS participant did not close";
    } else {
      try {
        directory_lock->set_aside_attempt(kept);
      } catch (const OutputError& e) {
        not_again = e.what();
      }
    }
    if (!not_again.empty()) {
      failure.blame("not started again (" + not_again + ")");
      progress->finish(0, 0);
      break;
    }
    authentication_restarts.push_back({{"attempt", attempt},
                                       {"never_authenticated", end.never_authenticated},
                                       {"failure", failure_text},
                                       {"outputs", kept}});
    failure.clear();
    // A signal during the restart ends the run: its callback's failure came
    // after the attempt's (and was kept out) or was just cleared; one after
    // this check is the next attempt's failure and stops its spawning.
    if (watcher.received()) {
      failure.set("interrupted by " + signal_name(watcher.signal()) + " before attempt " + std::to_string(attempt + 1));
      progress->finish(0, 0);
      break;
    }
    run_over.store(false);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  // 6. Collect: the outputs of hosts with their own out_dir first (also
  // after a failure: their traces up to the last step count), then no trace
  // keeps a row of a step that did not complete.
  if (supervisor && options.spawn)
    for (const HostSpec& host : deployment.hosts)
      if (const std::string error = collect_outputs(host, out_dir); !error.empty() && failure.get().empty())
        failure.set(error);

  // No coordinator: an attempt that could not be started again (nothing was stepped).
  const uint32_t steps_completed =
      coordinator ? std::min(scenario.steps(), steps_known_completed(out_dir, *coordinator, layout)) : 0;
  if (steps_completed < scenario.steps())
    if (const std::string error = cut_traces(out_dir, steps_completed); !error.empty() && failure.get().empty())
      failure.set(error);
  // A split middlebox's parts become the ground truth of one (middlebox_merge.hpp).
  if (const std::string error = merge_middlebox_outputs(out_dir, layout.middleboxes()); !error.empty() && failure.get().empty())
    failure.set(error);
  RunFacts facts;
  facts.transport = options.transport;
  facts.steps_completed = steps_completed;
  facts.wall_time_s = wall;
  facts.failure = failure.get();
  facts.success = facts.failure.empty() && facts.steps_completed == scenario.steps();
  if (!facts.success && facts.failure.empty()) facts.failure = "run ended early";
  // The outsiders' expectations: a detection the scenario expects is its pass.
  std::vector<RogueVerdict> rogue_verdicts;
  if (options.spawn && options.transport != "inproc")
    for (const AttackSpec* rogue : outsider_attacks(scenario.attacks))
      rogue_verdicts.push_back(judge_rogue(*rogue, out_dir, facts.success ? std::string() : facts.failure));
  nlohmann::json summary = build_summary(scenario, out_dir, facts);  // a failure stays one
  if (!authentication_restarts.empty()) summary["authentication_restarts"] = authentication_restarts;
  // A scalar a sweep's table keeps (sweep_table.cpp flattens scalars only).
  if (scenario.security.mode != SecurityMode::kNone)
    summary["authentication_attempts_used"] = static_cast<int>(authentication_restarts.size()) + 1;
  if (!rogue_verdicts.empty()) {
    bool all_met = true, detected = false;
    nlohmann::json list = nlohmann::json::array();
    for (const RogueVerdict& v : rogue_verdicts) {
      list.push_back(v.entry);
      all_met = all_met && v.met;
      detected = detected || (v.met && v.outcome == "detected");
      std::fprintf(stderr, "resbed: rogue_participant '%s': %s: %s\n", v.entry.value("name", "").c_str(),
                   v.outcome.c_str(), spec::printable(v.why, 2000).c_str());
    }
    summary["rogue_participants"] = list;
    if (!all_met) {
      std::string why;
      for (const RogueVerdict& v : rogue_verdicts)
        if (!v.met) why += (why.empty() ? "" : "; ") + ("rogue_participant '" + v.entry.value("name", "") + "' expected " +
                                                        v.entry.value("expect", "") + ": " + v.why);
      facts.success = false;
      facts.failure = why;
      summary["success"] = false;
      summary["failure"] = why;
    } else if (detected) {
      // The run stopped because the forgery was visible, as expected: the
      // scenario passes; what stopped the run stays in the summary.
      facts.success = true;
      summary["success"] = true;
      summary["stopped_by_detection"] = summary.value("failure", facts.failure);
      summary.erase("failure");
    }
  }
  summary["mode"] = "sampled";  // the lockstep run of the sampled-data scheme (`resbed reference`: "reference")
  summary["domain_id"] = domain;
  // build_summary() copies the plant's lateness record; a paced run whose
  // plant wrote none (it died) still says what was asked.
  if (options.realtime.enabled() && !summary.contains("realtime"))
    summary["realtime"] = {{"factor", options.realtime.factor},
                           {"overrun", overrun_policy_text(options.realtime)},
                           {"recorded", false}};
  if (stepping_start > wall_start)
    // Wall time from the launcher's start to step 0: spawning the processes
    // and the discovery barrier (inproc: building the nodes).
    summary["wall_startup_s"] = std::chrono::duration<double>(stepping_start - wall_start).count();
  if (stepping_end > stepping_start && facts.steps_completed > 0) {
    // Wall time of the lockstep itself (barrier and shutdown excluded), per step.
    summary["wall_per_step_s"] =
        std::chrono::duration<double>(stepping_end - stepping_start).count() / facts.steps_completed;
  }
  // Atomic (a reader never sees a part), into the space reserved at the start.
  std::string summary_error;
  try {
    write_file_atomically(out_dir + "/summary.json",
                          summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  } catch (const OutputError& e) {
    summary_error = e.what();
  }
  const std::string shown_out = spec::printable(out_dir, 4096);
  if (!facts.success || !summary.value("success", false)) {  // the summary fails a run whose traces are missing
    const auto failure = summary.find("failure");
    std::fprintf(stderr, "resbed: run failed after %u of %u steps: %s\n", facts.steps_completed, scenario.steps(),
                 spec::printable(failure != summary.end() && failure->is_string() ? failure->get<std::string>()
                                                                                  : facts.failure,
                                 4000)
                     .c_str());
    if (!summary_error.empty()) std::fprintf(stderr, "resbed: %s; there is no summary.json\n", summary_error.c_str());
    std::fprintf(stderr, "resbed: outputs in %s\n", shown_out.c_str());
    return 1;
  }
  if (!summary_error.empty()) {
    std::fprintf(stderr, "resbed: run failed after %u of %u steps: %s; there is no summary.json\nresbed: outputs in %s\n",
                 facts.steps_completed, scenario.steps(), summary_error.c_str(), shown_out.c_str());
    return 1;
  }
  if (summary.contains("realtime") && summary["realtime"].value("recorded", false)) {
    const auto& rt = summary["realtime"];
    std::fprintf(stderr, "resbed: real time at %gx: %s deadline misses (longest run %s), lateness p50 %.1f us, p99 %.1f us, max %.1f us\n",
                 rt.value("factor", 0.0), rt["deadline_misses"].dump().c_str(), rt["longest_miss_run"].dump().c_str(),
                 rt.value("lateness_p50_s", 0.0) * 1e6, rt.value("lateness_p99_s", 0.0) * 1e6,
                 rt.value("lateness_max_s", 0.0) * 1e6);
  }
  if (summary.contains("stopped_by_detection")) {
    std::fprintf(stderr, "resbed: %s passed: the outsider was detected after %u of %u steps, as expected\nresbed: outputs in %s\n",
                 scenario.name.c_str(), facts.steps_completed, scenario.steps(), shown_out.c_str());
    return 0;
  }
  const auto& metrics = summary["metrics"];
  std::fprintf(stderr, "resbed: %s done: %u steps, %.3f s sim in %.2f s wall (RTF %.2fx); mse_tail = %s; digest %s\n"
                       "resbed: outputs in %s\n",
               scenario.name.c_str(), facts.steps_completed, summary["sim_time_s"].get<double>(), wall,
               summary["real_time_factor"].get<double>(), metrics["mse_tail"].dump().c_str(),
               summary["trace_digest"].get<std::string>().c_str(), shown_out.c_str());
  return 0;
}

}  // namespace

RunDirectoryLock prepare_run_directory(const std::string& out_dir, const std::string& command_line) {
  RunDirectoryLock lock = claim_run_directory(out_dir, command_line);
  lock.empty_previous_run();
  return lock;
}

int run_scenario(const RunOptions& options) {
  try {
    if (options.signals != nullptr) return run_one(options, *options.signals);
    // Called without the program's watcher (tests): a watcher of its own.
    SignalWatcher own([](int signo) {
      std::fprintf(stderr, "resbed: interrupted by %s\n", signal_name(signo).c_str());
      ::_exit(1);
    });
    return run_one(options, own);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "resbed: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "resbed: run failed: %s\n", spec::printable(e.what(), 4000).c_str());
    return 1;
  }
}

int run_scenarios(const std::vector<std::string>& scenario_paths, const RunOptions& options) {
  if (scenario_paths.size() == 1) {
    RunOptions one = options;
    one.scenario_path = scenario_paths.front();
    return run_scenario(one);
  }
  std::vector<std::string> names;
  for (const std::string& path : scenario_paths) {
    try {
      const Scenario sc = load_scenario(path, options.overrides);
      warning_log().print(sc.warnings, std::cerr);
      names.push_back(sc.name);
    } catch (const ScenarioError& e) {
      std::fprintf(stderr, "resbed: %s\n", e.what());
      return 2;
    }
  }
  for (std::size_t i = 0; i < names.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (names[i] == names[j] && !options.out_dir.empty()) {
        std::fprintf(stderr, "resbed: %s and %s have the same name '%s': their outputs would collide in %s\n",
                     scenario_paths[j].c_str(), scenario_paths[i].c_str(), names[i].c_str(), options.out_dir.c_str());
        return 2;
      }
  // A run that fails (exit 1: the scheme blew up, a process died) is a
  // result like any other, so the set goes on; a signal or bad input
  // (exit 2) ends it.
  std::vector<std::string> failed;
  for (std::size_t i = 0; i < scenario_paths.size(); ++i) {
    RunOptions one = options;
    one.scenario_path = scenario_paths[i];
    if (!options.out_dir.empty()) one.out_dir = options.out_dir + "/" + names[i];
    std::fprintf(stderr, "resbed: [%zu/%zu] %s\n", i + 1, scenario_paths.size(), scenario_paths[i].c_str());
    const int code = run_scenario(one);
    if (abandoned_teardowns() > 0) {
      // Its participant holds the vendor's locks: the next run could not
      // create one (bounded_teardown.hpp).
      std::fprintf(stderr, "resbed: stopping the set after %s: its DDS participant did not close\n",
                   scenario_paths[i].c_str());
      return code == 0 ? 1 : code;
    }
    if (code == 0) continue;
    if (code != 1 || (options.signals != nullptr && options.signals->received())) {
      std::fprintf(stderr, "resbed: stopping the set after %s (exit %d)\n", scenario_paths[i].c_str(), code);
      return code;
    }
    failed.push_back(names[i]);
  }
  if (failed.empty()) return 0;
  std::string list;
  for (const std::string& name : failed) list += (list.empty() ? "" : ", ") + name;
  std::fprintf(stderr, "resbed: %zu of %zu runs failed: %s\n", failed.size(), scenario_paths.size(), list.c_str());
  return 1;
}

}  // namespace resbed
