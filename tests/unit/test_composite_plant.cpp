// CompositePlantModel (plant/composite_plant_model.hpp): N independent bodies
// stacked into one PlantModel, checked against the bodies evaluated alone.
#include <gtest/gtest.h>

#include <memory>

#include "plant/composite_plant_model.hpp"
#include "resbed/errors.hpp"

namespace resbed {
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

// A two-state, two-input body without noise: p' = v, v' = −p + u_0 − 2 u_1 + t,
// sensor `id` with one channel (p) of size 1 and one (p, v) of size 2.
class Oscillator final : public PlantModel {
 public:
  Oscillator(int id, double p0) : id_(id), p0_(p0) {}
  int state_size() const override { return 2; }
  int input_size() const override { return 2; }
  int noise_size() const override { return 0; }
  std::vector<std::string> state_names() const override { return {"p", "v"}; }
  Eigen::VectorXd initial_state() const override { return Eigen::Vector2d(p0_, 0.0); }
  void derivatives(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, const Eigen::VectorXd&,
                   Eigen::VectorXd& xdot) const override {
    xdot.resize(2);
    xdot << x[1], -x[0] + u[0] - 2.0 * u[1] + t;
  }
  std::vector<int> sensor_ids() const override { return {id_}; }
  std::vector<int> channel_sizes(int s) const override {
    if (s != id_) throw Error("Oscillator: no sensor " + std::to_string(s));
    return {1, 2};
  }
  Eigen::VectorXd measure(double, const Eigen::VectorXd& x, int s, int channel) const override {
    if (s != id_) throw Error("Oscillator: no sensor " + std::to_string(s));
    return channel == 0 ? Eigen::VectorXd(x.head(1)) : x;
  }

 private:
  int id_;
  double p0_;
};

TEST(CompositePlant, StacksStatesInputsNoiseAndSensors) {
  std::vector<CompositePlantModel::Body> bodies;
  bodies.push_back({std::make_shared<Oscillator>(1, 0.1), "a", {{1, 1}}});
  bodies.push_back({std::make_shared<ToyBody>(), "toy", {{7, 9}}});
  bodies.push_back({std::make_shared<Oscillator>(1, -0.3), "b", {{1, 3}}});
  const CompositePlantModel c(bodies);
  EXPECT_EQ(c.state_size(), 5);
  EXPECT_EQ(c.input_size(), 5);
  EXPECT_EQ(c.noise_size(), 1);
  EXPECT_EQ(c.body_count(), 3);
  EXPECT_EQ(c.state_offset(1), 2);
  EXPECT_EQ(c.state_offset(2), 3);
  EXPECT_EQ(c.input_offset(2), 3);
  EXPECT_EQ(c.noise_offset(2), 1);
  EXPECT_EQ(c.input_channel(1).offset, 2);
  EXPECT_EQ(c.input_channel(1).size, 1);
  EXPECT_EQ(c.input_channel(2).offset, 3);
  EXPECT_EQ(c.input_channel(2).size, 2);
  EXPECT_EQ(c.sensor_ids(), (std::vector<int>{1, 3, 9}));
  EXPECT_EQ(c.channel_sizes(9), (std::vector<int>{1, 1}));
  EXPECT_EQ(c.channel_sizes(3), (std::vector<int>{1, 2}));
  EXPECT_EQ(c.body_of_sensor(3), 2);
  const auto names = c.state_names();
  ASSERT_EQ(names.size(), 5u);
  EXPECT_EQ(names[0], "a.p");
  EXPECT_EQ(names[2], "toy.x");
  EXPECT_EQ(names[4], "b.v");
  Eigen::VectorXd x0(5);
  x0 << 0.1, 0, 0.5, -0.3, 0;
  EXPECT_EQ(c.initial_state(), x0);

  Eigen::VectorXd x(5), u(5), w(1), xdot;
  x << 0.1, 0.4, 2.0, -0.2, 0.7;
  u << 0.5, -1.0, 0.25, 0.5, -1.0;
  w << -0.5;
  c.derivatives(1.5, x, u, w, xdot);
  // Hand values: body a: [0.4, −0.1 + 0.5 + 2 + 1.5]; toy: −2 + 0.25 − 1; body b: [0.7, 0.2 + 0.5 + 2 + 1.5].
  EXPECT_DOUBLE_EQ(xdot[0], 0.4);
  EXPECT_DOUBLE_EQ(xdot[1], 3.9);
  EXPECT_DOUBLE_EQ(xdot[2], -2.75);
  EXPECT_DOUBLE_EQ(xdot[3], 0.7);
  EXPECT_DOUBLE_EQ(xdot[4], 4.2);
  EXPECT_EQ(c.measure(0.0, x, 9, 1), Eigen::VectorXd::Constant(1, 6.0));
  EXPECT_EQ(c.measure(0.0, x, 3, 1), Eigen::Vector2d(-0.2, 0.7));
  EXPECT_EQ(c.measure(0.0, x, 1, 0), Eigen::VectorXd::Constant(1, 0.1));
  EXPECT_THROW(c.measure(0.0, x, 2, 0), Error);
  EXPECT_THROW(c.derivatives(0.0, x, Eigen::VectorXd::Zero(4), w, xdot), Error);
}

TEST(CompositePlant, RejectsBadMappings) {
  auto p1 = std::make_shared<Oscillator>(1, 0.0);
  EXPECT_THROW(CompositePlantModel({}), Error);
  EXPECT_THROW(CompositePlantModel({{p1, "a", {}}}), Error);                            // unmapped sensor
  EXPECT_THROW(CompositePlantModel({{p1, "a", {{2, 2}}}}), Error);                      // wrong body sensor
  EXPECT_THROW(CompositePlantModel({{p1, "a", {{1, 1}}}, {p1, "b", {{1, 1}}}}), Error);  // agent id twice
  EXPECT_THROW(CompositePlantModel({{p1, "a", {{1, 1}}}, {p1, "a", {{1, 2}}}}), Error);  // label twice
  EXPECT_THROW(CompositePlantModel({{nullptr, "a", {}}}), Error);
}

}  // namespace
}  // namespace resbed
