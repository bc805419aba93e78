/// @file qos.hpp
/// The single place where resbed's QoS is defined. Backends translate a
/// TopicQos into vendor QoS; they never choose QoS themselves.
#pragma once

#include <chrono>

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
  /// heartbeats on data, so its writers are acknowledged without periodic
  /// heartbeats and a shorter period costs nothing until a packet is lost.
  std::chrono::microseconds cyclone_heartbeat{500};
  std::chrono::microseconds nack_response_delay{0};   ///< writer: NACK -> retransmission
  std::chrono::microseconds heartbeat_response_delay{0};  ///< reader: HEARTBEAT -> ACKNACK/NACK
  bool data_sharing = false;                 ///< Fast DDS data sharing (always off)
};

/// The QoS profile of a topic (identical for writers and readers).
TopicQos topic_qos(Topic topic);

}  // namespace resbed
