/// @file plant_model.hpp
/// The physical plant as a pure, const model:
///   x'(t) = f(t, x, u, w),        y_{i,c}(t) = h_{i,c}(t, x)
/// x: state (state_size()), u: control input (input_size(), applied by
/// actuators), w: process noise (noise_size()), both held constant over a
/// sample interval [t_k, t_{k+1}). Sensor i (= agent id i) has one or more
/// measurement channels c = 0..channel_sizes(i).size()-1.
/// The model holds no state: the state is data owned by PlantSimulator.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace resbed {

class PlantModel {
 public:
  virtual ~PlantModel() = default;

  /// Dimension of x (>= 1).
  virtual int state_size() const = 0;
  /// Dimension of u (>= 0).
  virtual int input_size() const = 0;
  /// Dimension of w (>= 0).
  virtual int noise_size() const = 0;
  /// One name per state entry (recording column names), state_size() entries.
  virtual std::vector<std::string> state_names() const = 0;
  /// x(t_0).
  virtual Eigen::VectorXd initial_state() const = 0;

  /// xdot = f(t, x, u, w).
  /// @pre x.size() == state_size(), u.size() == input_size(), w.size() == noise_size().
  /// @param xdot output, resized to state_size() by the implementation if needed.
  virtual void derivatives(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                           const Eigen::VectorXd& w, Eigen::VectorXd& xdot) const = 0;

  /// Agent ids that own a sensor, ascending.
  virtual std::vector<int> sensor_ids() const = 0;
  /// Row count of every channel of `sensor`. @pre sensor in sensor_ids().
  virtual std::vector<int> channel_sizes(int sensor) const = 0;
  /// y_{sensor,channel} = h(t, x).
  /// @pre sensor in sensor_ids(), 0 <= channel < channel_sizes(sensor).size().
  virtual Eigen::VectorXd measure(double t, const Eigen::VectorXd& x, int sensor, int channel) const = 0;

  /// Whether the exact Jacobians below are implemented (the sample-free
  /// reference, reference_loop.hpp, integrates the closed loop with them;
  /// without them it uses difference quotients).
  virtual bool has_jacobian() const { return false; }
  /// ∂f/∂x (n_x x n_x) and ∂f/∂u (n_x x n_u) at (t, x, u, w), fully overwritten.
  /// @pre has_jacobian().
  virtual void jacobian(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, const Eigen::VectorXd& w,
                        Eigen::MatrixXd& fx, Eigen::MatrixXd& fu) const {
    (void)t, (void)x, (void)u, (void)w, (void)fx, (void)fu;
  }
  /// ∂h_{sensor,channel}/∂x (rows of the channel x n_x). @pre has_jacobian().
  virtual Eigen::MatrixXd measurement_jacobian(double t, const Eigen::VectorXd& x, int sensor, int channel) const {
    (void)t, (void)sensor, (void)channel;
    return Eigen::MatrixXd::Zero(0, x.size());
  }
};

}  // namespace resbed
