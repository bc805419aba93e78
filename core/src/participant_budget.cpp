#include "resbed/participant_budget.hpp"

#include <algorithm>

#include "resbed/qos.hpp"
#include "resbed/registry.hpp"
#include "resbed/scenario.hpp"

namespace resbed {

int dds_participant_count(const Scenario& scenario) {
  constexpr int kPlant = 1, kMiddlebox = 1, kCoordinator = 1;
  // A process hosting several agents has one participant (process_layout.hpp).
  const ProcessLayout layout(scenario.agent_count(), scenario.deployment.processes);
  // rogue_participant attacks: up to two participants each (one per action), not in the lockstep.
  int outsiders = 0;
  for (const AttackSpec& attack : scenario.attacks)
    if (const AttackKindEntry* kind = registry().attack(attack.kind); kind != nullptr && kind->outsider) outsiders += 2;
  return layout.agent_processes() + kPlant + kMiddlebox * layout.middleboxes() + kCoordinator + outsiders;
}

int lockstep_node_count(const Scenario& scenario) {
  constexpr int kPlant = 1, kCoordinator = 1;
  const ProcessLayout layout(scenario.agent_count(), scenario.deployment.processes);
  return kPlant + layout.middleboxes() + scenario.agent_count() + kCoordinator;
}

int participant_index_limit(int participants) { return std::max(participants, 1) + kParticipantIndexHeadroom; }

namespace {
/// The highest port `participants` participants use in `domain`: the data
/// port of their highest index.
long long highest_port(int domain, int participants) {
  return RtpsPortMapping::unicast_data_port(domain, participant_index_limit(participants) - 1);
}
bool fits(int domain, int participants) { return highest_port(domain, participants) <= RtpsPortMapping::kHighestUdpPort; }
/// The most participants whose indices fit `domain` (0 if none).
int most_participants_in(int domain) {
  const long long spare = RtpsPortMapping::kHighestUdpPort - RtpsPortMapping::unicast_data_port(domain, 0);
  if (spare < 0) return 0;
  const long long indices = spare / RtpsPortMapping::kParticipantGain + 1;
  return static_cast<int>(std::max<long long>(0, indices - kParticipantIndexHeadroom));
}
}  // namespace

int highest_domain_for(int participants) {
  for (int domain = 232; domain >= 0; --domain)
    if (fits(domain, participants)) return domain;
  return -1;
}

std::string participant_port_problem(int domain, int participants) {
  if (fits(domain, participants)) return "";
  const int limit = participant_index_limit(participants);
  const long long highest = highest_port(domain, participants);
  std::string why = std::to_string(participants) + " DDS participants (indices 0.." + std::to_string(limit - 1) +
                    " with headroom) need UDP ports up to " + std::to_string(highest) + " in domain " +
                    std::to_string(domain) + ", above 65535 (RTPS port 7411 + 250 domain + 2 index); at most " +
                    std::to_string(most_participants_in(domain)) + " participants fit domain " +
                    std::to_string(domain);
  const int highest_domain = highest_domain_for(participants);
  if (highest_domain >= 0)
    why += ": use --domain " + std::to_string(highest_domain) + " or lower";
  return why;
}

int domains_spanned(int participants) {
  const long long reach = highest_port(0, participants) - RtpsPortMapping::kPortBase;
  return 1 + static_cast<int>(reach / RtpsPortMapping::kDomainGain);
}

int highest_domain_below_ephemeral(int participants, int first_ephemeral_port) {
  for (int domain = 232; domain >= 0; --domain)
    if (highest_port(domain, participants) < first_ephemeral_port) return domain;
  return -1;
}

std::string ephemeral_port_overlap(int domain, int participants, int first_ephemeral_port) {
  const long long highest = highest_port(domain, participants);
  if (highest < first_ephemeral_port) return "";
  std::string why = "domain " + std::to_string(domain) + ": the ports of " + std::to_string(participants) +
                    " DDS participants reach " + std::to_string(highest) + ", into the kernel's ephemeral ports (from " +
                    std::to_string(first_ephemeral_port) +
                    ", net.ipv4.ip_local_port_range), where any socket may take a participant's fixed port by chance "
                    "and that process then fails to start";
  if (const int below = highest_domain_below_ephemeral(participants, first_ephemeral_port); below >= 0)
    why += "; use --domain " + std::to_string(below) + " or lower, or leave --domain out";
  return why;
}

std::string socket_buffer_shortfall(int nodes, long long rmem_max) {
  const auto wanted = static_cast<long long>(kSocketBufferBytes);
  if (nodes <= kNodesAtTablePeriod || rmem_max >= wanted) return "";
  return "net.core.rmem_max is " + std::to_string(rmem_max) + " bytes, below the " + std::to_string(wanted) +
         " bytes of socket receive buffer resbed asks for: in a run of " + std::to_string(nodes) +
         " nodes a middlebox's buffer can overflow with a step's frames (each lost frame is repaired after a "
         "heartbeat, so the run is slower, not different); raise it with `sysctl -w net.core.rmem_max=" +
         std::to_string(wanted) + "` (docs/hosts.md \"Socket buffers\")";
}

std::string discovery_load_warning(int participants, unsigned cores) {
  const long long limit = static_cast<long long>(kParticipantsPerCoreToStart) * std::max(cores, 1u);
  if (participants <= limit) return "";
  return std::to_string(participants) + " DDS participants on a host of " + std::to_string(std::max(cores, 1u)) +
         " CPU cores, more than the " + std::to_string(limit) + " (" + std::to_string(kParticipantsPerCoreToStart) +
         " per core) whose mesh discovery is known to finish: with `deployment: {discovery: mesh}` every "
         "participant discovers every other, and beyond that the discovery traffic can saturate the cores so "
         "that the run never starts (on 2 cores 131 participants did not within 400 s); leave discovery at "
         "its default star (only the coordinator and the middleboxes discover everyone), host several agents "
         "per process with `deployment: {agents_per_process: K}` or `--agents-per-process K` (128 agents with "
         "K = 16: 12 participants), or spread the processes over hosts (`hosts:`; docs/hosts.md)";
}

}  // namespace resbed
