/// @file event_resilient_spec.hpp
/// The spec of agent kind `event_resilient` (section agents[k].event_resilient);
/// event_resilient_estimator.hpp states the equations.
#pragma once

#include <Eigen/Dense>
#include <string>

#include "resbed/integrator_spec.hpp"
#include "resbed/spec/choices.hpp"

namespace resbed {

/// Chapter 4 estimator of one agent i, (4.17)-(4.22), with the event-based
/// communication (4.4)-(4.8), (4.13) (agents/event_resilient_estimator.hpp
/// states the equations):
///   xhat_i' = A xhat_i + K_i delta_i + M_i xi*_i + B dhat_i + F v_i,
///   dhat_i' = S dhat_i + G_i delta_i + J_i xi*_i,   delta_i = y_i - C_i xhat_i - D_i dhat_i,
///   v_i = c (epshat_i^2 phi^2 / sqrt(|W_i delta_i|^2 epshat_i^2 phi^2 + eps_i)) W_i delta_i,
///   epshat_i' = -a1 epshat_i + 2 a2 phi |W_i delta_i|,
/// with c = compensation_sign (-1 as printed in (4.21)).
/// The deception compensation v_i of (4.21).
enum class Compensation {
  kAdaptive,  ///< (4.21)-(4.22)
  kNone,      ///< v = 0 (ablation of Figure 4.5)
  /// v = the true attack signal `oracle_signal` from `oracle_from`: a
  /// diagnostic that reads what no real agent could.
  kOracle,
};
inline const spec::Choices<Compensation> kCompensations{
    "compensation", {{"adaptive", Compensation::kAdaptive}, {"none", Compensation::kNone}, {"oracle", Compensation::kOracle}}};

/// When an agent transmits.
enum class Trigger {
  kEvent,     ///< the dynamic event trigger (4.7)
  kPeriodic,  ///< every step
};
inline const spec::Choices<Trigger> kTriggers{"trigger", {{"event", Trigger::kEvent}, {"periodic", Trigger::kPeriodic}}};

struct EventResilientSpec {
  Eigen::MatrixXd K;  ///< n_x x m_i
  Eigen::MatrixXd G;  ///< n_d x m_i
  Eigen::MatrixXd M;  ///< n_x x n_x
  Eigen::MatrixXd J;  ///< n_d x n_x
  Eigen::MatrixXd W;  ///< 1 x m_i
  Eigen::VectorXd x0, d0;  ///< initial estimates (default zero)
  double eps_hat0 = 0.0;   ///< epshat_i(t_0)
  // Adaptive deception compensation (4.21)-(4.22).
  Compensation compensation = Compensation::kAdaptive;
  double compensation_sign = -1.0;  ///< c in v_i: -1 as printed in (4.21), +1 as the proof of Thm 4.5.1 needs
  double a1 = 0.03, a2 = 0.25;      ///< abar_1, abar_2 of (4.22)
  double epsilon = 0.005;           ///< eps_i of (4.21)
  std::string phi = "tanh(0.2*t)";  ///< phi(t) of Assumption 4.2.1 (muparser, t [s])
  std::string oracle_signal;        ///< kOracle: f(t) (muparser)
  double oracle_from = 0.0;         ///< kOracle: f = 0 before this time [s]
  /// false: no disturbance observer (dhat = 0, G, J unused; ablation of Figure 4.4).
  bool disturbance_observer = true;
  // Event-based communication (4.4)-(4.8), (4.13).
  Trigger trigger = Trigger::kEvent;
  double rho = 1.1, q = 0.2, varsigma = 0.005;  ///< rho_i, q_i, varsigma_i of (4.8)
  double varpi0 = 0.01;  ///< varpi_i(t_0) > varsigma_i / rho_i
  double sigma = 0.05;   ///< fixed interval under DoS [s] (4.7)
  IntegratorSpec integrator;  ///< CVODE settings of the agent's integration between steps
};


}  // namespace resbed
