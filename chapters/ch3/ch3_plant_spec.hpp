/// @file ch3_plant_spec.hpp
/// The spec of plant kind `ch3_multi_disturbance`, thesis (3.1)-(3.5) with
/// section 3.6's nonlinearities (ch3_multi_disturbance_model.hpp states the
/// equations; docs/thesis-notes.md rows 22-29 the readings):
///   x' = A x + G g(x,t) + Bw w,   g(x,t) = g_gain sin(omega t) x,
///   y_i = C_i x + H_i h(x,t) + Dv_i v_i + D1_i d_i (+ D2_i f_i, injected by the attacker),
///   d_i' = S_i d_i,               h(x,t) = h_gain sin(omega t) x,
///   w uniform in the ball ||w|| <= w_bound (beta_1), held per step,
///   v_i uniform in [-v_bound, v_bound]^n_v per sample.
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace resbed {

/// Sensor i of (3.2): one channel of m rows.
struct Ch3SensorSpec {
  int agent = 0;
  Eigen::MatrixXd C;   ///< m x n_x
  Eigen::MatrixXd H;   ///< m x n_x (h(x,t) has n_x entries)
  Eigen::MatrixXd Dv;  ///< m x n_v (thesis D_i)
  Eigen::MatrixXd D1;  ///< m x p_i (thesis D_1^i)
  Eigen::MatrixXd D2;  ///< m x n_f (thesis D_2^i): model knowledge of the estimators, f_i is injected by the attacker
  Eigen::MatrixXd S;   ///< p_i x p_i exosystem of d_i (3.5)
  Eigen::VectorXd d0;  ///< d_i(0), p_i entries
};

struct Ch3PlantSpec {
  Eigen::MatrixXd A;        ///< n_x x n_x
  Eigen::VectorXd x0;       ///< n_x
  Eigen::MatrixXd Bw;       ///< n_x x n_w (thesis B)
  Eigen::MatrixXd G;        ///< n_x x n_x
  Eigen::MatrixXd U1, U2;   ///< Lipschitz matrices of g and h (Assumption 3.2.2), n_x x n_x
  double g_gain = 1.0, h_gain = 0.5;
  double omega = 31.41592653589793;  ///< [rad/s], 10 pi
  double w_bound = 1.0;     ///< beta_1
  double v_bound = 1.0;     ///< beta_2
  std::vector<Ch3SensorSpec> sensors;  ///< one per agent, ordered by agent id

  int state_size() const { return static_cast<int>(A.rows()); }
  /// n_d = sum p_i: the stacked d = [d_1; ...; d_N].
  int disturbance_size() const;
  /// The sensor of agent `agent`. @throws resbed::Error if it has none.
  const Ch3SensorSpec& sensor(int agent) const;
};

}  // namespace resbed
