/// @file ch3_design_command.hpp
/// `resbed design` for the chapter-3 kinds (ch3_three_stage, ch3_hinf_baseline):
/// solves Omega (3.14), Omega_1 (Theorem 3.4.1) and Omega_2 (3.31), or the
/// baseline's H-infinity LMI (resbed/lmi/ch3_design.hpp), prints the design
/// report next to the thesis' values and writes the per-agent gains for
/// `gains_file:` (sections three_stage: / hinf_baseline:).
#pragma once

#include "design_command.hpp"
#include "resbed/scenario.hpp"

namespace resbed {

/// Exit codes as design_scenario().
int design_ch3_scenario(const Scenario& sc, const DesignOptions& options);

}  // namespace resbed
