/// @file participant_budget.hpp
/// How many DDS participants a run needs, and whether their ports fit.
///
/// Both vendors use the standard RTPS port mapping (docs/hosts.md): for domain
/// d and participant index p, discovery goes to 7400 + 250 d (multicast) and
/// 7410 + 250 d + 2 p (unicast), data to 7401 + 250 d and 7411 + 250 d + 2 p.
/// A run's participant has a fixed index (star discovery, discovery_plan.hpp)
/// or takes the first free index on its host (mesh discovery, an outsider:
/// Cyclone's automatic ParticipantIndex, Fast DDS's port mutation), and
/// unicast discovery probes the ports of the indices its plan names (every
/// index up to the limit by default). So a run's transports are sized
/// from the run's own participant count (participant_index_limit()), and the
/// highest unicast port of that many indices must stay a UDP port (< 65536):
/// the one remaining limit, checked before anything starts
/// (participant_port_problem()).
#pragma once

#include <string>

namespace resbed {

struct Scenario;

/// The RTPS port mapping both backends use (PB, DG, PG, d1, d3).
struct RtpsPortMapping {
  static constexpr int kPortBase = 7400;
  static constexpr int kDomainGain = 250;
  static constexpr int kParticipantGain = 2;
  static constexpr int kUnicastDiscoveryOffset = 10;
  static constexpr int kUnicastDataOffset = 11;
  static constexpr int kHighestUdpPort = 65535;
  /// The unicast discovery (SPDP) port of participant index `index` in `domain`.
  static constexpr long long unicast_discovery_port(int domain, int index) {
    return kPortBase + static_cast<long long>(kDomainGain) * domain + kUnicastDiscoveryOffset +
           static_cast<long long>(kParticipantGain) * index;
  }
  /// The unicast data port of participant index `index` in `domain`: the
  /// highest port that index uses.
  static constexpr long long unicast_data_port(int domain, int index) {
    return kPortBase + static_cast<long long>(kDomainGain) * domain + kUnicastDataOffset +
           static_cast<long long>(kParticipantGain) * index;
  }
};

/// Indices beyond the run's own participants, for a participant that lost a
/// race for an index (both vendors then take the next one) and for tools
/// such as ddsperf in the same domain.
inline constexpr int kParticipantIndexHeadroom = 8;
/// The index limit of a transport that is not told the run's size (a test,
/// a process of an older launcher): the former fixed 32.
inline constexpr int kDefaultParticipantIndexLimit = 32;

/// The DDS participants of a run, over all hosts: one per process (plant,
/// middlebox, every agent process: one per group of
/// deployment.agents_per_process agents) and the launcher's coordinator.
int dds_participant_count(const Scenario& scenario);

/// The lockstep nodes of a run: the plant, every middlebox, every agent
/// (hosted or not) and the coordinator. What the run's traffic grows with
/// (TransportOptions::run_nodes), where the participants count processes.
int lockstep_node_count(const Scenario& scenario);

/// Participant indices 0..limit-1 a run of `participants` participants
/// allows per host: participants + kParticipantIndexHeadroom.
int participant_index_limit(int participants);

/// The largest domain id at which `participants` participants keep every
/// port below 65536 (-1 if none does).
int highest_domain_for(int participants);

/// How many consecutive domains, from the run's own on, the ports of
/// `participants` participants touch: 1 up to 120 indices (the 250 ports of
/// a domain), 2 beyond, when the highest indices take the ports of the next
/// domain's first ones (and its multicast ports). The launcher holds every
/// such domain (domain_claim.hpp), so that no other run of this host uses
/// the ports a fixed index needs.
int domains_spanned(int participants);

/// The first port of the kernel's ephemeral range (Linux's default
/// net.ipv4.ip_local_port_range 32768-60999): ports every socket bound to
/// port 0 may get, the extra unicast socket of every Cyclone participant
/// and the sending sockets of both vendors among them.
inline constexpr int kDefaultFirstEphemeralPort = 32768;

/// The largest domain id at which `participants` participants keep every
/// port below `first_ephemeral_port` (-1 if none does). A participant with a
/// fixed index (deployment.discovery star, discovery_plan.hpp) cannot take
/// another when a socket of the run got its port by chance: at domain 151,
/// one of 128 agents one per process failed so; below the range no socket
/// gets such a port.
int highest_domain_below_ephemeral(int participants, int first_ephemeral_port);

/// Empty when every port of `participants` participants in `domain` lies
/// below `first_ephemeral_port`; otherwise a warning naming the ports, the
/// range and the highest domain that avoids it.
std::string ephemeral_port_overlap(int domain, int participants, int first_ephemeral_port);

/// Empty when `participants` participants fit the port range of `domain`;
/// otherwise why not, with the limit and how to raise it, e.g. "140 DDS
/// participants (indices 0..147) need UDP ports up to 65705 in domain 232,
/// above 65535: use --domain 231 or lower (at most 62 participants fit
/// domain 232)".
std::string participant_port_problem(int domain, int participants);

/// Empty when a run of `nodes` lockstep nodes gets the socket receive
/// buffers resbed asks for (qos.hpp kSocketBufferBytes) from a kernel whose
/// net.core.rmem_max is `rmem_max` bytes, or is small enough not to need
/// them (at most kNodesAtTablePeriod nodes); otherwise a warning naming the
/// limit and how to raise it. A burst of a step's frames to one middlebox
/// then overflows its buffer: the run stays correct (RELIABLE repairs every
/// loss) but slower, each lost frame waiting for a heartbeat.
std::string socket_buffer_shortfall(int nodes, long long rmem_max);

/// The DDS participants per CPU core of one host up to which a run's mesh
/// discovery (deployment.discovery mesh; the star, discovery_plan.hpp,
/// started 131 participants on 2 cores) is known to finish: every
/// participant discovers every other,
/// and past a point the discovery traffic (Cyclone: every match restarts a
/// writer's heartbeats to all its readers) saturates the cores, datagrams
/// are dropped and repaired, and the run never starts. On 2 cores 67
/// participants (64 agents one per process) started in 13-40 s, 99 once in
/// 85 s and once not within 250 s, 131 not within 400 s
/// (docs/performance.md "One agent per process: start-up against N").
inline constexpr int kParticipantsPerCoreToStart = 40;

/// For a run with mesh discovery: empty when `participants` DDS participants
/// on one host of `cores` CPU cores are within kParticipantsPerCoreToStart
/// per core; otherwise a
/// warning naming the limit and the way out (grouping agents into processes,
/// more hosts). Not a refusal: a faster host may start such a run, and the
/// run is correct once started.
std::string discovery_load_warning(int participants, unsigned cores);

}  // namespace resbed
