/// @file reference_command.hpp
/// `resbed reference SCENARIO [--out DIR] [--set ...]`: the sample-free
/// reference of a scenario (core's reference_loop.hpp): the plant, every
/// agent's continuous-time law (registered by its kind, AgentKind::continuous)
/// and the continuous forms of the scenario's own `attacks:`
/// (attacker/continuous_attacks.hpp) integrated as one ODE in one process,
/// with no network and no hold, by an L-stable implicit Runge-Kutta method
/// (ARKODE) with the exact Jacobian and the event-triggered rules located in
/// continuous time.
///
/// It writes the run directory `resbed run` writes: scenario.yaml, traces/
/// (true_state, estimate_agent_<i>, internals_agent_<i>, measurements_agent_<i>
/// at the sample instants t_k = k h of the scenario, every `recording.every`;
/// transmissions.csv with the exact event times; attack_log.csv with the
/// attack windows as they switch), stats/ and summary.json, whose "mode" is
/// "reference" and whose "reference" section gives the integrator's settings
/// and counts; the chapters' summary sections run on it unchanged. The
/// directory is claimed like `resbed run`'s (prepare_run_directory(),
/// run_command.hpp): `--out` of `/`, a home directory or a foreign non-empty
/// directory, or one another resbed writes now, is exit 2 naming why (the
/// holder: pid, command line, start time), with nothing written or deleted.
///
/// Refused with exit 2 before anything is written, naming the file, line and
/// key: an agent whose kind has no continuous-time law, an attack whose kind
/// has no continuous-time form (replay, delay, a DoS on a measurement or
/// actuation link). Exit 1: the integration failed, or a state, record or
/// internal became non-finite (the message names the process, the
/// quantity, the sample and t, as `resbed run`'s does: finite_values.hpp;
/// traces up to the last sample reached are kept).
#pragma once

#include <string>
#include <vector>

#include "resbed/stepping_integrator.hpp"

namespace resbed {

class SignalWatcher;

struct ReferenceOptions {
  std::string scenario_path;
  std::vector<std::string> overrides;
  std::string out_dir;  ///< empty: runs/<name>-reference-<time>
  bool progress = true;
  SteppingIntegratorSpec integrator;  ///< --method, --rtol, --atol, --max-step
  SignalWatcher* signals = nullptr;
  /// The launcher's command line, recorded as the holder of the run
  /// directory (run_directory.hpp) for a rival's message.
  std::string command_line = "resbed reference";
};

/// Exit codes: 0 completed, 1 the integration failed or an output could not
/// be written (or interrupted), 2 bad input (nothing written). Never throws.
int reference_scenario(const ReferenceOptions& options);

}  // namespace resbed
