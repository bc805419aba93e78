/// @file test_transport_contract.cpp
/// The one Transport contract, run on every backend and on both mixed-vendor
/// pairings (writer on one vendor, reader on the other, over RTPS): every
/// message type round-trips with equal fields; KEEP_ALL/RELIABLE delivers a
/// burst in order; Ready reaches a late joiner (TRANSIENT_LOCAL);
/// receiver-qualified topics reach only their reader; writes are checked;
/// wait_matched() times out naming the participant, the topics and the counts,
/// and counts only the run's participants' endpoints when it knows them.
///
/// Run it in a private network namespace (multicast on lo) and on the plain
/// host loopback; ctest runs it as is.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "inproc/inproc_transport.hpp"
#include "resbed/errors.hpp"
#include "resbed/transport.hpp"
#include "resbed/transport_factory.hpp"
#include "tests/support/match_expectation.hpp"
#include "tests/support/message_equality.hpp"

namespace resbed {
namespace {

using namespace std::chrono_literals;
using test_support::readers_of;
using test_support::writers_of;

/// A writer backend and a reader backend (equal except for the mixed pairs).
struct Pairing {
  std::string name;
  std::string writer;
  std::string reader;
};

std::ostream& operator<<(std::ostream& os, const Pairing& p) { return os << p.name; }

/// A fresh DDS domain per test, so that tests never see each other's participants.
int fresh_domain() {
  static std::atomic<int> next{0};
  return 20 + static_cast<int>((getpid() * 7 + next++) % 200);
}

class TransportContract : public ::testing::TestWithParam<Pairing> {
 protected:
  std::unique_ptr<Transport> make(const std::string& backend, const std::string& participant) {
    return make_transport(backend, TransportOptions{domain_, participant, {}}, &bus_);
  }
  std::unique_ptr<Transport> writer(const std::string& participant) { return make(GetParam().writer, participant); }
  std::unique_ptr<Transport> reader(const std::string& participant) { return make(GetParam().reader, participant); }

  InprocBus bus_;
  int domain_ = fresh_domain();
};

Header header(uint32_t step, int32_t sender) {
  Header h;
  h.step = step;
  h.sim_time = 0.01 * step + 1e-13;
  h.sender = sender;
  h.delivery_step = step + 1;
  return h;
}

std::vector<TopicKey> all_topics() {
  std::vector<TopicKey> topics;
  for (int t = 0; t < kTopicCount; ++t) topics.push_back(static_cast<Topic>(t));
  return topics;
}

/// A frame with every kind of link sample, every field non-default
/// (extreme doubles, empty and long payloads).
StepFrame full_frame(uint32_t step, int32_t sender, int32_t receiver) {
  StepFrame f;
  f.header = header(step, sender);
  f.receiver = receiver;
  f.measurements = {Measurement{header(9, node_id::kPlant), 2, 1, {1.5, -2.25, 1e300, -0.0, 5e-324}},
                    Measurement{header(10, node_id::kPlant), 3, 0, {}}};
  f.messages = {AgentMessage{header(11, 4), 5, AgentMessageKind::kEstimate, 0, {0.1, 0.2}},
                AgentMessage{header(12, 5), 4, AgentMessageKind::kAck, 11, {}}};
  f.actuations = {Actuation{header(13, 1), 2, {-0.5}}, Actuation{header(14, 1), 0, std::vector<double>(300, 3.25)}};
  f.steps = 4;
  return f;
}

/// One distinct sample per topic.
std::map<Topic, AnyMessage> sample_per_topic() {
  std::map<Topic, AnyMessage> samples;
  samples[Topic::kControl] = StepCommand{header(7, node_id::kCoordinator), true};
  samples[Topic::kProgress] = Progress{header(8, 3), "the attacker's frame of step 8", 4000000000u};
  samples[Topic::kReady] = Ready{header(0, 2), "agent"};
  samples[Topic::kFrameSent] = full_frame(15, 3, node_id::kAttacker);
  samples[Topic::kFrameDelivered] = StepFrame{header(16, node_id::kAttacker), 2, {}, {}, {}};  // an empty frame
  return samples;
}


/// Brings reader `r` in step with writer `w` on `topics` before a test's
/// samples are written: probes (steps kProbeStep + i) until one arrives, then
/// a last probe, and everything up to it is drained. Matching on both sides
/// is not enough across vendors: a Cyclone reader that matched a non-Cyclone
/// volatile writer starts at the sequence number after the writer's first
/// heartbeat it receives, so samples written after matching but before that
/// heartbeat are skipped (Cyclone's handling of the first heartbeat, see
/// eclipse-cyclonedds issue #165 and ros2/rmw_cyclonedds issue #367). Once a
/// sample of the writer has arrived, RELIABLE/KEEP_ALL holds from there on.
constexpr uint32_t kProbeStep = 4000000000u;
AnyMessage probe(const AnyMessage& like, uint32_t step) {
  AnyMessage m = like;
  std::visit([step](auto& message) { message.header.step = step; }, m);
  return m;
}
uint32_t step_of(const AnyMessage& m) {
  return std::visit([](const auto& message) { return message.header.step; }, m);
}
void bring_in_step(Transport& w, Transport& r, const std::map<TopicKey, AnyMessage>& probes) {
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  for (const auto& [topic, like] : probes) {
    bool arrived = false;
    for (uint32_t i = 0; !arrived; ++i) {
      ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "no probe arrived on " << topic_name(topic.topic);
      w.write(topic, probe(like, kProbeStep + i));
      arrived = r.inbox().pop_until(std::chrono::steady_clock::now() + 20ms).has_value();
    }
    const uint32_t last = kProbeStep + 100000000u;
    w.write(topic, probe(like, last));
    for (;;) {
      auto got = r.inbox().pop_until(deadline);
      ASSERT_TRUE(got.has_value()) << "the last probe did not arrive on " << topic_name(topic.topic);
      ASSERT_GE(step_of(got->message), kProbeStep) << "a sample that is not a probe";
      if (step_of(got->message) == last) break;
    }
  }
}

TEST_P(TransportContract, BackendNamesItself) {
  EXPECT_EQ(writer("w")->backend_name(), GetParam().writer);
  EXPECT_EQ(reader("r")->backend_name(), GetParam().reader);
}

TEST_P(TransportContract, EveryMessageTypeRoundTripsWithEqualFields) {
  auto w = writer("writer");
  auto r = reader("reader");
  w->open(all_topics(), {});
  r->open({}, all_topics());
  w->wait_matched(readers_of(all_topics(), 1), 10s);
  r->wait_matched(writers_of(all_topics(), 1), 10s);
  const auto samples = sample_per_topic();
  std::map<TopicKey, AnyMessage> probes;
  for (const auto& [topic, message] : samples) probes[topic] = message;
  ASSERT_NO_FATAL_FAILURE(bring_in_step(*w, *r, probes));
  for (const auto& [topic, message] : samples) w->write(topic, message);
  std::map<Topic, AnyMessage> received;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (received.size() < samples.size()) {
    auto got = r->inbox().pop_until(deadline);
    ASSERT_TRUE(got.has_value()) << "received only " << received.size() << " of " << samples.size();
    EXPECT_TRUE(received.emplace(got->topic, got->message).second) << "duplicate on " << topic_name(got->topic);
  }
  for (const auto& [topic, message] : samples) {
    SCOPED_TRACE(topic_name(topic));
    ASSERT_TRUE(received.count(topic));
    test_support::expect_messages_equal(message, received.at(topic));
  }
  EXPECT_EQ(w->inbox().size(), 0u);
}

TEST_P(TransportContract, KeepAllDeliversABurstInOrder) {
  auto w = writer("burst-writer");
  auto r = reader("burst-reader");
  w->open({Topic::kFrameSent}, {});
  r->open({}, {Topic::kFrameSent});
  w->wait_matched(readers_of({Topic::kFrameSent}, 1), 10s);
  r->wait_matched(writers_of({Topic::kFrameSent}, 1), 10s);
  ASSERT_NO_FATAL_FAILURE(bring_in_step(*w, *r, {{Topic::kFrameSent, StepFrame{header(0, 0), 1000, {}, {}, {}}}}));
  constexpr uint32_t kCount = 500;
  for (uint32_t k = 0; k < kCount; ++k)
    w->write(Topic::kFrameSent, StepFrame{header(k, 0), 1000, {Measurement{header(k, 0), 1, 0, {double(k)}}}, {}, {}});
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  for (uint32_t k = 0; k < kCount; ++k) {
    auto got = r->inbox().pop_until(deadline);
    ASSERT_TRUE(got.has_value()) << "sample " << k << " missing";
    EXPECT_EQ(std::get<StepFrame>(got->message).header.step, k);
    EXPECT_EQ(std::get<StepFrame>(got->message).measurements.at(0).values, std::vector<double>{double(k)});
  }
}

TEST_P(TransportContract, ReadyReachesALateJoiner) {
  auto early = writer("early");
  early->open({Topic::kReady}, {});
  early->write(Topic::kReady, Ready{header(0, 7), "plant"});
  auto late = reader("late");
  late->open({}, {Topic::kReady});
  late->wait_matched(writers_of({Topic::kReady}, 1), 10s);
  auto got = late->inbox().pop_until(std::chrono::steady_clock::now() + 10s);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->topic, Topic::kReady);
  EXPECT_EQ(std::get<Ready>(got->message).role, "plant");
  EXPECT_EQ(std::get<Ready>(got->message).header.sender, 7);
}

TEST_P(TransportContract, QualifiedTopicsReachOnlyTheirReader) {
  const TopicKey to2(Topic::kFrameDelivered, 2), to3(Topic::kFrameDelivered, 3);
  auto w = writer("middlebox");
  auto r2 = reader("agent-2");
  auto r3 = reader("agent-3");
  w->open({to2, to3}, {});
  r2->open({}, {to2});
  r3->open({}, {to3});
  w->wait_matched(readers_of({to2, to3}, 1), 10s);
  r2->wait_matched(writers_of({to2}, 1), 10s);
  r3->wait_matched(writers_of({to3}, 1), 10s);
  ASSERT_NO_FATAL_FAILURE(bring_in_step(*w, *r2, {{to2, StepFrame{header(0, 1000), 2, {}, {}, {}}}}));
  ASSERT_NO_FATAL_FAILURE(bring_in_step(*w, *r3, {{to3, StepFrame{header(0, 1000), 3, {}, {}, {}}}}));
  w->write(to2, StepFrame{header(1, 1000), 2, {}, {AgentMessage{header(1, 1), 2, AgentMessageKind::kEstimate, 0, {2.0}}}, {}});
  w->write(to3, StepFrame{header(1, 1000), 3, {}, {AgentMessage{header(1, 1), 3, AgentMessageKind::kEstimate, 0, {3.0}}}, {}});
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  auto got2 = r2->inbox().pop_until(deadline);
  auto got3 = r3->inbox().pop_until(deadline);
  ASSERT_TRUE(got2 && got3);
  EXPECT_EQ(got2->topic, Topic::kFrameDelivered);  // the unqualified topic of the sample
  EXPECT_EQ(std::get<StepFrame>(got2->message).messages.at(0).values, std::vector<double>{2.0});
  EXPECT_EQ(std::get<StepFrame>(got3->message).messages.at(0).values, std::vector<double>{3.0});
  EXPECT_FALSE(r2->inbox().pop_until(std::chrono::steady_clock::now() + 100ms).has_value());
  EXPECT_FALSE(r3->inbox().pop_until(std::chrono::steady_clock::now() + 100ms).has_value());
}

TEST_P(TransportContract, WritesAreChecked) {
  auto t = writer("checker");
  t->open({Topic::kProgress}, {Topic::kControl});
  EXPECT_THROW(t->write(Topic::kControl, StepCommand{}), TransportError);  // opened for reading only
  EXPECT_THROW(t->write(Topic::kProgress, StepCommand{}), TransportError); // wrong type for the topic
  try {
    t->write(Topic::kFrameSent, StepFrame{});
    FAIL() << "no TransportError";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("resbed_frame_sent"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(t->write(Topic::kProgress, Progress{}));
  EXPECT_THROW(t->open({}, {}), TransportError);  // open once only
  MatchExpectation unknown;                         // a topic that is not opened is an error right away
  unknown.readers_per_written_topic[Topic::kControl] = 1;
  EXPECT_THROW(t->wait_matched(unknown, 10ms), TransportError);
}

/// With a writer rule (TransportOptions::legitimate_writer, as every node of
/// a run has) a sample from a writer that is not the rule's participant, or
/// from a second writer of that name, fails the reader's inbox naming the
/// topic, the step and the foreign writer's GUID; the legitimate writer's
/// samples arrive. The names come from discovery, across vendors too.
std::string refusal_after_forgery(Transport& legitimate, Transport& forger, Transport& r, const TopicKey& topic) {
  legitimate.open({topic}, {});
  forger.open({topic}, {});
  r.open({}, {topic});
  legitimate.wait_matched(readers_of({topic}, 1), 10s);
  forger.wait_matched(readers_of({topic}, 1), 10s);
  r.wait_matched(writers_of({topic}, 2), 10s);
  const AnyMessage delivered = StepFrame{header(16, node_id::kAttacker), 1, {}, {}, {}};
  bring_in_step(legitimate, r, {{topic, delivered}});
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  // Repeated: a Cyclone reader may skip a Fast DDS writer's first samples
  // (bring_in_step); the first one that arrives must fail the inbox.
  while (std::chrono::steady_clock::now() < deadline) {
    forger.write(topic, probe(delivered, 5));
    try {
      if (auto got = r.inbox().pop_until(std::chrono::steady_clock::now() + 20ms))
        ADD_FAILURE() << "the forged sample of step " << step_of(got->message) << " was delivered";
    } catch (const TransportError& e) {
      EXPECT_THROW(r.inbox().pop_until(std::chrono::steady_clock::now()), TransportError) << "the failure stays";
      return e.what();
    }
  }
  ADD_FAILURE() << "no refusal within 10 s";
  return "";
}

TEST_P(TransportContract, AFrameFromAForeignWriterFailsTheReader) {
  if (GetParam().writer == "inproc") GTEST_SKIP() << "inproc: no network, nobody to forge";
  const TopicKey to1(Topic::kFrameDelivered, 1);
  TransportOptions options{domain_, "agent-1", {}};
  options.legitimate_writer = [](const TopicKey&, const AnyMessage&) { return std::string("attacker"); };
  auto r = make_transport(GetParam().reader, options);
  auto legitimate = writer("attacker");
  auto forger = writer("rogue");
  const std::string what = refusal_after_forgery(*legitimate, *forger, *r, to1);
  EXPECT_NE(what.find("topic 'resbed_frame_delivered_to_1': step 5: a sample from foreign writer "), std::string::npos)
      << what;
  EXPECT_NE(what.find("(participant 'rogue', not 'attacker')"), std::string::npos) << what;
}

TEST_P(TransportContract, ASecondWriterOfTheSameNameFailsTheReader) {
  if (GetParam().writer == "inproc") GTEST_SKIP() << "inproc: no network, nobody to forge";
  const TopicKey to1(Topic::kFrameDelivered, 1);
  TransportOptions options{domain_, "agent-1", {}};
  options.legitimate_writer = [](const TopicKey&, const AnyMessage&) { return std::string("attacker"); };
  auto r = make_transport(GetParam().reader, options);
  auto legitimate = writer("attacker");
  auto impostor = writer("attacker");
  const std::string what = refusal_after_forgery(*legitimate, *impostor, *r, to1);
  // Both writers named: which one is the impostor, a name cannot tell.
  EXPECT_NE(what.find("topic 'resbed_frame_delivered_to_1': step 5: a sample from a second writer that calls itself "
                      "'attacker', "),
            std::string::npos)
      << what;
  const std::size_t first = what.find("; its first writer is ");
  ASSERT_NE(first, std::string::npos) << what;
  EXPECT_NE(what.find(": one of the two is an impostor", first), std::string::npos) << what;
  const std::string second_guid = what.substr(what.find("'attacker', ") + 12, first - what.find("'attacker', ") - 12);
  const std::size_t first_end = what.find(": one of the two", first);
  const std::string first_guid = what.substr(first + 22, first_end - first - 22);
  EXPECT_FALSE(second_guid.empty()) << what;
  EXPECT_FALSE(first_guid.empty()) << what;
  EXPECT_NE(first_guid, second_guid) << what;
}

/// With the run's participants given (TransportOptions::run_participants, as
/// every node of a run has) wait_matched() counts only their endpoints: an
/// outsider's reader of a topic the node writes and its writer of a topic the
/// node reads are matched, named in the timeout, and not counted; the run's
/// own endpoints then complete the match. Across vendors too.
TEST_P(TransportContract, AnOutsidersEndpointIsNoMatch) {
  if (GetParam().writer == "inproc") GTEST_SKIP() << "inproc: no network, no outsider";
  const TopicKey to1(Topic::kFrameDelivered, 1);
  TransportOptions options{domain_, "agent-1", {}};
  options.run_participants = {"agent-1", "attacker"};
  auto node = make_transport(GetParam().reader, options);
  node->open({Topic::kFrameSent}, {to1});
  MatchExpectation expected;
  expected.readers_per_written_topic[Topic::kFrameSent] = 1;
  expected.writers_per_read_topic[to1] = 1;
  auto outsider = writer("rogue");
  outsider->open({to1}, {Topic::kFrameSent});
  // Until the node has matched both endpoints of the outsider (each named once).
  std::string what;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  auto named = [&] {
    std::size_t count = 0;
    for (auto at = what.find("rogue ("); at != std::string::npos; at = what.find("rogue (", at + 1)) ++count;
    return count;
  };
  while (named() < 2 && std::chrono::steady_clock::now() < deadline) {
    try {
      node->wait_matched(expected, 100ms);
      FAIL() << "the outsider's endpoints completed the match";
    } catch (const TransportError& e) {
      what = e.what();
    }
  }
  EXPECT_NE(what.find("writer resbed_frame_sent: 0 of 1 matched readers (also matched, not counted: rogue ("),
            std::string::npos) << what;
  EXPECT_NE(what.find("reader resbed_frame_delivered_to_1: 0 of 1 matched writers (also matched, not counted: rogue ("),
            std::string::npos) << what;
  auto attacker = writer("attacker");
  attacker->open({to1}, {Topic::kFrameSent});
  EXPECT_NO_THROW(node->wait_matched(expected, 10s));
}

TEST_P(TransportContract, WaitMatchedWithoutPeerTimesOutNamingTopicsAndCounts) {
  auto t = writer("lonely");
  t->open({Topic::kControl}, {Topic::kProgress});
  MatchExpectation e;
  e.readers_per_written_topic[Topic::kControl] = 1;
  e.writers_per_read_topic[Topic::kProgress] = 2;
  const auto start = std::chrono::steady_clock::now();
  try {
    t->wait_matched(e, 300ms);
    FAIL() << "no TransportError";
  } catch (const TransportError& err) {
    const std::string what = err.what();
    EXPECT_NE(what.find("writer resbed_control: 0 of 1 matched readers"), std::string::npos) << what;
    EXPECT_NE(what.find("reader resbed_progress: 0 of 2 matched writers"), std::string::npos) << what;
    EXPECT_NE(what.find("lonely"), std::string::npos) << what;
    EXPECT_NE(what.find("300 ms"), std::string::npos) << what;
  }
  const auto elapsed = std::chrono::steady_clock::now() - start;
  EXPECT_GE(elapsed, 290ms);
  EXPECT_LT(elapsed, 3s);
}

/// The outsider of the mp case `forgery_is_visible` (tests/integration/
/// cases_forgery.py), active only when that case runs this binary with
/// RESBED_FORGER_DOMAIN set: a participant named RESBED_FORGER_NAME on the
/// run's domain (backend RESBED_FORGER_BACKEND) that waits for agent 1's
/// reader and the coordinator's start command, then writes one forged
/// delivered frame (step 5) to agent 1, and stays until the stop command
/// (or until the case ends it).
TEST(Forger, WritesOneForgedFrameToAgent1) {
  const char* domain = std::getenv("RESBED_FORGER_DOMAIN");
  if (domain == nullptr) GTEST_SKIP() << "only run by the mp case forgery_is_visible";
  const char* backend = std::getenv("RESBED_FORGER_BACKEND");
  const char* name = std::getenv("RESBED_FORGER_NAME");
  ASSERT_NE(backend, nullptr);
  ASSERT_NE(name, nullptr);
  auto forger = make_transport(backend, TransportOptions{std::atoi(domain), name, {}});
  const TopicKey to1(Topic::kFrameDelivered, 1);
  forger->open({to1}, {Topic::kControl});
  forger->wait_matched(readers_of({to1}, 1), 60s);
  forger->wait_matched(writers_of({Topic::kControl}, 1), 60s);
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  auto command = [&] {
    for (;;) {
      auto got = forger->inbox().pop_until(deadline);
      if (!got) return std::optional<StepCommand>();
      if (got->topic == Topic::kControl) return std::optional(std::get<StepCommand>(got->message));
    }
  };
  const auto start = command();
  ASSERT_TRUE(start.has_value() && !start->stop) << "no start command";
  forger->write(to1, StepFrame{header(5, node_id::kAttacker), 1, {}, {}, {}});
  std::printf("forger: wrote a delivered frame of step 5 to agent 1\n");
  std::fflush(stdout);
  (void)command();  // the stop command (or the deadline)
}

INSTANTIATE_TEST_SUITE_P(Backends, TransportContract,
                         ::testing::Values(Pairing{"inproc", "inproc", "inproc"},
                                           Pairing{"cyclone", "cyclone", "cyclone"},
                                           Pairing{"fastdds", "fastdds", "fastdds"},
                                           Pairing{"cyclone_to_fastdds", "cyclone", "fastdds"},
                                           Pairing{"fastdds_to_cyclone", "fastdds", "cyclone"}),
                         [](const ::testing::TestParamInfo<Pairing>& info) { return info.param.name; });

}  // namespace
}  // namespace resbed
