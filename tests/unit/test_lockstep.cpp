// The lockstep building blocks on the in-process backend: the inbox, the
// delivery collector, the role endpoints, and the inproc bus' matching of late
// joiners. The contract every backend meets is test_transport_contract.cpp.
#include <gtest/gtest.h>
#include <atomic>

#include <thread>
#include <utility>
#include <vector>

#include "inproc/inproc_transport.hpp"
#include "resbed/errors.hpp"
#include "resbed/lockstep.hpp"

namespace resbed {
namespace {

using std::chrono::milliseconds;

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

Measurement measurement(int sensor, int channel, uint32_t step) {
  Measurement m;
  m.header.step = step;
  m.header.delivery_step = step;
  m.sensor = sensor;
  m.channel = channel;
  m.values = {double(channel)};
  return m;
}

AgentMessage estimate(int from, int to, uint32_t sent_step) {
  AgentMessage m;
  m.header.step = sent_step;
  m.header.sender = from;
  m.header.delivery_step = sent_step + 1;
  m.receiver = to;
  return m;
}

Received frame(int receiver, uint32_t step, std::vector<Measurement> measurements, std::vector<AgentMessage> messages) {
  StepFrame f;
  f.header.step = step;
  f.header.sender = node_id::kAttacker;
  f.receiver = receiver;
  f.measurements = std::move(measurements);
  f.messages = std::move(messages);
  return {Topic::kFrameDelivered, f};
}

// The early-frame rule of the plant and the middlebox: bit for bit, per
// delivered actuation; a channel with no delivery keeps its value.
TEST(DeliveryKeepsInputs, EveryDeliveredActuationMustCarryItsAssumedValueBitForBit) {
  auto actuation = [](int32_t channel, std::vector<double> values) {
    Actuation a;
    a.channel = channel;
    a.values = std::move(values);
    return a;
  };
  const std::vector<Actuation> assumed{actuation(0, {0.0}), actuation(1, {1.5, -2.0})};
  EXPECT_TRUE(delivery_keeps_inputs({}, assumed));  // nothing delivered: u held
  EXPECT_TRUE(delivery_keeps_inputs({actuation(1, {1.5, -2.0})}, assumed));
  EXPECT_TRUE(delivery_keeps_inputs({actuation(1, {1.5, -2.0}), actuation(0, {0.0})}, assumed));
  EXPECT_FALSE(delivery_keeps_inputs({actuation(0, {-0.0})}, assumed));          // equal, not the same bits
  EXPECT_FALSE(delivery_keeps_inputs({actuation(1, {1.5, -2.0000000000000004})}, assumed));
  EXPECT_FALSE(delivery_keeps_inputs({actuation(1, {1.5})}, assumed));           // another size
  EXPECT_FALSE(delivery_keeps_inputs({actuation(2, {0.0})}, assumed));           // a channel it did not assume
  EXPECT_FALSE(delivery_keeps_inputs({actuation(0, {0.0}), actuation(0, {1.0})}, assumed));  // one of two differs
}

TEST(DeliveryCollector, CompleteWhenItsFrameArrivedAndTakenInCanonicalOrder) {
  DeliveryCollector c(2);
  EXPECT_FALSE(c.complete(5));
  EXPECT_FALSE(c.accept(frame(3, 5, {measurement(3, 0, 5)}, {})));  // someone else's
  EXPECT_FALSE(c.complete(5));
  // Arrival order inside the frame: channel 1 before 0, a delayed sample of step 3 last.
  EXPECT_TRUE(c.accept(frame(2, 5, {measurement(2, 1, 5), measurement(2, 0, 5), measurement(2, 0, 3)},
                             {estimate(4, 2, 4), estimate(1, 2, 4)})));
  EXPECT_TRUE(c.complete(5));
  EXPECT_FALSE(c.complete(6));
  const auto set = c.take(5);
  ASSERT_EQ(set.measurements.size(), 3u);
  EXPECT_EQ(set.measurements[0].channel, 0);  // canonical order, not arrival order
  EXPECT_EQ(set.measurements[0].header.step, 3u);
  EXPECT_EQ(set.measurements[1].channel, 0);
  EXPECT_EQ(set.measurements[1].header.step, 5u);
  EXPECT_EQ(set.measurements[2].channel, 1);
  ASSERT_EQ(set.messages.size(), 2u);
  EXPECT_EQ(set.messages[0].header.sender, 1);
  EXPECT_EQ(set.messages[1].header.sender, 4);
  EXPECT_FALSE(c.complete(5));  // taken
}

TEST(DeliveryCollector, AnEmptyFrameIsACompleteSetWithNothingDelivered) {
  DeliveryCollector c(1);
  c.accept(frame(1, 0, {}, {}));
  EXPECT_TRUE(c.complete(0));
  const auto set = c.take(0);
  EXPECT_TRUE(set.measurements.empty() && set.messages.empty() && set.actuations.empty());
}

TEST(DeliveryCollector, ASecondFrameForTheSameStepIsAProtocolError) {
  DeliveryCollector c(1);
  c.accept(frame(1, 3, {measurement(1, 0, 3)}, {}));
  EXPECT_THROW(c.accept(frame(1, 3, {}, {})), RunError);
}

Received covering(Received received, uint32_t steps) {
  std::get<StepFrame>(received.message).steps = steps;
  return received;
}

// A frame of several delivery steps (the middlebox's to a plant that runs
// ahead) completes each of them, with each sample under its delivery step.
TEST(DeliveryCollector, AFrameOfSeveralStepsCompletesEachWithItsOwnSamples) {
  DeliveryCollector c(2);
  EXPECT_TRUE(c.accept(covering(frame(2, 4, {measurement(2, 0, 6), measurement(2, 0, 4)}, {estimate(1, 2, 4)}), 3)));
  for (uint32_t s : {4u, 5u, 6u}) EXPECT_TRUE(c.complete(s)) << s;
  EXPECT_FALSE(c.complete(3));
  EXPECT_FALSE(c.complete(7));
  const auto four = c.take(4), five = c.take(5), six = c.take(6);
  ASSERT_EQ(four.measurements.size(), 1u);
  EXPECT_EQ(four.measurements[0].header.step, 4u);
  EXPECT_TRUE(four.messages.empty());
  ASSERT_EQ(five.messages.size(), 1u);  // sent in 4, delivered in 5
  EXPECT_TRUE(five.measurements.empty());
  ASSERT_EQ(six.measurements.size(), 1u);
  EXPECT_EQ(six.measurements[0].header.step, 6u);
}

TEST(DeliveryCollector, AFrameOfSeveralStepsThatOverlapsOrHoldsAStraySampleIsAProtocolError) {
  DeliveryCollector c(1);
  c.accept(frame(1, 5, {}, {}));
  EXPECT_THROW(c.accept(covering(frame(1, 3, {}, {}), 3)), RunError);  // 3..5 overlaps 5
  EXPECT_FALSE(c.complete(3));                                          // and nothing of it was filed
  EXPECT_THROW(c.accept(covering(frame(1, 6, {measurement(1, 0, 9)}, {}), 2)), RunError);  // 9 is not in 6..7
  EXPECT_FALSE(c.complete(6));
  EXPECT_THROW(c.accept(covering(frame(1, 8, {}, {}), 0)), RunError);  // covers no step
  EXPECT_THROW(c.accept(covering(frame(1, 8, {}, {}), kPlantBatch + 1)), RunError);  // more than a batch
  EXPECT_FALSE(c.complete(8));
}

// --- Coordinator: off the critical path, but it names a silent process.

Received progress_of(int32_t sender, uint32_t completed, const std::string& waiting, uint32_t deadline_misses = 0) {
  Progress p;
  p.header.sender = sender;
  p.header.step = completed;
  p.waiting = waiting;
  p.deadline_misses = deadline_misses;
  return {Topic::kProgress, p};
}

TEST(Coordinator, FollowsTheLeastProgressedProcessAndFinishesWhenAllAreDone) {
  InprocBus bus;
  InprocTransport t(bus, "coordinator");
  t.open({Topic::kControl}, {});
  Coordinator c(t, 1, 0.001, 10, milliseconds(1000));
  for (int32_t id : process_ids(1)) c.on_receive({Topic::kReady, Ready{Header{0, 0.0, id, 0}, "x"}}, nullptr);
  EXPECT_TRUE(c.all_ready());
  c.start();
  std::vector<uint32_t> seen;
  auto progress = [&](const Coordinator::Progress& p) { seen.push_back(p.step); };
  c.on_receive(progress_of(0, 10, ""), progress);
  c.on_receive(progress_of(1000, 4, "agent-1"), progress);
  EXPECT_EQ(c.completed_steps(), 0u);  // agent-1 has not reported yet
  c.on_receive(progress_of(1, 3, "x"), progress);
  EXPECT_EQ(c.completed_steps(), 3u);
  EXPECT_FALSE(c.done());
  c.on_receive(progress_of(1, 10, ""), progress);
  c.on_receive(progress_of(1000, 10, ""), progress);
  EXPECT_TRUE(c.done());
  EXPECT_EQ(seen, (std::vector<uint32_t>{2, 3, 9}));  // the last completed step, whenever the least one advanced
}

TEST(Coordinator, PassesOnTheMostDeadlineMissesAnyProcessReported) {
  // Real-time mode: the plant counts the steps that missed their deadline
  // and says so in every Progress; the launcher's progress line shows it.
  InprocBus bus;
  InprocTransport t(bus, "coordinator");
  t.open({Topic::kControl}, {});
  Coordinator c(t, 1, 0.001, 10, milliseconds(1000));
  c.start();
  std::vector<uint32_t> misses;
  auto progress = [&](const Coordinator::Progress& p) { misses.push_back(p.deadline_misses); };
  c.on_receive(progress_of(1, 3, ""), progress);
  c.on_receive(progress_of(1000, 3, ""), progress);
  c.on_receive(progress_of(0, 3, "", 2), progress);  // the last one to step 3: progress, 2 misses
  EXPECT_EQ(c.deadline_misses(), 2u);
  c.on_receive(progress_of(0, 5, "", 7), progress);  // no advance (the others are at 3), but counted
  EXPECT_EQ(c.deadline_misses(), 7u);
  c.on_receive(progress_of(0, 6, "", 5), progress);  // an older report arriving late never lowers it
  for (int32_t id : {1, 1000}) c.on_receive(progress_of(id, 6, ""), progress);
  EXPECT_EQ(misses, (std::vector<uint32_t>{2, 7}));  // at steps 3 and 6, when the least advanced
  EXPECT_EQ(c.deadline_misses(), 7u);
}

TEST(Coordinator, AStallNamesTheSilentProcessOrWhatTheStuckOnesWaitFor) {
  InprocBus bus;
  InprocTransport t(bus, "coordinator");
  t.open({Topic::kControl}, {});
  Coordinator c(t, 2, 0.5, 100, milliseconds(60));
  c.start();
  const auto started = std::chrono::steady_clock::now();
  EXPECT_NO_THROW(c.check_stall(started));
  // Everyone reaches step 7; then agent 2 falls silent while the others keep reporting as they wait.
  for (int32_t id : {0, 1, 2, 1000}) c.on_receive(progress_of(id, 7, "the attacker's frame of step 7"), nullptr);
  EXPECT_EQ(c.completed_steps(), 7u);
  std::this_thread::sleep_for(milliseconds(70));  // test only: let the step timeout pass
  for (int32_t id : {0, 1, 1000}) c.on_receive(progress_of(id, 7, "something"), nullptr);
  try {
    c.check_stall(std::chrono::steady_clock::now());
    FAIL() << "no stall detected";
  } catch (const RunError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("step 7 (t = 3.5 s) did not complete within 0.06 s: no acknowledgement from agent-2"),
              std::string::npos) << what;
    EXPECT_EQ(what.find("agent-1"), std::string::npos) << what;
  }
  // Everyone alive but stuck: the message says what they wait for.
  c.on_receive(progress_of(2, 7, "the attacker's frame of step 7"), nullptr);
  const std::string stuck = c.stall_message(std::chrono::steady_clock::now(), "cannot complete");
  EXPECT_NE(stuck.find("no progress from"), std::string::npos) << stuck;
  EXPECT_NE(stuck.find("agent-2 (waiting for the attacker's frame of step 7)"), std::string::npos) << stuck;
}

TEST(Coordinator, RunFindsAStallWhileTheLiveProcessesKeepReporting) {
  // The live processes' heartbeats arrive far more often than the
  // coordinator's poll interval (100 ms here): run() must still notice that
  // agent-2 fell silent, and throw while the heartbeats go on.
  InprocBus bus;
  InprocTransport coordinator_transport(bus, "coordinator");
  coordinator_transport.open({Topic::kControl}, {Topic::kProgress});
  InprocTransport others(bus, "others");
  others.open({Topic::kProgress}, {});
  Coordinator c(coordinator_transport, 2, 0.5, 100, milliseconds(2000));
  std::atomic<bool> coordinator_returned{false};
  std::atomic<bool> heartbeats_ended{false};
  std::thread heartbeats([&] {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (!coordinator_returned && std::chrono::steady_clock::now() < until) {
      for (int32_t id : {0, 1, 1000}) {
        const Received r = progress_of(id, 7, "agent-2's estimate of step 7");
        others.write(Topic::kProgress, std::get<Progress>(r.message));
      }
      std::this_thread::sleep_for(milliseconds(10));
    }
    heartbeats_ended = true;
  });
  std::string error;
  try {
    c.run(nullptr);
  } catch (const RunError& e) {
    error = e.what();
  }
  const bool heartbeats_were_running = !heartbeats_ended;
  coordinator_returned = true;
  heartbeats.join();
  EXPECT_TRUE(heartbeats_were_running) << "the stall was found only after the heartbeats stopped";
  EXPECT_NE(error.find("no acknowledgement from agent-2"), std::string::npos) << error;
}

TEST(Lockstep, EndpointsOfEveryRoleMatchEachOther) {
  // Every DDS topic some process reads is written by some process, and vice
  // versa; each agent reads only its own delivered topic.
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
  EXPECT_EQ(readers[TopicKey(Topic::kFrameDelivered, 3)], 1);
  EXPECT_EQ(writers[Topic::kFrameSent], n + 1);
  EXPECT_EQ(topic_name(TopicKey(Topic::kFrameDelivered, 3)), "resbed_frame_delivered_to_3");
  EXPECT_EQ(topic_name(TopicKey(Topic::kFrameDelivered, node_id::kPlant)), "resbed_frame_delivered_to_plant");
  EXPECT_EQ(topic_name(Topic::kControl), "resbed_control");
  EXPECT_EQ(process_ids(n), (std::vector<int32_t>{0, 1, 2, 3, 4, 1000}));
}


TEST(ProcessLayout, GroupsAgentsInContiguousBlocksOfK) {
  const ProcessLayout layout(10, ProcessOptions{4});
  EXPECT_EQ(layout.agent_processes(), 3);  // ceil(10 / 4)
  EXPECT_EQ(layout.agents_of(1), (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(layout.agents_of(3), (std::vector<int>{9, 10}));  // the last group holds the rest
  EXPECT_EQ(layout.group_of(4), 1);
  EXPECT_EQ(layout.group_of(5), 2);
  EXPECT_EQ(layout.group_of(10), 3);
  EXPECT_EQ(layout.group_name(2), "agents-5-8");
  EXPECT_EQ(layout.process_of_agent(9), "agents-9-10");
  EXPECT_EQ(layout.process_names(), (std::vector<std::string>{"plant", "attacker", "agents-1-4", "agents-5-8", "agents-9-10"}));
  EXPECT_THROW(layout.group_of(11), Error);
  EXPECT_THROW(layout.agents_of(4), Error);
  EXPECT_THROW(ProcessLayout(4, ProcessOptions{0}), Error);
}

TEST(ProcessLayout, OneAgentPerProcessKeepsTheNamesOfToday) {
  const ProcessLayout one(3, ProcessOptions{});
  EXPECT_EQ(one.agent_processes(), 3);
  EXPECT_EQ(one.group_name(2), "agent-2");
  EXPECT_EQ(one.agents_of(2), std::vector<int>{2});
  // K >= N: one process for every agent; a group of one agent keeps its name only with K = 1.
  const ProcessLayout all(3, ProcessOptions{8});
  EXPECT_EQ(all.agent_processes(), 1);
  EXPECT_EQ(all.group_name(1), "agents-1-3");
  EXPECT_EQ(ProcessLayout(5, ProcessOptions{2}).group_name(3), "agents-5-5");
}

TEST(ProcessLayout, GroupedEndpointsMatchEachOtherAndCountProcesses) {
  // Six agents in groups of four: two agent processes. Every read topic is
  // written, and every expectation is met by the participants there are.
  const int n = 6;
  const ProcessLayout layout(n, ProcessOptions{4});
  const int p = layout.agent_processes();
  std::vector<Endpoints> all{endpoints_for(Role::kCoordinator, n, p), endpoints_for(Role::kPlant, n, p),
                             endpoints_for(Role::kAttacker, n, p)};
  for (int g = 1; g <= p; ++g) all.push_back(endpoints_for_agents(layout.agents_of(g), n));
  std::map<TopicKey, int> writers, readers;
  for (const Endpoints& e : all) {
    for (const TopicKey& t : e.writes) writers[t]++;
    for (const TopicKey& t : e.reads) readers[t]++;
  }
  for (const auto& [topic, count] : readers) EXPECT_GT(writers[topic], 0) << topic_name(topic);
  for (const auto& [topic, count] : writers) EXPECT_GT(readers[topic], 0) << topic_name(topic);
  for (const Endpoints& e : all) {
    for (const auto& [topic, count] : e.expect.readers_per_written_topic) EXPECT_EQ(count, readers[topic]) << topic_name(topic);
    for (const auto& [topic, count] : e.expect.writers_per_read_topic) EXPECT_EQ(count, writers[topic]) << topic_name(topic);
  }
  EXPECT_EQ(writers[Topic::kFrameSent], p + 1);  // one writer per process, not per agent
  for (int i = 1; i <= n; ++i) EXPECT_EQ(readers[TopicKey(Topic::kFrameDelivered, i)], 1);
}

TEST(ProcessLayout, AHostedAgentsFramesComeFromItsProcessParticipant) {
  const ProcessLayout layout(6, ProcessOptions{4});
  const WriterRule rule = legitimate_writer_of(layout);
  StepFrame frame;
  frame.header.sender = 5;
  EXPECT_EQ(rule(Topic::kFrameSent, frame), "agents-5-6");
  Progress progress;
  progress.header.sender = 2;
  EXPECT_EQ(rule(Topic::kProgress, progress), "agents-1-4");
  frame.header.sender = node_id::kPlant;
  EXPECT_EQ(rule(Topic::kFrameSent, frame), "plant");
  frame.receiver = 5;
  frame.header.sender = node_id::kAttacker;
  EXPECT_EQ(rule(TopicKey(Topic::kFrameDelivered, 5), frame), "attacker");
  frame.header.sender = 5;  // a forged delivered frame is still the middlebox's to write
  EXPECT_EQ(rule(TopicKey(Topic::kFrameDelivered, 5), frame), "attacker");
  // One agent per process: the rule of today.
  EXPECT_EQ(legitimate_writer_of(ProcessLayout(6, {}))(Topic::kFrameSent, frame), "agent-5");
}


TEST(ProcessLayout, MiddleboxMOwnsTheReceiversOfIndexMMinusOneModuloM) {
  const ProcessLayout layout(6, ProcessOptions{1, 3});
  EXPECT_EQ(layout.middlebox_of(node_id::kPlant), 1);  // the plant is receiver 0
  EXPECT_EQ(layout.middlebox_of(1), 2);
  EXPECT_EQ(layout.middlebox_of(3), 1);
  EXPECT_EQ(layout.middlebox_of(5), 3);
  EXPECT_TRUE(layout.owns(3, 2));
  EXPECT_EQ(ProcessLayout::middlebox_name(1), "attacker");
  EXPECT_EQ(ProcessLayout::middlebox_name(3), "attacker-3");
  EXPECT_EQ(node_name_of_id(ProcessLayout::middlebox_id(2)), "attacker-2");
  EXPECT_EQ(node_name(Role::kAttacker), "attacker");
  EXPECT_EQ(layout.process_names(), (std::vector<std::string>{"plant", "attacker", "attacker-2", "attacker-3", "agent-1",
                                                              "agent-2", "agent-3", "agent-4", "agent-5", "agent-6"}));
  EXPECT_THROW(layout.middlebox_of(7), Error);
  EXPECT_THROW(ProcessLayout(4, ProcessOptions{1, kMaxMiddleboxes + 1}), Error);
  EXPECT_EQ(process_ids(layout), (std::vector<int32_t>{0, 1, 2, 3, 4, 5, 6, 1000, 1001, 1002}));
}

TEST(ProcessLayout, EveryEndpointOfAGroupedSplitRunIsMatchedExactly) {
  // Six agents in processes of three, two middleboxes: every expectation is
  // exactly the number of participants on the other side, each delivered
  // topic has one writer (its receiver's middlebox) and one reader.
  const ProcessLayout layout(6, ProcessOptions{3, 2});
  std::vector<Endpoints> all{endpoints_in(layout, Role::kCoordinator, 0), endpoints_in(layout, Role::kPlant, 0)};
  for (int m = 1; m <= 2; ++m) all.push_back(endpoints_in(layout, Role::kAttacker, m));
  for (int g = 1; g <= 2; ++g) all.push_back(endpoints_in(layout, Role::kAgent, g));
  std::map<TopicKey, int> writers, readers;
  for (const Endpoints& e : all) {
    for (const TopicKey& t : e.writes) writers[t]++;
    for (const TopicKey& t : e.reads) readers[t]++;
  }
  for (const Endpoints& e : all) {
    for (const auto& [topic, count] : e.expect.readers_per_written_topic) EXPECT_EQ(count, readers[topic]) << topic_name(topic);
    for (const auto& [topic, count] : e.expect.writers_per_read_topic) EXPECT_EQ(count, writers[topic]) << topic_name(topic);
  }
  EXPECT_EQ(readers[Topic::kFrameSent], 2);
  EXPECT_EQ(writers[Topic::kProgress], 5);  // plant, two middleboxes, two agent processes
  EXPECT_EQ(writers[TopicKey(Topic::kFrameDelivered, node_id::kPlant)], 1);
  const Endpoints second = endpoints_in(layout, Role::kAttacker, 2);
  for (const TopicKey& t : second.writes)
    if (t.topic == Topic::kFrameDelivered) EXPECT_TRUE(t.receiver == 1 || t.receiver == 3 || t.receiver == 5) << topic_name(t);
  // Its delivered frames are the owning middlebox's to write.
  StepFrame frame;
  EXPECT_EQ(legitimate_writer_of(layout)(TopicKey(Topic::kFrameDelivered, 3), frame), "attacker-2");
  EXPECT_EQ(legitimate_writer_of(layout)(TopicKey(Topic::kFrameDelivered, node_id::kPlant), frame), "attacker");
  // One process per node: the endpoints of today.
  const ProcessLayout plain(4, ProcessOptions{});
  EXPECT_EQ(endpoints_in(plain, Role::kAttacker, 1).writes, endpoints_for(Role::kAttacker, 4).writes);
  EXPECT_EQ(endpoints_in(plain, Role::kCoordinator, 0).expect.writers_per_read_topic,
            endpoints_for(Role::kCoordinator, 4).expect.writers_per_read_topic);
}

}  // namespace
}  // namespace resbed
