// `resbed sweep`: see sweep_command.hpp and docs/sweeps.md.
#include "sweep_command.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "resbed/deployment_spec.hpp"
#include "resbed/errors.hpp"
#include "resbed/output_file.hpp"
#include "resbed/scenario.hpp"
#include "resbed/signals.hpp"
#include "resbed/warning_log.hpp"
#include "process_supervisor.hpp"
#include "run_directory.hpp"
#include "sweep_plan.hpp"
#include "sweep_table.hpp"

namespace resbed {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Writes through a temporary file and a rename, so a reader never sees half a
/// table; every call checked (OutputError names the file and the OS error).
void write_table(const std::string& path, const std::string& text) { write_file_atomically(path, text); }

std::pair<int, int> parse_domains(const std::string& text) {
  const auto dash = text.find('-');
  try {
    if (dash == std::string::npos) {
      const int d = std::stoi(text);
      return {d, d};
    }
    return {std::stoi(text.substr(0, dash)), std::stoi(text.substr(dash + 1))};
  } catch (const std::exception&) {
    throw Error("--domains " + text + ": expected FIRST-LAST, e.g. 1-99");
  }
}

/// tools/netns-run.sh, looked up like tools/report.py (report_command.hpp).
std::string locate_netns_wrapper(const std::string& bin_dir) {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("RESBED_TOOLS_DIR"); env && *env) candidates.push_back(fs::path(env) / "netns-run.sh");
  candidates.push_back(fs::path(bin_dir) / "netns-run.sh");
  candidates.push_back(fs::path(bin_dir) / ".." / "share" / "resbed" / "tools" / "netns-run.sh");
#ifdef RESBED_TOOLS_DIR
  candidates.push_back(fs::path(RESBED_TOOLS_DIR) / "netns-run.sh");
#endif
  for (const fs::path& p : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0) return fs::weakly_canonical(p).string();
  }
  return {};
}

bool private_netns_available() {
  return ::getuid() == 0 && std::system("unshare --net true >/dev/null 2>&1") == 0;
}

/// A child `resbed run` of the sweep.
struct Child {
  std::size_t run = 0;
  Clock::time_point started;
};

/// The reason a run gave for failing, from its last lines when it left no
/// summary: its "run failed" line, else its last line but the "outputs in"
/// pointer.
std::string failure_line(const std::vector<std::string>& tail) {
  for (const std::string& line : tail)
    if (line.find("run failed") != std::string::npos) return line;
  for (auto it = tail.rbegin(); it != tail.rend(); ++it)
    if (it->rfind("resbed: outputs in ", 0) != 0) return *it;
  return "(the run printed nothing)";
}

/// The marker a --dry-run line appends to its run's launcher.log when the
/// run fails: "resbed sweep: exit 2".
constexpr const char* kExitMarker = "resbed sweep: exit ";

/// A --dry-run line: the run, its output into its launcher.log and, when it
/// fails, the exit code after it (the line then fails with that code too).
std::string dry_run_line(const sweep::PlannedRun& run) {
  const std::string log = shell_word(run.out_dir + "/launcher.log");
  return shell_line(run.argv) + " > " + log + " 2>&1 || { c=$?; echo \"" + kExitMarker + "$c\" >> " + log +
         "; exit $c; }";
}

/// What a run's launcher.log says of a run that a --dry-run line ran
/// without completing it: its exit code and failure, as the sweep's own
/// jobs record them; nullopt when it has no launcher.log (never started).
struct LoggedEnd {
  int exit_code = -1;
  std::string failure;
};
std::optional<LoggedEnd> logged_end(const std::string& log_path) {
  std::ifstream in(log_path);
  if (!in) return std::nullopt;
  std::vector<std::string> tail;
  std::optional<int> exit_code;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(kExitMarker, 0) == 0) {
      exit_code = std::atoi(line.c_str() + std::strlen(kExitMarker));
      continue;
    }
    tail.push_back(line);
    if (tail.size() > ChildExit::kTailLines) tail.erase(tail.begin());
  }
  if (exit_code) return LoggedEnd{*exit_code, "exit " + std::to_string(*exit_code) + ": " + failure_line(tail)};
  return LoggedEnd{-1, "no end recorded (the run was killed, or is still running): " + failure_line(tail)};
}

/// The wall time a completed run's summary.json states (0 without one).
double summary_wall_s(const sweep::PlannedRun& run) {
  const nlohmann::json s = nlohmann::json::parse(read_text(run.out_dir + "/summary.json"), nullptr, false);
  return s.is_object() ? s.value("wall_time_s", 0.0) : 0.0;
}

/// What became of a run of the plan.
struct Outcome {
  enum class State { kPending, kSkipped, kSucceeded, kFailed, kNotRun } state = State::kPending;
  int exit_code = 0;
  double wall_s = 0.0;  ///< as measured by the sweep (skipped: from summary.json)
  std::string failure;
};

}  // namespace

int sweep_scenarios(const SweepOptions& options) {
  const auto call_started = Clock::now();  // the final line's time: --slurm --wait waits before the runs' clock starts
  // 1. The plan; every cell of every scenario is validated before anything starts.
  sweep::SweepSpec spec;
  std::vector<sweep::GridCell> cells;
  std::vector<sweep::PlannedRun> runs;
  try {
    if (options.out_dir.empty()) throw Error("--out DIR is required");
    if (options.jobs < 1) throw Error("--jobs must be at least 1");
    if (options.slurm) {
      // The runs are the array's tasks: nothing here runs them (--jobs), and
      // the array is submitted, not printed (--dry-run) nor only read (--collect).
      if (options.jobs != 1 || options.dry_run || options.collect_only)
        throw Error("--slurm cannot be combined with --jobs, --dry-run or --collect");
      if (options.slurm_options.max_running < 0) throw Error("--slurm-max-running must be at least 1");
      (void)locate_sbatch();  // no sbatch: refused before anything is written
    }
    spec.seeds = sweep::parse_seeds(options.seeds);
    for (const std::string& g : options.grid) spec.axes.push_back(sweep::parse_grid_axis(g));
    std::tie(spec.domain_first, spec.domain_last) = parse_domains(options.domains);
    spec.transport = options.transport;
    spec.overrides = options.overrides;
    spec.out_dir = fs::absolute(options.out_dir).lexically_normal().string();
    spec.resbed_path = fs::absolute(fs::path(options.bin_dir) / "resbed").lexically_normal().string();
    for (const std::string& path : options.scenario_paths) {
      spec.scenario_paths.push_back(fs::absolute(path).lexically_normal().string());
      const Scenario sc = load_scenario(spec.scenario_paths.back(), options.overrides);
      warning_log().print(sc.warnings, std::cerr);
      spec.scenario_names.push_back(sc.name);
    }
    if (options.isolation != "auto" && options.isolation != "netns" && options.isolation != "none")
      throw Error("--isolation " + options.isolation + ": expected auto, netns or none");
    const bool dds = options.transport != "inproc";
    if (dds && options.isolation != "none") {
      const std::string wrapper = locate_netns_wrapper(options.bin_dir);
      const bool available = !wrapper.empty() && private_netns_available();
      if (options.isolation == "netns" && !available)
        throw Error("--isolation netns: no private network namespace here (needs root, unshare and tools/netns-run.sh)");
      // Lines run elsewhere (--dry-run, --slurm) use the wrapper, which
      // falls back to loopback where a node has no namespaces.
      if (available || (options.isolation == "auto" && (options.dry_run || options.slurm) && !wrapper.empty()))
        spec.wrapper = {wrapper};
    }
    runs = sweep::expand_sweep(spec, &cells);
    const int span = spec.domain_last - spec.domain_first + 1;
    if (options.jobs > span)
      throw Error("--jobs " + std::to_string(options.jobs) + " exceeds the " + std::to_string(span) +
                  " DDS domains of --domains " + options.domains);
    for (std::size_t s = 0; s < spec.scenario_paths.size(); ++s)
      for (const sweep::GridCell& cell : cells) {
        std::vector<std::string> overrides = {"seed=" + std::to_string(spec.seeds.front())};
        overrides.insert(overrides.end(), options.overrides.begin(), options.overrides.end());
        for (const auto& [key, value] : cell.assignments) overrides.push_back(key + "=" + value);
        try {
          warning_log().print(load_scenario(spec.scenario_paths[s], overrides).warnings, std::cerr);
        } catch (const ScenarioError& e) {
          throw Error(std::string(e.what()) + (cell.label.empty() ? "" : " (grid cell " + cell.label + ")"));
        }
      }
  } catch (const Error& e) {
    std::fprintf(stderr, "resbed sweep: %s\n", e.what());
    return 2;
  }

  // 2. The sweep directory: claimed (one sweep at a time writes it; a run
  // or another sweep there is refused, run_directory.hpp), then the plan on
  // disk, and what a previous call already completed. --dry-run writes the
  // plan too, so that the runs it prints (e.g. by GNU parallel) land in a
  // sweep directory that --collect then tabulates.
  std::optional<RunDirectoryLock> directory_lock;
  try {
    directory_lock.emplace(claim_run_directory(spec.out_dir, options.command_line, DirectoryKind::kSweep));
  } catch (const DirectoryRefused& e) {
    std::fprintf(stderr, "resbed sweep: --out: %s\n", e.what());
    return 2;
  } catch (const OutputError& e) {
    std::fprintf(stderr, "resbed sweep: cannot prepare %s: %s\n", spec.out_dir.c_str(), e.what());
    return 1;
  }
  std::vector<std::string> expected(runs.size());
  std::vector<Outcome> outcomes(runs.size());
  try {
    fs::create_directories(spec.out_dir + "/runs");
    nlohmann::json plan;
    plan["generator"] = "resbed sweep";
    plan["scenarios"] = spec.scenario_paths;
    plan["scenario_names"] = spec.scenario_names;
    plan["seeds"] = spec.seeds;
    plan["transport"] = spec.transport;
    plan["overrides"] = spec.overrides;
    plan["domains"] = {spec.domain_first, spec.domain_last};
    plan["isolation"] = spec.wrapper.empty() ? "domain" : "domain + network namespace";
    plan["grid"] = nlohmann::json::array();
    for (const sweep::GridAxis& axis : spec.axes) plan["grid"].push_back({{"key", axis.key}, {"values", axis.values}});
    plan["runs"] = nlohmann::json::array();
    for (const sweep::PlannedRun& run : runs)
      plan["runs"].push_back({{"index", run.index}, {"id", run.id}, {"dir", "runs/" + run.id},
                              {"seed", run.seed}, {"overrides", run.overrides}, {"command", shell_line(run.argv)}});
    write_table(spec.out_dir + "/sweep.json", plan.dump(2) + "\n");
    if (options.dry_run) {
      // Each line writes its run's launcher.log, and on failure its exit
      // code there, so --collect reports a failed line (a failed array task)
      // as a failed run with its reason, as --jobs does. The run directories
      // are made and marked here for that log (the run then claims them).
      for (const sweep::PlannedRun& run : runs) {
        mark_run_directory(run.out_dir);
        std::printf("%s\n", dry_run_line(run).c_str());
      }
      std::fflush(stdout);
      std::fprintf(stderr, "resbed sweep: %zu runs (%zu scenarios x %zu cells x %zu seeds)%s; the plan is in %s/sweep.json\n",
                   runs.size(), spec.scenario_paths.size(), cells.size(), spec.seeds.size(),
                   spec.wrapper.empty() ? "" : ", each in a private network namespace (tools/netns-run.sh)",
                   spec.out_dir.c_str());
      return 0;
    }
    for (const sweep::PlannedRun& run : runs) {
      expected[run.index] = resolved_scenario_yaml(spec.scenario_paths[run.scenario], run.overrides);
      if (sweep::run_is_complete(run, expected[run.index], spec.transport)) {
        outcomes[run.index].state = Outcome::State::kSkipped;
        outcomes[run.index].wall_s = summary_wall_s(run);
      }
    }
  } catch (const OutputError& e) {
    std::fprintf(stderr, "resbed sweep: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "resbed sweep: %s\n", e.what());
    return 2;
  }
  std::size_t skipped = 0;
  for (const Outcome& o : outcomes) skipped += o.state == Outcome::State::kSkipped;

  // --slurm: the runs not complete, one array task each, the --dry-run line
  // of each; then exit, or (--wait) tabulate them once the array ended.
  bool collect = options.collect_only;
  if (options.slurm) {
    std::vector<std::string> lines, ids;
    try {
      for (const sweep::PlannedRun& run : runs)
        if (outcomes[run.index].state == Outcome::State::kPending) {
          mark_run_directory(run.out_dir);  // for the line's launcher.log, as --dry-run
          lines.push_back(dry_run_line(run));
          ids.push_back(run.id);
        }
      if (lines.empty()) {
        std::fprintf(stderr, "resbed sweep: all %zu runs are complete; nothing submitted\n", runs.size());
      } else {
        const SlurmSubmission submitted =
            submit_slurm_array(spec.out_dir, lines, ids, options.slurm_options, options.signals);
        std::printf("%s\n", submitted.job_id.c_str());
        std::fflush(stdout);
        std::fprintf(stderr,
                     "resbed sweep: %zu of %zu runs submitted as Slurm job array %s (tasks 1-%zu: the lines of "
                     "%s/slurm/commands-%d.txt; recorded in %s/slurm/submissions.json)\n",
                     lines.size(), runs.size(), submitted.job_id.c_str(), lines.size(), spec.out_dir.c_str(),
                     submitted.number, spec.out_dir.c_str());
        if (submitted.interrupted) {
          std::fprintf(stderr,
                       "resbed sweep: interrupted while waiting; job array %s runs on (scancel %s stops it); "
                       "the same sweep with --collect tabulates it once it ended\n",
                       submitted.job_id.c_str(), submitted.job_id.c_str());
          return 1;
        }
        if (!options.slurm_options.wait) {
          std::fprintf(stderr, "resbed sweep: once it ended, the same sweep with --collect instead of --slurm "
                               "writes the tables\n");
          return 0;
        }
      }
    } catch (const SlurmRefused& e) {
      std::fprintf(stderr, "resbed sweep: %s\n", e.what());
      return 2;
    } catch (const DirectoryRefused& e) {
      std::fprintf(stderr, "resbed sweep: %s\n", e.what());
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "resbed sweep: --slurm: %s\n", e.what());
      return 1;
    }
    collect = true;
  }

  // 3. Run what is pending, `jobs` at a time: each run a child of the
  // supervisor, whose output reaches the sweep through a pipe (so its last
  // words are known even when its launcher.log cannot be written).
  std::mutex mutex;  // guards `exited` and `stop` between the reaper, the signal watcher and this thread
  std::condition_variable changed;
  std::deque<ChildExit> exited;
  bool stop = false;
  ProcessSupervisor supervisor([&](const ChildExit& exit) {
    {
      std::lock_guard lock(mutex);
      exited.push_back(exit);
    }
    changed.notify_all();
  });
  std::map<pid_t, Child> children;  // this thread's only
  auto on_signal = [&](int signo) {
    {
      std::lock_guard lock(mutex);
      stop = true;
    }
    std::fprintf(stderr, "\nresbed sweep: %s: stopping the running runs\n", strsignal(signo));
    supervisor.signal_all(SIGTERM);  // each run shuts down in order
    changed.notify_all();
  };
  auto stopping = [&] {
    std::lock_guard lock(mutex);
    return stop;
  };
  // One sigwait thread per program: with the program's watcher (started in
  // main) a second one would take the signal only sometimes. Its callback
  // is swapped in for the sweep and restored after it.
  std::optional<SignalWatcher> own_watcher;
  struct CallbackRestore {
    SignalWatcher* watcher;
    std::function<void(int)> previous;
    ~CallbackRestore() {
      if (watcher != nullptr) watcher->set_callback(std::move(previous));
    }
  } restore{options.signals, nullptr};
  if (options.signals != nullptr)
    restore.previous = options.signals->set_callback(on_signal);
  else
    own_watcher.emplace(on_signal);
  supervisor.start_reaping();
  std::vector<std::size_t> pending;
  for (const sweep::PlannedRun& run : runs)
    if (outcomes[run.index].state == Outcome::State::kPending) pending.push_back(run.index);
  if (collect) {
    for (const std::size_t r : pending) {
      // The array of this call (--slurm --wait) completed it.
      if (options.slurm && sweep::run_is_complete(runs[r], expected[r], spec.transport)) {
        outcomes[r].state = Outcome::State::kSucceeded;
        outcomes[r].wall_s = summary_wall_s(runs[r]);
        continue;
      }
      const std::optional<LoggedEnd> end = logged_end(runs[r].out_dir + "/launcher.log");
      if (!end) {
        outcomes[r].state = Outcome::State::kNotRun;
        outcomes[r].failure = "not run";
        continue;
      }
      // A --dry-run line ran it and it did not complete: failed, with the
      // failure its summary names, else its exit code and last words.
      outcomes[r].state = Outcome::State::kFailed;
      outcomes[r].exit_code = end->exit_code;
      const nlohmann::json s = nlohmann::json::parse(read_text(runs[r].out_dir + "/summary.json"), nullptr, false);
      outcomes[r].failure = s.is_object() && s.contains("failure") && s["failure"].is_string()
                                ? s["failure"].get<std::string>()
                                : end->failure;
    }
    pending.clear();
  }
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const auto start = Clock::now();
  std::size_t finished = 0, failed = 0;
  const std::size_t total = runs.size();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  std::size_t next = 0;  // position in `pending`: the runs before it were started
  auto draw = [&](bool newline) {
    if (!options.progress) return;
    const std::size_t remaining = (pending.size() - std::min(next, pending.size())) + children.size();
    const std::string line = sweep::progress_line(skipped + finished, total, failed, children.size(), elapsed(),
                                                  sweep::eta_seconds(elapsed(), finished, remaining));
    std::fprintf(stderr, "%sresbed sweep %s%s", tty ? "\r\033[K" : "", line.c_str(), newline || !tty ? "\n" : "");
    std::fflush(stderr);
  };
  if (options.progress && !pending.empty())
    std::fprintf(stderr, "resbed sweep: %zu runs, %zu already complete, %zu to run, %d at a time%s\n", total, skipped,
                 pending.size(), options.jobs,
                 spec.wrapper.empty() ? "" : ", each in a private network namespace");
  auto report = [&](const sweep::PlannedRun& run, const Outcome& o, bool ok) {
    if (!ok || (!tty && options.progress)) {  // failures always; successes as progress lines
      if (tty) std::fprintf(stderr, "\r\033[K");
      std::fprintf(stderr, "resbed sweep: %s %s in %.1f s%s%s\n", run.id.c_str(), ok ? "ok" : "FAILED", o.wall_s,
                   ok ? "" : ": ", o.failure.c_str());
    }
    if (!tty) draw(false);
  };
  // A child ended: its outcome from its exit status, the files it left
  // and, without them, its own last words.
  auto finish_child = [&](const ChildExit& exit, bool interrupted) {
    const auto it = children.find(exit.pid);
    if (it == children.end()) return;
    const Child child = it->second;
    children.erase(it);
    const sweep::PlannedRun& run = runs[child.run];
    Outcome& o = outcomes[child.run];
    o.wall_s = std::chrono::duration<double>(Clock::now() - child.started).count();
    o.exit_code = exit.exit_code;
    const nlohmann::json s = nlohmann::json::parse(read_text(run.out_dir + "/summary.json"), nullptr, false);
    const bool ok = o.exit_code == 0 && sweep::run_is_complete(run, expected[child.run], spec.transport);
    o.state = ok ? Outcome::State::kSucceeded : Outcome::State::kFailed;
    if (!ok) {
      if (s.is_object() && s.contains("failure") && s["failure"].is_string())
        o.failure = s["failure"].get<std::string>();
      else if (exit.signal != 0)
        o.failure = "killed by " + signal_name(exit.signal);
      else
        o.failure = "exit " + std::to_string(o.exit_code) + ": " + failure_line(exit.tail);
      if (interrupted) o.failure = "interrupted: " + o.failure;
      ++failed;
    }
    ++finished;
    report(run, o, ok);
  };
  // Launches the next pending runs whose domain no running run uses.
  auto launch = [&] {
    while (children.size() < static_cast<std::size_t>(options.jobs) && next < pending.size() && !stopping()) {
      std::set<int> busy;
      for (const auto& [pid, child] : children) busy.insert(runs[child.run].domain);
      std::size_t pick = next;
      while (pick < pending.size() && busy.count(runs[pending[pick]].domain)) ++pick;
      if (pick == pending.size()) return;
      std::swap(pending[next], pending[pick]);
      const sweep::PlannedRun& run = runs[pending[next]];
      ++next;
      try {
        // The sweep writes launcher.log into the run's directory, so it
        // makes and marks it first (the run then claims it).
        mark_run_directory(run.out_dir);
        ChildSpec child{run.id, run.argv.front(), {run.argv.begin() + 1, run.argv.end()}, run.out_dir + "/launcher.log"};
        child.death_signal = SIGTERM;  // a run stops its processes in order
        children[supervisor.spawn(child)] = {run.index, Clock::now()};
      } catch (const Error& e) {
        Outcome& o = outcomes[run.index];
        o = {Outcome::State::kFailed, -1, 0.0, std::string("not started: ") + e.what()};
        ++finished;
        ++failed;
        report(run, o, false);
      }
    }
  };
  for (;;) {
    launch();
    std::unique_lock lock(mutex);
    if (children.empty() && (stop || next >= pending.size())) break;
    // Here a run is running (launch() started one, or the loop ended): wait
    // until one ends (after a signal too: each got its SIGTERM); on a
    // terminal, redraw the progress line twice a second meanwhile.
    const auto ended_one = [&] { return !exited.empty(); };
    if (tty && options.progress)
      changed.wait_until(lock, Clock::now() + std::chrono::milliseconds(500), ended_one);
    else
      changed.wait(lock, ended_one);
    std::deque<ChildExit> ended;
    ended.swap(exited);
    const bool interrupted = stop;
    lock.unlock();
    for (const ChildExit& exit : ended) finish_child(exit, interrupted);
    if (tty && ended.empty()) draw(false);
  }
  for (std::size_t i = next; i < pending.size(); ++i) {
    outcomes[pending[i]].state = Outcome::State::kNotRun;
    outcomes[pending[i]].failure = "not run (sweep interrupted)";
  }
  if (tty && options.progress) draw(true);

  // 4. The tables.
  std::vector<std::string> identity = {"run", "scenario", "scenario_path", "cell"};
  for (const sweep::GridAxis& axis : spec.axes) identity.push_back(axis.key);
  for (const char* c : {"seed", "transport", "status", "exit_code", "failure", "sweep_wall_s", "domain", "dir"})
    identity.push_back(c);
  std::vector<sweep::Row> rows;
  nlohmann::json rows_json = nlohmann::json::array();
  std::size_t ok_count = 0, failed_count = 0, not_run = 0;
  for (const sweep::PlannedRun& run : runs) {
    const Outcome& o = outcomes[run.index];
    sweep::Row row;
    row.emplace_back("run", run.id);
    row.emplace_back("scenario", spec.scenario_names[run.scenario]);
    row.emplace_back("scenario_path", spec.scenario_paths[run.scenario]);
    row.emplace_back("cell", cells[run.cell].label);
    for (const auto& [key, value] : cells[run.cell].assignments) row.emplace_back(key, value);
    row.emplace_back("seed", run.seed);
    row.emplace_back("transport", spec.transport);
    const bool ok = o.state == Outcome::State::kSucceeded || o.state == Outcome::State::kSkipped;
    const char* status = ok ? "ok" : o.state == Outcome::State::kNotRun ? "not run" : "failed";
    ok_count += ok;
    failed_count += o.state == Outcome::State::kFailed;
    not_run += o.state == Outcome::State::kNotRun;
    row.emplace_back("status", status);
    row.emplace_back("exit_code", o.state == Outcome::State::kSkipped ? 0 : o.exit_code);
    row.emplace_back("failure", o.failure);
    row.emplace_back("sweep_wall_s", o.wall_s);
    row.emplace_back("domain", run.domain);
    row.emplace_back("dir", "runs/" + run.id);
    const nlohmann::json summary = nlohmann::json::parse(read_text(run.out_dir + "/summary.json"), nullptr, false);
    for (auto& kv : sweep::flatten_summary(summary)) {
      if (kv.first == "failure") continue;  // the sweep's failure column says it
      row.push_back(std::move(kv));
    }
    if (std::none_of(row.begin(), row.end(), [](const auto& kv) { return kv.first == "success"; }))
      row.emplace_back("success", false);
    else if (!ok)
      for (auto& kv : row)
        if (kv.first == "success") kv.second = false;
    nlohmann::json object = nlohmann::json::object();
    for (const auto& [key, value] : row) object[key] = value;
    rows_json.push_back(object);
    rows.push_back(std::move(row));
  }
  std::vector<std::string> cell_columns = {"scenario", "cell"};
  for (const sweep::GridAxis& axis : spec.axes) cell_columns.push_back(axis.key);
  std::vector<std::string> not_metrics = identity;
  for (const char* c : {"steps_planned", "domain_id", "step_s"}) not_metrics.push_back(c);
  const std::vector<std::string> metrics = sweep::metric_columns(rows, not_metrics);
  const std::vector<sweep::Row> aggregate = sweep::aggregate(rows, cell_columns, metrics);
  std::vector<std::string> aggregate_columns = cell_columns;
  for (const char* c : {"metric", "n", "mean", "std", "median", "min", "max", "ci95_low", "ci95_high"})
    aggregate_columns.push_back(c);
  try {
    write_table(spec.out_dir + "/runs.csv", sweep::to_csv(rows, sweep::columns_of(rows, identity)));
    write_table(spec.out_dir + "/runs.json", rows_json.dump(1) + "\n");
    write_table(spec.out_dir + "/aggregate.csv", sweep::to_csv(aggregate, aggregate_columns));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "resbed sweep: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr,
               "resbed sweep: %zu runs: %zu ok (%zu complete before this call), %zu failed, %zu not run; %.1f s\n"
               "resbed sweep: tables in %s/{runs.csv,runs.json,aggregate.csv}\n",
               total, ok_count, skipped, failed_count, not_run,
               std::chrono::duration<double>(Clock::now() - call_started).count(), spec.out_dir.c_str());
  return ok_count == total ? 0 : 1;
}

}  // namespace resbed
