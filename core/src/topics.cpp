#include <variant>

#include "resbed/transport.hpp"

namespace resbed {

namespace {
const char* base_name(Topic topic) {
  switch (topic) {
    case Topic::kControl: return "resbed_control";
    case Topic::kAck: return "resbed_ack";
    case Topic::kReady: return "resbed_ready";
    case Topic::kMeasurementSent: return "resbed_measurement_sent";
    case Topic::kMeasurementDelivered: return "resbed_measurement_delivered";
    case Topic::kMessageSent: return "resbed_message_sent";
    case Topic::kMessageDelivered: return "resbed_message_delivered";
    case Topic::kActuationSent: return "resbed_actuation_sent";
    case Topic::kActuationDelivered: return "resbed_actuation_delivered";
    case Topic::kDeliveryReport: return "resbed_delivery_report";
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
    case Topic::kAck: return std::holds_alternative<StepAck>(message);
    case Topic::kReady: return std::holds_alternative<Ready>(message);
    case Topic::kMeasurementSent:
    case Topic::kMeasurementDelivered: return std::holds_alternative<Measurement>(message);
    case Topic::kMessageSent:
    case Topic::kMessageDelivered: return std::holds_alternative<AgentMessage>(message);
    case Topic::kActuationSent:
    case Topic::kActuationDelivered: return std::holds_alternative<Actuation>(message);
    case Topic::kDeliveryReport: return std::holds_alternative<DeliveryReport>(message);
  }
  return false;
}

}  // namespace resbed
