/// @file sdp_export.hpp
/// `resbed design --export-sdp`: the compiled SDP as JSON, read by
/// tools/lmi_crosscheck.py and tools/bench_lmi.py.
#pragma once

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "resbed/lmi/problem.hpp"

namespace resbed::lmi {

/// A matrix as a list of rows.
nlohmann::json matrix_json(const Eigen::MatrixXd& M);

/// The compiled SDP (CSDP's dual form) as JSON: form, nz, c, c0, blocks.
nlohmann::json compiled_json(const lmi::CompiledProblem& cp);

/// compiled_json plus the CSDP outcome of solving it (status, code, objective, seconds).
nlohmann::json solved_sdp_json(const lmi::CompiledProblem& cp, const lmi::Solution& solution);

}  // namespace resbed::lmi
