#include "resbed/finite_values.hpp"

#include <cmath>

#include "resbed/csv_trace.hpp"
#include "resbed/errors.hpp"

namespace resbed {

void require_finite(const Eigen::VectorXd& values, const std::vector<std::string>& names, const std::string& what,
                    const std::string& who, uint32_t k) {
  for (Eigen::Index i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw RunError(who + ": step " + std::to_string(k) + ": " + what + " " +
                     (static_cast<std::size_t>(i) < names.size() ? names[static_cast<std::size_t>(i)]
                                                                 : "entry " + std::to_string(i + 1)) +
                     " is not finite (" + format_double(values[i]) + ")");
}

}  // namespace resbed
