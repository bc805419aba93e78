/// @file host_deployment.hpp
/// The launcher's side of a scenario's `network:` and `hosts:` sections
/// (docs/hosts.md): the network flags every process gets, the command line
/// that starts a process on its host through the host's spawn template,
/// and the copy that brings a host's outputs into the run directory.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "process_supervisor.hpp"
#include "resbed/deployment_spec.hpp"
#include "resbed/scenario.hpp"

namespace resbed {

/// `resbed run --interface/--peer/--multicast`: replace the scenario's
/// `network:` values that are given.
struct NetworkOverride {
  std::optional<std::string> interface;
  std::vector<std::string> peers;  ///< non-empty: replaces the scenario's peers
  std::optional<std::string> multicast;
};

/// The scenario's deployment with the command line's flags applied, and the
/// launcher's own network resolved on this machine. Throws
/// NetworkConfigError naming the bad value (bad input: exit 2), or
/// ScenarioError at network.interface / network.multicast when the value
/// that this machine cannot use came from the scenario ("s.yaml:24:
/// network.interface: no such interface 'eth7' (have: lo)").
DeploymentSpec effective_deployment(const Scenario& scenario, const NetworkOverride& override_flags);

/// "--interface X --multicast M --peer A --peer B" for a process.
std::vector<std::string> network_arguments(const NetworkOptions& network);

/// Where a process reads its scenario and writes its outputs: the run
/// directory, or its host's out_dir.
std::string process_out_dir(const DeploymentSpec& deployment, const std::string& process,
                            const std::string& run_dir);

/// The child the launcher supervises for a process placed on `host`:
/// `/bin/sh -c "exec <spawn>"` with {cmd} the shell-quoted command line of
/// `local` ({host}, {address} the host's), its executable taken from the
/// host's bin_dir when it has one (same file name). Its name and log stay
/// the local ones, so a dead or silent remote process is named like a local
/// one.
ChildSpec remote_child(const HostSpec& host, const ChildSpec& local);

/// For a host with its own out_dir: checks and marks out_dir as a run
/// directory there (remote_run_directory_script(), run_directory.hpp),
/// empties its logs/, traces/ and stats/ of an earlier run's files, as the
/// local run directory is, and writes the resolved scenario to
/// out_dir/scenario.yaml, through the spawn template (the file goes on
/// standard input of `cat`). Throws DirectoryRefused when the host refuses
/// out_dir (`/`, its home, a non-empty directory that is no run directory),
/// RunError naming the host and the command on any other failure.
void push_scenario(const HostSpec& host, const std::string& scenario_text);

/// Runs the host's copy template ({remote} = out_dir, {local} = run_dir,
/// both shell-quoted);
/// returns "" or the failure ("copying the outputs of host B failed: exit 1
/// (scp -r ...)"). A host without copy shares the run directory: "".
std::string collect_outputs(const HostSpec& host, const std::string& run_dir);

}  // namespace resbed
