#include "host_deployment.hpp"

#include <sys/wait.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "resbed/errors.hpp"
#include "run_directory.hpp"

namespace resbed {

DeploymentSpec effective_deployment(const Scenario& scenario, const NetworkOverride& override_flags) {
  DeploymentSpec deployment = scenario.deployment;
  NetworkOptions& network = deployment.network;
  if (override_flags.interface) network.interface = *override_flags.interface;
  for (const auto& peer : override_flags.peers)
    if (!is_ipv4_address(peer)) throw NetworkConfigError("--peer '" + peer + "' is not an IPv4 address");
  if (!override_flags.peers.empty()) network.peers = override_flags.peers;
  if (override_flags.multicast) network.multicast = parse_multicast_mode(*override_flags.multicast);
  // The launcher's own participant (the coordinator) runs here: check it
  // now, and report a value the scenario gave at its key.
  try {
    resolve_network(deployment.network_of("coordinator"));
  } catch (const NetworkConfigError& e) {
    using Option = NetworkConfigError::Option;
    const bool interface = e.option() == Option::kInterface && !override_flags.interface;
    const bool multicast = e.option() == Option::kMulticast && !override_flags.multicast;
    const DeploymentSpec::Origin& origin = interface ? deployment.interface_origin : deployment.multicast_origin;
    if ((interface || multicast) && origin.line > 0)
      throw ScenarioError(origin.file, origin.line, interface ? "network.interface" : "network.multicast", e.what());
    throw;
  }
  return deployment;
}

std::vector<std::string> network_arguments(const NetworkOptions& network) {
  std::vector<std::string> args{"--interface", network.interface, "--multicast",
                                multicast_mode_name(network.multicast)};
  for (const auto& peer : network.peers) {
    args.push_back("--peer");
    args.push_back(peer);
  }
  return args;
}

std::string process_out_dir(const DeploymentSpec& deployment, const std::string& process,
                            const std::string& run_dir) {
  const HostSpec* host = deployment.host_of(process);
  return host != nullptr && !host->out_dir.empty() ? host->out_dir : run_dir;
}

namespace {

std::vector<std::pair<std::string, std::string>> host_values(const HostSpec& host) {
  return {{"host", host.name}, {"address", host.address}};
}

/// "exit 3", "killed by signal 9", from a wait status.
std::string describe_status(int status) {
  if (status == -1) return std::string("could not run: ") + std::strerror(errno);
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
  return "status " + std::to_string(status);
}

}  // namespace

ChildSpec remote_child(const HostSpec& host, const ChildSpec& local) {
  std::string executable = local.executable;
  if (!host.bin_dir.empty()) {
    const size_t slash = executable.rfind('/');
    executable = host.bin_dir + "/" + (slash == std::string::npos ? executable : executable.substr(slash + 1));
  }
  std::vector<std::string> argv{executable};
  argv.insert(argv.end(), local.args.begin(), local.args.end());
  auto values = host_values(host);
  values.emplace_back("cmd", shell_line(argv));
  ChildSpec remote = local;
  remote.executable = "/bin/sh";
  remote.args = {"-c", "exec " + expand_template(host.spawn, values)};
  return remote;
}

void push_scenario(const HostSpec& host, const std::string& scenario_text) {
  auto values = host_values(host);
  // Like the local run directory, the host's out_dir is checked and marked
  // (run_directory.hpp), and its folders start empty: a trace or stats file
  // of an earlier run must not be copied back as this one's.
  values.emplace_back("cmd", "sh -c " + shell_word(remote_run_directory_script(host.out_dir, "cat > \"$d/scenario.yaml\"")));
  const std::string command = expand_template(host.spawn, values);
  std::FILE* pipe = ::popen(command.c_str(), "w");
  if (pipe == nullptr)
    throw RunError("host " + host.name + ": cannot start '" + command + "': " + std::strerror(errno));
  const size_t written = std::fwrite(scenario_text.data(), 1, scenario_text.size(), pipe);
  const int status = ::pclose(pipe);
  if (status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == kRemoteRefusedExit)
    throw DirectoryRefused("hosts." + host.name + ".out_dir: host " + host.name + " refused '" + host.out_dir +
                           "' as a run directory (the line above says why); nothing was started");
  if (written != scenario_text.size() || status != 0)
    throw RunError("host " + host.name + ": writing the scenario to " + host.out_dir + " failed: " +
                   describe_status(status) + " (" + command + ")");
}

std::string collect_outputs(const HostSpec& host, const std::string& run_dir) {
  if (host.copy.empty()) return "";
  auto values = host_values(host);
  values.emplace_back("remote", shell_word(host.out_dir));
  values.emplace_back("local", shell_word(run_dir));
  const std::string command = expand_template(host.copy, values);
  const int status = std::system(command.c_str());
  if (status == 0) return "";
  return "copying the outputs of host " + host.name + " failed: " + describe_status(status) + " (" + command + ")";
}

}  // namespace resbed
