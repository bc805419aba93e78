/// @file ch3_summary.hpp
/// Chapter-3 additions to summary.json (summary section "ch3", registered by
/// chapters/ch3/register.cpp and called by build_summary()):
///   metrics.epsilon, metrics.beta            the design values the agents ran with
///                                            (ThreeStageSpec epsilon, threshold; agent 1);
///   metrics.stage_switch_s                   the latest agent's stage switch (null if
///                                            an agent never switched), and per agent in
///                                            metrics.stage_switch_per_agent_s;
///   agents[i].false_alarms                   alarm onsets (detection_times_s, from the
///                                            agent) at times when no FDI bias attack is
///                                            active on measurement:plant->i;
///   agents[i].attack_onsets_s                onsets of the FDI bias on that link;
///   agents[i].bias_injected_final            the bias on y_i at the end (scenario ground truth);
///   agents[i].f_injected_final               f_i = bias / D2_i (thesis-notes row 25),
///                                            next to the agent's own f_hat_final.
///   agents[i].bias_phases                    [[start, end, bias], ...]: the FDI bias on
///                                            y_i, piecewise constant over [0, sim_time_s]
///                                            (consecutive equal biases merged; for every
///                                            agent of a ch3_multi_disturbance plant, the
///                                            baseline's too).
/// The attack schedule is read here, by the launcher, never by the agents.
#pragma once

#include <nlohmann/json.hpp>

#include "resbed/scenario.hpp"

namespace resbed {

/// Sum of the FDI biases on the measurement link of `agent` active at time t.
double ch3_injected_bias(const Scenario& sc, int agent, double t);

/// The bias_phases of `agent` over [0, t_end] (see above).
nlohmann::json ch3_bias_phases(const Scenario& sc, int agent, double t_end);

/// Adds the fields above to `summary` (no-op unless an agent runs three_stage).
void add_ch3_summary(const Scenario& sc, nlohmann::json& summary);

}  // namespace resbed
