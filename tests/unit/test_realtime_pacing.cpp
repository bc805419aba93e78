// Real-time pacing: the release schedule (absolute, drift-free), the
// lateness record and the overrun policy, against hand-computed values.
#include <gtest/gtest.h>

#include <stdexcept>

#include "resbed/realtime_pacing.hpp"

namespace resbed {
namespace {

using std::chrono::nanoseconds;

TEST(RealtimeSchedule, ReleasesAreStepTimesOverTheFactor) {
  const RealtimeSchedule real_time(1e-3, 1.0);
  EXPECT_EQ(real_time.release_offset(0), nanoseconds(0));
  EXPECT_EQ(real_time.release_offset(1), nanoseconds(1'000'000));
  EXPECT_EQ(real_time.deadline_offset(1), nanoseconds(2'000'000));
  const RealtimeSchedule twice(1e-3, 2.0);
  EXPECT_EQ(twice.release_offset(3), nanoseconds(1'500'000));
  const RealtimeSchedule slow(1e-4, 0.5);
  EXPECT_EQ(slow.release_offset(10), nanoseconds(2'000'000));
}

TEST(RealtimeSchedule, LateStepsDoNotDrift) {
  // h = 0.1 ms is not exact in binary; summing it 200000 times would drift,
  // computing k h / F from k does not: 200000 * 0.1 ms = 20 s exactly.
  const RealtimeSchedule schedule(1e-4, 1.0);
  EXPECT_EQ(schedule.release_offset(200'000), nanoseconds(20'000'000'000LL));
  EXPECT_EQ(schedule.release_offset(30'001), nanoseconds(3'000'100'000LL));
}

TEST(RealtimeSchedule, RejectsNonPositiveStepOrFactor) {
  EXPECT_THROW(RealtimeSchedule(0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(RealtimeSchedule(1e-3, 0.0), std::invalid_argument);
  EXPECT_THROW(RealtimeSchedule(1e-3, -2.0), std::invalid_argument);
}

TEST(RealtimeSchedule, AnOffsetBeyondSixtyFourBitsStaysAtTheLargest) {
  // 1e-300 x real time: a step of 1e297 s; the launcher refuses it
  // (realtime_problem), the schedule itself never wraps to a negative time.
  const RealtimeSchedule absurd(1e-3, 1e-300);
  EXPECT_EQ(absurd.release_offset(1), nanoseconds::max());
  EXPECT_EQ(absurd.release_offset(0), nanoseconds(0));
  EXPECT_GT(absurd.deadline_offset(7), nanoseconds(0));
}

TEST(RealtimeFactor, DecimalPositiveFiniteOnly) {
  EXPECT_EQ(parse_realtime_factor("1"), 1.0);
  EXPECT_EQ(parse_realtime_factor("2.5"), 2.5);
  EXPECT_EQ(parse_realtime_factor("1e-3"), 1e-3);
  for (const char* bad : {"", "0", "-1", "0x10", "inf", "nan", "+2", " 2", "2 ", "2x", "1e400", "0x1p3", "1,5"}) {
    try {
      parse_realtime_factor(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("'" + std::string(bad) + "' is not a positive decimal number"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(RealtimeFactor, APacedStepMustBeShorterThanTheStepTimeoutAndTheRunBounded) {
  EXPECT_EQ(realtime_problem(1.0, 1e-3, 30001, 10.0), "");
  EXPECT_EQ(realtime_problem(1e-3, 1e-3, 30001, 10.0), "");  // 1 s per step
  const std::string slow = realtime_problem(1e-9, 1e-3, 30001, 10.0);
  EXPECT_NE(slow.find("--realtime=1e-09: a paced step takes h / FACTOR = 1e+06 s, not shorter than "
                      "lockstep.step_timeout = 10 s"),
            std::string::npos)
      << slow;
  EXPECT_NE(realtime_problem(1e-300, 1e-3, 2, 3600.0).find("not shorter than lockstep.step_timeout"), std::string::npos);
  EXPECT_NE(realtime_problem(1e-4, 1e-3, 10, 10.0).find("not shorter"), std::string::npos);  // exactly 10 s
  const std::string long_run = realtime_problem(2e-4, 1e-3, 30'000'001, 3600.0);
  EXPECT_NE(long_run.find("the paced run would take (steps - 1) h / FACTOR = 1.5e+08 s, more than the limit of 1e+08 s"),
            std::string::npos)
      << long_run;
}

TEST(DeadlineRecord, CountsMissesAndTheLongestRunOfThem) {
  DeadlineRecord record;
  const long lateness_us[] = {-500, 200, 300, -100, 50, 60, 70, -10};
  for (size_t k = 0; k < 8; ++k) record.record(k, nanoseconds(lateness_us[k] * 1000));
  const LatenessSummary s = record.summary();
  EXPECT_EQ(s.steps, 8u);
  EXPECT_EQ(s.misses, 5u);
  EXPECT_EQ(s.longest_miss_run, 3u);
  EXPECT_EQ(record.current_miss_run(), 0u);
  // sorted (us): -500 -100 -10 50 60 70 200 300; nearest rank: p50 = 4th, p99 = 8th
  EXPECT_DOUBLE_EQ(s.p50_s, 50e-6);
  EXPECT_DOUBLE_EQ(s.p99_s, 300e-6);
  EXPECT_DOUBLE_EQ(s.max_s, 300e-6);
}

TEST(DeadlineRecord, AnEmptyRecordHasNoMisses) {
  const LatenessSummary s = DeadlineRecord{}.summary();
  EXPECT_EQ(s.steps, 0u);
  EXPECT_EQ(s.misses, 0u);
  EXPECT_EQ(s.max_s, 0.0);
}

TEST(OverrunPolicy, FailAfterNMisses) {
  RealtimeOptions options;
  options.factor = 1.0;
  parse_overrun_policy("fail:3", options);
  EXPECT_EQ(options.overrun, OverrunPolicy::kFail);
  EXPECT_EQ(options.max_misses, 3u);
  DeadlineRecord record;
  record.record(0, nanoseconds(1));
  record.record(1, nanoseconds(-1));
  record.record(2, nanoseconds(1));
  EXPECT_FALSE(record.must_fail(options));
  record.record(3, nanoseconds(1));
  EXPECT_TRUE(record.must_fail(options));
}

TEST(OverrunPolicy, ContinueNeverFails) {
  RealtimeOptions options;
  options.factor = 1.0;
  parse_overrun_policy("continue", options);
  DeadlineRecord record;
  for (int k = 0; k < 100; ++k) record.record(k, nanoseconds(1000));
  EXPECT_FALSE(record.must_fail(options));
  EXPECT_EQ(record.summary().longest_miss_run, 100u);
}

TEST(OverrunPolicy, BadTextIsNamed) {
  RealtimeOptions options;
  for (const char* bad : {"", "fail:", "fail:0", "fail:x", "stop", "fail:-1"}) {
    try {
      parse_overrun_policy(bad, options);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("'" + std::string(bad) + "'"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace resbed
