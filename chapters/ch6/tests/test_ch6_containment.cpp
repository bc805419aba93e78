// The graph and r of (6.10), the hull Z(t) of (6.7), the event rule
// (6.13)-(6.14) with Lemma 6.3.1's bound, and the fault model (6.3) as the
// scenario's attacks apply it (samples and continuous form).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "attacker/attack.hpp"
#include "resbed/attack.hpp"
#include "chapters/ch6/containment_graph.hpp"
#include "chapters/ch6/containment_metrics.hpp"
#include "chapters/ch6/event_trigger.hpp"
#include "resbed/errors.hpp"
#include "resbed/scenario.hpp"

namespace resbed::ch6 {
namespace {

TEST(ContainmentGraph, ThesisLaplacianBlocks) {
  const ContainmentGraph g = ContainmentGraph::thesis_section_6_5();
  Eigen::Matrix3d l1, l2;
  l1 << 2, -1, 0, -1, 3, -1, 0, -1, 3;
  l2 << -1, 0, 0, 0, -1, 0, -1, 0, -1;
  EXPECT_TRUE(g.l1().isApprox(l1, 0.0)) << g.l1();
  EXPECT_TRUE(g.l2().isApprox(l2, 0.0)) << g.l2();
  EXPECT_EQ(g.in_neighbours(1), (std::vector<int>{2, 4}));
  EXPECT_EQ(g.in_neighbours(2), (std::vector<int>{1, 3, 5}));
  EXPECT_EQ(g.in_neighbours(3), (std::vector<int>{2, 4, 6}));
  EXPECT_EQ(g.out_neighbours(4), (std::vector<int>{1, 3}));
  EXPECT_EQ(g.out_neighbours(2), (std::vector<int>{1, 3}));
  EXPECT_TRUE(g.in_neighbours(5).empty());
}

TEST(ContainmentGraph, WeightsByHandAndRowSums) {
  // L1⁻¹ = [[8,3,1],[3,6,2],[1,2,5]] / 13, so −L1⁻¹L2 = [[9,3,1],[5,6,2],[6,2,5]] / 13.
  const Eigen::MatrixXd w = ContainmentGraph::thesis_section_6_5().containment_weights();
  Eigen::Matrix3d hand;
  hand << 9, 3, 1, 5, 6, 2, 6, 2, 5;
  hand /= 13.0;
  EXPECT_LT((w - hand).cwiseAbs().maxCoeff(), 1e-15);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(w.row(i).sum(), 1.0, 1e-15);
  EXPECT_GE(w.minCoeff(), 0.0);
}

TEST(ContainmentGraph, RowSumsOneOnOtherGraphsReachedByLeaders) {
  // A chain 1 <- 2 <- 3 <- leader 5, and follower 1 also hears leader 4.
  const ContainmentGraph chain = ContainmentGraph::from_edges(3, 2, {{1, 2}, {2, 3}, {3, 5}, {1, 4}});
  const Eigen::MatrixXd w = chain.containment_weights();
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(w.row(i).sum(), 1.0, 1e-14);
  EXPECT_GE(w.minCoeff(), -1e-15);
  // Follower 3 hears only leader 5: r_3 = y_5.
  EXPECT_NEAR(w(2, 1), 1.0, 1e-14);
}

TEST(ContainmentGraph, ReferenceIsKroneckerProduct) {
  const Eigen::MatrixXd w = ContainmentGraph::thesis_section_6_5().containment_weights();
  Eigen::VectorXd y(6);
  y << 1, 2, -1, 0.5, 0.3, -2;  // y_4, y_5, y_6
  const Eigen::VectorXd r = containment_reference(w, y, 2);
  // r_1 = (9 y_4 + 3 y_5 + y_6)/13
  EXPECT_NEAR(r[0], (9 * 1 + 3 * -1 + 1 * 0.3) / 13.0, 1e-15);
  EXPECT_NEAR(r[1], (9 * 2 + 3 * 0.5 + 1 * -2) / 13.0, 1e-15);
  EXPECT_NEAR(r[5], (6 * 2 + 2 * 0.5 + 5 * -2) / 13.0, 1e-15);
  // Kronecker form
  Eigen::MatrixXd kron = Eigen::MatrixXd::Zero(6, 6);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) kron.block(2 * i, 2 * j, 2, 2) = w(i, j) * Eigen::Matrix2d::Identity();
  EXPECT_LT((kron * y - r).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_THROW(containment_reference(w, Eigen::VectorXd::Zero(5), 2), Error);
}

TEST(ContainmentGraph, RejectsFollowerUnreachedByLeaders) {
  EXPECT_THROW(ContainmentGraph::from_edges(2, 1, {{1, 3}}), Error);          // follower 2 isolated
  EXPECT_THROW(ContainmentGraph::from_edges(2, 1, {{1, 3}, {3, 1}, {2, 1}}), Error);  // leader with in-neighbour
}

TEST(ConvexHull, SquareAndDistances) {
  const auto hull = convex_hull({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {0.5, 0}});
  ASSERT_EQ(hull.size(), 4u);
  EXPECT_TRUE(in_convex_hull(hull, {0.2, 0.9}));
  EXPECT_TRUE(in_convex_hull(hull, {1.0, 0.3}));  // on the boundary
  EXPECT_FALSE(in_convex_hull(hull, {1.01, 0.3}));
  EXPECT_NEAR(distance_to_hull(hull, {2.0, 0.5}), 1.0, 1e-15);
  EXPECT_NEAR(distance_to_hull(hull, {2.0, 2.0}), std::sqrt(2.0), 1e-15);
  EXPECT_EQ(distance_to_hull(hull, {0.5, 0.5}), 0.0);
}

TEST(ConvexHull, DegenerateHulls) {
  const auto point = convex_hull({{0, 0}, {0, 0}, {0, 0}});
  ASSERT_EQ(point.size(), 1u);
  EXPECT_TRUE(in_convex_hull(point, {0, 0}));
  EXPECT_FALSE(in_convex_hull(point, {1e-6, 0}));
  const auto segment = convex_hull({{0, 0}, {1, 1}, {2, 2}});
  ASSERT_EQ(segment.size(), 2u);
  EXPECT_TRUE(in_convex_hull(segment, {1.5, 1.5}, 1e-12));
  EXPECT_NEAR(distance_to_hull(segment, {1, 0}), std::sqrt(0.5), 1e-15);
}

TEST(ConvexHull, ReferenceLiesInLeadersHull) {
  // r_i is a convex combination of the leaders (row sums 1, W >= 0).
  const Eigen::MatrixXd w = ContainmentGraph::thesis_section_6_5().containment_weights();
  Eigen::VectorXd y(6);
  y << 0.9, -0.2, 1.4, 0.6, -0.3, 1.1;
  const Eigen::VectorXd r = containment_reference(w, y, 2);
  const auto hull = convex_hull({y.segment<2>(0), y.segment<2>(2), y.segment<2>(4)});
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(in_convex_hull(hull, r.segment<2>(2 * i), 1e-12)) << i;
}

TEST(EventTrigger, FiresWhenGapReachesThreshold) {
  EventTrigger trig(0.05, 1.0, EventTrigger::Mode::kEvent);  // threshold 0.05
  Eigen::VectorXd rate(2);
  rate << 0.012, 0.0;
  std::vector<int> events;
  for (int k = 0; k <= 12; ++k) {
    Eigen::VectorXd psi(2);
    psi << 0.012 * k, 1.0;
    if (trig.decide(k * 0.1, psi, rate)) events.push_back(k);
  }
  EXPECT_EQ(events, (std::vector<int>{0, 5, 10}));  // gaps 0.048 < 0.05 <= 0.06
  EXPECT_EQ(trig.events(), 3);
  EXPECT_EQ(trig.decisions(), 13);
  EXPECT_NEAR(trig.min_inter_event(), 0.5, 1e-12);
  EXPECT_NEAR(trig.transmitted()[0], 0.12, 1e-15);
  EXPECT_NEAR(trig.iota_estimate(), 2 * 0.06 * 0.012, 1e-15);  // max |2 ψ̄ᵀψ̇|, at the events
}

TEST(EventTrigger, ContinuousModeSendsEveryStep) {
  EventTrigger trig(0.05, 1.0, EventTrigger::Mode::kContinuous);
  const Eigen::VectorXd psi = Eigen::VectorXd::Zero(2);
  for (int k = 0; k < 7; ++k) EXPECT_TRUE(trig.decide(k * 0.001, psi, psi));
  EXPECT_EQ(trig.events(), 7);
  EXPECT_NEAR(trig.min_inter_event(), 0.001, 1e-15);
}

TEST(EventTrigger, LemmaBound) {
  EXPECT_NEAR(inter_event_lower_bound(0.05, 1.0, 0.1), 0.025, 1e-15);  // λ²/(σ²ι)
  EXPECT_NEAR(inter_event_lower_bound(0.05, 2.0, 0.1), 0.00625, 1e-15);
  EXPECT_EQ(inter_event_lower_bound(0.05, 1.0, 0.0), std::numeric_limits<double>::infinity());
  EXPECT_THROW(EventTrigger(0.0, 1.0, EventTrigger::Mode::kEvent), Error);
}

/// u as the actuator of follower i applies it at t: the scenario's own
/// actuator_fault attacks, as the middlebox (samples) and the reference
/// (continuous form) apply them.
struct Applied {
  Eigen::VectorXd sampled, continuous;
};
Applied applied(const Scenario& sc, int follower, double t, const Eigen::Vector2d& u) {
  const AttackContext ctx{sc.step, sc.duration, sc.seed};
  AttackPipeline pipeline(sc);
  LinkSample sample;
  sample.link = LinkId{LinkKind::kActuation, follower, 0, follower - 1};
  sample.channel = follower - 1;
  sample.step = static_cast<uint32_t>(std::lround(t / sc.step));
  sample.time = t;
  sample.values = {u[0], u[1]};
  pipeline.process(sample);
  Applied out;
  out.sampled = Eigen::Map<const Eigen::VectorXd>(sample.values.data(), 2);
  out.continuous = u;
  Eigen::VectorXd scale;
  for (const AttackSpec& spec : sc.attacks) {
    const auto form = make_continuous_attack(spec, ctx);
    if (form->targets(sample.link, -1) && form->active_at(t)) form->apply_to_signal(t, out.continuous, scale);
  }
  return out;
}

TEST(ActuatorFaults, TheScenarioAppliesSection65ElementwiseInBothForms) {
  const Scenario sc = load_scenario(std::string(RESBED_SOURCE_DIR) + "/scenarios/ch6_containment.yaml");
  const Eigen::Vector2d u(2.0, -3.0);
  struct Case {
    int follower;
    double t;
    Eigen::Vector2d expected;
  };
  const std::vector<Case> cases{{1, 0.999, u},
                                {1, 1.0, Eigen::Vector2d(-2.0, -3.0)},                 // δ̄_{1,1} = −1 from T_{1,1} = 1 s
                                {1, 5.0, Eigen::Vector2d(-2.0, -3.0 * 0.7)},           // δ̄_{1,2} = 0.7 from 5 s
                                {2, 9.999, u},
                                {2, 10.0, Eigen::Vector2d(2.0 * 0.3, -3.0)},           // actuator 2 of follower 2 never faults
                                {3, 2.0, Eigen::Vector2d(-2.0, -3.0)},
                                {3, 20.0, Eigen::Vector2d(-2.0, -3.0 * 0.5)}};
  for (const Case& c : cases) {
    const Applied a = applied(sc, c.follower, c.t, u);
    EXPECT_TRUE(a.sampled.isApprox(c.expected, 1e-15)) << "follower " << c.follower << " t " << c.t << ": " << a.sampled.transpose();
    EXPECT_TRUE(a.continuous.isApprox(c.expected, 1e-15)) << "follower " << c.follower << " t " << c.t;
  }
  // k h rounding: step 1000 of h = 1e-3 is the fault instant 1 s.
  EXPECT_EQ(applied(sc, 1, 1000 * 1e-3, u).sampled[0], -2.0);
}

}  // namespace
}  // namespace resbed::ch6
