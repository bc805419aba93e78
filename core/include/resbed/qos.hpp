/// @file qos.hpp
/// The single place where resbed's QoS is defined. Backends translate a
/// TopicQos into vendor QoS; they never choose QoS themselves.
#pragma once

#include <chrono>
#include <cstddef>

#include "resbed/transport.hpp"

namespace resbed {

enum class Durability { kVolatile, kTransientLocal };

struct TopicQos {
  bool reliable = true;                      ///< RELIABLE (true) or BEST_EFFORT
  Durability durability = Durability::kVolatile;
  bool keep_all = true;                      ///< KEEP_ALL (true) or KEEP_LAST(depth)
  int depth = 1;                             ///< history depth for KEEP_LAST
  int max_samples = 100000;                  ///< resource limit for KEEP_ALL
  /// Repair timing of a reliable writer/reader pair (see qos.cpp). A lost
  /// packet is found when the reader sees the writer's next heartbeat, so it
  /// costs about one heartbeat period plus the two response delays.
  std::chrono::microseconds heartbeat{1000};          ///< Fast DDS writer heartbeat period (while data is unacknowledged)
  /// Cyclone's heartbeat period (per domain: the shortest of the table).
  /// The vendors differ: a Fast DDS writer heartbeats every period while any
  /// sample is unacknowledged, and every reader answers each one, so in
  /// lockstep (every writer writes every step) the period costs two
  /// datagrams per writer and period even without loss; Cyclone piggybacks
  /// a heartbeat on every data packet and asks for an acknowledgement only
  /// when a write follows the writer's previous one by 0.8 period or more,
  /// when nothing was written for a period, or when the unacknowledged data
  /// pass half of cyclone_whc_high (qos.cpp).
  std::chrono::microseconds cyclone_heartbeat{600};
  /// Cyclone's writer-history high watermark (per domain: the smallest of
  /// the table). A writer asks its readers for an acknowledgement once half
  /// of it is unacknowledged, and dds_write blocks beyond it.
  std::size_t cyclone_whc_high_bytes = 256 * 1024;
  std::chrono::microseconds nack_response_delay{0};   ///< writer: NACK -> retransmission
  std::chrono::microseconds heartbeat_response_delay{0};  ///< reader: HEARTBEAT -> ACKNACK/NACK
  bool data_sharing = false;                 ///< Fast DDS data sharing (always off)

  bool operator==(const TopicQos&) const = default;
};

/// The QoS profile of a topic (identical for writers and readers).
TopicQos topic_qos(Topic topic);

/// The socket send and receive buffers a DDS participant asks for (Fast DDS
/// always; Cyclone its receive buffer in a run of more than
/// kNodesAtTablePeriod nodes, below that its own 1 MiB): a step's burst of
/// frames to one middlebox of a large run must fit, and so must the
/// discovery traffic of a hundred participants. The kernel grants at most
/// net.core.rmem_max / wmem_max.
inline constexpr std::size_t kSocketBufferBytes = std::size_t{4} << 20;

/// The run size up to which the table's heartbeat periods hold: every
/// committed scenario has fewer lockstep nodes (the flagship 7).
inline constexpr int kNodesAtTablePeriod = 12;

/// The heartbeat period (Fast DDS's per writer, Cyclone's per domain) in a
/// run of `nodes` lockstep nodes (plant, middleboxes, agents, coordinator):
///   period(nodes) = table_period                              nodes <= 12
///                 = table_period * nodes / 12                 beyond,
/// so the heartbeats the whole run sends per second grow with its size
/// instead of with its square (every writer with unacknowledged data
/// heartbeats every period to every matched reader; at the table's period
/// a run of 128 agents spends most of its datagrams on heartbeats,
/// docs/performance.md "Scale"). Loss repair gets slower by the same factor.
std::chrono::microseconds run_heartbeat(std::chrono::microseconds table_period, int nodes);

/// Cyclone's heartbeat period (per domain, so per process) for a discovery
/// hub (the coordinator or a middlebox, discovery_plan.hpp) in a run of
/// `participants` DDS participants, from the run's period (run_heartbeat()):
///   hub(period, P) = period                                 P <= 12
///                  = period * P / 12                        beyond.
/// A hub's built-in writers (SEDP, participant messages) have every other
/// participant's reader, Cyclone restarts a writer's heartbeats at the base
/// period whenever it matches a new reader and sends each to all of them, so
/// a hub heartbeats P readers again for each of the P arrivals; at the run's
/// period 64 agents one per process took 13 s to start with 1.49 M
/// datagrams, 93% heartbeats and acknowledgements of the two hubs, and 96
/// did not start (docs/performance.md "Discovery along the links"). Its own
/// frames' loss repair is slower by the same factor; the leaves keep the
/// run's period, and a run of at most 12 participants (every grouped run of
/// up to 128 agents in groups of 16) is unchanged.
std::chrono::microseconds hub_heartbeat(std::chrono::microseconds run_period, int participants);

/// The participants a hub serves, for hub_heartbeat(): the run's own
/// (TransportOptions::run_participants, outsiders not counted), or for a
/// transport not told them the participants its index limit was sized for.
int hub_served_participants(const TransportOptions& options);

/// The run size a transport sizes its repair timing from: the run's lockstep
/// nodes (TransportOptions::run_nodes; outsiders, which the participant
/// count includes, do not count), or for a transport not told them the
/// participants its index limit was sized for.
int repair_run_size(const TransportOptions& options);

}  // namespace resbed
