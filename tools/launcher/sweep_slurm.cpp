// `resbed sweep --slurm`: see sweep_slurm.hpp and docs/sweeps.md.
#include "sweep_slurm.hpp"

#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <optional>
#include <regex>
#include <sstream>
#include <nlohmann/json.hpp>

#include "resbed/deployment_spec.hpp"
#include "resbed/output_file.hpp"
#include "resbed/signals.hpp"
#include "process_supervisor.hpp"

namespace resbed {

namespace fs = std::filesystem;

std::string locate_sbatch() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (dir.empty()) continue;  // an empty entry means the working directory: not for a submit command
    const fs::path candidate = fs::path(dir) / "sbatch";
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0)
      return fs::absolute(candidate).lexically_normal().string();
  }
  throw Error("--slurm: no sbatch on PATH (Slurm's submit command; run the sweep where jobs are submitted, e.g. a "
              "cluster's login node, or print the runs with --dry-run and submit them yourself)");
}

std::string slurm_array_script(const std::string& commands_path) {
  const std::string file = shell_word(commands_path);
  return "#!/bin/sh\n"
         "# resbed sweep --slurm: array task i runs line i of " + commands_path + ",\n"
         "# which writes its run's output to the run's launcher.log (and its exit code there when it fails).\n"
         "line=$(sed -n \"${SLURM_ARRAY_TASK_ID}p\" " + file + ")\n"
         "if [ -z \"$line\" ]; then\n"
         "  echo \"resbed sweep: no line ${SLURM_ARRAY_TASK_ID} in \"" + file + " >&2\n"
         "  exit 2\n"
         "fi\n"
         "eval \"$line\"\n";
}

std::vector<std::string> sbatch_arguments(std::size_t tasks, const SlurmOptions& options, const std::string& sweep_dir,
                                          int submission, const std::string& script_path) {
  const std::string k = std::to_string(submission);
  std::string array = "--array=1-" + std::to_string(tasks);
  if (options.max_running > 0) array += "%" + std::to_string(options.max_running);
  std::vector<std::string> args = {array, "--job-name=resbed-sweep-" + fs::path(sweep_dir).filename().string(),
                                   "--chdir=" + sweep_dir, "--output=" + sweep_dir + "/slurm/task-" + k + "-%a.out"};
  if (options.wait) args.push_back("--wait");
  args.insert(args.end(), options.sbatch_args.begin(), options.sbatch_args.end());
  args.push_back(script_path);
  return args;
}

std::string submitted_job_id(const std::vector<std::string>& sbatch_lines) {
  static const std::regex submitted(R"(Submitted batch job ([0-9]+))");
  static const std::regex parsable(R"(^([0-9]+)(;\S*)?\s*$)");  // sbatch --parsable: "123" or "123;cluster"
  for (const std::string& line : sbatch_lines) {
    std::smatch m;
    if (std::regex_search(line, m, submitted) || std::regex_match(line, m, parsable)) return m[1].str();
  }
  return {};
}

namespace {

/// DIR/slurm/submissions.json: an array, one entry per accepted submission.
nlohmann::json read_slurm_submissions(const std::string& path) {
  std::ifstream in(path);
  if (!in) return nlohmann::json::array();
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_array()) throw Error(path + ": not the JSON array resbed sweep --slurm writes; move it away to submit again");
  return j;
}

/// A Slurm command run to its end as a child of a ProcessSupervisor (its
/// output into `log_path` and its last lines). With `signals`, a SIGINT or
/// SIGTERM meanwhile sends it SIGTERM and sets *interrupted.
ChildExit run_slurm_command(const std::string& executable, const std::vector<std::string>& args,
                            const std::string& log_path, SignalWatcher* signals, bool* interrupted) {
  std::mutex mutex;
  std::condition_variable ended;
  std::optional<ChildExit> end;
  ProcessSupervisor supervisor([&](const ChildExit& e) {
    {
      std::lock_guard lock(mutex);
      end = e;
    }
    ended.notify_all();
  });
  std::function<void(int)> previous;
  if (signals != nullptr)
    previous = signals->set_callback([&](int) {
      {
        std::lock_guard lock(mutex);
        *interrupted = true;
      }
      supervisor.signal_all(SIGTERM);
    });
  struct RestoreSlurmCallback {
    SignalWatcher* watcher;
    std::function<void(int)>& previous;
    ~RestoreSlurmCallback() {
      if (watcher != nullptr) watcher->set_callback(std::move(previous));
    }
  } restore{signals, previous};
  ChildSpec child{fs::path(executable).filename().string(), executable, args, log_path};
  child.death_signal = SIGTERM;
  supervisor.spawn(child);
  supervisor.start_reaping();
  std::unique_lock lock(mutex);
  ended.wait(lock, [&] { return end.has_value(); });
  return *end;
}

std::string slurm_said(const ChildExit& end) {
  std::string said;
  for (const std::string& line : end.tail) said += "\n  " + line;
  return said.empty() ? std::string(" it printed nothing") : said;
}

/// Refuses a submission while an array submitted before from this sweep
/// directory is still pending or running (its runs would run twice, into
/// the same directories): asks squeue, which is beside sbatch.
void refuse_while_slurm_array_active(const nlohmann::json& record, const std::string& sbatch,
                                     const std::string& folder) {
  std::string ids;
  for (const nlohmann::json& entry : record)
    if (entry.is_object() && entry.contains("job_id") && entry["job_id"].is_string())
      ids += (ids.empty() ? "" : ",") + entry["job_id"].get<std::string>();
  if (ids.empty()) return;
  const std::string squeue = (fs::path(sbatch).parent_path() / "squeue").string();
  if (::access(squeue.c_str(), X_OK) != 0)
    throw SlurmRefused("--slurm: no squeue beside " + sbatch + " to tell whether job " + ids +
                       " (submitted before from this sweep directory) still runs");
  const ChildExit end = run_slurm_command(squeue, {"--noheader", "--states=PD,R,S,CG,CF", "--jobs=" + ids, "--format=%i"},
                                          folder + "/squeue.log", nullptr, nullptr);
  // An id that Slurm forgot (long ended) makes squeue fail this way.
  const bool forgotten = end.exit_code != 0 && std::any_of(end.tail.begin(), end.tail.end(), [](const std::string& l) {
                           return l.find("Invalid job id specified") != std::string::npos;
                         });
  if (end.exit_code != 0 && !forgotten)
    throw SlurmRefused("--slurm: cannot tell whether job " + ids + " (submitted before from this sweep directory) still "
                       "runs: squeue exit " + std::to_string(end.exit_code) + ":" + slurm_said(end));
  if (end.exit_code == 0 && !end.tail.empty())
    throw SlurmRefused("--slurm: job array " + end.tail.front() + ", submitted before from this sweep directory, is "
                       "still pending or running (squeue); submitting its runs again would run them twice: wait until "
                       "it ended (then --slurm submits what it did not complete) or scancel it");
}

}  // namespace

SlurmSubmission submit_slurm_array(const std::string& sweep_dir, const std::vector<std::string>& task_lines,
                                   const std::vector<std::string>& run_ids, const SlurmOptions& options,
                                   SignalWatcher* signals) {
  const std::string sbatch = locate_sbatch();
  const std::string folder = sweep_dir + "/slurm";
  const std::string record_path = folder + "/submissions.json";
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw OutputError(folder + ": cannot create: " + ec.message());
  nlohmann::json record = read_slurm_submissions(record_path);
  refuse_while_slurm_array_active(record, sbatch, folder);
  SlurmSubmission result;
  result.number = static_cast<int>(record.size()) + 1;
  const std::string k = std::to_string(result.number);
  const std::string commands_path = folder + "/commands-" + k + ".txt";
  const std::string script_path = folder + "/array-" + k + ".sh";
  std::string commands;
  for (const std::string& line : task_lines) commands += line + "\n";
  write_file_atomically(commands_path, commands);
  write_file_atomically(script_path, slurm_array_script(commands_path));
  fs::permissions(script_path, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add, ec);
  const std::vector<std::string> args = sbatch_arguments(task_lines.size(), options, sweep_dir, result.number, script_path);
  std::vector<std::string> argv = {sbatch};
  argv.insert(argv.end(), args.begin(), args.end());
  // sbatch's output (the job id first) into sbatch-K.log and its last lines.
  // A signal while it waits stops the wait (sbatch --wait ends on SIGTERM),
  // not the array: the sweep then says how to stop or collect it.
  const ChildExit end = run_slurm_command(sbatch, args, folder + "/sbatch-" + k + ".log", signals, &result.interrupted);
  result.job_id = submitted_job_id(end.tail);
  result.sbatch_exit = end.exit_code;
  if (result.job_id.empty())
    throw SlurmRefused("--slurm: sbatch refused the job array (" +
                       (end.signal != 0 ? "killed by " + signal_name(end.signal) : "exit " + std::to_string(end.exit_code)) +
                       "; " + shell_line(argv) + "):" + slurm_said(end));
  record.push_back({{"submission", result.number},
                    {"job_id", result.job_id},
                    {"tasks", task_lines.size()},
                    {"runs", run_ids},
                    {"commands", commands_path},
                    {"script", script_path},
                    {"sbatch", shell_line(argv)}});
  write_file_atomically(record_path, record.dump(2) + "\n");
  return result;
}

}  // namespace resbed
