/// @file transport.hpp
/// The one transport interface of resbed. A process opens one Transport
/// (backend chosen at start-up: "fastdds", "cyclone" or "inproc"), declares
/// which topics it writes and reads, waits until its endpoints are matched,
/// then writes samples and receives everything it subscribed to in its
/// Inbox. Backends push received samples into the inbox from their
/// listener/waitset thread; the node code blocks on the inbox's condition
/// variable, never on a timer.
///
/// QoS: every topic has exactly one profile, defined in qos.hpp
/// (`topic_qos()`), and every backend maps that profile onto its vendor's
/// QoS. Nothing else in the code base sets QoS.
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "resbed/messages.hpp"

namespace resbed {

/// Every DDS topic of resbed. Link traffic has a "sent" side (written by
/// plant/agents, read by the attacker middlebox) and a "delivered" side
/// (written by the middlebox, read by the receivers).
enum class Topic : int {
  kControl = 0,           ///< StepCommand, coordinator -> all
  kAck,                   ///< StepAck, all -> coordinator and attacker
  kReady,                 ///< Ready, all -> all (TRANSIENT_LOCAL)
  kMeasurementSent,       ///< Measurement, plant -> attacker
  kMeasurementDelivered,  ///< Measurement, attacker -> agents
  kMessageSent,           ///< AgentMessage, agents -> attacker
  kMessageDelivered,      ///< AgentMessage, attacker -> agents
  kActuationSent,         ///< Actuation, agents -> attacker
  kActuationDelivered,    ///< Actuation, attacker -> plant
  kDeliveryReport,        ///< DeliveryReport, attacker -> receivers
};
constexpr int kTopicCount = 10;

/// DDS topic name of a topic (identical for both vendors).
const char* topic_name(Topic topic);

/// Any message; the alternative must match the topic (see Topic docs).
using AnyMessage = std::variant<StepCommand, StepAck, Ready, Measurement, AgentMessage, Actuation,
                                DeliveryReport>;

/// Does this message alternative belong on this topic?
bool message_matches_topic(Topic topic, const AnyMessage& message);

/// One received sample.
struct Received {
  Topic topic;
  AnyMessage message;
};

/// Thread-safe queue of received samples. Backends push from their own
/// threads; the node pops, blocking on a condition variable.
class Inbox {
 public:
  void push(Received received);
  /// Pops the oldest sample, waiting until `deadline` at most.
  /// Returns std::nullopt on timeout or after close().
  std::optional<Received> pop_until(std::chrono::steady_clock::time_point deadline);
  /// Wakes every waiter; later pops return what is queued, then nullopt.
  void close();
  bool closed() const;
  std::size_t size() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<Received> queue_;
  bool closed_ = false;
};

/// How many remote endpoints each local endpoint must see before the
/// process may declare itself ready.
struct MatchExpectation {
  std::map<Topic, int> readers_per_written_topic;  ///< matched readers per local writer
  std::map<Topic, int> writers_per_read_topic;     ///< matched writers per local reader
};

/// Per-process transport. Not copyable; one per node.
class Transport {
 public:
  virtual ~Transport() = default;
  Transport(const Transport&) = delete;
  Transport& operator=(const Transport&) = delete;

  /// "fastdds", "cyclone" or "inproc".
  virtual std::string backend_name() const = 0;

  /// Creates the writers and readers of this process. Called once.
  virtual void open(const std::vector<Topic>& writes, const std::vector<Topic>& reads) = 0;

  /// Writes one sample. Throws TransportError if the topic is not opened for
  /// writing, the message does not match the topic, or the write fails.
  virtual void write(Topic topic, const AnyMessage& message) = 0;

  /// Blocks until every local endpoint has at least the expected number of
  /// matched remote endpoints. Throws TransportError naming the topic and
  /// the counts on timeout.
  virtual void wait_matched(const MatchExpectation& expectation, std::chrono::milliseconds timeout) = 0;

  /// Samples received on the topics opened for reading.
  Inbox& inbox() { return inbox_; }

 protected:
  Transport() = default;

 private:
  Inbox inbox_;
};

/// Options shared by all backends.
struct TransportOptions {
  int domain_id = 0;        ///< DDS domain (ignored by inproc)
  std::string participant;  ///< participant name, e.g. "agent-3"
};

}  // namespace resbed
