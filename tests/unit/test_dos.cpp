// DosSchedule: half-open windows, step-index decisions robust to rounding.
#include <gtest/gtest.h>

#include <cmath>

#include "resbed/dos_schedule.hpp"
#include "resbed/errors.hpp"

namespace resbed {
namespace {

// The DoS intervals H_j of section 4.6.
std::vector<std::pair<double, double>> thesis_dos() {
  return {{1.54, 2.49}, {4.97, 5.88}, {6.69, 7.98}, {8.05, 8.25}, {8.58, 9.09},
                        {10.48, 10.86}, {11.16, 12.97}, {14.51, 15.24}, {15.38, 15.60},
                        {17.20, 17.74}, {19.16, 22.38}, {23.69, 23.73}, {24.59, 25.47},
                        {25.59, 26.22}, {26.65, 29.27}};
}

TEST(DosSchedule, HalfOpenInTime) {
  const DosSchedule s({{1.0, 2.0}, {3.0, 3.5}});
  EXPECT_FALSE(s.active(0.999));
  EXPECT_TRUE(s.active(1.0));
  EXPECT_TRUE(s.active(1.999));
  EXPECT_FALSE(s.active(2.0));
  EXPECT_TRUE(s.active(3.25));
  EXPECT_FALSE(s.active(3.5));
  EXPECT_FALSE(DosSchedule().active(1.0));
}

TEST(DosSchedule, StepIndexAtOneMillisecond) {
  const DosSchedule s(thesis_dos());
  const double h = 1e-3;
  // [1.54, 2.49): steps 1540..2489 exactly, whatever 1540 * 1e-3 rounds to.
  EXPECT_FALSE(s.active_at_step(1539, h));
  EXPECT_TRUE(s.active_at_step(1540, h));
  EXPECT_TRUE(s.active_at_step(2489, h));
  EXPECT_FALSE(s.active_at_step(2490, h));
  // Short window [23.69, 23.73): 40 steps.
  int count = 0;
  for (uint32_t k = 23000; k < 24000; ++k) count += s.active_at_step(k, h) ? 1 : 0;
  EXPECT_EQ(count, 40);
  // Total attacked steps = sum of lengths / h (every end point on the grid).
  double total = 0.0;
  for (const auto& [a, b] : s.windows()) total += b - a;
  int attacked = 0;
  for (uint32_t k = 0; k <= 30000; ++k) attacked += s.active_at_step(k, h) ? 1 : 0;
  EXPECT_EQ(attacked, static_cast<int>(std::lround(total / h)));
}

TEST(DosSchedule, RoundingOfEndPoints) {
  // 0.1 + 0.2 != 0.3 in binary; with h = 0.1, step 3 is the end of [0.1, 0.1 + 0.2).
  const DosSchedule s({{0.1, 0.1 + 0.2}});
  EXPECT_FALSE(s.active_at_step(0, 0.1));
  EXPECT_TRUE(s.active_at_step(1, 0.1));
  EXPECT_TRUE(s.active_at_step(2, 0.1));
  EXPECT_FALSE(s.active_at_step(3, 0.1));
}

TEST(DosSchedule, WindowsSortedAndValidated) {
  const DosSchedule s({{5.0, 6.0}, {1.0, 2.0}});
  ASSERT_EQ(s.windows().size(), 2u);
  EXPECT_EQ(s.windows()[0], std::make_pair(1.0, 2.0));
  EXPECT_THROW(DosSchedule({{2.0, 1.0}}), Error);
  EXPECT_THROW(DosSchedule({{1.0, 1.0}}), Error);
  EXPECT_THROW(s.active_at_step(1, 0.0), Error);
}

}  // namespace
}  // namespace resbed
