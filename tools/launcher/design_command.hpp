/// @file design_command.hpp
/// `resbed design SCENARIO [--out FILE] [--export-sdp FILE]`: runs the LMI
/// design the scenario's `design:` section asks for (its design kind,
/// registry.hpp), prints the kind's report and writes the gains file
/// (gains_file_yaml(), docs/lmi.md).
#pragma once

#include <string>
#include <vector>

namespace resbed {

struct DesignOptions {
  std::string scenario_path;
  std::vector<std::string> overrides;  ///< --set key=value, as for `resbed run`
  std::string out_path;                ///< empty: <scenario name>.gains.yaml in the current directory
  std::string export_sdp;              ///< optional: the solved SDP as JSON (tools/lmi_crosscheck.py)
};

/// Exit codes: 0 designed and verified, 1 infeasible / failed / not verified
/// (the message names the LMI and the parameters), 2 bad input.
int design_scenario(const DesignOptions& options);

}  // namespace resbed
