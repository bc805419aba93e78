/// @file containment_harness.hpp
/// The closed loop of thesis §6.5 in one process, without DDS: three
/// followers (6.77) as one CompositePlantModel integrated by CVODE, three
/// followers `containment_nussbaum` and three leaders as sampled-data agents,
/// the actuator faults (6.3) applied to the commanded ū_i(t_k), all in
/// lockstep at t_k = k h:
///
///   1. y_i(t_k) from the plant; every agent files the values its
///      in-neighbours transmitted in step k − 1 (one step of delay, as the
///      lockstep transport delivers them), decides its event on ψ(t_k) and
///      (followers) computes ū_i(t_k);
///   2. what is transmitted now is delivered in step k + 1;
///   3. u_i(t_k) = δ_i(t_k) ū_i(t_k) is held by the plant on [t_k, t_{k+1})
///      (the middlebox's job in a multi-process run);
///   4. plant and agents integrate to t_{k+1}.
///
/// Metrics (containment_metrics.hpp) are taken at every t_k from the true
/// plant outputs and the leaders' outputs: r(t_k) of (6.10), ||y_i − r_i||,
/// y_i in the leaders' hull Z(t_k). "Tail" is t >= (1 − tail_fraction) T.
/// Pure: no clock, no I/O (the tool chapters/ch6/tests/ch6_inprocess.cpp
/// writes files). A numeric failure ends the run early with completed =
/// false and the error text in `failure`; statistics cover the steps run.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "chapters/ch6/actuator_fault_schedule.hpp"
#include "chapters/ch6/containment_leader.hpp"
#include "chapters/ch6/containment_nussbaum_law.hpp"

namespace resbed::ch6 {

struct HarnessConfig {
  double step = 1e-3;      ///< h [s]
  double duration = 60.0;  ///< T [s]
  ContainmentNussbaumParams follower = ContainmentNussbaumParams::thesis_section_6_5();
  ActuatorFaultSchedule faults = ActuatorFaultSchedule::thesis_section_6_5();
  double leader_lambda = 0.05;
  EventTrigger::Mode leader_communication = EventTrigger::Mode::kEvent;
  LeaderStart leader_start = LeaderStart::kZero;
  IntegratorSpec plant_integrator{1e-10, 1e-12, 0.0, 100000};
  IntegratorSpec leader_integrator{1e-10, 1e-12, 0.0, 100000};
  double tail_fraction = 0.2;
  double hull_tolerance = 1e-9;  ///< [rad]
  int trace_every = 0;           ///< record a trace row every this many steps (0: none)
  /// Reference run, not the sampled-data scheme: plant and the followers'
  /// controllers form one ODE between the instants t_k, so ū_i(t) is the
  /// continuous-time control law (6.65) evaluated on y_i(t); communication,
  /// events and the fault switching stay at the instants t_k.
  bool continuous_control = false;
};

struct AgentEventStats {
  int agent = 0;
  long transmissions = 0;
  long decisions = 0;          ///< = steps: what continuous communication would send
  double min_inter_event = 0;  ///< [s] (+inf: fewer than two events)
  double iota_estimate = 0;    ///< ι̂_j from the sample instants (estimated)
  double bound = 0;            ///< λ²/(σ² ι̂_j) [s] (estimated, Lemma 6.3.1); NaN with continuous communication
  double max_psi_rate = 0;
};

struct FollowerStats {
  AgentEventStats events;
  double containment_error_tail = 0;   ///< max ||y_i − r_i|| in the tail [rad]
  double containment_error_final = 0;  ///< at the last instant [rad]
  double in_hull_fraction_tail = 0;
  double hull_distance_tail = 0;       ///< max distance outside Z in the tail [rad]
  double last_outside_time = -1;       ///< last t_k with y_i outside Z (−1: never)
  double filter_error_tail = 0;        ///< max ||η_{i,1} − r_i|| in the tail (ε_i)
  double tracking_error_tail = 0;      ///< max ||z_{i,1}|| = ||y_i − η_{i,1}|| in the tail
  double max_abs_u = 0;                ///< max |ū_{i,j}| (commanded)
  double beta_max = 0;                 ///< max |β_{i,j}|
  double max_abs_gain = 0;             ///< max |H_j(β_{i,j})|
  double max_abs_y = 0, max_abs_ydot = 0;
  double max_abs_controller_state = 0;
  double max_alpha_gradient = 0;       ///< max ||∂α_{i,1}/∂y_i||
  double max_step2_rate = 0;           ///< max c_2 + ¼ + γ_2 ||∂α_{i,1}/∂y_i||² [1/s]
  double max_phi_hat = 0;
};

struct HarnessResult {
  bool completed = false;
  std::string failure;
  double t_end = 0;
  long steps = 0;
  std::vector<FollowerStats> followers;
  std::vector<AgentEventStats> leaders;
  std::vector<std::string> trace_columns;
  std::vector<std::vector<double>> trace;
};

/// Runs §6.5 (graph, plants, leaders of the thesis) with the given config.
/// @pre step > 0, duration >= step, 0 < tail_fraction <= 1 (throws resbed::Error).
HarnessResult run_containment(const HarnessConfig& config);

}  // namespace resbed::ch6
