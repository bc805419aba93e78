/// @file robot_arm_model.cpp
#include "chapters/ch5/robot_arm_model.hpp"

#include <cmath>
#include <string>

#include "resbed/errors.hpp"

namespace resbed::ch5 {

double RobotArmParameters::disturbance_acceleration_bound() const {
  return disturbance_scale == DisturbanceScale::kTorque ? disturbance_bound / J : disturbance_bound;
}

void RobotArmParameters::validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw Error(std::string("RobotArmParameters: ") + what);
  };
  require(std::isfinite(J) && J > 0, "J must be > 0");
  require(std::isfinite(m) && m > 0, "m must be > 0");
  require(std::isfinite(phi) && phi >= 0, "phi must be >= 0");
  require(std::isfinite(g) && g >= 0, "g must be >= 0");
  require(std::isfinite(disturbance_bound) && disturbance_bound >= 0, "disturbance_bound must be >= 0");
  require(x0.allFinite(), "x0 must be finite");
  require(encoder_count >= 1, "encoder_count must be >= 1");
}

RobotArmModel::RobotArmModel(const RobotArmParameters& params) : params_(params) { params_.validate(); }

double RobotArmModel::disturbance_torque(double w) const {
  return params_.disturbance_scale == DisturbanceScale::kTorque ? w : params_.J * w;
}

void RobotArmModel::derivatives(double /*t*/, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                                const Eigen::VectorXd& w, Eigen::VectorXd& xdot) const {
  if (x.size() != 2 || u.size() != 1 || w.size() != 1)
    throw Error("RobotArmModel::derivatives: expected x of size 2, u and w of size 1");
  xdot.resize(2);
  xdot(0) = x(1);
  xdot(1) = -params_.gravity_coefficient() * std::sin(x(0)) + (u(0) - disturbance_torque(w(0))) / params_.J;
}

std::vector<int> RobotArmModel::channel_sizes(int sensor) const {
  if (sensor != params_.sensor_agent)
    throw Error("RobotArmModel: no sensor of agent " + std::to_string(sensor));
  return std::vector<int>(static_cast<size_t>(params_.encoder_count + (params_.true_angle_channel ? 1 : 0)), 1);
}

Eigen::VectorXd RobotArmModel::measure(double /*t*/, const Eigen::VectorXd& x, int sensor, int channel) const {
  if (sensor != params_.sensor_agent)
    throw Error("RobotArmModel: no sensor of agent " + std::to_string(sensor));
  if (channel < 0 || channel >= params_.encoder_count + (params_.true_angle_channel ? 1 : 0))
    throw Error("RobotArmModel: encoder channel " + std::to_string(channel) + " out of range");
  if (x.size() != 2) throw Error("RobotArmModel::measure: expected x of size 2");
  return Eigen::VectorXd::Constant(1, x(0));
}

}  // namespace resbed::ch5

namespace resbed::ch5 {

ChainFormSystem robot_arm_chain_form(const RobotArmParameters& params) {
  params.validate();
  ChainFormSystem sys;
  sys.n = 2;
  sys.bbar = params.input_gain();
  sys.dbar = params.disturbance_scale == DisturbanceScale::kTorque ? params.disturbance_bound
                                                                   : params.J * params.disturbance_bound;
  const double c = params.gravity_coefficient();
  sys.varphi = [c](double x1) {
    Eigen::VectorXd v(2);
    v << 0.0, -c * std::sin(x1);
    return v;
  };
  sys.varphi_lipschitz = Eigen::Vector2d(0.0, c);
  return sys;
}

}  // namespace resbed::ch5
