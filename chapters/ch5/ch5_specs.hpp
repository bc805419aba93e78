/// @file ch5_specs.hpp
/// The specs of chapter 5's kinds (register.cpp):
///   plant kind `robot_arm`      (section `plant:`)            -> RobotArmSpec
///   agent kind `secure_kfilter` (section `agents[k].secure_kfilter`) -> SecureKFilterSpec
///   design kind `kfilter_constants` (section `design:`)       -> KFilterConstantsSpec
/// The equations are stated in robot_arm_model.hpp, secure_estimator.hpp,
/// monitoring_function.hpp, backstepping_controller.hpp and
/// secure_arm_agent.hpp; the readings of the thesis in docs/thesis-notes.md
/// (rows 101-).
#pragma once

#include "chapters/ch5/robot_arm_model.hpp"
#include "chapters/ch5/secure_arm_agent.hpp"

namespace resbed::ch5 {

/// `plant: {model: robot_arm, ...}`: (5.4) with the section-5.5 constants.
/// The estimator's model knowledge is this same spec (J, m, phi, g, the
/// disturbance scale and bound): model-based, as the thesis' design.
struct RobotArmSpec {
  RobotArmParameters arm;
};

/// `agents[k].secure_kfilter`: the secure estimator (5.5)-(5.23) and the input
/// of the agent (open loop, feedforward trajectory program, or backstepping
/// (5.32)-(5.36)). The sample step h of the monitoring is the scenario's step,
/// l is the plant's encoder count.
struct SecureKFilterSpec {
  SecureArmAgentConfig config;
};

/// `design: {kind: kfilter_constants, beta: ...}`: P0 from A0^T P0 + P0 A0 = -2I,
/// f (5.14), the smallest mu of (5.24) for beta and the bound (5.25), for the
/// estimator of the scenario's first secure_kfilter agent.
struct KFilterConstantsSpec {
  double beta = 0.1;  ///< [rad] (Assumption 5.3.1)
};

}  // namespace resbed::ch5
