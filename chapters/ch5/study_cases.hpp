/// @file study_cases.hpp
/// The named in-process cases of chapter 5 (section 5.5, its ablations and
/// the cases beyond the thesis), shared by the acceptance tests and
/// ch5_inprocess. Every case uses the section-5.5 constants unless its
/// name says otherwise: J, m, phi, g of the arm, mu = 50, k1 = 2, k2 = 1,
/// alpha(j) = j + 1, l = 4, s = 2, lexicographic modes, a = [0 5 0 5] from
/// t = 0, gamma per unit inertia with bound 0.1, beta = 0.1 rad, velocity bound
/// 20 rad/s, h = 1e-4 s, 20 s; seed 1 (callers override it).
///   simulation study (open loop, u = 0.004 sin t, x(0) = [0.6, 0]):
///     sim, sim_diagnostic, sim_residual_only, sim_printed_floor, sim_torque, sim_h1ms,
///     sim_no_switching, sim_mu5, sim_s3, sim_s3_three_attacked, sim_ramp,
///     sim_late_attack
///   Experiment 2 (backstepping, c1 = c2 = 2, x(0) = [0.2, 0], x1d = 0.5 sin t):
///     exp2_attack_free, exp2, exp2_diagnostic, exp2_residual_only, exp2_printed_floor, exp2_torque,
///     exp2_h1ms, exp2_no_switching, exp2_mu5, exp2_z1_estimate, exp2_s3,
///     exp2_s3_three_attacked, exp2_ramp, exp2_late_attack
///   robustness: sim_x0_1.0, sim_x0_-0.3, sim_attack_1, sim_attack_-3,
///     exp2_attack_1, exp2_attack_-3, exp2_x1d_0.1, exp2_x1d_1.0_2t,
///     exp2_x1d_step_0.5 (constant x1d), exp2_x1d_stealthy (constant
///     x1d = (pi + 2.5)/2, where the first wrong mode is gravity-consistent),
///     exp2_x1d_stealthy_residual_only (the same without kept-set consistency)
#pragma once

#include <string>
#include <vector>

#include "chapters/ch5/closed_loop_harness.hpp"

namespace resbed::ch5 {

/// The section-5.5 simulation study, default (observable) monitoring.
ClosedLoopCase simulation_study_case();
/// Experiment 2 under the sparse attack (the thesis ran it attack-free).
ClosedLoopCase experiment2_attacked_case();
/// All named cases, in the order above.
std::vector<ClosedLoopCase> study_cases();
/// The case called `name`. @throws resbed::Error if there is none.
ClosedLoopCase study_case(const std::string& name);

}  // namespace resbed::ch5
