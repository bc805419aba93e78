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
  std::chrono::microseconds heartbeat{1000};          ///< writer heartbeat period (while data is unacknowledged)
  std::chrono::microseconds nack_response_delay{0};   ///< writer: NACK -> retransmission
  std::chrono::microseconds heartbeat_response_delay{0};  ///< reader: HEARTBEAT -> ACKNACK/NACK
  bool data_sharing = false;                 ///< Fast DDS data sharing (always off)
};

/// The QoS profile of a topic (identical for writers and readers).
TopicQos topic_qos(Topic topic);

}  // namespace resbed
