// DoublePendulumModel (6.77) and CompositePlantModel.
#include <gtest/gtest.h>

#include <memory>

#include "chapters/ch6/double_pendulum_model.hpp"
#include "plant/composite_plant_model.hpp"
#include "chapters/ch6/output_regressors.hpp"
#include "resbed/errors.hpp"

namespace resbed::ch6 {
namespace {

TEST(DoublePendulum, DerivativeAgainstHandValues) {
  // x = [0.1, 0.4, 0.3, −0.2], u = [0.5, −1]; values from (6.77) evaluated by hand
  // (python math): ÿ_1 = sin 0.1 − 0.5 + M3 (sin .4 cos .4 − sin .1 cos .1), ÿ_2 = sin .4 + 1 − M3 (…).
  Eigen::VectorXd x(4), u(2), xdot;
  x << 0.1, 0.4, 0.3, -0.2;
  u << 0.5, -1.0;
  const DoublePendulumModel f1(thesis_follower(1));  // M3 = 0.25
  f1.derivatives(0.0, x, u, Eigen::VectorXd(), xdot);
  EXPECT_DOUBLE_EQ(xdot[0], 0.3);
  EXPECT_DOUBLE_EQ(xdot[1], -0.2);
  EXPECT_NEAR(xdot[2], -0.3353307383401142, 1e-15);
  EXPECT_NEAR(xdot[3], 1.3245824972955929, 1e-15);
  const DoublePendulumModel f2(thesis_follower(2));  // M3 = 0.5
  f2.derivatives(0.0, x, u, Eigen::VectorXd(), xdot);
  EXPECT_NEAR(xdot[2], -0.27049489332705645, 1e-15);
  EXPECT_NEAR(xdot[3], 1.2597466522825351, 1e-15);
  DoublePendulumParams p;
  p.m1 = 1.3;
  p.m2 = -0.7;
  p.m3 = 0.4;
  DoublePendulumModel(p).derivatives(0.0, x, u, Eigen::VectorXd(), xdot);
  EXPECT_NEAR(xdot[2], 0.5835207936617689, 1e-15);
  EXPECT_NEAR(xdot[3], -0.2974935070196465, 1e-15);
}

TEST(DoublePendulum, ThesisFollowersAndSensor) {
  const DoublePendulumModel f3(thesis_follower(3));
  EXPECT_EQ(f3.params().m3, 0.3);
  EXPECT_EQ(f3.initial_state(), Eigen::Vector4d(0.0, 0.2, 0.0, 0.0));
  EXPECT_EQ(DoublePendulumModel(thesis_follower(2)).initial_state(), Eigen::Vector4d(0.6, 0.3, 0.0, 0.0));
  EXPECT_EQ(DoublePendulumModel(thesis_follower(1)).initial_state(), Eigen::Vector4d(0.1, 0.4, 0.0, 0.0));
  EXPECT_EQ(f3.sensor_ids(), std::vector<int>{3});
  EXPECT_EQ(f3.channel_sizes(3), std::vector<int>{2});
  Eigen::VectorXd x(4);
  x << 0.1, 0.2, 0.3, 0.4;
  EXPECT_EQ(f3.measure(0.0, x, 3, 0), Eigen::Vector2d(0.1, 0.2));
  EXPECT_THROW(f3.measure(0.0, x, 1, 0), Error);
  EXPECT_THROW(thesis_follower(4), Error);
}

TEST(DoublePendulum, RegressorsAreTheModelsNonlinearities) {
  // ẍ blocks of (6.1): M1 f_1 + M3 f_2 − M2 u reproduces (6.77).
  const DoublePendulumModel m(thesis_follower(1));
  const DoublePendulumRegressors reg;
  Eigen::VectorXd x(4), u(2), xdot;
  x << -0.7, 1.2, 0.0, 0.0;
  u << 0.3, 0.1;
  m.derivatives(0.0, x, u, Eigen::VectorXd(), xdot);
  std::vector<Eigen::VectorXd> f;
  reg.values(x.head(2), f);
  const Eigen::VectorXd rebuilt = 1.0 * f[0] + 0.25 * f[1];
  EXPECT_NEAR(rebuilt[2] - u[0], xdot[2], 1e-15);
  EXPECT_NEAR(rebuilt[3] - u[1], xdot[3], 1e-15);
  EXPECT_EQ(rebuilt.head(2), Eigen::Vector2d::Zero());  // f_{p,1} = 0
}

// The three followers of §6.5 as one composite plant (the plant kind's model).
TEST(DoublePendulum, ThreeFollowersAsOneCompositePlant) {
  std::vector<CompositePlantModel::Body> bodies;
  for (int i = 1; i <= 3; ++i)
    bodies.push_back({std::make_shared<DoublePendulumModel>(thesis_follower(i)), "f" + std::to_string(i), {{i, i}}});
  const CompositePlantModel c(bodies);
  EXPECT_EQ(c.state_size(), 12);
  EXPECT_EQ(c.input_size(), 6);
  EXPECT_EQ(c.sensor_ids(), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(c.state_names()[0], "f1.y1");
  EXPECT_EQ(c.state_names()[11], "f3.y2dot");
  Eigen::VectorXd x(12), u(6), xdot;
  x << 0.1, 0.4, 0.3, -0.2, 0.1, 0.4, 0.3, -0.2, 0.1, 0.4, 0.3, -0.2;
  u << 0.5, -1.0, 0.5, -1.0, 0.5, -1.0;
  c.derivatives(0.0, x, u, Eigen::VectorXd(), xdot);
  EXPECT_NEAR(xdot[2], -0.3353307383401142, 1e-15);  // follower 1 (M3 = 0.25), hand value above
  EXPECT_NEAR(xdot[6], -0.27049489332705645, 1e-15);  // follower 2 (M3 = 0.5)
  EXPECT_EQ(c.measure(0.0, x, 3, 0), Eigen::Vector2d(0.1, 0.4));
}

}  // namespace
}  // namespace resbed::ch6
