// The lockstep building blocks on the in-process backend: the inbox, the
// delivery collector, the role endpoints, and the inproc bus' matching of late
// joiners. The contract every backend meets is test_transport_contract.cpp.
#include <gtest/gtest.h>

#include <thread>

#include "inproc/inproc_transport.hpp"
#include "resbed/errors.hpp"
#include "resbed/lockstep.hpp"

namespace resbed {
namespace {

using std::chrono::milliseconds;

Received pop(Transport& t) {
  auto r = t.inbox().pop_until(std::chrono::steady_clock::now() + milliseconds(500));
  if (!r) throw std::runtime_error("nothing received");
  return *r;
}

TEST(InprocTransport, WaitMatchedSeesLateJoinersAndTimesOutNamingTheTopic) {
  InprocBus bus;
  InprocTransport writer(bus);
  writer.open({Topic::kControl}, {});
  MatchExpectation expect;
  expect.readers_per_written_topic[Topic::kControl] = 1;
  EXPECT_THROW(
      {
        try {
          writer.wait_matched(expect, milliseconds(50));
        } catch (const TransportError& e) {
          EXPECT_NE(std::string(e.what()).find("resbed_control"), std::string::npos) << e.what();
          throw;
        }
      },
      TransportError);
  InprocTransport reader(bus);
  std::thread joiner([&reader] {
    std::this_thread::sleep_for(milliseconds(20));  // test only: a late peer
    reader.open({}, {Topic::kControl});
  });
  writer.wait_matched(expect, milliseconds(2000));
  joiner.join();
}

TEST(InboxTest, CloseWakesAWaiterAndReportsClosed) {
  Inbox inbox;
  std::thread closer([&] {
    std::this_thread::sleep_for(milliseconds(20));
    inbox.close();
  });
  auto r = inbox.pop_until(std::chrono::steady_clock::now() + std::chrono::seconds(10));
  closer.join();
  EXPECT_FALSE(r.has_value());
  EXPECT_TRUE(inbox.closed());
}

// --- DeliveryCollector: the receiver's side of the lockstep protocol.

Received measurement(int sensor, int channel, uint32_t step) {
  Measurement m;
  m.header.step = step;
  m.header.delivery_step = step;
  m.sensor = sensor;
  m.channel = channel;
  m.values = {double(channel)};
  return {Topic::kMeasurementDelivered, m};
}

Received estimate(int from, int to, uint32_t sent_step) {
  AgentMessage m;
  m.header.step = sent_step;
  m.header.sender = from;
  m.header.delivery_step = sent_step + 1;
  m.receiver = to;
  return {Topic::kMessageDelivered, m};
}

Received report(int receiver, uint32_t step, uint32_t measurements, uint32_t messages) {
  DeliveryReport r;
  r.header.step = step;
  r.receiver = receiver;
  r.measurements = measurements;
  r.messages = messages;
  return {Topic::kDeliveryReport, r};
}

TEST(DeliveryCollector, CompleteOnlyWhenReportAndAllSamplesArrivedInAnyOrder) {
  DeliveryCollector c(2);
  EXPECT_TRUE(c.accept(report(2, 5, 2, 1)));  // report first
  EXPECT_FALSE(c.complete(5));
  EXPECT_TRUE(c.accept(measurement(2, 1, 5)));
  EXPECT_FALSE(c.accept(measurement(3, 0, 5)));  // someone else's
  EXPECT_TRUE(c.accept(estimate(1, 2, 4)));
  EXPECT_FALSE(c.complete(5));
  EXPECT_TRUE(c.accept(measurement(2, 0, 5)));
  EXPECT_TRUE(c.complete(5));
  const auto set = c.take(5);
  ASSERT_EQ(set.measurements.size(), 2u);
  EXPECT_EQ(set.measurements[0].channel, 0);  // canonical order, not arrival order
  EXPECT_EQ(set.measurements[1].channel, 1);
  ASSERT_EQ(set.messages.size(), 1u);
  EXPECT_FALSE(c.complete(5));  // taken
}

TEST(DeliveryCollector, ZeroReportedMeansNothingIsOwed) {
  DeliveryCollector c(1);
  c.accept(report(1, 0, 0, 0));
  EXPECT_TRUE(c.complete(0));
}

TEST(DeliveryCollector, MoreSamplesThanReportedIsAProtocolError) {
  DeliveryCollector c(1);
  c.accept(measurement(1, 0, 3));
  c.accept(measurement(1, 1, 3));
  c.accept(report(1, 3, 1, 0));
  EXPECT_THROW(c.complete(3), RunError);
}

TEST(Lockstep, EndpointsOfEveryRoleMatchEachOther) {
  // Every DDS topic some process reads is written by some process, and vice
  // versa; each agent reads only its own delivered topics.
  const int n = 4;
  std::vector<Endpoints> all{endpoints_for(Role::kCoordinator, n), endpoints_for(Role::kPlant, n),
                             endpoints_for(Role::kAttacker, n)};
  for (int i = 1; i <= n; ++i) all.push_back(endpoints_for_agent(i, n));
  std::map<TopicKey, int> writers, readers;
  for (const Endpoints& e : all) {
    for (const TopicKey& t : e.writes) writers[t]++;
    for (const TopicKey& t : e.reads) readers[t]++;
  }
  for (const auto& [topic, count] : readers) EXPECT_GT(writers[topic], 0) << topic_name(topic);
  for (const auto& [topic, count] : writers) EXPECT_GT(readers[topic], 0) << topic_name(topic);
  for (const Endpoints& e : all) {
    for (const auto& [topic, count] : e.expect.readers_per_written_topic) EXPECT_LE(count, readers[topic]);
    for (const auto& [topic, count] : e.expect.writers_per_read_topic) EXPECT_LE(count, writers[topic]);
  }
  EXPECT_EQ(readers[TopicKey(Topic::kMessageDelivered, 3)], 1);
  EXPECT_EQ(topic_name(TopicKey(Topic::kMessageDelivered, 3)), "resbed_message_delivered_to_3");
  EXPECT_EQ(topic_name(TopicKey(Topic::kDeliveryReport, node_id::kPlant)), "resbed_delivery_report_to_plant");
  EXPECT_EQ(topic_name(Topic::kControl), "resbed_control");
  EXPECT_EQ(process_ids(n), (std::vector<int32_t>{0, 1, 2, 3, 4, 1000}));
}

}  // namespace
}  // namespace resbed
