/// @file ch3_agent_model.cpp
#include "chapters/ch3/ch3_agent_model.hpp"

#include <cmath>

#include "resbed/errors.hpp"

namespace resbed {

Eigen::VectorXd Ch3AgentModel::Gg(const Eigen::VectorXd& x, double t) const {
  return (g_gain * std::sin(omega * t)) * (G * x);
}

Eigen::VectorXd Ch3AgentModel::Hh(const Eigen::VectorXd& x, double t) const {
  return (h_gain * std::sin(omega * t)) * (H * x);
}

Ch3AgentModel ch3_agent_model(const Ch3PlantSpec& plant, int agent) {
  const Ch3SensorSpec& s = plant.sensor(agent);
  Ch3AgentModel m;
  m.agent = agent;
  m.A = plant.A;
  m.G = plant.G;
  m.g_gain = plant.g_gain;
  m.h_gain = plant.h_gain;
  m.omega = plant.omega;
  m.C = s.C;
  m.H = s.H;
  m.D1 = s.D1;
  m.S = s.S;
  m.D2 = s.D2;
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
