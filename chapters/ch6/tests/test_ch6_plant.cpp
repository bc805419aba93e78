// DoublePendulumModel (6.77) and CompositePlantModel.
#include <gtest/gtest.h>

#include <memory>

#include "chapters/ch6/composite_plant_model.hpp"
#include "chapters/ch6/double_pendulum_model.hpp"
#include "chapters/ch6/output_regressors.hpp"
#include "resbed/errors.hpp"

namespace resbed::ch6 {
namespace {

// A one-state body with noise: x' = −x + u + 2w, sensor 7 with two channels (x, 3x).
class ToyBody final : public PlantModel {
 public:
  int state_size() const override { return 1; }
  int input_size() const override { return 1; }
  int noise_size() const override { return 1; }
  std::vector<std::string> state_names() const override { return {"x"}; }
  Eigen::VectorXd initial_state() const override { return Eigen::VectorXd::Constant(1, 0.5); }
  void derivatives(double, const Eigen::VectorXd& x, const Eigen::VectorXd& u, const Eigen::VectorXd& w,
                   Eigen::VectorXd& xdot) const override {
    xdot = -x + u + 2.0 * w;
  }
  std::vector<int> sensor_ids() const override { return {7}; }
  std::vector<int> channel_sizes(int) const override { return {1, 1}; }
  Eigen::VectorXd measure(double, const Eigen::VectorXd& x, int, int channel) const override {
    return channel == 0 ? x : Eigen::VectorXd(3.0 * x);
  }
};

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

TEST(CompositePlant, StacksStatesInputsNoiseAndSensors) {
  std::vector<CompositePlantModel::Body> bodies;
  bodies.push_back({std::make_shared<DoublePendulumModel>(thesis_follower(1)), "f1", {{1, 1}}});
  bodies.push_back({std::make_shared<ToyBody>(), "toy", {{7, 9}}});
  bodies.push_back({std::make_shared<DoublePendulumModel>(thesis_follower(3)), "f3", {{3, 3}}});
  const CompositePlantModel c(bodies);
  EXPECT_EQ(c.state_size(), 9);
  EXPECT_EQ(c.input_size(), 5);
  EXPECT_EQ(c.noise_size(), 1);
  EXPECT_EQ(c.state_offset(1), 4);
  EXPECT_EQ(c.state_offset(2), 5);
  EXPECT_EQ(c.input_offset(2), 3);
  EXPECT_EQ(c.noise_offset(2), 1);
  EXPECT_EQ(c.input_channel(1).offset, 2);
  EXPECT_EQ(c.input_channel(1).size, 1);
  EXPECT_EQ(c.sensor_ids(), (std::vector<int>{1, 3, 9}));
  EXPECT_EQ(c.channel_sizes(9), (std::vector<int>{1, 1}));
  EXPECT_EQ(c.body_of_sensor(3), 2);
  const auto names = c.state_names();
  ASSERT_EQ(names.size(), 9u);
  EXPECT_EQ(names[0], "f1.y1");
  EXPECT_EQ(names[4], "toy.x");
  EXPECT_EQ(names[8], "f3.y2dot");
  Eigen::VectorXd x0(9);
  x0 << 0.1, 0.4, 0, 0, 0.5, 0, 0.2, 0, 0;
  EXPECT_EQ(c.initial_state(), x0);

  Eigen::VectorXd x(9), u(5), w(1), xdot;
  x << 0.1, 0.4, 0.3, -0.2, 2.0, 0.1, 0.4, 0.3, -0.2;
  u << 0.5, -1.0, 0.25, 0.5, -1.0;
  w << -0.5;
  c.derivatives(1.0, x, u, w, xdot);
  EXPECT_NEAR(xdot[2], -0.3353307383401142, 1e-15);  // follower 1 (M3 = 0.25)
  EXPECT_NEAR(xdot[4], -2.0 + 0.25 - 1.0, 1e-15);    // toy body: −x + u + 2w
  Eigen::VectorXd part;
  DoublePendulumModel(thesis_follower(3)).derivatives(1.0, x.tail(4), u.tail(2), Eigen::VectorXd(), part);
  EXPECT_EQ(xdot.tail(4), part);
  EXPECT_EQ(c.measure(0.0, x, 9, 1), Eigen::VectorXd::Constant(1, 6.0));
  EXPECT_EQ(c.measure(0.0, x, 3, 0), Eigen::Vector2d(0.1, 0.4));
  EXPECT_THROW(c.measure(0.0, x, 2, 0), Error);
  EXPECT_THROW(c.derivatives(0.0, x, Eigen::VectorXd::Zero(4), w, xdot), Error);
}

TEST(CompositePlant, RejectsBadMappings) {
  auto p1 = std::make_shared<DoublePendulumModel>(thesis_follower(1));
  EXPECT_THROW(CompositePlantModel({}), Error);
  EXPECT_THROW(CompositePlantModel({{p1, "a", {}}}), Error);                        // unmapped sensor
  EXPECT_THROW(CompositePlantModel({{p1, "a", {{2, 2}}}}), Error);                  // wrong body sensor
  EXPECT_THROW(CompositePlantModel({{p1, "a", {{1, 1}}}, {p1, "b", {{1, 1}}}}), Error);  // agent id twice
  EXPECT_THROW(CompositePlantModel({{p1, "a", {{1, 1}}}, {p1, "a", {{1, 2}}}}), Error);  // label twice
  EXPECT_THROW(CompositePlantModel({{nullptr, "a", {}}}), Error);
}

}  // namespace
}  // namespace resbed::ch6
