/// @file sweep_slurm.hpp
/// `resbed sweep --slurm` (docs/sweeps.md): the runs of a sweep that are not
/// complete, submitted to Slurm as one job array, one array task per run.
///
/// Submission K of a sweep directory DIR writes
///
///     DIR/slurm/commands-K.txt   line i: the --dry-run line of the i-th run submitted
///     DIR/slurm/array-K.sh       the batch script: array task i evals line i
///     DIR/slurm/sbatch-K.log     what sbatch printed
///     DIR/slurm/task-K-<i>.out   what array task i printed beside its run's launcher.log
///
/// and, once sbatch accepted the array, appends {submission, job_id, runs,
/// sbatch command} to DIR/slurm/submissions.json. A submission is refused
/// while an array recorded there is still pending or running (squeue): its
/// runs would run twice. sbatch and squeue are started through the
/// ProcessSupervisor; the files use absolute paths only, so the job can
/// start on any node that shares the file system. The pure parts (the script, the
/// sbatch command line, the job id in sbatch's output) are separate for
/// tests.
#pragma once

#include <string>
#include <vector>

#include "resbed/errors.hpp"

namespace resbed {

class SignalWatcher;

/// sbatch refused the array (or could not be started): bad input, exit 2.
/// what() holds sbatch's exit code and its last lines.
class SlurmRefused : public Error {
 public:
  using Error::Error;
};

struct SlurmOptions {
  int max_running = 0;                   ///< --slurm-max-running P: array tasks at a time (0: Slurm decides)
  std::vector<std::string> sbatch_args;  ///< --sbatch-arg, each passed to sbatch as one argument
  bool wait = false;                     ///< sbatch --wait: return when every array task ended
};

/// The absolute path of `sbatch` on PATH; throws Error ("--slurm: no sbatch
/// on PATH ...") when there is none.
std::string locate_sbatch();

/// The batch script of an array whose task i runs line i of `commands_path`
/// (absolute); a task without its line fails with exit 2 and says so.
std::string slurm_array_script(const std::string& commands_path);

/// sbatch's arguments (argv[1..]) for `tasks` array tasks: --array=1-N[%P],
/// the job name, the task output files and the working directory (the
/// sweep directory), --wait if asked, then the user's --sbatch-arg values
/// (which so override the defaults before them), then the script.
std::vector<std::string> sbatch_arguments(std::size_t tasks, const SlurmOptions& options, const std::string& sweep_dir,
                                          int submission, const std::string& script_path);

/// The job id of "Submitted batch job 123[ on cluster c]" (or, with
/// --sbatch-arg=--parsable, "123[;cluster]") among sbatch's lines, "" when
/// no line says it.
std::string submitted_job_id(const std::vector<std::string>& sbatch_lines);

struct SlurmSubmission {
  int number = 0;       ///< K
  std::string job_id;
  int sbatch_exit = 0;  ///< with --wait: the highest exit code of the array's tasks
  bool interrupted = false;  ///< a signal stopped the wait (the array runs on)
};

/// Writes submission K (the next number in DIR/slurm/submissions.json) of
/// `task_lines` (one shell line per array task, `run_ids` in the same
/// order), submits it with sbatch and, with options.wait, waits until the
/// array ended; a SIGINT/SIGTERM meanwhile stops the wait, not the array.
/// Throws SlurmRefused (nothing was submitted: sbatch refused, or an array
/// submitted before is still active, or squeue cannot tell), OutputError (a
/// file could not be written) or Error (sbatch could not be spawned).
SlurmSubmission submit_slurm_array(const std::string& sweep_dir, const std::vector<std::string>& task_lines,
                                   const std::vector<std::string>& run_ids, const SlurmOptions& options,
                                   SignalWatcher* signals);

}  // namespace resbed
