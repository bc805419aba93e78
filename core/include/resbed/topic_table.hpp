/// @file topic_table.hpp
/// The one table of resbed's DDS topics: for every Topic its DDS name, the
/// message type it carries and its QoS. Every backend creates its topics from
/// this table (names, types, QoS) and checks writes against it; nothing else
/// names a topic or decides its type. The QoS column is topic_qos(), defined
/// in qos.cpp alone.
#pragma once

#include <array>
#include <cstddef>
#include <variant>

#include "resbed/qos.hpp"
#include "resbed/transport.hpp"

namespace resbed {

/// Index of the AnyMessage alternative `Message`.
template <class Message, std::size_t I = 0>
constexpr std::size_t message_index() {
  static_assert(I < std::variant_size_v<AnyMessage>, "not an AnyMessage alternative");
  if constexpr (std::is_same_v<std::variant_alternative_t<I, AnyMessage>, Message>)
    return I;
  else
    return message_index<Message, I + 1>();
}

/// One row of the table.
struct TopicSpec {
  Topic topic;
  const char* base_name;      ///< DDS topic name, qualified per receiver by topic_name()
  std::size_t message_index;  ///< the AnyMessage alternative every sample of the topic holds
  TopicQos qos;               ///< topic_qos(topic) (qos.cpp), for writers and readers alike
};

/// Every topic, row i for Topic i.
const std::array<TopicSpec, kTopicCount>& topic_table();

/// The row of `topic`. Throws TransportError for a value outside the enum.
const TopicSpec& topic_spec(Topic topic);

}  // namespace resbed
