/// @file design_report.hpp
/// What every design kind reports the same way (registry.hpp's DesignOutcome):
/// the failure line of an unverified design and the solver and margin facts
/// of its gains file.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "resbed/lmi/problem.hpp"

namespace resbed::lmi {

/// "<lmi>: solver <status> (CSDP code <n>: <message>)", followed by the failed
/// checks and the closed loop where the solver produced a point.
std::string design_failure(const std::string& lmi, const Solution& solution, const Verification& verification,
                           bool closed_loop_ok, double max_real_eigenvalue);

/// {name: csdp, status, code, message}.
nlohmann::ordered_json solver_facts(const Solution& solution);

/// {verified, min_slack_over_required, closed_loop_max_real_eigenvalue,
/// required_max_real_eigenvalue, lmis: [{name, slack, required}]}.
nlohmann::ordered_json margin_facts(const Verification& verification, double max_real_eigenvalue,
                                    double required_max_real_eigenvalue);

}  // namespace resbed::lmi
