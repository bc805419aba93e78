/// @file ch3_agent_model.cpp
#include "agents/ch3_agent_model.hpp"

#include <cmath>

#include "resbed/errors.hpp"

namespace resbed {

Eigen::VectorXd Ch3AgentModel::Gg(const Eigen::VectorXd& x, double t) const {
  return (g_gain * std::sin(omega * t)) * (G * x);
}

Eigen::VectorXd Ch3AgentModel::Hh(const Eigen::VectorXd& x, double t) const {
  return (h_gain * std::sin(omega * t)) * (H * x);
}

Ch3AgentModel ch3_agent_model(const Scenario& sc, int agent) {
  if (sc.plant.model != "ch3_multi_disturbance") throw Error("ch3_agent_model: the plant is not ch3_multi_disturbance");
  if (agent < 1 || agent > static_cast<int>(sc.plant.linear.sensors.size()))
    throw Error("ch3_agent_model: no sensor of agent " + std::to_string(agent));
  const SensorSpec& s = sc.plant.linear.sensors[static_cast<size_t>(agent - 1)];
  Ch3AgentModel m;
  m.agent = agent;
  m.A = sc.plant.linear.A;
  m.G = sc.plant.ch3.G;
  m.g_gain = sc.plant.ch3.g_gain;
  m.h_gain = sc.plant.ch3.h_gain;
  m.omega = sc.plant.ch3.omega;
  m.C = s.channels.at(0).C;
  m.H = s.ch3.H;
  m.D1 = s.ch3.D1;
  m.S = s.ch3.S;
  m.D2 = s.ch3.D2;
  return m;
}

Eigen::VectorXd rk4(const std::function<Eigen::VectorXd(double, const Eigen::VectorXd&)>& f, double t0,
                    const Eigen::VectorXd& s0, double h, int substeps) {
  if (substeps < 1) throw Error("rk4: substeps must be >= 1");
  const double dt = h / substeps;
  Eigen::VectorXd s = s0;
  for (int q = 0; q < substeps; ++q) {
    const double t = t0 + q * dt;
    const Eigen::VectorXd k1 = f(t, s);
    const Eigen::VectorXd k2 = f(t + 0.5 * dt, s + 0.5 * dt * k1);
    const Eigen::VectorXd k3 = f(t + 0.5 * dt, s + 0.5 * dt * k2);
    const Eigen::VectorXd k4 = f(t + dt, s + dt * k3);
    s += (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return s;
}

}  // namespace resbed
