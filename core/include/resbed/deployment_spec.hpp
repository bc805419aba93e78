/// @file deployment_spec.hpp
/// Where a run's processes execute and how their DDS traffic travels: the
/// scenario's `network:` and `hosts:` sections (docs/hosts.md). Neither
/// changes what a run computes; a run split across hosts is bit-identical to
/// the single-host run.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "resbed/network_options.hpp"
#include "resbed/process_layout.hpp"

namespace resbed {

/// One named host of `hosts:`.
struct HostSpec {
  std::string name;     ///< identifier, e.g. "A"
  std::string address;  ///< its IPv4 address: the interface its processes bind to, and a peer of everyone
  /// How the launcher starts a process there: a shell command template with
  /// {cmd} (the process's command line, shell-quoted), and optionally {host}
  /// and {address}. E.g. "ssh {host} {cmd}", "ip netns exec {host} {cmd}".
  std::string spawn;
  /// How the launcher fetches the host's output folder after the run: a
  /// template with {remote} (out_dir) and {local} (the run directory), both
  /// shell-quoted (shell_word), e.g.
  /// "scp -r {host}:{remote}/. {local}". Empty: the host shares the run
  /// directory (same file system); out_dir must then be empty too.
  std::string copy;
  /// Folder the host's processes write their traces, stats and logs to;
  /// empty: the run directory itself.
  std::string out_dir;
  /// Folder of resbed-plant, resbed-agent and resbed-attacker on that host
  /// (absolute); empty: the launcher's own folder, at the same path there.
  std::string bin_dir;
  /// Processes placed there: "plant", "attacker", "agent-<id>".
  std::vector<std::string> processes;
};

/// `network:`, `hosts:` and `deployment:` of a scenario.
struct DeploymentSpec {
  /// The launcher's own interface (its coordinator) and that of every
  /// process not placed on a host; peers and multicast apply to all.
  NetworkOptions network;
  std::vector<HostSpec> hosts;
  /// Where the scenario wrote `network.interface` and `network.multicast`
  /// (file and line; line 0: not written, the default), so that a value this
  /// machine cannot use is reported at its key (they are resolved only when
  /// the run starts, on the machine that runs the process).
  struct Origin {
    std::string file;
    int line = 0;
  };
  Origin interface_origin, multicast_origin;
  /// `deployment:`: how many agents one process hosts (process_layout.hpp).
  ProcessOptions processes;

  /// No `network:` and no `hosts:` (`deployment:` aside: it places nothing on a host).
  bool is_default() const { return network.is_default() && hosts.empty(); }
  /// The host a process ("plant", "attacker", "agent-3") is placed on, or
  /// nullptr if it runs beside the launcher.
  const HostSpec* host_of(const std::string& process) const;
  /// The network options of a process: on a host, its interface is the
  /// host's address; every process gets every host's address (and the
  /// launcher's, if it is an address) as unicast peers.
  NetworkOptions network_of(const std::string& process) const;
};

/// Expands a command template: every {name} in `text` is replaced by its
/// value from `values` (pairs of name, value); "{{" and "}}" stand for
/// literal braces. Throws std::invalid_argument naming an unknown {name} or
/// an unbalanced brace.
std::string expand_template(const std::string& text,
                            const std::vector<std::pair<std::string, std::string>>& values);

/// POSIX shell quoting of one word: a word of letters, digits and _-./=:@%+,
/// as it is, anything else (the empty word too) in '...' with ' as '\''.
std::string shell_word(const std::string& word);
/// A command line as one shell-ready line: shell_word of every argument,
/// joined by spaces ("resbed run 'x y.yaml'"), for {cmd} and `resbed sweep`.
std::string shell_line(const std::vector<std::string>& argv);

}  // namespace resbed
