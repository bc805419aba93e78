/// @file ch5_summary.hpp
/// Chapter 5's fields of summary.json (summary section "ch5"), for a run
/// whose agent is a `secure_kfilter` (the first one), under `metrics`:
///   switch_times_s, switch_count, final_mode, final_excluded_sensors (1-based),
///     from the agent's final stats;
///   attacked_sensors: the encoders the scenario's `sparse`/`fdi` attacks on
///     the agent's measurement link touch (channel c is encoder c + 1; ground
///     truth of the scenario, never shown to the agent);
///   final_mode_drops_attacked: every attacked encoder is in
///     final_excluded_sensors; identified_at_s: then the last switching time
///     (0 without a switch), else null;
///   error_tail: max ||x(t_k) - xhat(t_k)|| over the recorded steps with
///     t_k >= 0.8 t_end (traces), next to error_bound ((5.25) from the
///     scenario's constants) and error_within_bound;
///   tracking_error_tail: max |x1 - x1d| over the same tail (control law
///     feedforward or backstepping; null in open loop);
///   control_rms, max_abs_u (over every step, the agent's u), max_abs_x2
///     (recorded steps), mu_condition_524 and mu_min_524 ((5.24) for the
///     agent's beta), residual_floor_rho, monitoring and
///     monitoring_reads_true_state (true only for the labelled diagnostic
///     `true_state_diagnostic`, which reads the plant's true angle channel).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "resbed/scenario.hpp"

namespace resbed::ch5 {

/// Adds the fields above (nothing when no agent is a secure_kfilter).
void add_ch5_summary(const Scenario& sc, const std::string& out_dir, nlohmann::json& summary);

}  // namespace resbed::ch5
