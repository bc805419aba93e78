/// @file sinusoid.hpp
/// s(t) = offset + amplitude sin(omega t + phase) and its first two time
/// derivatives: the open-loop input u = 0.004 sin t of the simulation study
/// (N m) and the desired trajectory x1d of Experiment 2 (rad).
#pragma once

#include <cmath>

namespace resbed::ch5 {

struct Sinusoid {
  double offset = 0.0;
  double amplitude = 0.0;
  double angular_frequency = 1.0;  ///< omega [rad/s]
  double phase = 0.0;              ///< [rad]

  double value(double t) const { return offset + amplitude * std::sin(angular_frequency * t + phase); }
  double derivative(double t) const {
    return amplitude * angular_frequency * std::cos(angular_frequency * t + phase);
  }
  double second_derivative(double t) const {
    return -amplitude * angular_frequency * angular_frequency * std::sin(angular_frequency * t + phase);
  }
};

}  // namespace resbed::ch5
