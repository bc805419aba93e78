// resbed: the launcher and command line of the testbed.
#include <cmath>
#include <cstdlib>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <new>

#include "chapters/all.hpp"
#include "resbed/deployment_spec.hpp"
#include "resbed/errors.hpp"
#include "resbed/realtime_pacing.hpp"
#include "resbed/signals.hpp"
#include "resbed/spec/node.hpp"
#include "bounded_teardown.hpp"
#include "design_command.hpp"
#include "kinds_command.hpp"
#include "reference_command.hpp"
#include "report_command.hpp"
#include "resbed/plugin.hpp"
#include "resbed/provenance.hpp"
#include "resbed/registry.hpp"
#include "run_command.hpp"
#include "sweep_command.hpp"

namespace {
std::string own_directory() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}
}  // namespace

namespace {
int launcher_main(int argc, char** argv, resbed::SignalWatcher& signals);
}  // namespace

int main(int argc, char** argv) {
  // Signals from the first line on. Until a run has processes to stop in
  // order (run_command.cpp swaps in its own callback), a signal ends the
  // program at once: loading a scenario or designing has nothing to save.
  resbed::SignalWatcher::block_signals();
  resbed::SignalWatcher signals([](int signo) {
    std::fprintf(stderr, "resbed: interrupted by %s\n", resbed::signal_name(signo).c_str());
    std::fflush(stderr);
    ::_exit(1);
  });
  // Every exception becomes an exit code with a message, never an abort.
  try {
    const int code = launcher_main(argc, argv, signals);
    if (resbed::abandoned_teardowns() > 0) {
      // A DDS participant that never closed (bounded_teardown.hpp): the
      // vendor's static destructors would wait for its locks.
      std::fflush(nullptr);
      std::_Exit(code);
    }
    return code;
  } catch (const resbed::ScenarioError& e) {
    std::fprintf(stderr, "resbed: %s\n", e.what());
    return 2;
  } catch (const resbed::PluginError& e) {
    std::fprintf(stderr, "resbed: %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fputs("resbed: out of memory\n", stderr);
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "resbed: internal error: %s\n", resbed::spec::printable(e.what(), 4000).c_str());
    return 1;
  } catch (...) {
    std::fputs("resbed: internal error: unknown exception\n", stderr);
    return 1;
  }
}

namespace {
int launcher_main(int argc, char** argv, resbed::SignalWatcher& signals) {
  resbed::chapters::register_all();
  CLI::App app{"resbed: a deterministic multi-process DDS testbed for resilient estimation and control"};
  app.set_version_flag("--version", resbed::provenance_text(), "print the release, git commit (dirty flag), build type and library versions");
  app.require_subcommand(1);

  // The command line, for the holder of an output directory (run_directory.hpp).
  const std::string command_line = resbed::shell_line(std::vector<std::string>(argv, argv + argc));
  resbed::RunOptions run;
  run.bin_dir = own_directory();
  run.command_line = command_line;
  run.signals = &signals;
  bool quiet = false;
  CLI::App* run_cmd = app.add_subcommand("run", "validate a scenario, spawn its processes, collect the results");
  std::vector<std::string> scenario_paths;
  run_cmd->add_option("scenario", scenario_paths,
                      "scenario YAML; several: run them one after the other, each in --out/<name>")
      ->required();
  run_cmd->add_option("--transport", run.transport, "cyclone | fastdds | mixed | inproc")
      ->check(CLI::IsMember({"cyclone", "fastdds", "mixed", "inproc"}));
  run_cmd->add_option("--out", run.out_dir, "output directory (default runs/<name>-<transport>-<time>)");
  run_cmd->add_option("--set", run.overrides, "override a scenario key: --set duration=5 (repeatable)");
  run_cmd->add_option("--domain", run.domain, "DDS domain id (default derived from the pid)")->check(CLI::Range(0, 232));
  std::string interface, multicast, overrun = "continue";
  std::string realtime;  // text: a flag's numeric value would be parsed as an integer (2.5 -> 2)
  run_cmd->add_flag("--realtime{1}", realtime,
                    "pace step k to start no earlier than k h / FACTOR after the start (--realtime=FACTOR, default 1)");
  CLI::Option* overrun_option =
      run_cmd->add_option("--overrun", overrun, "real-time deadline misses: continue (count them) | fail | fail:N");
  std::vector<std::string> peers;
  run_cmd->add_option("--interface", interface,
                      "network interface of the DDS traffic, name or IPv4 address (default: the scenario's network:, else lo)");
  run_cmd->add_option("--peer", peers, "unicast discovery peer address (repeatable; replaces the scenario's peers)");
  run_cmd->add_option("--multicast", multicast, "auto | on | off")->check(CLI::IsMember({"auto", "on", "off"}));
  run_cmd->add_flag("--quiet", quiet, "no progress display");
  std::string security;
  run_cmd->add_option("--security", security, "DDS Security: none | sign | encrypt (over the scenario's security.mode)")
      ->check(CLI::IsMember({"none", "sign", "encrypt"}));
  std::string agents_per_process;  // text: the loader checks it like the scenario's key
  run_cmd->add_option("--agents-per-process", agents_per_process,
                      "agents hosted by one agent process, one DDS participant (over the scenario's "
                      "deployment.agents_per_process; default 1)");
  bool no_spawn = false;
  run_cmd->add_flag("--no-spawn", no_spawn,
                    "start no process: print each process' command line and coordinate the processes started by hand");

  resbed::SweepOptions sweep;
  sweep.bin_dir = run.bin_dir;
  sweep.command_line = command_line;
  sweep.signals = &signals;
  bool sweep_quiet = false;
  CLI::App* sweep_cmd = app.add_subcommand(
      "sweep", "run scenarios x --grid cells x --seeds, each run its own `resbed run` process (docs/sweeps.md)");
  sweep_cmd->add_option("scenario", sweep.scenario_paths, "scenario YAML files (each swept over the same grid and seeds)")
      ->required();
  sweep_cmd->add_option("--seeds", sweep.seeds, "seeds: 1-20, or 1,5,9-11 (default 1)");
  sweep_cmd->add_option("--grid", sweep.grid,
                        "a swept key: key=v1,v2,... (repeatable; the cross product is run; values may be YAML lists)");
  sweep_cmd->add_option("--set", sweep.overrides, "override a key in every run (repeatable)");
  sweep_cmd->add_option("--transport", sweep.transport, "cyclone | fastdds | mixed | inproc")
      ->check(CLI::IsMember({"cyclone", "fastdds", "mixed", "inproc"}));
  sweep_cmd->add_option("--jobs,-j", sweep.jobs, "runs at a time (default 1)")->check(CLI::Range(1, 233));
  sweep_cmd->add_option("--out", sweep.out_dir, "sweep directory: runs/<id>/, runs.csv, runs.json, aggregate.csv")
      ->required();
  sweep_cmd->add_option("--domains", sweep.domains, "DDS domains handed out by run index (default 1-99)");
  sweep_cmd->add_option("--isolation", sweep.isolation,
                        "auto (a private network namespace per DDS run where available) | netns | none")
      ->check(CLI::IsMember({"auto", "netns", "none"}));
  sweep_cmd->add_flag("--dry-run", sweep.dry_run, "print every run's command line (for GNU parallel, Slurm), run nothing");
  sweep_cmd->add_flag("--collect", sweep.collect_only, "run nothing: tabulate the runs that exist");
  sweep_cmd->add_flag("--quiet", sweep_quiet, "no progress display");
  CLI::Option* slurm_flag = sweep_cmd->add_flag(
      "--slurm", sweep.slurm,
      "submit the runs not complete as one Slurm job array (sbatch, one task per run), print its job id and exit");
  slurm_flag->excludes(sweep_cmd->get_option("--jobs"))
      ->excludes(sweep_cmd->get_option("--dry-run"))
      ->excludes(sweep_cmd->get_option("--collect"));
  sweep_cmd->add_option("--slurm-max-running", sweep.slurm_options.max_running,
                        "with --slurm: array tasks running at a time (sbatch --array=1-N%P)")
      ->check(CLI::PositiveNumber)
      ->needs(slurm_flag);
  sweep_cmd->add_option("--sbatch-arg", sweep.slurm_options.sbatch_args,
                        "with --slurm: one more sbatch argument, e.g. --sbatch-arg=--time=00:30:00 (repeatable)")
      ->allow_extra_args(false)
      ->needs(slurm_flag);
  sweep_cmd->add_flag("--wait", sweep.slurm_options.wait,
                      "with --slurm: wait until the array ended (sbatch --wait), then write the tables as --collect")
      ->needs(slurm_flag);

  resbed::ReferenceOptions reference;
  reference.signals = &signals;
  reference.command_line = command_line;
  bool reference_quiet = false;
  CLI::App* reference_cmd = app.add_subcommand(
      "reference",
      "the sample-free reference of a scenario: plant, continuous-time laws and attacks as one ODE, no network, no hold "
      "(ARKODE, L-stable implicit Runge-Kutta, exact Jacobian, events located); writes a run directory like `run`");
  reference_cmd->add_option("scenario", reference.scenario_path, "scenario YAML")->required();
  reference_cmd->add_option("--out", reference.out_dir, "output directory (default runs/<name>-reference-<time>)");
  reference_cmd->add_option("--set", reference.overrides, "override a scenario key (repeatable)");
  reference_cmd->add_option("--method", reference.integrator.method,
                            "CVODE_BDF_<q> (BDF capped at order q: 1, 2 A-stable) or an L-stable ARKODE DIRK table "
                            "(default " + reference.integrator.method + ")");
  reference_cmd->add_option("--rtol", reference.integrator.rtol, "relative tolerance")->check(CLI::PositiveNumber);
  reference_cmd->add_option("--atol", reference.integrator.atol, "absolute tolerance")->check(CLI::PositiveNumber);
  reference_cmd->add_option("--max-step", reference.integrator.max_internal_step, "largest internal step [s] (0: none)")
      ->check(CLI::NonNegativeNumber);
  reference_cmd->add_flag("--quiet", reference_quiet, "no progress display");

  resbed::DesignOptions design;
  CLI::App* design_cmd = app.add_subcommand("design", "design the estimator gains the scenario's design: section asks for (LMIs, CSDP)");
  design_cmd->add_option("scenario", design.scenario_path, "scenario YAML")->required();
  design_cmd->add_option("--out", design.out_path, "gains YAML (default <name>.gains.yaml)");
  design_cmd->add_option("--set", design.overrides, "override a scenario key, e.g. --set design.decay=1 (repeatable)");
  design_cmd->add_option("--export-sdp", design.export_sdp, "also write the solved SDP as JSON (tools/lmi_crosscheck.py)");

  CLI::App* kinds_cmd =
      app.add_subcommand("kinds", "list the registered plant, agent, design and attack kinds and summary sections, with their keys");

  // Everything after `report` goes to tools/report.py unchanged (its own
  // argparse handles the options and --help).
  CLI::App* report_cmd = app.add_subcommand(
      "report", "figures and tables of run directories: RUN_DIR... [--out DIR] [--labels a,b] [--title T] [--json]"
                " (tools/report.py; `resbed report --help` for all options)");
  report_cmd->prefix_command();
  report_cmd->set_help_flag();

  // --plugin PATH on every command that reads scenarios: added to
  // RESBED_PLUGIN_PATH (absolute), so the processes, sweep runs and
  // references this command starts load the same plugins.
  std::vector<std::string> plugin_paths;
  for (CLI::App* cmd : {run_cmd, sweep_cmd, reference_cmd, design_cmd, kinds_cmd})
    cmd->add_option("--plugin", plugin_paths, "load a plugin (a shared library of kinds, docs/extending.md; repeatable)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (!report_cmd->parsed()) {
    std::string joined;
    for (const std::string& p : plugin_paths) {
      if (!std::filesystem::is_regular_file(p))
        throw resbed::PluginError("--plugin: plugin '" + p + "': no such file");
      joined += (joined.empty() ? "" : ":") + std::filesystem::absolute(p).string();
    }
    if (const char* env = std::getenv("RESBED_PLUGIN_PATH"); env != nullptr && *env != '\0')
      joined += (joined.empty() ? "" : ":") + std::string(env);
    if (!joined.empty()) ::setenv("RESBED_PLUGIN_PATH", joined.c_str(), 1);
    resbed::load_plugins_from_environment(resbed::registry());
  }
  if (kinds_cmd->parsed()) return resbed::print_kinds();
  if (report_cmd->parsed()) return resbed::report_runs({report_cmd->remaining(), own_directory()});
  if (design_cmd->parsed()) return resbed::design_scenario(design);
  if (reference_cmd->parsed()) {
    reference.progress = !reference_quiet;
    return resbed::reference_scenario(reference);
  }
  if (sweep_cmd->parsed()) {
    sweep.progress = !sweep_quiet;
    return resbed::sweep_scenarios(sweep);
  }
  if (run_cmd->parsed()) {
    run.progress = !quiet;
    run.spawn = !no_spawn;
    // The scenario's own key, so it goes through the same validation and
    // into the resolved scenario every process reads.
    if (!security.empty()) run.overrides.push_back("security.mode=" + security);
    if (!agents_per_process.empty()) run.overrides.push_back("deployment.agents_per_process=" + agents_per_process);
    if (!interface.empty()) run.network.interface = interface;
    if (!realtime.empty()) {
      try {
        run.realtime.factor = resbed::parse_realtime_factor(realtime);
      } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "resbed: --realtime: %s\n", resbed::spec::printable(e.what(), 300).c_str());
        return 2;
      }
    } else if (overrun_option->count() > 0) {
      std::fprintf(stderr, "resbed: --overrun %s: the policy of real-time deadline misses needs --realtime[=FACTOR]\n",
                   resbed::spec::printable(overrun, 300).c_str());
      return 2;
    }
    try {
      resbed::parse_overrun_policy(overrun, run.realtime);
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "resbed: --overrun: %s\n", e.what());
      return 2;
    }
    run.network.peers = peers;
    if (!multicast.empty()) run.network.multicast = multicast;
    return resbed::run_scenarios(scenario_paths, run);
  }
  return 2;
}
}  // namespace
