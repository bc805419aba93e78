#include "resbed/topic_table.hpp"

#include <string>

#include "resbed/errors.hpp"

namespace resbed {

const std::array<TopicSpec, kTopicCount>& topic_table() {
  static const std::array<TopicSpec, kTopicCount> table{{
      {Topic::kControl, "resbed_control", message_index<StepCommand>(), topic_qos(Topic::kControl)},
      {Topic::kProgress, "resbed_progress", message_index<Progress>(), topic_qos(Topic::kProgress)},
      {Topic::kReady, "resbed_ready", message_index<Ready>(), topic_qos(Topic::kReady)},
      {Topic::kFrameSent, "resbed_frame_sent", message_index<StepFrame>(), topic_qos(Topic::kFrameSent)},
      {Topic::kFrameDelivered, "resbed_frame_delivered", message_index<StepFrame>(),
       topic_qos(Topic::kFrameDelivered)},
  }};
  return table;
}

const TopicSpec& topic_spec(Topic topic) {
  const int index = static_cast<int>(topic);
  if (index < 0 || index >= kTopicCount) throw TransportError("unknown topic id " + std::to_string(index));
  return topic_table()[static_cast<std::size_t>(index)];  // row i is Topic i (test_messages)
}

std::string topic_name(const TopicKey& key) {
  std::string name = topic_spec(key.topic).base_name;
  if (key.receiver == TopicKey::kShared) return name;
  return name + "_to_" + (key.receiver == node_id::kPlant ? std::string("plant") : std::to_string(key.receiver));
}

bool message_matches_topic(Topic topic, const AnyMessage& message) {
  return message.index() == topic_spec(topic).message_index;
}

}  // namespace resbed
