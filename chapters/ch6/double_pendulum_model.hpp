/// @file double_pendulum_model.hpp
/// One follower of thesis §6.5: a coupled inverted double pendulum pair
/// (6.77), [126]:
///
///   ÿ_1 = M̃_1 sin y_1 − M̃_2 u_1 + M̃_3 ρ̃_1(y)
///   ÿ_2 = M̃_1 sin y_2 − M̃_2 u_2 + M̃_3 ρ̃_2(y)
///   ρ̃_1(y) = sin y_2 cos y_2 − sin y_1 cos y_1,   ρ̃_2(y) = −ρ̃_1(y)
///
/// State x = [y_1, y_2, ẏ_1, ẏ_2] (rad, rad, rad/s, rad/s), input
/// u = [u_1, u_2] (the torques the actuators apply, i.e. after any actuator
/// fault (6.3), which is not part of this model), no process noise.
/// One sensor (agent id given at construction) with one channel y = [y_1, y_2].
///
/// In the form (6.1) (q = 2, n_i = 2, m_i = 0, ν_i = 2):
///   A_{i,1} = M̃_1 I_2, A_{i,2} = M̃_3 I_2, B_{i,0} = −M̃_2 I_2,
///   f_{i,1}(y) = [0, 0, sin y_1, sin y_2],  f_{i,2}(y) = [0, 0, ρ̃_1(y), ρ̃_2(y)]
/// (DoublePendulumRegressors in output_regressors.hpp; the controller knows
/// f_{i,p}, not A, B).
/// Pure, const: the state is data.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "resbed/plant_model.hpp"

namespace resbed::ch6 {

struct DoublePendulumParams {
  double m1 = 1.0;  ///< M̃_{i,1} [1/s²]
  double m2 = 1.0;  ///< M̃_{i,2} [rad/(s² · torque unit)], nonzero
  double m3 = 0.25; ///< M̃_{i,3} [1/s²]
  Eigen::Vector4d x0 = Eigen::Vector4d::Zero();  ///< x(0)
  int sensor = 1;   ///< agent id of the sensor
};

/// §6.5: M̃_1 = M̃_2 = 1, M̃_3 = 0.25 / 0.5 / 0.3 and x_1(0) = [0.1, 0.4, 0, 0],
/// x_2(0) = [0.6, 0.3, 0, 0], x_3(0) = [0, 0.2, 0, 0] for follower 1 / 2 / 3.
/// @pre follower in {1, 2, 3}; the sensor goes to agent `follower`.
DoublePendulumParams thesis_follower(int follower);

/// ρ̃(y) = [ρ̃_1(y), ρ̃_2(y)] of (6.77).
template <typename Scalar>
Eigen::Matrix<Scalar, 2, 1> pendulum_coupling(const Scalar& y1, const Scalar& y2) {
  using std::cos;
  using std::sin;
  const Scalar a = sin(y2) * cos(y2) - sin(y1) * cos(y1);
  Eigen::Matrix<Scalar, 2, 1> r;
  r << a, -a;
  return r;
}

class DoublePendulumModel final : public PlantModel {
 public:
  /// @pre m2 != 0, x0 finite (throws resbed::Error).
  explicit DoublePendulumModel(const DoublePendulumParams& params);

  int state_size() const override { return 4; }
  int input_size() const override { return 2; }
  int noise_size() const override { return 0; }
  std::vector<std::string> state_names() const override { return {"y1", "y2", "y1dot", "y2dot"}; }
  Eigen::VectorXd initial_state() const override { return params_.x0; }
  void derivatives(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, const Eigen::VectorXd& w,
                   Eigen::VectorXd& xdot) const override;
  std::vector<int> sensor_ids() const override { return {params_.sensor}; }
  std::vector<int> channel_sizes(int sensor) const override;
  Eigen::VectorXd measure(double t, const Eigen::VectorXd& x, int sensor, int channel) const override;
  /// ∂f/∂x = [[0, I], [M̃_1 diag(cos y) + M̃_3 ∂ρ̃/∂y, 0]], ∂f/∂u = [0; −M̃_2 I], ∂h/∂x = [I, 0].
  bool has_jacobian() const override { return true; }
  void jacobian(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, const Eigen::VectorXd& w,
                Eigen::MatrixXd& fx, Eigen::MatrixXd& fu) const override;
  Eigen::MatrixXd measurement_jacobian(double t, const Eigen::VectorXd& x, int sensor, int channel) const override;

  const DoublePendulumParams& params() const { return params_; }

 private:
  DoublePendulumParams params_;
};

}  // namespace resbed::ch6
