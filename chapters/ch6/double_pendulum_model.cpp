#include "chapters/ch6/double_pendulum_model.hpp"

#include <cmath>

#include "resbed/errors.hpp"

namespace resbed::ch6 {

DoublePendulumParams thesis_follower(int follower) {
  DoublePendulumParams p;
  p.sensor = follower;
  switch (follower) {
    case 1: p.m3 = 0.25; p.x0 << 0.1, 0.4, 0.0, 0.0; break;
    case 2: p.m3 = 0.5; p.x0 << 0.6, 0.3, 0.0, 0.0; break;
    case 3: p.m3 = 0.3; p.x0 << 0.0, 0.2, 0.0, 0.0; break;
    default: throw Error("thesis_follower: §6.5 has followers 1-3, not " + std::to_string(follower));
  }
  return p;
}

DoublePendulumModel::DoublePendulumModel(const DoublePendulumParams& params) : params_(params) {
  if (params_.m2 == 0.0) throw Error("DoublePendulumModel: M2 must be nonzero");
  if (!params_.x0.allFinite()) throw Error("DoublePendulumModel: x0 must be finite");
}

void DoublePendulumModel::derivatives(double /*t*/, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                                      const Eigen::VectorXd& w, Eigen::VectorXd& xdot) const {
  if (x.size() != 4 || u.size() != 2 || w.size() != 0)
    throw Error("DoublePendulumModel::derivatives: expected x(4), u(2), w(0)");
  const Eigen::Vector2d coupling = pendulum_coupling(x[0], x[1]);
  xdot.resize(4);
  xdot[0] = x[2];
  xdot[1] = x[3];
  xdot[2] = params_.m1 * std::sin(x[0]) - params_.m2 * u[0] + params_.m3 * coupling[0];
  xdot[3] = params_.m1 * std::sin(x[1]) - params_.m2 * u[1] + params_.m3 * coupling[1];
}

void DoublePendulumModel::jacobian(double /*t*/, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                                   const Eigen::VectorXd& w, Eigen::MatrixXd& fx, Eigen::MatrixXd& fu) const {
  if (x.size() != 4 || u.size() != 2 || w.size() != 0)
    throw Error("DoublePendulumModel::jacobian: expected x(4), u(2), w(0)");
  // ρ̃_1 = sin y_2 cos y_2 − sin y_1 cos y_1 = (sin 2y_2 − sin 2y_1)/2, ρ̃_2 = −ρ̃_1.
  const double d1 = -std::cos(2.0 * x[0]), d2 = std::cos(2.0 * x[1]);  // ∂ρ̃_1/∂y_1, ∂ρ̃_1/∂y_2
  fx = Eigen::MatrixXd::Zero(4, 4);
  fx(0, 2) = fx(1, 3) = 1.0;
  fx(2, 0) = params_.m1 * std::cos(x[0]) + params_.m3 * d1;
  fx(2, 1) = params_.m3 * d2;
  fx(3, 0) = -params_.m3 * d1;
  fx(3, 1) = params_.m1 * std::cos(x[1]) - params_.m3 * d2;
  fu = Eigen::MatrixXd::Zero(4, 2);
  fu(2, 0) = fu(3, 1) = -params_.m2;
}

Eigen::MatrixXd DoublePendulumModel::measurement_jacobian(double /*t*/, const Eigen::VectorXd& x, int sensor,
                                                          int channel) const {
  if (sensor != params_.sensor || channel != 0 || x.size() != 4)
    throw Error("DoublePendulumModel: no channel " + std::to_string(channel) + " of sensor " + std::to_string(sensor));
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(2, 4);
  h(0, 0) = h(1, 1) = 1.0;
  return h;
}

std::vector<int> DoublePendulumModel::channel_sizes(int sensor) const {
  if (sensor != params_.sensor) throw Error("DoublePendulumModel: no sensor " + std::to_string(sensor));
  return {2};
}

Eigen::VectorXd DoublePendulumModel::measure(double /*t*/, const Eigen::VectorXd& x, int sensor, int channel) const {
  if (sensor != params_.sensor || channel != 0)
    throw Error("DoublePendulumModel: no channel " + std::to_string(channel) + " of sensor " + std::to_string(sensor));
  return x.head(2);
}

}  // namespace resbed::ch6
