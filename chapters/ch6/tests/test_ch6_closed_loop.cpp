// The in-process closed loop of §6.5 (containment_harness.hpp), shortened.
// The full runs and their table are in chapters/ch6/README.md (tool
// ch6_inprocess); these tests pin what a short run must show.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "chapters/ch6/containment_harness.hpp"

namespace resbed::ch6 {
namespace {

HarnessConfig short_run(double duration) {
  HarnessConfig c;
  c.duration = duration;
  c.trace_every = 50;
  return c;
}

TEST(ClosedLoop, NoFaultsEventsInsteadOfContinuousCommunication) {
  HarnessConfig c = short_run(4.0);
  c.faults = ActuatorFaultSchedule();
  const HarnessResult r = run_containment(c);
  ASSERT_TRUE(r.completed) << r.failure;
  ASSERT_EQ(r.followers.size(), 3u);
  ASSERT_EQ(r.leaders.size(), 3u);
  std::vector<AgentEventStats> all = r.leaders;
  for (const auto& f : r.followers) {
    all.push_back(f.events);
    EXPECT_LT(f.max_abs_u, 100.0);  // bounded signals over the run
    EXPECT_LT(f.beta_max, 2.0);
    EXPECT_LT(f.max_abs_y, 2.0);
  }
  for (const auto& a : all) {
    EXPECT_EQ(a.decisions, 4001) << "agent " << a.agent;
    EXPECT_GT(a.transmissions, 1) << "agent " << a.agent;
    EXPECT_LT(a.transmissions, a.decisions / 20) << "agent " << a.agent;  // < 5 % of continuous
    EXPECT_GT(a.min_inter_event, 10 * c.step) << "agent " << a.agent;    // no Zeno at the sample resolution
    // Lemma 6.3.1 with ι estimated at the sample instants
    EXPECT_GE(a.min_inter_event, a.bound) << "agent " << a.agent;
  }
}

TEST(ClosedLoop, ContinuousCommunicationSendsEveryStep) {
  HarnessConfig c = short_run(0.5);
  c.faults = ActuatorFaultSchedule();
  c.follower.communication = EventTrigger::Mode::kContinuous;
  c.leader_communication = EventTrigger::Mode::kContinuous;
  const HarnessResult r = run_containment(c);
  ASSERT_TRUE(r.completed) << r.failure;
  for (const auto& f : r.followers) EXPECT_EQ(f.events.transmissions, f.events.decisions);
  for (const auto& l : r.leaders) EXPECT_EQ(l.transmissions, 501);
}

TEST(ClosedLoop, BitIdenticalRepeatedRuns) {
  const HarnessResult a = run_containment(short_run(0.6));
  const HarnessResult b = run_containment(short_run(0.6));
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (size_t k = 0; k < a.trace.size(); ++k) EXPECT_EQ(a.trace[k], b.trace[k]) << "row " << k;
}

TEST(ClosedLoop, ThesisFaultsEndTheRunWithANamedError) {
  // The measured behaviour of §6.5 with its faults (chapters/ch6/README.md, in-process results): the
  // reverse fault δ̄_{1,1} = −1 at 1 s drives follower 1 into a blow-up near
  // 2.9 s, before its Nussbaum gain H_1(β_{1,1}) changes sign (at β = −2.98).
  // The run must end with an error naming the agent, not with NaN traces.
  const HarnessResult r = run_containment(short_run(3.5));
  EXPECT_FALSE(r.completed);
  EXPECT_NE(r.failure.find("agent 1 (containment_nussbaum)"), std::string::npos) << r.failure;
  EXPECT_GT(r.t_end, 2.0);
  EXPECT_LT(r.t_end, 3.5);
  for (const auto& row : r.trace)
    for (double v : row) EXPECT_TRUE(std::isfinite(v));
}

}  // namespace
}  // namespace resbed::ch6
