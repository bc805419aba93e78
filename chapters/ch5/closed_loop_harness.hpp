/// @file closed_loop_harness.hpp
/// In-process sampled-data run of the chapter-5 loop, without DDS, for the
/// chapter's acceptance tests and the in-process table of chapters/ch5/README.md:
///   plant (5.4) integrated by the plant node's PlantSimulator (CVODE) from
///   t_k to t_{k+1} with u_k and the disturbance w_k held; w_k uniform on
///   [-disturbance_bound, disturbance_bound] from the plant node's NoiseSource
///   ("uniform_ball" with n = 1, stream derive_seed(seed, "plant.noise"):
///   "white noise upper bounded by 0.1"); samples k = 0 .. duration/h as in
///   the lockstep shells, so a DDS run of the same case is sample-identical; encoder samples y_i(t_k) = x1(t_k) + a_i(t_k) (sparse_attack.hpp);
///   the agent (secure_arm_agent.hpp) updated with them at t_k, its u_k applied
///   on [t_k, t_{k+1}) (no transport delay, as in a lockstep step).
/// CVODE is restarted at t_k whenever u_k or w_k changes (PlantSimulator). Tolerances rtol = 1e-10,
/// atol = 1e-12: integration errors ~1e-10 rad, far below the smallest level
/// compared (the residual floor rho ~ 3e-3 rad).
/// Pure: no clock, no I/O; the result is a deterministic function of the case.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "chapters/ch5/robot_arm_model.hpp"
#include "chapters/ch5/secure_arm_agent.hpp"
#include "chapters/ch5/sparse_attack.hpp"
#include "resbed/cvode_integrator.hpp"  // IntegratorSpec

namespace resbed::ch5 {

struct ClosedLoopCase {
  std::string name;
  RobotArmParameters arm;
  SecureArmAgentConfig agent;  ///< agent.estimator.monitoring.step is the sample step h
  std::optional<SparseAttack> attack;  ///< none: attack-free
  double duration = 20.0;              ///< [s]
  uint64_t seed = 1;                   ///< root seed of the disturbance
  IntegratorSpec integrator{1e-10, 1e-12, 0.0, 100000};
  bool keep_trace = false;
};

struct TraceRow {
  double t, x1, x2, xhat1, xhat2, u, y_eta, x1d, psi, varpi, residual;
  int eta;
  bool switched;
};

struct ClosedLoopResult {
  std::vector<double> switch_times;
  int switch_count = 0;
  std::vector<int> final_excluded;       ///< 1-based
  bool final_mode_attack_free = false;   ///< the final mode drops every attacked sensor
  std::optional<double> identified_at;   ///< time of the last switch into the final, attack-free mode
  double error_tail = 0.0;               ///< max ||x~|| over the last 20% of the run
  double error_tail_x1 = 0.0;            ///< max |x~1| over the last 20%
  double error_bound = 0.0;              ///< (5.25) from the case's constants
  bool mu_condition = false;             ///< (5.24) for the case's beta
  std::optional<double> tracking_error_tail;  ///< max |x1 - x1d| over the last 20% (control law on)
  double control_rms = 0.0;              ///< sqrt(mean u^2) over the run [N m]
  double residual_floor = 0.0;           ///< rho of the model-residual monitoring [rad]
  double max_abs_x2 = 0.0;               ///< max |x2| over the run (against the velocity bound)
  double max_abs_u = 0.0;                ///< max |u| over the run [N m]
  double residual_tail = 0.0;            ///< max |r| (the monitored residual) over the last 20% [rad]
  std::vector<TraceRow> trace;           ///< every step if keep_trace
};

/// @throws resbed::Error on an inconsistent case; SolverError if CVODE fails.
ClosedLoopResult run_closed_loop(const ClosedLoopCase& c);

}  // namespace resbed::ch5
