// The robot arm (5.4) against hand-computed derivatives and its chain form (5.1).
#include <gtest/gtest.h>

#include <cmath>

#include "chapters/ch5/robot_arm_model.hpp"
#include "resbed/errors.hpp"

namespace resbed::ch5 {
namespace {

// m g phi / J = 0.08 * 9.8 * 0.055 / 8.5e-5 = 0.04312 / 8.5e-5.
constexpr double kGravity = 0.04312 / 8.5e-5;  // 507.294117647... 1/s^2

TEST(RobotArmModel, DerivativePerUnitInertia) {
  RobotArmParameters p;  // section 5.5 constants, gamma / J = w
  const RobotArmModel model(p);
  Eigen::VectorXd x(2), u(1), w(1), xdot;
  x << 0.6, -0.3;
  u << 0.004;
  w << 0.05;
  model.derivatives(0.0, x, u, w, xdot);
  ASSERT_EQ(xdot.size(), 2);
  EXPECT_DOUBLE_EQ(xdot(0), -0.3);
  // x2' = -507.294 sin(0.6) + 0.004 / 8.5e-5 - 0.05 = -286.4398 + 47.0588 - 0.05.
  const double expected = -kGravity * 0.5646424733950354 + 0.004 / 8.5e-5 - 0.05;
  EXPECT_NEAR(xdot(1), expected, 1e-11);
  EXPECT_NEAR(xdot(1), -239.430982, 1e-5);
}

TEST(RobotArmModel, DerivativeTorque) {
  RobotArmParameters p;
  p.disturbance_scale = DisturbanceScale::kTorque;  // gamma = w [N m]
  const RobotArmModel model(p);
  Eigen::VectorXd x(2), u(1), w(1), xdot;
  x << -1.2, 2.0;
  u << -0.01;
  w << 0.1;
  model.derivatives(3.0, x, u, w, xdot);
  // x2' = -507.294 sin(-1.2) + (-0.01 - 0.1) / 8.5e-5 = 472.8179 - 1294.1176.
  EXPECT_NEAR(xdot(1), -kGravity * -0.9320390859672263 + (-0.11) / 8.5e-5, 1e-10);
  EXPECT_NEAR(xdot(1), -821.299701, 1e-5);
  EXPECT_DOUBLE_EQ(model.disturbance_torque(0.1), 0.1);
}

TEST(RobotArmModel, FourEncodersOfOneChannelEach) {
  const RobotArmModel model(RobotArmParameters{});
  EXPECT_EQ(model.sensor_ids(), std::vector<int>{1});
  EXPECT_EQ(model.channel_sizes(1), (std::vector<int>{1, 1, 1, 1}));
  Eigen::VectorXd x(2);
  x << 0.25, 7.0;
  for (int c = 0; c < 4; ++c) {
    const Eigen::VectorXd y = model.measure(0.0, x, 1, c);
    ASSERT_EQ(y.size(), 1);
    EXPECT_DOUBLE_EQ(y(0), 0.25);  // C_i = [1 0]
  }
  EXPECT_THROW(model.measure(0.0, x, 1, 4), Error);
  EXPECT_THROW(model.channel_sizes(2), Error);
  EXPECT_EQ(model.initial_state(), Eigen::VectorXd(Eigen::Vector2d(0.6, 0.0)));
}

TEST(RobotArmModel, ChainFormAndDisturbanceScale) {
  RobotArmParameters p;
  const ChainFormSystem s = robot_arm_chain_form(p);
  EXPECT_EQ(s.n, 2);
  EXPECT_DOUBLE_EQ(s.bbar, 1.0 / 8.5e-5);
  EXPECT_NEAR(s.bbar * s.dbar, 0.1, 1e-15);  // |gamma / J| <= 0.1
  const Eigen::VectorXd v = s.varphi(0.6);
  EXPECT_DOUBLE_EQ(v(0), 0.0);
  EXPECT_NEAR(v(1), -kGravity * 0.5646424733950354, 1e-11);
  EXPECT_NEAR(s.varphi_lipschitz(1), kGravity, 1e-10);
  p.disturbance_scale = DisturbanceScale::kTorque;
  const ChainFormSystem t = robot_arm_chain_form(p);
  EXPECT_NEAR(t.bbar * t.dbar, 0.1 / 8.5e-5, 1e-9);  // 1176.47 rad/s^2
  EXPECT_DOUBLE_EQ(p.disturbance_acceleration_bound(), 0.1 / 8.5e-5);
}

TEST(RobotArmModel, Preconditions) {
  RobotArmParameters p;
  p.J = 0.0;
  EXPECT_THROW(RobotArmModel{p}, Error);
  const RobotArmModel model(RobotArmParameters{});
  Eigen::VectorXd x(2), u(2), w(1), xdot;
  x.setZero();
  u.setZero();
  w.setZero();
  EXPECT_THROW(model.derivatives(0.0, x, u, w, xdot), Error);
  EXPECT_EQ(kDisturbanceScales.value("torque"), DisturbanceScale::kTorque);
  EXPECT_THROW(kDisturbanceScales.value("Nm"), Error);
}

}  // namespace
}  // namespace resbed::ch5
