/// @file inproc_transport.hpp
/// In-process backend: every node of a run lives in one process and shares
/// one InprocBus. Same Transport interface and QoS semantics as the DDS
/// backends (reliable, in order per writer, TRANSIENT_LOCAL replay of the
/// Ready topic), so all code above the transport runs unchanged.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <vector>

#include "resbed/transport.hpp"

namespace resbed {

class InprocTransport;

/// The shared "network" of an in-process run.
class InprocBus {
 public:
  InprocBus() = default;
  InprocBus(const InprocBus&) = delete;
  InprocBus& operator=(const InprocBus&) = delete;

 private:
  friend class InprocTransport;
  void attach(InprocTransport* transport, const std::vector<TopicKey>& writes, const std::vector<TopicKey>& reads);
  void detach(InprocTransport* transport);
  void publish(InprocTransport* writer, const TopicKey& topic, const AnyMessage& message);
  int readers_of(const TopicKey& topic);
  int writers_of(const TopicKey& topic);

  std::mutex mutex_;
  std::condition_variable changed_;
  std::map<TopicKey, std::set<InprocTransport*>> readers_;
  std::map<TopicKey, std::set<InprocTransport*>> writers_;
  /// TRANSIENT_LOCAL history: last sample per writer on durable topics.
  std::map<TopicKey, std::map<InprocTransport*, AnyMessage>> durable_;
};

class InprocTransport final : public Transport {
 public:
  explicit InprocTransport(InprocBus& bus, std::string participant = "inproc");
  ~InprocTransport() override;
  std::string backend_name() const override { return "inproc"; }
  void open(const std::vector<TopicKey>& writes, const std::vector<TopicKey>& reads) override;
  void write(const TopicKey& topic, const AnyMessage& message) override;
  void wait_matched(const MatchExpectation& expectation, std::chrono::milliseconds timeout) override;

 private:
  InprocBus& bus_;
  std::string participant_;
  std::set<TopicKey> writes_, reads_;
  bool opened_ = false;
};

}  // namespace resbed
