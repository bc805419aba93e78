/// @file discovery_plan.hpp
/// Whom a run's DDS participant announces itself to, from the run's own
/// topology (docs/hosts.md "Discovery").
///
/// A DDS participant is found by its announcements (SPDP) to the discovery
/// port of another participant (7410 + 250 d + 2 i for participant index i,
/// participant_budget.hpp), and each pair that found each other exchanges
/// all their endpoints (SEDP) and keeps the built-in reliable writers of both
/// heartbeating. Every pair of a run that announces to every index (DDS's
/// default, DiscoveryMode::kMesh) is P^2 pairs, and each new match restarts
/// heartbeats to every reader (Cyclone): start-up traffic of about P^3,
/// which kept 128 agents one per process from starting on 2 cores.
///
/// Yet a run's topics form a star (docs/lockstep.md "Participants and
/// topics"): an agent process reads only the coordinator's control and its
/// middlebox's delivered frames and writes only to them; the plant the same.
/// With DiscoveryMode::kStar every run participant takes a fixed index,
/// the hubs (the coordinator and every middlebox) announce to every index,
/// the leaves (the plant and the agent processes) only to the hubs and to
/// the indices no run participant has (an outsider's): two leaves never
/// hear of each other, and discovery is (hubs x P) pairs.
/// Multicast announcements are off for it (they would reach everyone).
///
/// Indices: 0..kParticipantIndexHeadroom-1 stay free (an outsider, a tool
/// such as ddsperf, takes the first free index), then the coordinator, the
/// plant, the middleboxes and the agent processes in the order of
/// ProcessLayout::process_names(). Every index is below the run's
/// participant_index_limit(). Pure.
#pragma once

#include <string>
#include <vector>

namespace resbed {

class ProcessLayout;

struct DiscoveryPlan {
  /// This participant's fixed index; -1: the first free one (auto).
  int participant_index = -1;
  /// The indices whose discovery port gets this participant's
  /// announcements, on every peer address of its network; empty: every
  /// index below the participant index limit.
  std::vector<int> announce_to;
  /// Announce by multicast too where the network allows it (never for a
  /// star: a multicast announcement reaches every participant).
  bool multicast = true;
  /// A hub of a star (the coordinator or a middlebox): it has every
  /// participant's built-in readers, and Cyclone's heartbeats of its
  /// writers are slower in a large run (qos.hpp hub_heartbeat()).
  bool hub = false;
};

/// The participant index of run participant `participant` (a name of
/// ProcessLayout::process_names() or "coordinator"). @throws Error for a
/// name that is not a participant of the run.
int run_participant_index(const ProcessLayout& layout, const std::string& participant);

/// Is `participant` a hub of the run (the coordinator or a middlebox)?
bool is_discovery_hub(const std::string& participant);

/// The plan of run participant `participant` under layout.discovery(), in a
/// run sized for indices 0..participant_index_limit-1 (participant_budget.hpp):
/// kMesh: auto index, every index, multicast as the network has it (as DDS
/// does); kStar: its fixed index, hubs announce to every index, leaves to
/// the hubs' indices and to every index no run participant has (the
/// headroom and the outsiders' indices beyond the run's: an outsider is met
/// whichever starts first). @throws Error for a name not in the run.
DiscoveryPlan discovery_plan(const ProcessLayout& layout, const std::string& participant, int participant_index_limit);

}  // namespace resbed
