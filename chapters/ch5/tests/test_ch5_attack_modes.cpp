// The attack modes of section 5.3: enumeration, (5.5) and (5.6).
#include <gtest/gtest.h>

#include "chapters/ch5/attack_modes.hpp"
#include "resbed/errors.hpp"

namespace resbed::ch5 {
namespace {

using Sets = std::vector<std::vector<int>>;

Sets all_excluded(const AttackModes& m) {
  Sets out;
  for (int eta = 1; eta <= m.count(); ++eta) out.push_back(m.excluded(eta));
  return out;
}

TEST(AttackModes, FourChooseTwoLexicographic) {
  const AttackModes m(4, 2);
  EXPECT_EQ(m.count(), 6);
  EXPECT_EQ(all_excluded(m), (Sets{{1, 2}, {1, 3}, {1, 4}, {2, 3}, {2, 4}, {3, 4}}));
  // a = [0 5 0 5] is removed by S_5 = {2, 4}: four switchings from eta = 1.
  EXPECT_EQ(m.find({4, 2}), 5);
  EXPECT_EQ(m.kept(5), (std::vector<int>{1, 3}));
  EXPECT_EQ(m.selection(5), Eigen::Vector4d(1, 0, 1, 0));
}

TEST(AttackModes, Colexicographic) {
  const AttackModes m(4, 2, ModeOrder::kColexicographic);
  EXPECT_EQ(all_excluded(m), (Sets{{1, 2}, {1, 3}, {2, 3}, {1, 4}, {2, 4}, {3, 4}}));
}

TEST(AttackModes, OtherSizes) {
  EXPECT_EQ(all_excluded(AttackModes(4, 3)), (Sets{{1, 2, 3}, {1, 2, 4}, {1, 3, 4}, {2, 3, 4}}));
  EXPECT_EQ(all_excluded(AttackModes(4, 1)), (Sets{{1}, {2}, {3}, {4}}));
  const AttackModes none(4, 0);
  EXPECT_EQ(none.count(), 1);
  EXPECT_TRUE(none.excluded(1).empty());
  EXPECT_EQ(AttackModes(7, 3).count(), 35);
  EXPECT_EQ(binomial(10, 4), 210);
}

TEST(AttackModes, SwitchingIndexCycles) {
  // (5.5): eta = mod(q - 1, C) + 1 on [t_{q-1}, t_q).
  const AttackModes m(4, 2);
  const std::vector<int> expected{1, 2, 3, 4, 5, 6, 1, 2, 3, 4, 5, 6, 1};
  for (int q = 1; q <= 13; ++q) EXPECT_EQ(m.index_for(q), expected[static_cast<size_t>(q - 1)]) << q;
  EXPECT_THROW(m.index_for(0), Error);
}

TEST(AttackModes, SwitchedMeasurement) {
  // x1 = 1, a = [0 5 0 5]: y = [1 6 1 6].
  const AttackModes m(4, 2);
  const Eigen::Vector4d y(1, 6, 1, 6);
  EXPECT_DOUBLE_EQ(m.switched_measurement(y, 1), 3.5);  // keeps 3, 4
  EXPECT_DOUBLE_EQ(m.switched_measurement(y, 2), 6.0);  // keeps 2, 4
  EXPECT_DOUBLE_EQ(m.switched_measurement(y, 3), 3.5);  // keeps 2, 3
  EXPECT_DOUBLE_EQ(m.switched_measurement(y, 4), 3.5);  // keeps 1, 4
  EXPECT_DOUBLE_EQ(m.switched_measurement(y, 5), 1.0);  // keeps 1, 3: y_eta = x1
  EXPECT_DOUBLE_EQ(m.switched_measurement(y, 6), 3.5);  // keeps 1, 2
  EXPECT_DOUBLE_EQ(AttackModes(4, 0).switched_measurement(y, 1), 3.5);  // all four averaged
  EXPECT_DOUBLE_EQ(AttackModes(4, 3).switched_measurement(y, 2), 1.0);  // keeps 3 only
}

TEST(AttackModes, ExplicitOrderAndPreconditions) {
  const AttackModes m(4, 2, Sets{{3, 4}, {2, 3}, {1, 2}, {4, 2}, {1, 3}, {1, 4}});
  EXPECT_EQ(m.find({2, 4}), 4);
  EXPECT_EQ(m.excluded(4), (std::vector<int>{2, 4}));
  EXPECT_THROW(AttackModes(4, 2, Sets{{1, 2}, {1, 3}}), Error);                                  // incomplete
  EXPECT_THROW(AttackModes(4, 2, Sets{{1, 2}, {2, 1}, {1, 4}, {2, 3}, {2, 4}, {3, 4}}), Error);  // repeated
  EXPECT_THROW(AttackModes(4, 2, Sets{{1, 5}, {1, 3}, {1, 4}, {2, 3}, {2, 4}, {3, 4}}), Error);  // range
  EXPECT_THROW(AttackModes(4, 4), Error);  // s <= l - 1
  EXPECT_THROW(AttackModes(4, -1), Error);
  EXPECT_THROW(m.excluded(7), Error);
  EXPECT_THROW(m.switched_measurement(Eigen::Vector3d(1, 2, 3), 1), Error);
}

}  // namespace
}  // namespace resbed::ch5
