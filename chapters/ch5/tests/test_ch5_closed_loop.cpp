// Acceptance of chapter 5 in process (closed_loop_harness.hpp), over several
// disturbance seeds: the simulation study ends in the mode that drops
// encoders 2 and 4 with ||x~|| within (5.25); Experiment 2 under the sparse
// attack tracks x1d after identification; the printed-floor ablation never
// switches in closed loop. Runs are shortened to 10 s (identification takes
// < 3 s; the tail is the last 2 s).
#include <gtest/gtest.h>

#include <string>

#include "chapters/ch5/study_cases.hpp"
#include "resbed/rng.hpp"

namespace resbed::ch5 {
namespace {

constexpr int kSeeds = 3;
uint64_t seed(int i) { return derive_seed(0xC5C5, "ch5.test.seed" + std::to_string(i)); }

ClosedLoopResult run(ClosedLoopCase c, int i, double duration = 10.0) {
  c.seed = seed(i);
  c.duration = duration;
  return run_closed_loop(c);
}

TEST(ClosedLoop, SimulationStudyIdentifiesEncoders2And4) {
  for (int i = 1; i <= kSeeds; ++i) {
    const ClosedLoopResult r = run(simulation_study_case(), i);
    EXPECT_EQ(r.final_excluded, (std::vector<int>{2, 4})) << "seed " << i;
    EXPECT_TRUE(r.final_mode_attack_free);
    EXPECT_EQ(r.switch_count, 4) << "seed " << i;  // lexicographic order: {2,4} is the fifth mode
    EXPECT_TRUE(r.mu_condition);
    EXPECT_LE(r.error_tail, r.error_bound) << "seed " << i;  // (5.25)
    EXPECT_GT(r.error_tail, 0.0);
  }
}

TEST(ClosedLoop, Experiment2UnderAttackTracksAfterIdentification) {
  for (int i = 1; i <= kSeeds; ++i) {
    const ClosedLoopResult r = run(experiment2_attacked_case(), i);
    EXPECT_EQ(r.final_excluded, (std::vector<int>{2, 4})) << "seed " << i;
    ASSERT_TRUE(r.identified_at.has_value());
    EXPECT_LT(*r.identified_at, 5.0);
    ASSERT_TRUE(r.tracking_error_tail.has_value());
    EXPECT_LE(*r.tracking_error_tail, 0.05) << "seed " << i;  // 10% of the 0.5 rad amplitude
    EXPECT_LE(r.error_tail, r.error_bound) << "seed " << i;
  }
}

TEST(ClosedLoop, PrintedFloorNeverSwitchesInClosedLoop) {
  // The ablation: y_eta - xhat1 against (5.21)'s printed floor (the issue's
  // reference found the same: no switch, tracking misses by ~0.7 rad).
  ClosedLoopCase c = experiment2_attacked_case();
  c.agent.estimator.monitoring.quantity = MonitoringQuantity::kOutputResidualPrintedFloor;
  for (int i = 1; i <= 2; ++i) {
    const ClosedLoopResult r = run(c, i);
    EXPECT_EQ(r.switch_count, 0) << "seed " << i;
    ASSERT_TRUE(r.tracking_error_tail.has_value());
    EXPECT_GT(*r.tracking_error_tail, 0.3) << "seed " << i;
  }
}

TEST(ClosedLoop, Deterministic) {
  ClosedLoopCase c = experiment2_attacked_case();
  c.keep_trace = true;
  const ClosedLoopResult a = run(c, 1, 1.0), b = run(c, 1, 1.0);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (size_t k = 0; k < a.trace.size(); ++k) {
    ASSERT_EQ(a.trace[k].x1, b.trace[k].x1) << k;  // bit-identical
    ASSERT_EQ(a.trace[k].xhat2, b.trace[k].xhat2) << k;
    ASSERT_EQ(a.trace[k].u, b.trace[k].u) << k;
  }
  const ClosedLoopResult other = run(c, 2, 1.0);
  EXPECT_NE(other.trace.back().x2, a.trace.back().x2);  // the seed reaches the disturbance
}

}  // namespace
}  // namespace resbed::ch5
