// Whom a run's participants announce themselves to (discovery_plan.hpp).
#include <gtest/gtest.h>

#include "resbed/discovery_plan.hpp"
#include "resbed/errors.hpp"
#include "resbed/participant_budget.hpp"
#include "resbed/process_layout.hpp"

namespace resbed {
namespace {

ProcessLayout layout(int agents, int per_process, int middleboxes, DiscoveryMode mode = DiscoveryMode::kStar) {
  ProcessOptions options;
  options.agents_per_process = per_process;
  options.middleboxes = middleboxes;
  options.discovery = mode;
  return ProcessLayout(agents, options);
}

TEST(DiscoveryPlan, IndicesFollowTheHeadroomInTheOrderOfTheRunsProcesses) {
  const ProcessLayout l = layout(5, 2, 2);  // groups agents-1-2, agents-3-4, agents-5-5
  const int h = kParticipantIndexHeadroom;
  EXPECT_EQ(run_participant_index(l, "coordinator"), h);
  EXPECT_EQ(run_participant_index(l, "plant"), h + 1);
  EXPECT_EQ(run_participant_index(l, "attacker"), h + 2);
  EXPECT_EQ(run_participant_index(l, "attacker-2"), h + 3);
  EXPECT_EQ(run_participant_index(l, "agents-1-2"), h + 4);
  EXPECT_EQ(run_participant_index(l, "agents-5-5") , h + 6);
  // Every index is below the run's limit (the participants plus headroom).
  EXPECT_LT(run_participant_index(l, "agents-5-5"), participant_index_limit(7));
}

TEST(DiscoveryPlan, LeavesAnnounceToTheHubsAndHubsToEveryone) {
  const ProcessLayout l = layout(128, 1, 2);
  const int h = kParticipantIndexHeadroom;
  const int run = 1 + 1 + 2 + 128;               // coordinator, plant, middleboxes, agents
  const int limit = participant_index_limit(run + 4);  // and two rogue_participant attacks
  const DiscoveryPlan agent = discovery_plan(l, "agent-77", limit);
  EXPECT_EQ(agent.participant_index, h + 4 + 76);
  // The hubs (coordinator, attacker, attacker-2), then every index no run
  // participant has: the headroom and the outsiders' beyond the run's.
  std::vector<int> want{h, h + 2, h + 3};
  for (int i = 0; i < h; ++i) want.push_back(i);
  for (int i = h + run; i < limit; ++i) want.push_back(i);
  EXPECT_EQ(agent.announce_to, want);
  EXPECT_EQ(want.size(), 3u + h + 4u);
  EXPECT_FALSE(agent.multicast);
  EXPECT_FALSE(agent.hub);
  const DiscoveryPlan plant = discovery_plan(l, "plant", limit);
  EXPECT_EQ(plant.announce_to, agent.announce_to);
  EXPECT_FALSE(plant.hub);
  for (const char* hub : {"coordinator", "attacker", "attacker-2"}) {
    const DiscoveryPlan plan = discovery_plan(l, hub, limit);
    EXPECT_TRUE(plan.announce_to.empty()) << hub;  // every index below the limit
    EXPECT_TRUE(plan.hub) << hub;
    EXPECT_FALSE(plan.multicast) << hub;
    EXPECT_GE(plan.participant_index, h) << hub;
  }
}

TEST(DiscoveryPlan, MeshIsWhatDdsDoes) {
  const ProcessLayout l = layout(4, 1, 1, DiscoveryMode::kMesh);
  for (const char* name : {"coordinator", "plant", "attacker", "agent-3"}) {
    const DiscoveryPlan plan = discovery_plan(l, name, participant_index_limit(7));
    EXPECT_EQ(plan.participant_index, -1) << name;
    EXPECT_TRUE(plan.announce_to.empty()) << name;
    EXPECT_TRUE(plan.multicast) << name;
    EXPECT_FALSE(plan.hub) << name;
  }
}

TEST(DiscoveryPlan, ANameOutsideTheRunIsRefused) {
  const ProcessLayout l = layout(4, 1, 1);
  EXPECT_THROW(discovery_plan(l, "agent-5", 15), Error);
  EXPECT_THROW(discovery_plan(l, "rogue", 15), Error);
  EXPECT_THROW(discovery_plan(layout(4, 1, 1, DiscoveryMode::kMesh), "attacker-2", 15), Error);
  try {
    run_participant_index(l, "agents-1-2");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'agents-1-2' is not a DDS participant of the run"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace resbed
