// The chapter-5 agent: its input in both control modes and its records.
#include <gtest/gtest.h>

#include <cmath>

#include "chapters/ch5/secure_arm_agent.hpp"
#include "resbed/errors.hpp"

namespace resbed::ch5 {
namespace {

TEST(SecureArmAgent, OpenLoopInputOfTheSimulationStudy) {
  SecureArmAgent agent(RobotArmParameters{}, SecureArmAgentConfig{});
  const double h = 1e-4;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * h;
    agent.update(t, Eigen::Vector4d(0.6, 5.6, 0.6, 5.6));
    EXPECT_DOUBLE_EQ(agent.actuation(), 0.004 * std::sin(t));  // u = 0.004 sin t
    ASSERT_EQ(agent.record().size(), 5);
    EXPECT_DOUBLE_EQ(agent.record()(2), agent.actuation());
    EXPECT_DOUBLE_EQ(agent.record()(3), agent.estimator().y_eta());
    EXPECT_DOUBLE_EQ(agent.record()(4), 0.0);
    agent.advance();
  }
  EXPECT_EQ(SecureArmAgent::record_names().size(), 5u);
  EXPECT_EQ(agent.internals().size(), static_cast<Eigen::Index>(SecureArmAgent::internal_names().size()));
  EXPECT_DOUBLE_EQ(agent.internals()(4), agent.estimator().mode());
}

TEST(SecureArmAgent, BacksteppingComputesUFromTheEstimate) {
  RobotArmParameters arm;
  SecureArmAgentConfig c;
  c.law = ControlLaw::kBackstepping;
  SecureArmAgent agent(arm, c);
  const ChainFormSystem sys = robot_arm_chain_form(arm);
  const BacksteppingController reference(sys, agent.estimator().design(), c.gains, c.desired);
  const double h = 1e-4;
  for (int k = 0; k < 500; ++k) {
    const double t = k * h;
    agent.update(t, Eigen::Vector4d::Constant(0.2));
    const HighGainKFilters& f = agent.estimator().filters();
    EXPECT_DOUBLE_EQ(agent.actuation(), reference.evaluate(t, f.xi1(), f.xi2(), f.xi3(), 0.2).u);
    EXPECT_DOUBLE_EQ(agent.record()(4), 0.5 * std::sin(t));
    agent.advance();
  }
}

TEST(SecureArmAgent, Preconditions) {
  RobotArmParameters arm;
  SecureArmAgentConfig c;
  c.estimator.sensors = 3;
  EXPECT_THROW(SecureArmAgent(arm, c), Error);
  SecureArmAgent agent(arm, SecureArmAgentConfig{});
  EXPECT_THROW(agent.advance(), Error);  // advance before update
  EXPECT_THROW(agent.update(0.0, Eigen::Vector3d::Zero()), Error);
}

}  // namespace
}  // namespace resbed::ch5
