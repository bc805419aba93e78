/// @file ch3_agent_model.hpp
/// What agent i of chapter 3 knows of the plant (3.1)-(3.5): the model
/// matrices of its own sensor and the known nonlinearities
///   g(x,t) = g_gain sin(omega t) x,  h(x,t) = h_gain sin(omega t) x,
/// and a fixed-step RK4 integrator shared by the chapter-3 estimators.
/// Never the true state, the noise realisations or the attack schedule.
#pragma once

#include <Eigen/Dense>
#include <functional>

#include "chapters/ch3/ch3_plant_spec.hpp"

namespace resbed {

struct Ch3AgentModel {
  int agent = 0;
  Eigen::MatrixXd A, G;            ///< n_x x n_x
  double g_gain = 0, h_gain = 0, omega = 0;
  Eigen::MatrixXd C, H, D1, S, D2; ///< agent i's sensor: m x n_x, m x n_x, m x p, p x p, m x n_f
  int nx() const { return static_cast<int>(A.rows()); }
  int m() const { return static_cast<int>(C.rows()); }
  int p() const { return static_cast<int>(S.rows()); }
  int nf() const { return static_cast<int>(D2.cols()); }
  /// G g(x, t).
  Eigen::VectorXd Gg(const Eigen::VectorXd& x, double t) const;
  /// H h(x, t).
  Eigen::VectorXd Hh(const Eigen::VectorXd& x, double t) const;
};

/// Agent `agent`'s model from a validated ch3_multi_disturbance plant
/// (throws resbed::Error if the agent has no sensor).
Ch3AgentModel ch3_agent_model(const Ch3PlantSpec& plant, int agent);

/// s(t0 + h) of s' = f(t, s) by `substeps` classical RK4 steps of h / substeps.
Eigen::VectorXd rk4(const std::function<Eigen::VectorXd(double, const Eigen::VectorXd&)>& f, double t0,
                    const Eigen::VectorXd& s0, double h, int substeps);

}  // namespace resbed
