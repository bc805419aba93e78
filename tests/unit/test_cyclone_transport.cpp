// Cyclone DDS backend: round trip of every message type between two
// transports, TRANSIENT_LOCAL late joiner, write-side checks, the
// wait_matched timeout, and one exchange with a second process (the test
// binary re-executed as a peer) so that discovery and the loopback pinning
// are exercised over real sockets.
//
// Run both inside a network namespace with a multicast-capable lo and on the
// host loopback (no MULTICAST flag):
//   unshare --net sh -c 'ip link set lo up; ip link set lo multicast on; ./test_cyclone_transport'
//   ./test_cyclone_transport
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <map>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "resbed/errors.hpp"
#include "resbed/transport.hpp"
#include "resbed/transport_factory.hpp"

extern char** environ;

namespace resbed {
namespace {

using namespace std::chrono_literals;

constexpr const char* kPeerEnv = "RESBED_CYCLONE_TEST_PEER_DOMAIN";

int test_domain() { return static_cast<int>(getpid() % 200) + 10; }

std::unique_ptr<Transport> make(const std::string& name, int domain = test_domain()) {
  TransportOptions options;
  options.domain_id = domain;
  options.participant = name;
  return make_cyclone_transport(options);
}

Header header(uint32_t step, int32_t sender) {
  Header h;
  h.step = step;
  h.sim_time = 0.01 * step + 1e-13;
  h.sender = sender;
  h.delivery_step = step + 1;
  return h;
}

void expect_header_eq(const Header& a, const Header& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.sim_time, b.sim_time);
  EXPECT_EQ(a.sender, b.sender);
  EXPECT_EQ(a.delivery_step, b.delivery_step);
}

void expect_message_eq(const AnyMessage& sent, const AnyMessage& got) {
  ASSERT_EQ(sent.index(), got.index());
  std::visit(
      [&](const auto& s) {
        using Msg = std::decay_t<decltype(s)>;
        const Msg& g = std::get<Msg>(got);
        expect_header_eq(s.header, g.header);
        if constexpr (std::is_same_v<Msg, Measurement>) {
          EXPECT_EQ(s.sensor, g.sensor);
          EXPECT_EQ(s.channel, g.channel);
          EXPECT_EQ(s.values, g.values);
        } else if constexpr (std::is_same_v<Msg, AgentMessage>) {
          EXPECT_EQ(s.receiver, g.receiver);
          EXPECT_EQ(s.kind, g.kind);
          EXPECT_EQ(s.acked_step, g.acked_step);
          EXPECT_EQ(s.values, g.values);
        } else if constexpr (std::is_same_v<Msg, Actuation>) {
          EXPECT_EQ(s.channel, g.channel);
          EXPECT_EQ(s.values, g.values);
        } else if constexpr (std::is_same_v<Msg, StepCommand>) {
          EXPECT_EQ(s.stop, g.stop);
        } else if constexpr (std::is_same_v<Msg, StepAck>) {
          EXPECT_EQ(s.sent, g.sent);
        } else if constexpr (std::is_same_v<Msg, DeliveryReport>) {
          EXPECT_EQ(s.receiver, g.receiver);
          EXPECT_EQ(s.measurements, g.measurements);
          EXPECT_EQ(s.messages, g.messages);
          EXPECT_EQ(s.actuations, g.actuations);
        } else if constexpr (std::is_same_v<Msg, Ready>) {
          EXPECT_EQ(s.role, g.role);
        }
      },
      sent);
}

std::vector<TopicKey> all_topics() {
  std::vector<TopicKey> topics;
  for (int t = 0; t < kTopicCount; ++t) topics.push_back(static_cast<Topic>(t));
  return topics;
}

/// One distinct sample per topic, every field non-default.
std::map<Topic, AnyMessage> sample_per_topic() {
  std::map<Topic, AnyMessage> samples;
  samples[Topic::kControl] = StepCommand{header(7, node_id::kCoordinator), true};
  samples[Topic::kAck] = StepAck{header(8, 3), 42};
  samples[Topic::kReady] = Ready{header(0, 2), "agent"};
  samples[Topic::kMeasurementSent] = Measurement{header(9, node_id::kPlant), 2, 1, {1.5, -2.25, 1e300}};
  samples[Topic::kMeasurementDelivered] = Measurement{header(10, node_id::kPlant), 3, 0, {}};
  samples[Topic::kMessageSent] = AgentMessage{header(11, 4), 5, AgentMessageKind::kEstimate, 0, {0.1, 0.2}};
  samples[Topic::kMessageDelivered] = AgentMessage{header(12, 5), 4, AgentMessageKind::kAck, 11, {}};
  samples[Topic::kActuationSent] = Actuation{header(13, 1), 2, {-0.5}};
  samples[Topic::kActuationDelivered] = Actuation{header(14, 1), 0, std::vector<double>(300, 3.25)};
  samples[Topic::kDeliveryReport] = DeliveryReport{header(15, node_id::kAttacker), 2, 3, 4, 5};
  return samples;
}

MatchExpectation expect_readers(const std::vector<TopicKey>& topics, int n) {
  MatchExpectation e;
  for (const TopicKey& t : topics) e.readers_per_written_topic[t] = n;
  return e;
}
MatchExpectation expect_writers(const std::vector<TopicKey>& topics, int n) {
  MatchExpectation e;
  for (const TopicKey& t : topics) e.writers_per_read_topic[t] = n;
  return e;
}

TEST(CycloneTransport, BackendName) { EXPECT_EQ(make("name")->backend_name(), "cyclone"); }

TEST(CycloneTransport, EveryMessageTypeRoundTrips) {
  auto writer = make("writer");
  auto reader = make("reader");
  writer->open(all_topics(), {});
  reader->open({}, all_topics());
  writer->wait_matched(expect_readers(all_topics(), 1), 5s);
  reader->wait_matched(expect_writers(all_topics(), 1), 5s);

  const auto samples = sample_per_topic();
  for (const auto& [topic, message] : samples) writer->write(topic, message);

  std::map<Topic, AnyMessage> received;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (received.size() < samples.size()) {
    auto r = reader->inbox().pop_until(deadline);
    ASSERT_TRUE(r.has_value()) << "received only " << received.size() << " of " << samples.size();
    EXPECT_TRUE(received.emplace(r->topic, r->message).second) << "duplicate on " << topic_name(r->topic);
  }
  for (const auto& [topic, message] : samples) {
    SCOPED_TRACE(topic_name(topic));
    ASSERT_TRUE(received.count(topic));
    expect_message_eq(message, received.at(topic));
  }
  EXPECT_EQ(writer->inbox().size(), 0u);
}

TEST(CycloneTransport, KeepAllDeliversEverySampleInOrder) {
  auto writer = make("burst-writer");
  auto reader = make("burst-reader");
  writer->open({Topic::kMeasurementSent}, {});
  reader->open({}, {Topic::kMeasurementSent});
  writer->wait_matched(expect_readers({Topic::kMeasurementSent}, 1), 5s);
  reader->wait_matched(expect_writers({Topic::kMeasurementSent}, 1), 5s);
  constexpr uint32_t kCount = 500;
  for (uint32_t k = 0; k < kCount; ++k)
    writer->write(Topic::kMeasurementSent, Measurement{header(k, 0), 1, 0, {double(k)}});
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  for (uint32_t k = 0; k < kCount; ++k) {
    auto r = reader->inbox().pop_until(deadline);
    ASSERT_TRUE(r.has_value()) << "sample " << k << " missing";
    EXPECT_EQ(std::get<Measurement>(r->message).header.step, k);
  }
}

TEST(CycloneTransport, ReadyIsDeliveredToLateJoiner) {
  auto early = make("early");
  early->open({Topic::kReady}, {});
  early->write(Topic::kReady, Ready{header(0, 7), "plant"});

  auto late = make("late");
  late->open({}, {Topic::kReady});
  late->wait_matched(expect_writers({Topic::kReady}, 1), 5s);
  auto r = late->inbox().pop_until(std::chrono::steady_clock::now() + 5s);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->topic, Topic::kReady);
  EXPECT_EQ(std::get<Ready>(r->message).role, "plant");
  EXPECT_EQ(std::get<Ready>(r->message).header.sender, 7);
}

TEST(CycloneTransport, WriteChecksTopicAndMessageType) {
  auto t = make("checker");
  t->open({Topic::kAck}, {Topic::kControl});
  EXPECT_THROW(t->write(Topic::kControl, StepCommand{}), TransportError);  // opened for reading only
  EXPECT_THROW(t->write(Topic::kAck, StepCommand{}), TransportError);      // wrong type
  try {
    t->write(Topic::kMeasurementSent, Measurement{});
    FAIL() << "no TransportError";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("resbed_measurement_sent"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(t->write(Topic::kAck, StepAck{}));
  EXPECT_THROW(t->open({}, {}), TransportError);  // open once only
}

TEST(CycloneTransport, WaitMatchedWithoutPeerTimesOut) {
  auto t = make("lonely");
  t->open({Topic::kControl}, {Topic::kAck});
  MatchExpectation e;
  e.readers_per_written_topic[Topic::kControl] = 1;
  e.writers_per_read_topic[Topic::kAck] = 2;
  const auto start = std::chrono::steady_clock::now();
  try {
    t->wait_matched(e, 300ms);
    FAIL() << "no TransportError";
  } catch (const TransportError& err) {
    const std::string what = err.what();
    EXPECT_NE(what.find("resbed_control writer: 0 of 1 matched readers"), std::string::npos) << what;
    EXPECT_NE(what.find("resbed_ack reader: 0 of 2 matched writers"), std::string::npos) << what;
    EXPECT_NE(what.find("lonely"), std::string::npos) << what;
  }
  const auto elapsed = std::chrono::steady_clock::now() - start;
  EXPECT_GE(elapsed, 290ms);
  EXPECT_LT(elapsed, 3s);
  // A topic that is not opened is an error right away.
  MatchExpectation unknown;
  unknown.readers_per_written_topic[Topic::kAck] = 1;
  EXPECT_THROW(t->wait_matched(unknown, 10ms), TransportError);
}

// --- second process --------------------------------------------------------

/// Peer side (only active when re-executed by CrossProcessEcho): echoes
/// every Measurement from kMeasurementSent to kMeasurementDelivered.
TEST(CyclonePeer, Echo) {
  const char* domain_env = std::getenv(kPeerEnv);
  if (domain_env == nullptr) GTEST_SKIP() << "only run as the peer process of CrossProcessEcho";
  auto t = make("echo-peer", std::atoi(domain_env));
  t->open({Topic::kMeasurementDelivered}, {Topic::kMeasurementSent});
  t->wait_matched(expect_readers({Topic::kMeasurementDelivered}, 1), 10s);
  t->wait_matched(expect_writers({Topic::kMeasurementSent}, 1), 10s);
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  for (;;) {
    auto r = t->inbox().pop_until(deadline);
    ASSERT_TRUE(r.has_value());
    auto m = std::get<Measurement>(r->message);
    t->write(Topic::kMeasurementDelivered, m);
    if (m.header.step == 0) break;  // last one
  }
  // Deleting the writer lingers until the reliable echoes are acknowledged
  // (Cyclone's WriterLingerDuration), so the peer can simply exit.
}

TEST(CycloneTransport, CrossProcessEcho) {
  const int domain = test_domain();
  const std::string env_entry = std::string(kPeerEnv) + "=" + std::to_string(domain);
  std::vector<std::string> env_strings{env_entry};
  for (char** e = environ; *e != nullptr; ++e) env_strings.emplace_back(*e);
  std::vector<char*> envp;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::string exe = "/proc/self/exe";
  std::string filter = "--gtest_filter=CyclonePeer.Echo";
  char* argv[] = {exe.data(), filter.data(), nullptr};
  pid_t child = 0;
  ASSERT_EQ(posix_spawn(&child, exe.c_str(), nullptr, nullptr, argv, envp.data()), 0);

  {
    auto t = make("echo-parent", domain);
    t->open({Topic::kMeasurementSent}, {Topic::kMeasurementDelivered});
    t->wait_matched(expect_readers({Topic::kMeasurementSent}, 1), 10s);
    t->wait_matched(expect_writers({Topic::kMeasurementDelivered}, 1), 10s);
    constexpr uint32_t kCount = 20;
    for (uint32_t k = kCount; k-- > 0;)  // steps kCount-1 .. 0; 0 ends the peer
      t->write(Topic::kMeasurementSent, Measurement{header(k, 0), 1, 2, std::vector<double>(k, 0.5 * k)});
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    for (uint32_t k = kCount; k-- > 0;) {
      auto r = t->inbox().pop_until(deadline);
      ASSERT_TRUE(r.has_value()) << "echo of step " << k << " missing";
      EXPECT_EQ(r->topic, Topic::kMeasurementDelivered);
      expect_message_eq(Measurement{header(k, 0), 1, 2, std::vector<double>(k, 0.5 * k)}, r->message);
    }
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "peer process failed, status " << status;
}

}  // namespace
}  // namespace resbed
