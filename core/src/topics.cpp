#include <variant>

#include "resbed/transport.hpp"

namespace resbed {

namespace {
const char* base_name(Topic topic) {
  switch (topic) {
    case Topic::kControl: return "resbed_control";
    case Topic::kProgress: return "resbed_progress";
    case Topic::kReady: return "resbed_ready";
    case Topic::kFrameSent: return "resbed_frame_sent";
    case Topic::kFrameDelivered: return "resbed_frame_delivered";
  }
  return "resbed_unknown";
}
}  // namespace

std::string topic_name(const TopicKey& key) {
  std::string name = base_name(key.topic);
  if (key.receiver == TopicKey::kShared) return name;
  return name + "_to_" + (key.receiver == node_id::kPlant ? std::string("plant") : std::to_string(key.receiver));
}

bool message_matches_topic(Topic topic, const AnyMessage& message) {
  switch (topic) {
    case Topic::kControl: return std::holds_alternative<StepCommand>(message);
    case Topic::kProgress: return std::holds_alternative<Progress>(message);
    case Topic::kReady: return std::holds_alternative<Ready>(message);
    case Topic::kFrameSent:
    case Topic::kFrameDelivered: return std::holds_alternative<StepFrame>(message);
  }
  return false;
}

}  // namespace resbed
