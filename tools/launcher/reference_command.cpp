/// @file reference_command.cpp
#include "reference_command.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "resbed/attack.hpp"
#include "plant/noise_source.hpp"
#include "plant/plant_node.hpp"
#include "progress.hpp"
#include "resbed/agent_setup.hpp"
#include "resbed/csv_trace.hpp"
#include "resbed/errors.hpp"
#include "resbed/finite_values.hpp"
#include "resbed/output_file.hpp"
#include "resbed/reference_loop.hpp"
#include "resbed/stepping_integrator.hpp"
#include "resbed/warning_log.hpp"
#include "resbed/registry.hpp"
#include "resbed/rng.hpp"
#include "resbed/run_summary.hpp"
#include "resbed/signals.hpp"
#include "resbed/spec/reader.hpp"
#include "run_command.hpp"

namespace resbed {

namespace {

std::string default_reference_dir(const Scenario& scenario) {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  return "runs/" + scenario.name + "-reference-" + stamp;
}

/// The node of agents[k]'s kind key (`algorithm:` or the deprecated `estimator:`), or the entry.
const spec::Node& kind_node(const spec::Node& root, std::size_t k, std::string& path) {
  path = "agents[" + std::to_string(k) + "]";
  const spec::Node* agents = root.is_map() ? root.find("agents") : nullptr;
  if (agents == nullptr || !agents->is_seq() || k >= agents->items.size()) return root;
  const spec::Node& entry = agents->items[k];
  for (const char* key : {"algorithm", "estimator"})
    if (const spec::Node* n = entry.is_map() ? entry.find(key) : nullptr) {
      path += std::string(".") + key;
      return *n;
    }
  return entry;
}

/// attacks[k] of the tree, or the root.
const spec::Node& attack_node(const spec::Node& root, std::size_t k) {
  const spec::Node* attacks = root.is_map() ? root.find("attacks") : nullptr;
  if (attacks == nullptr || !attacks->is_seq() || k >= attacks->items.size()) return root;
  const spec::Node& entry = attacks->items[k];
  if (const spec::Node* kind = entry.is_map() ? entry.find("kind") : nullptr) return *kind;
  return entry;
}

/// Writes what `resbed run` writes, from the reference's samples.
class TraceWriter final : public ReferenceObserver {
 public:
  TraceWriter(const Scenario& scenario, const std::string& out_dir, const PlantModel& plant,
              const std::vector<ReferenceAgent>& agents, ProgressDisplay& progress, const std::atomic<int>& interrupt)
      : scenario_(scenario), progress_(progress), interrupt_(interrupt) {
    const std::string traces = out_dir + "/traces";
    std::vector<std::string> columns{"step", "time"};
    state_names_ = plant.state_names();
    for (const std::string& name : state_names_) columns.push_back(name);
    truth_ = std::make_unique<CsvTrace>(traces + "/true_state.csv", columns);
    for (const ReferenceAgent& a : agents) {
      const std::string suffix = "_agent_" + std::to_string(a.id) + ".csv";
      Files f;
      columns = {"step", "time"};
      const int record = scenario.record_size(a.id);
      for (int i = 0; i < record; ++i) f.record_names.push_back("z" + std::to_string(i + 1));
      columns.insert(columns.end(), f.record_names.begin(), f.record_names.end());
      f.estimate = std::make_unique<CsvTrace>(traces + "/estimate" + suffix, columns);
      const std::vector<InternalColumn> internal = a.law->internal_columns();
      if (!internal.empty()) {
        columns = {"step", "time"};
        for (const InternalColumn& c : internal) f.internal_names.push_back(c.name);
        columns.insert(columns.end(), f.internal_names.begin(), f.internal_names.end());
        f.internals = std::make_unique<CsvTrace>(traces + "/internals" + suffix, columns);
      }
      const std::vector<int> sensors = plant.sensor_ids();
      if (std::find(sensors.begin(), sensors.end(), a.id) != sensors.end()) {
        f.channel_sizes = plant.channel_sizes(a.id);
        columns = {"step", "time"};
        for (std::size_t c = 0; c < f.channel_sizes.size(); ++c) {
          columns.push_back("delivered_c" + std::to_string(c));
          for (int r = 0; r < f.channel_sizes[c]; ++r)
            columns.push_back("y_c" + std::to_string(c) + "_" + std::to_string(r + 1));
        }
        f.measurements = std::make_unique<CsvTrace>(traces + "/measurements" + suffix, columns);
      }
      f.record_size = record;
      files_[a.id] = std::move(f);
    }
    transmissions_ = std::make_unique<CsvTrace>(
        traces + "/transmissions.csv",
        std::vector<std::string>{"step", "time", "kind", "from", "to", "channel", "message", "outcome"});
    attack_log_ = std::make_unique<CsvTrace>(
        traces + "/attack_log.csv",
        std::vector<std::string>{"step", "time", "attack", "kind", "link", "from", "to", "channel", "ack", "action",
                                 "delivery_step", "original", "delivered"});
  }

  void on_sample(long k, double t, const Eigen::VectorXd& x, const std::vector<ReferenceAgentSample>& agents) override {
    if (const int signo = interrupt_.load()) throw RunError("interrupted by " + signal_name(signo));
    const uint32_t step = static_cast<uint32_t>(k);
    // The contract of `resbed run` (finite_values.hpp): a quantity that is
    // not finite ends the reference, named; run_reference() adds the time.
    require_finite(x, state_names_, "state", "plant", step);
    truth_->row(step, t, x);
    for (const ReferenceAgentSample& a : agents) {
      Files& f = files_.at(a.id);
      const Eigen::VectorXd& record = a.law->record();
      if (record.size() != f.record_size)
        throw RunError("agent-" + std::to_string(a.id) + ": its continuous law records " +
                       std::to_string(record.size()) + " entries, the kind declares " + std::to_string(f.record_size));
      require_finite(record, f.record_names, "recorded entry", "agent-" + std::to_string(a.id), step);
      f.estimate->row(step, t, record);
      if (f.internals) {
        const Eigen::VectorXd internals = a.law->internals();
        require_finite(internals, f.internal_names, "internal", "agent-" + std::to_string(a.id), step);
        f.internals->row(step, t, internals);
      }
      if (f.measurements) {
        std::vector<std::string> cells{std::to_string(step), format_double(t)};
        int row = 0;
        for (int size : f.channel_sizes) {
          cells.push_back("1");  // a continuous signal: always there
          for (int r = 0; r < size; ++r) cells.push_back(format_double(a.y[row + r]));
          row += size;
        }
        f.measurements->row(cells);
      }
    }
    last_step_ = step;
    progress_.update(step, 0);
  }

  void on_step(double t, double, const IntegratorStatistics&, const Eigen::VectorXd&) override {
    if (const int signo = interrupt_.load()) throw RunError("interrupted by " + signal_name(signo));
    progress_.update(sample_index(t), 0);
  }

  void on_transmission(const ReferenceTransmission& tx) override {
    const uint32_t step = sample_index(tx.t);
    const LinkId link{LinkKind::kEstimate, tx.from, tx.to, -1};
    Link& counts = links_[link];
    ++counts.sent;
    if (tx.delivered) ++counts.delivered;
    else ++counts.dropped;
    if (tx.altered) ++counts.altered;
    transmissions_->row({std::to_string(step), format_double(tx.t), "estimate", "agent-" + std::to_string(tx.from),
                         "agent-" + std::to_string(tx.to), "-1", "data", tx.delivered ? "delivered" : "dropped"});
    if (!tx.attack.empty()) {
      std::string& kind = attack_kinds_[tx.attack];
      attack_log_->row({std::to_string(step), format_double(tx.t), tx.attack, kind, to_string(link),
                        "agent-" + std::to_string(tx.from), "agent-" + std::to_string(tx.to), "-1", "0",
                        tx.delivered ? "altered" : "dropped", std::to_string(step), values_text(tx.sent),
                        tx.delivered ? values_text(tx.received) : ""});
      if (tx.delivered) ++attack_counts_[tx.attack].altered;
      else ++attack_counts_[tx.attack].dropped;
    }
  }

  void on_attack_switch(double t, const ContinuousAttack& attack, bool active) override {
    attack_kinds_[attack.name()] = attack.kind();
    const uint32_t step = sample_index(t);
    attack_log_->row({std::to_string(step), format_double(t), attack.name(), attack.kind(), "", "", "", "", "0",
                      active ? "active" : "inactive", std::to_string(step), "", ""});
  }

  void flush() {
    truth_->write_committed();
    for (auto& [id, f] : files_)
      for (CsvTrace* trace : {f.estimate.get(), f.internals.get(), f.measurements.get()})
        if (trace) trace->write_committed();
    transmissions_->write_committed();
    attack_log_->write_committed();
  }

  /// stats/attacker.json's `links` and `attacks`, as the middlebox writes them.
  nlohmann::json attacker_stats(const std::vector<std::unique_ptr<ContinuousAttack>>& attacks) const {
    nlohmann::json links = nlohmann::json::array();
    for (const LinkId& l : scenario_.links()) {
      nlohmann::json j{{"kind", l.kind == LinkKind::kMeasurement ? "measurement"
                                : l.kind == LinkKind::kActuation ? "actuation"
                                                                 : "estimate"},
                       {"from", l.from == 0 ? std::string("plant") : "agent-" + std::to_string(l.from)},
                       {"to", l.to == 0 ? std::string("plant") : "agent-" + std::to_string(l.to)}};
      if (l.kind == LinkKind::kActuation) j["channel"] = l.channel;
      if (l.kind == LinkKind::kEstimate) {
        const auto it = links_.find(l);
        const Link c = it == links_.end() ? Link{} : it->second;
        j["sent"] = c.sent;
        j["delivered"] = c.delivered;
        j["dropped"] = c.dropped;
        j["altered"] = c.altered;
      } else {
        j["continuous"] = true;  // a signal, not samples: nothing to count
      }
      links.push_back(std::move(j));
    }
    nlohmann::json list = nlohmann::json::array();
    for (const auto& a : attacks) {
      const auto it = attack_counts_.find(a->name());
      const Counts c = it == attack_counts_.end() ? Counts{} : it->second;
      nlohmann::json windows = nlohmann::json::array();
      for (const auto& [s, e] : a->windows())
        if (s <= scenario_.duration) windows.push_back({s, std::min(e, scenario_.duration)});
      list.push_back({{"name", a->name()}, {"kind", a->kind()}, {"active_windows", windows},
                      {"dropped", c.dropped}, {"altered", c.altered}, {"continuous", a->acts_on_signals()}});
    }
    return {{"links", links}, {"attacks", list}};
  }

  uint32_t last_step() const { return last_step_; }

 private:
  struct Files {
    std::unique_ptr<CsvTrace> estimate, internals, measurements;
    std::vector<std::string> record_names, internal_names;
    std::vector<int> channel_sizes;
    int record_size = 0;
  };
  struct Link {
    uint64_t sent = 0, delivered = 0, dropped = 0, altered = 0;
  };
  struct Counts {
    uint64_t dropped = 0, altered = 0;
  };

  uint32_t sample_index(double t) const {
    return static_cast<uint32_t>(std::max(0.0, std::floor(t / scenario_.step + 1e-9)));
  }
  static std::string values_text(const Eigen::VectorXd& v) {
    std::string out;
    for (Eigen::Index i = 0; i < v.size(); ++i) out += (i ? " " : "") + format_double(v[i]);
    return out;
  }

  const Scenario& scenario_;
  ProgressDisplay& progress_;
  const std::atomic<int>& interrupt_;
  std::vector<std::string> state_names_;
  std::unique_ptr<CsvTrace> truth_, transmissions_, attack_log_;
  std::map<int, Files> files_;
  std::map<LinkId, Link> links_;
  std::map<std::string, Counts> attack_counts_;
  std::map<std::string, std::string> attack_kinds_;
  uint32_t last_step_ = 0;
};

/// What `resbed reference` needs of the scenario, checked before anything is
/// written: a continuous law for every agent, a continuous form for every
/// attack. Throws ScenarioError at the offending key.
struct Prepared {
  std::vector<ReferenceAgent> agents;
  std::vector<std::unique_ptr<ContinuousAttack>> attacks;
};

Prepared prepare(const Scenario& scenario, const ReferenceOptions& options) {
  const spec::Node root = scenario_tree(options.scenario_path, options.overrides);
  Prepared p;
  if (scenario.plant.model == "fmu") {
    // The closed loop is one ODE of the plant's f(t, x, u, w); an FMU plant
    // steps itself (plant/plant_stepper.hpp) and holds its own state.
    const spec::Node* plant = root.find("plant");
    const spec::Node* model = plant != nullptr && plant->is_map() ? plant->find("model") : nullptr;
    spec::fail(model != nullptr ? *model : root, "plant.model",
               "plant kind 'fmu' steps the FMU itself (its state is the FMU's), so `resbed reference` cannot "
               "integrate it in the closed loop's one ODE");
  }
  for (std::size_t k = 0; k < scenario.agents.size(); ++k) {
    const AgentSpec& spec = scenario.agents[k];
    const AgentKindEntry* kind = registry().agent(spec.algorithm);
    std::string path;
    const spec::Node& node = kind_node(root, k, path);
    if (kind == nullptr || !kind->continuous) {
      std::string with;
      for (const std::string& name : registry().agent_kinds()) {
        const AgentKindEntry* e = registry().agent(name);
        if (e && e->continuous) with += (with.empty() ? "" : ", ") + name;
      }
      spec::fail(node, path,
                 "agent kind '" + spec.algorithm +
                     "' has no continuous-time law, so `resbed reference` cannot integrate it (kinds with one: " + with +
                     ")");
    }
    ReferenceAgent agent;
    agent.id = spec.id;
    const AgentSetup setup = AgentSetup::of(scenario, spec.id);
    try {
      agent.law = kind->continuous(spec.spec, setup);
    } catch (const ScenarioError&) {
      throw;
    } catch (const Error& e) {
      spec::fail(node, path, e.what());
    }
    for (const auto& [j, a] : setup.in_weights) agent.in_neighbours.push_back(j);
    agent.out_neighbours = setup.out_neighbours;
    agent.actuations = spec.actuations;
    p.agents.push_back(std::move(agent));
  }
  const AttackContext ctx{scenario.step, scenario.duration, scenario.seed};
  for (std::size_t k = 0; k < scenario.attacks.size(); ++k) {
    const AttackSpec& a = scenario.attacks[k];
    const std::string path = "attacks[" + std::to_string(k) + "].kind";
    if (const AttackKindEntry* kind = registry().attack(a.kind); kind != nullptr && kind->outsider)
      spec::fail(attack_node(root, k), path,
                 "attack '" + a.name + "' of kind " + a.kind +
                     " is an outsider on the run's DDS domain (its own program); `resbed reference` has no network");
    std::unique_ptr<ContinuousAttack> form = make_continuous_attack(a, ctx);
    if (!form)
      spec::fail(attack_node(root, k), path,
                 "attack '" + a.name + "' of kind " + a.kind +
                     " has no continuous-time form (it acts on samples), so `resbed reference` cannot apply it");
    for (const LinkId& l : a.links) {
      if (l.kind == LinkKind::kEstimate && !form->acts_on_transmissions())
        spec::fail(attack_node(root, k), path, "attack '" + a.name + "' (" + a.kind + ") has no form on " + to_string(l));
      if (l.kind != LinkKind::kEstimate && !form->acts_on_signals())
        spec::fail(attack_node(root, k), path,
                   "attack '" + a.name + "' (" + a.kind + ") has no continuous-time form on " + to_string(l) +
                       " (a DoS there holds the last sample: a sampled-data notion)");
    }
    p.attacks.push_back(std::move(form));
  }
  // A continuously communicating sender's links carry a signal.
  for (const ReferenceAgent& agent : p.agents) {
    if (agent.law->communication() != LawCommunication::kContinuous) continue;
    for (std::size_t k = 0; k < scenario.attacks.size(); ++k)
      for (int to : agent.out_neighbours)
        if (p.attacks[k]->targets(LinkId{LinkKind::kEstimate, agent.id, to, -1}, -1) && !p.attacks[k]->acts_on_signals())
          spec::fail(attack_node(root, k), "attacks[" + std::to_string(k) + "].kind",
                     "attack '" + scenario.attacks[k].name + "' drops transmissions, but agent " +
                         std::to_string(agent.id) + " communicates continuously (no transmissions to drop)");
  }
  return p;
}

int reference_one(const ReferenceOptions& options, SignalWatcher& watcher) {
  Scenario scenario;
  std::string resolved;
  Prepared prepared;
  try {
    scenario = load_scenario(options.scenario_path, options.overrides);
    warning_log().print(scenario.warnings, std::cerr);
    resolved = resolved_scenario_yaml(options.scenario_path, options.overrides);
    prepared = prepare(scenario, options);
    make_stepping_integrator(1, options.integrator);  // a bad --method or tolerance fails here, before anything is written
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "resbed: %s\n", e.what());
    return 2;
  } catch (const SolverError& e) {
    std::fprintf(stderr, "resbed: reference: %s\n", e.what());
    return 2;
  }
  const std::string out_dir = options.out_dir.empty() ? default_reference_dir(scenario) : options.out_dir;
  // The one writer of the run directory, from before anything is written
  // there to the last write (run_directory.hpp), as for `resbed run`.
  std::optional<RunDirectoryLock> directory_lock;
  try {
    directory_lock.emplace(prepare_run_directory(out_dir, options.command_line));
    write_file(out_dir + "/scenario.yaml", resolved);
  } catch (const DirectoryRefused& e) {
    std::fprintf(stderr, "resbed: --out: %s\n", e.what());
    return 2;
  } catch (const OutputError& e) {
    std::fprintf(stderr, "resbed: cannot prepare %s: %s\n", spec::printable(out_dir, 4096).c_str(), e.what());
    return 1;
  }
  std::atomic<int> interrupt{0};
  struct CallbackRestore {
    SignalWatcher& watcher;
    std::function<void(int)> previous;
    ~CallbackRestore() { watcher.set_callback(std::move(previous)); }
  } restore{watcher, watcher.set_callback([&](int signo) { interrupt.store(signo); })};

  const auto wall_start = std::chrono::steady_clock::now();
  ReferenceSetup setup;
  std::string failure;
  ReferenceOutcome outcome;
  ProgressDisplay progress(scenario.name + " [reference]", scenario.steps(), scenario.step, options.progress, false);
  try {
    setup.plant = make_plant_model(scenario);
    setup.input_channel_sizes = scenario.plant.descriptor.input_channel_sizes;
    if (setup.plant->noise_size() > 0) {
      // The plant's own noise realisation (plant_node.cpp): w_k is the k-th draw, held on [t_k, t_{k+1}).
      auto source = std::make_shared<NoiseSource>(scenario.plant.descriptor.noise, setup.plant->noise_size(),
                                                  derive_seed(scenario.seed, "plant.noise"));
      auto drawn = std::make_shared<std::vector<Eigen::VectorXd>>();
      setup.noise = [source, drawn](long k) {
        while (static_cast<long>(drawn->size()) <= k) drawn->push_back(source->draw());
        return (*drawn)[static_cast<std::size_t>(k)];
      };
    }
    setup.agents = std::move(prepared.agents);
    setup.attacks = std::move(prepared.attacks);
    setup.step = scenario.step;
    setup.steps = static_cast<long>(scenario.steps()) - 1;
    setup.record_every = scenario.recording.every;
    setup.integrator = options.integrator;
  } catch (const Error& e) {
    std::fprintf(stderr, "resbed: reference: %s\n", e.what());
    return 1;
  }
  std::unique_ptr<TraceWriter> writer;
  try {
    writer = std::make_unique<TraceWriter>(scenario, out_dir, *setup.plant, setup.agents, progress, interrupt);
  } catch (const Error& e) {
    std::fprintf(stderr, "resbed: cannot write the traces in %s: %s\n", spec::printable(out_dir, 4096).c_str(), e.what());
    return 1;
  }
  outcome = run_reference(setup, *writer);
  if (!outcome.completed) failure = outcome.failure;
  try {
    writer->flush();
  } catch (const OutputError& e) {
    if (failure.empty()) failure = e.what();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const uint32_t samples = static_cast<uint32_t>(outcome.samples_recorded);
  progress.finish(samples, 0);

  // stats/: what the processes of a lockstep run leave, from the laws.
  try {
    make_directories(out_dir + "/stats");
    for (const ReferenceAgent& agent : setup.agents) {
      nlohmann::json stats{{"id", agent.id},
                           {"algorithm", scenario.agent(agent.id).algorithm},
                           {"messages_per_transmission", agent.out_neighbours.size()},
                           {"blocked", 0},
                           {"steps_completed", samples}};
      nlohmann::json columns = nlohmann::json::array();
      for (const InternalColumn& c : agent.law->internal_columns()) {
        nlohmann::json col{{"name", c.name}, {"role", to_string(c.role)}};
        if (!c.paired_with.empty()) col["paired_with"] = c.paired_with;
        columns.push_back(col);
      }
      stats["internal_columns"] = columns;
      const nlohmann::json extra = agent.law->final_stats();
      for (const auto& [key, value] : extra.items()) stats[key] = value;
      if (!stats.contains("transmissions")) stats["transmissions"] = nullptr;
      if (!stats.contains("min_inter_event_s")) stats["min_inter_event_s"] = nullptr;
      write_file_atomically(out_dir + "/stats/agent-" + std::to_string(agent.id) + ".json",
                            stats.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
    }
    write_file_atomically(out_dir + "/stats/attacker.json", writer->attacker_stats(setup.attacks).dump(2));
    write_file_atomically(out_dir + "/stats/plant.json",
                          nlohmann::json{{"steps_completed", samples}, {"sim_time_s", outcome.t_end}}.dump(2));
  } catch (const OutputError& e) {
    if (failure.empty()) failure = e.what();
  }
  RunFacts facts;
  facts.transport = "reference";
  facts.steps_completed = samples;
  facts.wall_time_s = wall;
  facts.failure = failure;
  facts.success = failure.empty() && samples == scenario.steps();
  if (!facts.success && facts.failure.empty()) facts.failure = "reference ended early";
  nlohmann::json summary = build_summary(scenario, out_dir, facts);
  summary["mode"] = "reference";
  const IntegratorStatistics& st = outcome.integrator;
  summary["reference"] = {
      {"integrator",
       {{"method", options.integrator.method},
        {"rtol", options.integrator.rtol},
        {"atol", options.integrator.atol},
        {"max_internal_step_s", options.integrator.max_internal_step},
        {"jacobian", setup.plant->has_jacobian() ? "exact (plant and laws)" : "difference quotients"}}},
      {"t_end_s", outcome.t_end},
      {"events", outcome.events},
      {"statistics",
       {{"steps", st.steps},
        {"rhs_evaluations", st.rhs_evaluations},
        {"jacobian_evaluations", st.jacobian_evaluations},
        {"nonlinear_iterations", st.nonlinear_iterations},
        {"error_test_failures", st.error_test_failures},
        {"convergence_failures", st.convergence_failures},
        {"recoverable_rhs_failures", st.recoverable_rhs_failures},
        {"roots_located", st.roots_located},
        {"restarts", st.resets}}}};
  std::string summary_error;
  try {
    write_file_atomically(out_dir + "/summary.json",
                          summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  } catch (const OutputError& e) {
    summary_error = e.what();
  }
  const std::string shown_out = spec::printable(out_dir, 4096);
  if (!facts.success || !summary.value("success", false)) {
    std::fprintf(stderr, "resbed: reference failed after %u of %u samples (t = %.6g s): %s\n", samples, scenario.steps(),
                 outcome.t_end, spec::printable(summary.value("failure", facts.failure), 4000).c_str());
    if (!summary_error.empty()) std::fprintf(stderr, "resbed: %s; there is no summary.json\n", summary_error.c_str());
    std::fprintf(stderr, "resbed: outputs in %s\n", shown_out.c_str());
    return 1;
  }
  if (!summary_error.empty()) {
    std::fprintf(stderr, "resbed: %s; there is no summary.json\nresbed: outputs in %s\n", summary_error.c_str(),
                 shown_out.c_str());
    return 1;
  }
  std::fprintf(stderr,
               "resbed: %s reference done: %u samples, %.3f s in %.2f s wall; %ld internal steps, %ld right-hand sides, "
               "%ld Jacobians, %ld events; digest %s\nresbed: outputs in %s\n",
               scenario.name.c_str(), samples, outcome.t_end, wall, st.steps, st.rhs_evaluations, st.jacobian_evaluations,
               outcome.events, summary.value("trace_digest", std::string("null")).c_str(), shown_out.c_str());
  return 0;
}

}  // namespace

int reference_scenario(const ReferenceOptions& options) {
  try {
    if (options.signals != nullptr) return reference_one(options, *options.signals);
    SignalWatcher own([](int signo) {
      std::fprintf(stderr, "resbed: interrupted by %s\n", signal_name(signo).c_str());
      ::_exit(1);
    });
    return reference_one(options, own);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "resbed: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "resbed: reference failed: %s\n", spec::printable(e.what(), 4000).c_str());
    return 1;
  }
}

}  // namespace resbed
