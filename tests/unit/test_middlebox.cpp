// The middlebox's scheduling (attacker/attacker_node.cpp): it forwards a
// receiver's frame as soon as every sample that frame can hold is decided,
// not when the whole step is in, and still writes its rows in canonical
// order. Driven directly through the node's reactor on the inproc backend,
// with the flagship's ring of four agents (1-2, 2-3, 3-4, 4-1).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "attacker/attacker_node.hpp"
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
    node_ = make_attacker_node(NodeContext{scenario_, middlebox_transport_, RunPaths{out_.string()}});
    node_->begin();
  }
  void TearDown() override {
    node_.reset();
    fs::remove_all(out_);
  }

  void plant_frame(uint32_t k) {
    StepFrame frame;
    frame.header = make_header(k, scenario_.step, node_id::kPlant, k);
    frame.receiver = node_id::kAttacker;
    for (int sensor = 1; sensor <= 4; ++sensor) {
      Measurement& m = frame.measurements.emplace_back();
      m.header = frame.header;
      m.sensor = sensor;
      m.channel = 0;
      m.values = {1.0 * sensor, 2.0};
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

  /// (receiver, delivery step) of every frame sent since the last call.
  std::set<std::pair<int32_t, uint32_t>> sent() {
    std::set<std::pair<int32_t, uint32_t>> frames;
    while (probe_.inbox().size() > 0) {
      const auto received = probe_.inbox().pop_until(std::chrono::steady_clock::now());
      if (!received) break;
      const auto& frame = std::get<StepFrame>(received->message);
      frames.emplace(frame.receiver, frame.header.step);
    }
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
  // Step 0 is complete: the frames of 2 and 4, and the plant's (a plant
  // without inputs is paced by every agent's frame).
  EXPECT_EQ(sent(), (std::set<std::pair<int32_t, uint32_t>>{{2, 1}, {4, 1}, {node_id::kPlant, 1}}));
  EXPECT_EQ(node_->completed(), 1u);
  // The rows of step 0 in canonical order (sender, then receiver), not in the order the frames came.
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

}  // namespace
}  // namespace resbed
