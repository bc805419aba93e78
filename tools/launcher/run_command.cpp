#include "run_command.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>
#include <variant>

#include "agents/agent_node.hpp"
#include "design_command.hpp"
#include "attacker/attacker_node.hpp"
#include "inproc/inproc_transport.hpp"
#include "plant/plant_node.hpp"
#include "process_supervisor.hpp"
#include "progress.hpp"
#include "resbed/csv_trace.hpp"
#include "resbed/errors.hpp"
#include "resbed/lockstep.hpp"
#include "resbed/run_summary.hpp"
#include "resbed/signals.hpp"
#include "resbed/transport_factory.hpp"

namespace resbed {
namespace {

/// The node a process of the run plays, and its backend.
struct Member {
  Role role;
  int agent_id;
  std::string backend;
};

std::vector<Member> members_of(const Scenario& scenario, const std::string& transport) {
  std::vector<Member> members;
  auto backend_for = [&](Role role, int agent_id) -> std::string {
    if (transport != "mixed") return transport;
    // mixed: plant and attacker on Fast DDS, agents alternating (odd ids on
    // Cyclone) so that agent links cross vendors too.
    if (role == Role::kAgent) return agent_id % 2 == 1 ? "cyclone" : "fastdds";
    return "fastdds";
  };
  members.push_back({Role::kPlant, 0, backend_for(Role::kPlant, 0)});
  members.push_back({Role::kAttacker, 0, backend_for(Role::kAttacker, 0)});
  for (int i = 1; i <= scenario.agent_count(); ++i) members.push_back({Role::kAgent, i, backend_for(Role::kAgent, i)});
  return members;
}

std::unique_ptr<Node> make_node(const Member& member, const NodeContext& context) {
  switch (member.role) {
    case Role::kPlant: return make_plant_node(context);
    case Role::kAttacker: return make_attacker_node(context);
    case Role::kAgent: return make_agent_node(context, member.agent_id);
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

void prepare_out_dir(const std::string& out_dir) {
  for (const char* sub : {"traces", "stats", "logs"}) std::filesystem::remove_all(out_dir + "/" + sub);
  std::filesystem::remove(out_dir + "/summary.json");
  make_directories(out_dir + "/traces");
  make_directories(out_dir + "/stats");
  make_directories(out_dir + "/logs");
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

 private:
  mutable std::mutex mutex_;
  std::string message_;
};

}  // namespace

namespace {
/// Designing on the fly: when the scenario names a gains file that does not
/// exist and has a design: section, the design runs first (resbed design),
/// its gains go to <out_dir>/gains.yaml, and the run uses them. Returns the
/// options to run with, or an exit code (1 infeasible, 2 bad input).
std::variant<RunOptions, int> with_designed_gains(const RunOptions& options) {
  std::optional<std::string> missing;
  Scenario for_design;
  try {
    missing = missing_gains_file(options.scenario_path, options.overrides);
    if (!missing) return options;
    for_design = load_scenario_for_design(options.scenario_path, options.overrides);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "resbed: %s\n", e.what());
    return 2;
  }
  if (!for_design.design) {
    std::fprintf(stderr, "resbed: %s: gains_file: %s does not exist, and the scenario has no design: section to compute it\n",
                 options.scenario_path.c_str(), missing->c_str());
    return 2;
  }
  RunOptions designed = options;
  if (designed.out_dir.empty()) designed.out_dir = default_out_dir(for_design, options.transport);
  std::filesystem::create_directories(designed.out_dir);
  DesignOptions design;
  design.scenario_path = options.scenario_path;
  design.overrides = options.overrides;
  design.out_path = std::filesystem::absolute(designed.out_dir + "/gains.yaml").string();
  std::fprintf(stderr, "resbed: %s does not exist: designing the gains first (%s)\n", missing->c_str(),
               design.out_path.c_str());
  if (const int code = design_scenario(design); code != 0) return code;
  designed.overrides.push_back("gains_file=" + design.out_path);
  return designed;
}
}  // namespace

int run_scenario(const RunOptions& requested) {
  const std::variant<RunOptions, int> prepared = with_designed_gains(requested);
  if (const int* code = std::get_if<int>(&prepared)) return *code;
  const RunOptions& options = std::get<RunOptions>(prepared);
  // 1. Validate everything before anything starts.
  Scenario scenario;
  std::string resolved;
  try {
    scenario = load_scenario(options.scenario_path, options.overrides);
    resolved = resolved_scenario_yaml(options.scenario_path, options.overrides);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "resbed: %s\n", e.what());
    return 2;
  }
  if (!options.spawn && options.transport == "inproc") {
    std::fprintf(stderr, "resbed: --no-spawn needs a DDS transport (cyclone, fastdds or mixed), not inproc\n");
    return 2;
  }
  const std::string out_dir = options.out_dir.empty() ? default_out_dir(scenario, options.transport) : options.out_dir;
  const int domain = options.domain >= 0 ? options.domain : 100 + static_cast<int>(::getpid() % 100);
  try {
    prepare_out_dir(out_dir);
    std::ofstream(out_dir + "/scenario.yaml") << resolved;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "resbed: cannot prepare %s: %s\n", out_dir.c_str(), e.what());
    return 2;
  }
  const std::string scenario_file = out_dir + "/scenario.yaml";
  const std::vector<Member> members = members_of(scenario, options.transport);
  const auto barrier_timeout = discovery_timeout(scenario.lockstep);

  FailureLatch failure;
  std::atomic<bool> run_over{false};
  const auto wall_start = std::chrono::steady_clock::now();

  // 2. The coordinator's transport (inproc: the shared bus).
  InprocBus bus;
  TransportOptions coordinator_options{domain, "coordinator"};
  const std::string coordinator_backend =
      options.transport == "mixed" ? "cyclone" : options.transport;
  std::unique_ptr<Transport> coordinator_transport;
  try {
    coordinator_transport = make_transport(coordinator_backend, coordinator_options, &bus);
  } catch (const Error& e) {
    std::fprintf(stderr, "resbed: %s\n", e.what());
    return 1;
  }
  SignalWatcher watcher([&](int signo) {
    failure.set(std::string("interrupted by ") + strsignal(signo));
    coordinator_transport->inbox().close();
  });

  // 3. Start the nodes: threads on the bus, or child processes.
  std::vector<std::unique_ptr<Transport>> inproc_transports;
  std::vector<std::thread> inproc_threads;
  std::unique_ptr<ProcessSupervisor> supervisor;
  if (options.transport == "inproc") {
    for (const Member& member : members) {
      const std::string name = node_name(member.role, member.agent_id);
      inproc_transports.push_back(make_transport("inproc", {domain, name}, &bus));
      Transport* transport = inproc_transports.back().get();
      inproc_threads.emplace_back([&, member, transport, name] {
        try {
          std::unique_ptr<Node> node = make_node(member, NodeContext{scenario, *transport, RunPaths{out_dir}});
          node->run();
        } catch (const std::exception& e) {
          failure.set(name + " failed: " + e.what());
          coordinator_transport->inbox().close();
        }
      });
    }
  } else {
    supervisor = std::make_unique<ProcessSupervisor>([&](const ChildExit& exit) {
      if (run_over.load() && exit.exit_code == 0) return;
      failure.set(exit.describe() + " (see " + out_dir + "/logs/" + exit.name + ".log)");
      coordinator_transport->inbox().close();
    });
    try {
      for (const Member& member : members) {
        const std::string name = node_name(member.role, member.agent_id);
        std::string executable = options.bin_dir + "/resbed-" +
                                 (member.role == Role::kAgent ? std::string("agent") : name);
        ChildSpec spec{name, executable,
                       {"--scenario", scenario_file, "--out", out_dir, "--transport", member.backend, "--domain",
                        std::to_string(domain)},
                       out_dir + "/logs/" + name + ".log"};
        if (member.role == Role::kAgent) {
          spec.args.push_back("--id");
          spec.args.push_back(std::to_string(member.agent_id));
        }
        if (options.spawn) {
          supervisor->spawn(spec);
          continue;
        }
        std::string line = spec.executable;
        for (const std::string& arg : spec.args) line += " " + arg;
        std::fprintf(stderr, "resbed: start %s: %s\n", name.c_str(), line.c_str());
      }
    } catch (const Error& e) {
      failure.set(e.what());
    }
    supervisor->start_reaping();
  }

  // 4. Coordinate.
  Coordinator coordinator(*coordinator_transport, scenario.agent_count(), scenario.step, scenario.steps(), step_timeout(scenario.lockstep));
  ProgressDisplay progress(scenario.name + " [" + options.transport + "]", scenario.steps(), scenario.step,
                           options.progress);
  std::chrono::steady_clock::time_point stepping_start{}, stepping_end{};
  if (failure.get().empty()) {
    try {
      join_run(*coordinator_transport, Role::kCoordinator, 0, scenario.agent_count(), barrier_timeout);
      coordinator.wait_ready(barrier_timeout);
      stepping_start = std::chrono::steady_clock::now();
      coordinator.run([&](const Coordinator::Progress& p) { progress.update(p.step); });
      stepping_end = std::chrono::steady_clock::now();
    } catch (const StopRequested&) {
      failure.set("stopped");
    } catch (const Error& e) {
      failure.set(e.what());
    }
  }
  run_over.store(true);
  progress.finish(coordinator.completed_steps());

  // 5. Shut down in order: stop command, grace period, SIGTERM, SIGKILL.
  try {
    coordinator.stop();  // a closed inbox does not stop the writer
  } catch (const Error&) {
    // The transport may be unusable after a failure; the signals below still work.
  }
  if (supervisor) {
    if (!supervisor->wait_all(std::chrono::seconds(5))) {
      supervisor->signal_all(SIGTERM);
      if (!supervisor->wait_all(std::chrono::seconds(3))) {
        supervisor->signal_all(SIGCONT);  // a stopped (hung) child only dies by SIGKILL
        supervisor->signal_all(SIGKILL);
        supervisor->wait_all(std::chrono::seconds(3));
      }
    }
    for (const ChildExit& exit : supervisor->exits())
      if (exit.exit_code != 0 && failure.get().empty()) failure.set(exit.describe());
  }
  for (std::thread& thread : inproc_threads) thread.join();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  // 6. Collect.
  RunFacts facts;
  facts.transport = options.transport;
  facts.steps_completed = coordinator.completed_steps();
  facts.wall_time_s = wall;
  facts.failure = failure.get();
  facts.success = facts.failure.empty() && facts.steps_completed == scenario.steps();
  if (!facts.success && facts.failure.empty()) facts.failure = "run ended early";
  nlohmann::json summary = build_summary(scenario, out_dir, facts);
  summary["domain_id"] = domain;
  if (stepping_end > stepping_start && facts.steps_completed > 0) {
    // Wall time of the lockstep itself (barrier and shutdown excluded), per step.
    summary["wall_per_step_s"] =
        std::chrono::duration<double>(stepping_end - stepping_start).count() / facts.steps_completed;
  }
  std::ofstream(out_dir + "/summary.json") << summary.dump(2) << "\n";

  if (!facts.success || !summary.value("success", false)) {  // the summary fails a run whose traces are missing
    std::fprintf(stderr, "resbed: run failed after %u of %u steps: %s\nresbed: outputs in %s\n",
                 facts.steps_completed, scenario.steps(), summary.value("failure", facts.failure).c_str(),
                 out_dir.c_str());
    return 1;
  }
  const auto& metrics = summary["metrics"];
  std::fprintf(stderr, "resbed: %s done: %u steps, %.3f s sim in %.2f s wall (RTF %.2fx); mse_tail = %s; digest %s\n"
                       "resbed: outputs in %s\n",
               scenario.name.c_str(), facts.steps_completed, summary["sim_time_s"].get<double>(), wall,
               summary["real_time_factor"].get<double>(), metrics["mse_tail"].dump().c_str(),
               summary["trace_digest"].get<std::string>().c_str(), out_dir.c_str());
  return 0;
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
      names.push_back(load_scenario(path, options.overrides).name);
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
  for (std::size_t i = 0; i < scenario_paths.size(); ++i) {
    RunOptions one = options;
    one.scenario_path = scenario_paths[i];
    if (!options.out_dir.empty()) one.out_dir = options.out_dir + "/" + names[i];
    std::fprintf(stderr, "resbed: [%zu/%zu] %s\n", i + 1, scenario_paths.size(), scenario_paths[i].c_str());
    if (const int code = run_scenario(one); code != 0) {
      std::fprintf(stderr, "resbed: stopping the set after %s (exit %d)\n", scenario_paths[i].c_str(), code);
      return code;
    }
  }
  return 0;
}

}  // namespace resbed
