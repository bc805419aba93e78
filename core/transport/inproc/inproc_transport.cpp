#include "inproc/inproc_transport.hpp"

#include <string>

#include "resbed/errors.hpp"
#include "resbed/topic_table.hpp"

namespace resbed {

void InprocBus::attach(InprocTransport* transport, const std::vector<TopicKey>& writes,
                       const std::vector<TopicKey>& reads) {
  std::vector<std::pair<TopicKey, AnyMessage>> replay;
  {
    std::lock_guard lock(mutex_);
    for (const TopicKey& topic : writes) writers_[topic].insert(transport);
    for (const TopicKey& topic : reads) {
      readers_[topic].insert(transport);
      for (const auto& [writer, message] : durable_[topic]) replay.emplace_back(topic, message);
    }
  }
  for (auto& [topic, message] : replay) transport->inbox().push(Received{topic.topic, std::move(message)});
  changed_.notify_all();
}

void InprocBus::detach(InprocTransport* transport) {
  {
    std::lock_guard lock(mutex_);
    for (auto& [topic, set] : readers_) set.erase(transport);
    for (auto& [topic, set] : writers_) set.erase(transport);
    for (auto& [topic, history] : durable_) history.erase(transport);
  }
  changed_.notify_all();
}

void InprocBus::publish(InprocTransport* writer, const TopicKey& topic, const AnyMessage& message) {
  // Delivery happens under the bus lock so that samples of one writer reach
  // every reader in write order, as with a reliable DDS writer.
  std::lock_guard lock(mutex_);
  if (topic_spec(topic.topic).qos.durability == Durability::kTransientLocal) durable_[topic][writer] = message;
  for (InprocTransport* reader : readers_[topic]) reader->inbox().push(Received{topic.topic, message});
}

int InprocBus::readers_of(const TopicKey& topic) { return static_cast<int>(readers_[topic].size()); }
int InprocBus::writers_of(const TopicKey& topic) { return static_cast<int>(writers_[topic].size()); }

InprocTransport::InprocTransport(InprocBus& bus, std::string participant)
    : bus_(bus), participant_(std::move(participant)) {}

InprocTransport::~InprocTransport() {
  if (opened_) bus_.detach(this);
}

void InprocTransport::open(const std::vector<TopicKey>& writes, const std::vector<TopicKey>& reads) {
  if (opened_) throw TransportError("inproc: open() called twice");
  writes_.insert(writes.begin(), writes.end());
  reads_.insert(reads.begin(), reads.end());
  opened_ = true;
  bus_.attach(this, writes, reads);
}

void InprocTransport::write(const TopicKey& topic, const AnyMessage& message) {
  if (!writes_.contains(topic))
    throw TransportError(std::string("inproc: topic ") + topic_name(topic) + " is not opened for writing");
  if (!message_matches_topic(topic, message))
    throw TransportError(std::string("inproc: message type does not match topic ") + topic_name(topic));
  bus_.publish(this, topic, message);
}

void InprocTransport::wait_matched(const MatchExpectation& expectation, std::chrono::milliseconds timeout) {
  for (const auto& [topic, count] : expectation.readers_per_written_topic)
    if (!writes_.contains(topic))
      throw TransportError(std::string("inproc: wait_matched: topic ") + topic_name(topic) + " is not opened for writing");
  for (const auto& [topic, count] : expectation.writers_per_read_topic)
    if (!reads_.contains(topic))
      throw TransportError(std::string("inproc: wait_matched: topic ") + topic_name(topic) + " is not opened for reading");
  std::unique_lock lock(bus_.mutex_);
  auto satisfied = [&] {
    for (const auto& [topic, count] : expectation.readers_per_written_topic)
      if (bus_.readers_of(topic) < count) return false;
    for (const auto& [topic, count] : expectation.writers_per_read_topic)
      if (bus_.writers_of(topic) < count) return false;
    return true;
  };
  if (bus_.changed_.wait_for(lock, timeout, satisfied)) return;
  std::vector<EndpointMatch> report;
  for (const auto& [topic, count] : expectation.readers_per_written_topic)
    report.push_back({topic, true, bus_.readers_of(topic), count, ""});
  for (const auto& [topic, count] : expectation.writers_per_read_topic)
    report.push_back({topic, false, bus_.writers_of(topic), count, ""});
  throw TransportError(match_timeout_message("inproc", participant_, timeout, report));
}

}  // namespace resbed
