// The middlebox's scheduling (attacker/attacker_node.cpp): it forwards a
// receiver's frame as soon as every sample that frame can hold is decided,
// not when the whole step is in, and still writes its rows in canonical
// order. Driven directly through the node's reactor on the inproc backend,
// with the flagship's ring of four agents (1-2, 2-3, 3-4, 4-1).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "attacker/attacker_node.hpp"
#include "attacker/counter_floor.hpp"
#include "inproc/inproc_transport.hpp"
#include "resbed/lockstep.hpp"
#include "resbed/scenario.hpp"

namespace resbed {
namespace {

namespace fs = std::filesystem;

class MiddleboxScheduling : public ::testing::Test {
 protected:
  void SetUp() override {
    out_ = fs::temp_directory_path() / ("resbed_middlebox_" + std::to_string(::getpid()));
    fs::remove_all(out_);
    std::vector<TopicKey> delivered;
    for (int32_t id : {node_id::kPlant, 1, 2, 3, 4}) delivered.emplace_back(Topic::kFrameDelivered, id);
    middlebox_transport_.open(delivered, {});
    probe_.open({}, delivered);
    start(/*plant_paced=*/true);
  }
  /// A middlebox told that the plant is paced in real time sends it a frame
  /// per step; otherwise the flagship's plant (no inputs) runs ahead and
  /// gets one frame per kPlantBatch steps (lockstep.hpp plant_runs_ahead).
  void start(bool plant_paced) {
    node_.reset();
    RealtimeOptions realtime;
    if (plant_paced) realtime.factor = 1.0;
    node_ = make_attacker_node(NodeContext{scenario_, middlebox_transport_, RunPaths{out_.string()}, realtime});
    node_->begin();
  }
  void TearDown() override {
    node_.reset();
    fs::remove_all(out_);
  }

  /// The plant's frame of step k, or of `steps` steps from k in one.
  void plant_frame(uint32_t k, uint32_t steps = 1) {
    StepFrame frame;
    frame.header = make_header(k, scenario_.step, node_id::kPlant, k);
    frame.receiver = node_id::kAttacker;
    frame.steps = steps;
    for (uint32_t s = k; s < k + steps; ++s) {
      for (int sensor = 1; sensor <= 4; ++sensor) {
        Measurement& m = frame.measurements.emplace_back();
        m.header = make_header(s, scenario_.step, node_id::kPlant, s);
        m.sensor = sensor;
        m.channel = 0;
        m.values = {1.0 * sensor, 2.0 + s};
      }
    }
    node_->on_receive(Received{Topic::kFrameSent, frame});
  }

  /// Agent i's frame of step k: its estimate to both ring neighbours.
  void agent_frame(int32_t i, uint32_t k) {
    StepFrame frame;
    frame.header = make_header(k, scenario_.step, i, k + 1);
    frame.receiver = node_id::kAttacker;
    for (int32_t j : {i % 4 + 1, (i + 2) % 4 + 1}) {
      AgentMessage& m = frame.messages.emplace_back();
      m.header = frame.header;
      m.receiver = j;
      m.kind = AgentMessageKind::kEstimate;
      m.values.assign(8, 0.5 * i);
    }
    node_->on_receive(Received{Topic::kFrameSent, frame});
  }

  /// Every frame sent since the last call.
  std::vector<StepFrame> sent_frames() {
    std::vector<StepFrame> frames;
    while (probe_.inbox().size() > 0) {
      const auto received = probe_.inbox().pop_until(std::chrono::steady_clock::now());
      if (!received) break;
      frames.push_back(std::get<StepFrame>(received->message));
    }
    return frames;
  }
  /// (receiver, delivery step) of every frame sent since the last call.
  std::set<std::pair<int32_t, uint32_t>> sent() {
    std::set<std::pair<int32_t, uint32_t>> frames;
    for (const StepFrame& frame : sent_frames()) frames.emplace(frame.receiver, frame.header.step);
    return frames;
  }

  std::string transmissions() const {
    std::ifstream in(out_ / "traces" / "transmissions.csv");
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

  Scenario scenario_ = load_scenario(std::string(RESBED_SOURCE_DIR) + "/scenarios/grid_luenberger.yaml",
                                     {"duration=0.004"});
  fs::path out_;
  InprocBus bus_;
  InprocTransport middlebox_transport_{bus_, "attacker"};
  InprocTransport probe_{bus_, "probe"};
  std::unique_ptr<LockstepNode> node_;
};

TEST_F(MiddleboxScheduling, AFrameGoesOutOnceTheSamplesItCanHoldAreDecided) {
  plant_frame(0);
  EXPECT_EQ(sent(), (std::set<std::pair<int32_t, uint32_t>>{{1, 0}, {2, 0}, {3, 0}, {4, 0}}));
  plant_frame(1);
  EXPECT_TRUE(sent().empty());  // every frame of step 1 also holds agents' messages of step 0
  // Agents 1 and 3 receive only from 2 and 4 (estimates one way, acks the other).
  agent_frame(2, 0);
  EXPECT_TRUE(sent().empty());
  agent_frame(4, 0);
  EXPECT_EQ(sent(), (std::set<std::pair<int32_t, uint32_t>>{{1, 1}, {3, 1}}));
  agent_frame(1, 0);
  EXPECT_TRUE(sent().empty());  // 2 and 4 also wait for 3
  EXPECT_EQ(node_->completed(), 0u);
  agent_frame(3, 0);
  // Step 0 is complete: the frames of 2 and 4, and the plant's (a paced
  // plant without inputs is paced by every agent's frame).
  EXPECT_EQ(sent(), (std::set<std::pair<int32_t, uint32_t>>{{2, 1}, {4, 1}, {node_id::kPlant, 1}}));
  EXPECT_EQ(node_->completed(), 1u);
  // The rows of step 0 in canonical order (sender, then receiver), not in
  // the order the frames came; committed with the step, written before the
  // next Progress report.
  EXPECT_EQ(transmissions(), "step,time,kind,from,to,channel,message,outcome\n");
  node_->write_completed_rows();
  EXPECT_EQ(transmissions(),
            "step,time,kind,from,to,channel,message,outcome\n"
            "0,0,estimate,agent-1,agent-2,-1,data,delivered\n"
            "0,0,estimate,agent-1,agent-4,-1,data,delivered\n"
            "0,0,estimate,agent-2,agent-1,-1,data,delivered\n"
            "0,0,estimate,agent-2,agent-3,-1,data,delivered\n"
            "0,0,estimate,agent-3,agent-2,-1,data,delivered\n"
            "0,0,estimate,agent-3,agent-4,-1,data,delivered\n"
            "0,0,estimate,agent-4,agent-1,-1,data,delivered\n"
            "0,0,estimate,agent-4,agent-3,-1,data,delivered\n");
}

TEST_F(MiddleboxScheduling, WaitsForTheMeasurementsOfTheStepItDelivers) {
  plant_frame(0);
  (void)sent();
  for (int32_t i = 1; i <= 4; ++i) agent_frame(i, 0);
  // Every agent's messages of step 0 are decided, but step 1's measurements are not here.
  EXPECT_EQ(sent(), (std::set<std::pair<int32_t, uint32_t>>{{node_id::kPlant, 1}}));
  EXPECT_EQ(node_->waiting_for(), "the plant's frame of step 1");
  plant_frame(1);
  EXPECT_EQ(sent(), (std::set<std::pair<int32_t, uint32_t>>{{1, 1}, {2, 1}, {3, 1}, {4, 1}}));
}

TEST_F(MiddleboxScheduling, ASecondFrameOfAStepIsAnError) {
  plant_frame(0);
  agent_frame(2, 0);
  EXPECT_THROW(agent_frame(2, 0), RunError);
  EXPECT_THROW(plant_frame(0), RunError);
}

// A plant that runs ahead sends several steps in one frame: the middlebox
// decides each step's measurements as its own and sends the agents their
// frames step by step; the plant gets one frame per kPlantBatch delivery
// steps, once all of them are ready, and the last one covers what is left.
TEST_F(MiddleboxScheduling, APlantThatRunsAheadGetsOneFramePerBatchOfSteps) {
  start(/*plant_paced=*/false);
  static_assert(kPlantBatch == 4, "the expectations below are written for batches of four");
  ASSERT_EQ(scenario_.steps(), 5u);
  plant_frame(0, 4);  // steps 0..3
  EXPECT_EQ(sent(), (std::set<std::pair<int32_t, uint32_t>>{{1, 0}, {2, 0}, {3, 0}, {4, 0}}));
  for (uint32_t k = 0; k < 3; ++k) {
    for (int32_t i = 1; i <= 4; ++i) agent_frame(i, k);
    for (const StepFrame& frame : sent_frames()) {
      EXPECT_NE(frame.receiver, node_id::kPlant) << "step " << k << ": before its batch is ready";
      EXPECT_EQ(frame.header.step, k + 1);
      ASSERT_EQ(frame.measurements.size(), 1u);
      EXPECT_EQ(frame.measurements[0].values[1], 2.0 + (k + 1));  // the measurement of its own step
    }
    EXPECT_EQ(node_->completed(), 0u) << "rows wait for the plant's frame";
  }
  for (int32_t i = 1; i <= 4; ++i) agent_frame(i, 3);
  std::vector<StepFrame> frames = sent_frames();
  ASSERT_EQ(frames.size(), 1u);  // the agents' frames of step 4 wait for its measurements
  EXPECT_EQ(frames[0].receiver, node_id::kPlant);
  EXPECT_EQ(frames[0].header.step, 1u);
  EXPECT_EQ(frames[0].steps, 4u);  // delivery steps 1..4
  EXPECT_EQ(node_->completed(), 4u);  // steps 0..3: decided, frames out, rows written
  plant_frame(4);
  EXPECT_EQ(sent().size(), 4u);
  for (int32_t i = 1; i <= 4; ++i) agent_frame(i, 4);
  frames = sent_frames();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].header.step, 5u);
  EXPECT_EQ(frames[0].steps, 1u);  // the last: only delivery step 5 is left
  EXPECT_EQ(node_->completed(), 5u);
}

TEST_F(MiddleboxScheduling, APlantFrameOfSeveralStepsWithAStrayOrRepeatedStepIsAnError) {
  start(/*plant_paced=*/false);
  plant_frame(0, 2);
  EXPECT_THROW(plant_frame(1, 2), RunError);  // step 1 again
  StepFrame stray;
  stray.header = make_header(2, scenario_.step, node_id::kPlant, 2);
  stray.steps = 2;
  Measurement& m = stray.measurements.emplace_back();
  m.header = make_header(5, scenario_.step, node_id::kPlant, 5);
  m.sensor = 1;
  EXPECT_THROW(node_->on_receive(Received{Topic::kFrameSent, stray}), RunError);  // step 5 is not in 2..3
  stray.measurements.clear();
  stray.steps = 0;
  EXPECT_THROW(node_->on_receive(Received{Topic::kFrameSent, stray}), RunError);  // covers no step
}

// Chapter 4's plant has an input (agent 1's actuation channel 0, nominal
// 0), so it cannot run ahead; while u does not change it sends an early
// frame of step k (PlantNode::send_early_frame) before its actuation of k is
// here, with the value of u it assumed. The middlebox takes it as the
// plant's frame of step k when every actuation it delivers for k carries
// exactly that value, bit for bit, and drops it otherwise.
class MiddleboxEarlyFrames : public MiddleboxScheduling {
 protected:
  void SetUp() override {
    scenario_ = load_scenario(std::string(RESBED_SOURCE_DIR) + "/scenarios/ch4_power_grid.yaml", {"duration=0.005"});
    MiddleboxScheduling::SetUp();
    start(/*plant_paced=*/false);
  }

  /// The plant's early frame of step k: measurements `base + sensor`, and
  /// the input value it assumed for channel 0.
  void early_plant_frame(uint32_t k, double assumed_u, double base = 100.0) {
    StepFrame frame;
    frame.header = make_header(k, scenario_.step, node_id::kPlant, k);
    frame.receiver = node_id::kAttacker;
    for (int sensor = 1; sensor <= 4; ++sensor) {
      Measurement& m = frame.measurements.emplace_back();
      m.header = frame.header;
      m.sensor = sensor;
      m.channel = 0;
      m.values = {base + sensor, base};
    }
    Actuation& a = frame.actuations.emplace_back();
    a.header = frame.header;
    a.channel = 0;
    a.values = {assumed_u};
    node_->on_receive(Received{Topic::kFrameSent, frame});
  }

  /// Agent frames of step k from every agent; agent 1 also actuates `u`.
  void agent_frames(uint32_t k, double u) {
    for (int32_t i = 2; i <= 4; ++i) agent_frame(i, k);
    StepFrame frame;
    frame.header = make_header(k, scenario_.step, 1, k + 1);
    frame.receiver = node_id::kAttacker;
    Actuation& a = frame.actuations.emplace_back();
    a.header = frame.header;
    a.channel = 0;
    a.values = {u};
    node_->on_receive(Received{Topic::kFrameSent, frame});
  }

  /// The measurement values the frames sent since the last call delivered
  /// to agents, by agent.
  std::map<int32_t, std::vector<double>> delivered_measurements() {
    std::map<int32_t, std::vector<double>> values;
    for (const StepFrame& frame : sent_frames())
      if (frame.receiver != node_id::kPlant && !frame.measurements.empty())
        values[frame.receiver] = frame.measurements.at(0).values;
    return values;
  }
};

TEST_F(MiddleboxEarlyFrames, AnEarlyFrameWhoseInputIsDeliveredIsThePlantsFrame) {
  plant_frame(0);
  (void)sent();
  agent_frames(0, 0.0);
  EXPECT_EQ(sent(), (std::set<std::pair<int32_t, uint32_t>>{{node_id::kPlant, 1}}));
  early_plant_frame(1, 0.0);  // after its actuation went out
  EXPECT_EQ(delivered_measurements(),
            (std::map<int32_t, std::vector<double>>{{1, {101, 100}}, {2, {102, 100}}, {3, {103, 100}}, {4, {104, 100}}}));
  EXPECT_THROW(plant_frame(1), RunError);  // taken: the plant sends no other frame of step 1
}

TEST_F(MiddleboxEarlyFrames, AnEarlyFrameBeforeItsActuationIsTakenWhenTheActuationGoesOut) {
  plant_frame(0);
  (void)sent();
  early_plant_frame(1, 0.0);
  EXPECT_TRUE(sent().empty());  // the actuation of step 1 is not decided yet
  for (int32_t i = 2; i <= 4; ++i) agent_frame(i, 0);
  EXPECT_TRUE(sent().empty());
  StepFrame frame;
  frame.header = make_header(0, scenario_.step, 1, 1);
  frame.receiver = node_id::kAttacker;
  Actuation& a = frame.actuations.emplace_back();
  a.header = frame.header;
  a.channel = 0;
  a.values = {0.0};
  node_->on_receive(Received{Topic::kFrameSent, frame});
  // One arrival: the plant's actuation, then the agents' frames with the early measurements.
  EXPECT_EQ(sent(), (std::set<std::pair<int32_t, uint32_t>>{{node_id::kPlant, 1}, {1, 1}, {2, 1}, {3, 1}, {4, 1}}));
}

// -0.0 == 0.0, but not bit for bit: the plant would integrate with -0.0, and
// the early frame assumed +0.0, so it is dropped and the plant's own frame
// of step 1 is the one delivered.
TEST_F(MiddleboxEarlyFrames, AnEarlyFrameWhoseInputChangedIsDropped) {
  plant_frame(0);
  (void)sent();
  agent_frames(0, -0.0);
  EXPECT_EQ(sent(), (std::set<std::pair<int32_t, uint32_t>>{{node_id::kPlant, 1}}));
  early_plant_frame(1, 0.0);
  EXPECT_TRUE(sent().empty());
  EXPECT_EQ(node_->waiting_for(), "the plant's frame of step 1");
  plant_frame(1);
  EXPECT_EQ(delivered_measurements(),
            (std::map<int32_t, std::vector<double>>{{1, {1, 3}}, {2, {2, 3}}, {3, {3, 3}}, {4, {4, 3}}}));
}

TEST_F(MiddleboxEarlyFrames, AnEarlyFrameThatCannotBeIsAnError) {
  EXPECT_THROW(early_plant_frame(0, 0.0), RunError);  // step 0 has no actuation
  plant_frame(0);
  early_plant_frame(1, 0.0);
  EXPECT_THROW(early_plant_frame(1, 0.0), RunError);  // a second one
  EXPECT_THROW(plant_frame(1), RunError);             // the plant's frame while its early one waits
}

// The middlebox's "all of these agents decided through step s" (counter_floor.hpp).
TEST(CounterFloor, IsTheLeastCounterAsCountersStepUp) {
  CounterFloor floor(3);
  std::vector<uint32_t> counters(3, 0);
  EXPECT_EQ(floor.floor(), 0u);
  auto step = [&](int i) {
    floor.step_up(counters[i]++);
    EXPECT_EQ(floor.floor(), *std::min_element(counters.begin(), counters.end()));
  };
  step(0);  // 1 0 0
  step(0);  // 2 0 0
  step(2);  // 2 0 1
  EXPECT_EQ(floor.floor(), 0u);
  step(1);  // 2 1 1
  EXPECT_EQ(floor.floor(), 1u);
  step(1);
  step(2);  // 2 2 2
  EXPECT_EQ(floor.floor(), 2u);
  for (int k = 0; k < 100; ++k) step(k % 3);
  EXPECT_THROW(floor.step_up(0), std::logic_error);  // no counter is at 0 any more
}

TEST(CounterFloor, OfNoCountersBoundsNothing) { EXPECT_EQ(CounterFloor(0).floor(), UINT32_MAX); }

}  // namespace
}  // namespace resbed
