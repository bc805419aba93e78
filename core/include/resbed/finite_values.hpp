/// @file finite_values.hpp
/// A run whose state, measurements, estimates or internals stop being
/// finite numbers ends as a failure that names the process, the quantity
/// and the step (docs/failure-modes.md), never as a success with inf/nan
/// traces (which JSON and the metrics would turn into null).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace resbed {

/// Throws RunError "<who>: step <k>: <what> <name> is not finite (<value>)"
/// for the first entry of `values` that is inf or nan; `names` names the
/// entries (an entry without a name is "entry <i>", 1-based).
void require_finite(const Eigen::VectorXd& values, const std::vector<std::string>& names, const std::string& what,
                    const std::string& who, uint32_t k);

}  // namespace resbed
