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
  std::chrono::milliseconds heartbeat{10};   ///< reliable writer heartbeat period
  bool data_sharing = false;                 ///< Fast DDS data sharing (always off)
};

/// The QoS profile of a topic (identical for writers and readers).
TopicQos topic_qos(Topic topic);

}  // namespace resbed
