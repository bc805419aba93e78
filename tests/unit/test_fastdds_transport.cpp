// Fast DDS backend: two participants in one process exchange every message
// type over UDP on 127.0.0.1, and wait_matched fails cleanly without a peer.
//
// Run it once in an isolated namespace (multicast on lo) and once on the
// plain host loopback (no MULTICAST flag: unicast initial peers only):
//   unshare --net sh -c 'ip link set lo up; ip link set lo multicast on; ./bin/test_fastdds_transport'
//   ./bin/test_fastdds_transport
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <memory>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "resbed/errors.hpp"
#include "resbed/transport.hpp"
#include "resbed/transport_factory.hpp"

namespace resbed {

namespace {

// Field-wise equality for the assertions (named functions, so nothing clashes
// with operators the message structs may gain later).
bool same(const Header& a, const Header& b) {
  return a.step == b.step && a.sim_time == b.sim_time && a.sender == b.sender && a.delivery_step == b.delivery_step;
}
bool same(const Measurement& a, const Measurement& b) {
  return same(a.header, b.header) && a.sensor == b.sensor && a.channel == b.channel && a.values == b.values;
}
bool same(const AgentMessage& a, const AgentMessage& b) {
  return same(a.header, b.header) && a.receiver == b.receiver && a.kind == b.kind && a.acked_step == b.acked_step &&
         a.values == b.values;
}
bool same(const Actuation& a, const Actuation& b) {
  return same(a.header, b.header) && a.channel == b.channel && a.values == b.values;
}
bool same(const StepCommand& a, const StepCommand& b) { return same(a.header, b.header) && a.stop == b.stop; }
bool same(const StepAck& a, const StepAck& b) { return same(a.header, b.header) && a.sent == b.sent; }
bool same(const DeliveryReport& a, const DeliveryReport& b) {
  return same(a.header, b.header) && a.receiver == b.receiver && a.measurements == b.measurements &&
         a.messages == b.messages && a.actuations == b.actuations;
}
bool same(const Ready& a, const Ready& b) { return same(a.header, b.header) && a.role == b.role; }
bool same(const AnyMessage& a, const AnyMessage& b) {
  if (a.index() != b.index()) return false;
  return std::visit(
      [&](const auto& left) { return same(left, std::get<std::decay_t<decltype(left)>>(b)); }, a);
}

using namespace std::chrono_literals;

// Random-ish domain per process so parallel runs on the host do not meet.
int test_domain(int offset) { return static_cast<int>((getpid() + offset) % 200) + 10; }

Header header(uint32_t step, int32_t sender) {
  Header h;
  h.step = step;
  h.sim_time = 0.001 * step + 1e-12;  // not exactly representable: checks bit-exact doubles
  h.sender = sender;
  h.delivery_step = step + 1;
  return h;
}

struct Case {
  Topic topic;
  AnyMessage message;
};

std::vector<Case> one_of_each() {
  Measurement measurement;
  measurement.header = header(3, node_id::kPlant);
  measurement.sensor = 2;
  measurement.channel = 1;
  measurement.values = {1.5, -2.25, 3.0e-300, 0.1};

  AgentMessage estimate;
  estimate.header = header(4, 2);
  estimate.receiver = 3;
  estimate.kind = AgentMessageKind::kEstimate;
  estimate.acked_step = 0;
  estimate.values = {0.5, 0.25};

  AgentMessage ack;
  ack.header = header(5, 3);
  ack.receiver = 2;
  ack.kind = AgentMessageKind::kAck;
  ack.acked_step = 4;

  Actuation actuation;
  actuation.header = header(6, 1);
  actuation.channel = 4;
  actuation.values = {-7.0};

  StepCommand command;
  command.header = header(7, node_id::kCoordinator);
  command.stop = true;

  StepAck step_ack;
  step_ack.header = header(8, 5);
  step_ack.sent = 42;

  DeliveryReport report;
  report.header = header(9, node_id::kAttacker);
  report.receiver = 2;
  report.measurements = 3;
  report.messages = 4;
  report.actuations = 5;

  Ready ready;
  ready.header = header(0, 7);
  ready.role = "agent";

  return {
      {Topic::kMeasurementSent, measurement},  {Topic::kMeasurementDelivered, measurement},
      {Topic::kMessageSent, estimate},         {Topic::kMessageDelivered, ack},
      {Topic::kActuationSent, actuation},      {Topic::kActuationDelivered, actuation},
      {Topic::kControl, command},              {Topic::kAck, step_ack},
      {Topic::kDeliveryReport, report},        {Topic::kReady, ready},
  };
}

std::vector<TopicKey> all_topics() {
  std::vector<TopicKey> topics;
  for (int i = 0; i < kTopicCount; ++i) topics.push_back(static_cast<Topic>(i));
  return topics;
}

TEST(FastDdsTransport, DeliversEveryMessageTypeWithEqualFields) {
  const int domain = test_domain(0);
  auto writer = make_fastdds_transport(TransportOptions{domain, "test-writer"});
  auto reader = make_fastdds_transport(TransportOptions{domain, "test-reader"});
  EXPECT_EQ(writer->backend_name(), "fastdds");

  const std::vector<TopicKey> topics = all_topics();
  writer->open(topics, {});
  reader->open({}, topics);

  MatchExpectation writer_expects;
  MatchExpectation reader_expects;
  for (const TopicKey& topic : topics) {
    writer_expects.readers_per_written_topic[topic] = 1;
    reader_expects.writers_per_read_topic[topic] = 1;
  }
  writer->wait_matched(writer_expects, 5s);
  reader->wait_matched(reader_expects, 5s);

  const std::vector<Case> cases = one_of_each();
  for (const Case& c : cases) writer->write(c.topic, c.message);

  // One sample per topic; order across topics is not guaranteed.
  std::vector<bool> seen(cases.size(), false);
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  for (std::size_t n = 0; n < cases.size(); ++n) {
    auto received = reader->inbox().pop_until(deadline);
    ASSERT_TRUE(received.has_value()) << "only " << n << " of " << cases.size() << " samples arrived";
    bool matched = false;
    for (std::size_t i = 0; i < cases.size(); ++i) {
      if (!seen[i] && cases[i].topic == received->topic) {
        EXPECT_TRUE(same(received->message, cases[i].message)) << "fields differ on " << topic_name(received->topic);
        seen[i] = true;
        matched = true;
        break;
      }
    }
    EXPECT_TRUE(matched) << "unexpected sample on " << topic_name(received->topic);
  }
  EXPECT_EQ(reader->inbox().size(), 0u);
}

TEST(FastDdsTransport, DeliversManySamplesInOrder) {
  const int domain = test_domain(1);
  auto writer = make_fastdds_transport(TransportOptions{domain, "burst-writer"});
  auto reader = make_fastdds_transport(TransportOptions{domain, "burst-reader"});
  writer->open({Topic::kMeasurementSent}, {});
  reader->open({}, {Topic::kMeasurementSent});
  writer->wait_matched({{{Topic::kMeasurementSent, 1}}, {}}, 5s);
  reader->wait_matched({{}, {{Topic::kMeasurementSent, 1}}}, 5s);

  constexpr uint32_t kCount = 500;
  for (uint32_t k = 0; k < kCount; ++k) {
    Measurement m;
    m.header = header(k, node_id::kPlant);
    m.values = {static_cast<double>(k)};
    writer->write(Topic::kMeasurementSent, m);
  }
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  for (uint32_t k = 0; k < kCount; ++k) {
    auto received = reader->inbox().pop_until(deadline);
    ASSERT_TRUE(received.has_value()) << "sample " << k << " missing";
    ASSERT_EQ(received->topic, Topic::kMeasurementSent);
    EXPECT_EQ(std::get<Measurement>(received->message).header.step, k);
  }
}

TEST(FastDdsTransport, ReadyIsTransientLocalForLateReader) {
  const int domain = test_domain(2);
  auto writer = make_fastdds_transport(TransportOptions{domain, "early-writer"});
  writer->open({Topic::kReady}, {});
  Ready ready;
  ready.header = header(0, 9);
  ready.role = "plant";
  writer->write(Topic::kReady, ready);  // before any reader exists

  auto reader = make_fastdds_transport(TransportOptions{domain, "late-reader"});
  reader->open({}, {Topic::kReady});
  reader->wait_matched({{}, {{Topic::kReady, 1}}}, 5s);
  auto received = reader->inbox().pop_until(std::chrono::steady_clock::now() + 5s);
  ASSERT_TRUE(received.has_value());
  EXPECT_TRUE(same(received->message, AnyMessage(ready)));
}

TEST(FastDdsTransport, WaitMatchedTimesOutWithoutPeer) {
  auto lonely = make_fastdds_transport(TransportOptions{test_domain(3), "lonely"});
  lonely->open({Topic::kControl}, {Topic::kAck});
  MatchExpectation expectation;
  expectation.readers_per_written_topic[Topic::kControl] = 1;
  expectation.writers_per_read_topic[Topic::kAck] = 2;
  const auto start = std::chrono::steady_clock::now();
  try {
    lonely->wait_matched(expectation, 300ms);
    FAIL() << "wait_matched returned without any peer";
  } catch (const TransportError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(topic_name(Topic::kControl)), std::string::npos) << what;
    EXPECT_NE(what.find(topic_name(Topic::kAck)), std::string::npos) << what;
    EXPECT_NE(what.find("has 0 matched readers, expected 1"), std::string::npos) << what;
    EXPECT_NE(what.find("has 0 matched writers, expected 2"), std::string::npos) << what;
  }
  const auto elapsed = std::chrono::steady_clock::now() - start;
  EXPECT_GE(elapsed, 300ms);
  EXPECT_LT(elapsed, 3s);
}

TEST(FastDdsTransport, RejectsWrongTopicOrMessage) {
  auto transport = make_fastdds_transport(TransportOptions{test_domain(4), "strict"});
  transport->open({Topic::kControl}, {});
  StepAck ack;
  EXPECT_THROW(transport->write(Topic::kAck, ack), TransportError);      // not opened for writing
  EXPECT_THROW(transport->write(Topic::kControl, ack), TransportError);  // wrong alternative
  EXPECT_THROW(transport->wait_matched({{{Topic::kAck, 1}}, {}}, 10ms), TransportError);
  EXPECT_THROW(transport->open({Topic::kAck}, {}), TransportError);      // open twice
}

}  // namespace
}  // namespace resbed
