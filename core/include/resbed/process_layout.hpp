/// @file process_layout.hpp
/// Which process hosts which node of a run: the scenario's `deployment:`
/// section (docs/hosts.md "Process groups"). Agents run in groups of K
/// (`agents_per_process`): group g (1-based) hosts agents (g-1)K+1 .. gK (the
/// last group may hold fewer), in one process with one transport
/// participant. Each hosted agent keeps its own topics, frames, traces,
/// stats and seed, so grouping changes no output of the run. K = 1 is one
/// agent per process, named as before ("agent-3"); a group of several is
/// named after its agents ("agents-1-8").
///
/// The middlebox may be split into M processes (`middleboxes`). Middlebox m
/// (1-based) owns the receivers whose index (the plant 0, agent i i) is
/// m - 1 modulo M: it decides every sample delivered to them (their
/// measurement links, the estimates sent to them, the acks sent back to
/// them, and for the plant every actuation link) and writes their delivered
/// frames. Every middlebox reads every sent frame. Its rows of the ground
/// truth are merged by the launcher in the canonical order of one middlebox.
/// Middlebox 1 is "attacker", the others "attacker-2" .. "attacker-M".
#pragma once

#include <string>
#include <vector>

#include "resbed/messages.hpp"
#include "resbed/spec/archive.hpp"

namespace resbed {

/// Whom a run's DDS participants discover (discovery_plan.hpp).
enum class DiscoveryMode {
  /// Along the run's links only: every process discovers the coordinator and
  /// the middleboxes, which discover everyone; no two agent processes (or
  /// an agent process and the plant) discover each other. The default.
  kStar,
  /// Every participant discovers every other (the DDS default).
  kMesh,
};

/// `deployment:` of a scenario (process structure; changes no result).
struct ProcessOptions {
  int agents_per_process = 1;  ///< K: agents hosted by one agent process
  int middleboxes = 1;         ///< M: middlebox processes, each owning a share of the receivers
  DiscoveryMode discovery = DiscoveryMode::kStar;
  bool is_default() const {
    return agents_per_process == 1 && middleboxes == 1 && discovery == DiscoveryMode::kStar;
  }
};

/// The most middlebox processes a run may have (their node ids follow node_id::kAttacker).
inline constexpr int kMaxMiddleboxes = 64;

/// The field list of `deployment:`.
void process_option_fields(spec::Archive& a, ProcessOptions& o);

/// The processes of a run with `agent_count` agents, grouped by `options`. Pure.
class ProcessLayout {
 public:
  ProcessLayout(int agent_count, const ProcessOptions& options);

  int agent_count() const { return agent_count_; }
  int agents_per_process() const { return per_process_; }
  /// ceil(N / K): the agent processes.
  int agent_processes() const;
  /// The group (1..agent_processes()) hosting agent `agent_id` (1..N).
  int group_of(int agent_id) const;
  /// The agents of group `group`, ascending: the order they step in.
  std::vector<int> agents_of(int group) const;
  /// The process (and DDS participant) name of group `group`: "agent-3"
  /// for a group of one, "agents-1-8" otherwise.
  std::string group_name(int group) const;
  /// The process hosting agent `agent_id` (group_name(group_of(agent_id))).
  std::string process_of_agent(int agent_id) const;
  /// M: the middlebox processes.
  int middleboxes() const { return middleboxes_; }
  /// The middlebox (1..M) owning `receiver` (node_id::kPlant or an agent id).
  int middlebox_of(int32_t receiver) const;
  /// Does middlebox `m` own `receiver`?
  bool owns(int m, int32_t receiver) const { return middlebox_of(receiver) == m; }
  /// The node id of middlebox `m`: node_id::kAttacker + m - 1.
  static int32_t middlebox_id(int m) { return node_id::kAttacker + m - 1; }
  /// "attacker" for middlebox 1, "attacker-<m>" for the others.
  static std::string middlebox_name(int m);
  DiscoveryMode discovery() const { return discovery_; }
  /// Every process of the run except the coordinator: plant, the
  /// middleboxes, then the agent groups in order.
  std::vector<std::string> process_names() const;

 private:
  int agent_count_;
  int per_process_;
  int middleboxes_;
  DiscoveryMode discovery_;
};

}  // namespace resbed
