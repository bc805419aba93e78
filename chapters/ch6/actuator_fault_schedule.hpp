/// @file actuator_fault_schedule.hpp
/// The unknown-direction actuator faults of thesis chapter 6, (6.3)-(6.4),
/// per actuator element:
///
///   (6.3) u_{i,j}(t) = ū_{i,j}(t)            for 0 <= t < T_{i,j}
///                      δ̄_{i,j} ū_{i,j}(t)    for t >= T_{i,j},   δ̄_{i,j} ≠ 0
///   (6.4) δ_{i,j}(t) = 1 before T_{i,j}, δ̄_{i,j} after;  u_i = δ_i ū_i
///
/// ū_i is what follower i's controller commands, u_i what its actuators
/// apply. δ̄ < 0 is a reverse fault, 0 < δ̄ < 1 a partial loss of
/// effectiveness. Both sign and magnitude are unknown to the controller: this
/// schedule is ground truth for whoever applies it (the attacker middlebox in
/// a multi-process run, the in-process harness here), never an input of the
/// controller.
///
/// Time [s]; an element is faulted at t when t >= T − 1e-9 s (the tolerance
/// makes T = k h decided on the step index despite rounding of k h).
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace resbed::ch6 {

struct ActuatorFault {
  int agent = 0;        ///< follower id i (1-based)
  int element = 0;      ///< actuator j (1-based, 1..q)
  double time = 0.0;    ///< T_{i,j} [s]
  double factor = 1.0;  ///< δ̄_{i,j} (nonzero)
};

class ActuatorFaultSchedule {
 public:
  ActuatorFaultSchedule() = default;
  /// @pre every factor != 0, agent >= 1, element >= 1, time >= 0, and at most
  /// one fault per (agent, element) as in (6.3). Violations throw resbed::Error.
  explicit ActuatorFaultSchedule(std::vector<ActuatorFault> faults);

  /// §6.5: δ̄_{1,1} = −1 at 1 s, δ̄_{1,2} = 0.7 at 5 s, δ̄_{2,1} = 0.3 at 10 s,
  /// δ̄_{3,1} = −1 at 2 s, δ̄_{3,2} = 0.5 at 20 s.
  static ActuatorFaultSchedule thesis_section_6_5();

  /// diag entries of δ_i(t) (6.4), q entries. @pre q >= the faulted elements of agent.
  Eigen::VectorXd effectiveness(int agent, int q, double t) const;
  /// u_i = δ_i(t) ū_i (6.3).
  Eigen::VectorXd apply(int agent, double t, const Eigen::VectorXd& commanded) const;

  const std::vector<ActuatorFault>& faults() const { return faults_; }

 private:
  std::vector<ActuatorFault> faults_;
};

}  // namespace resbed::ch6
