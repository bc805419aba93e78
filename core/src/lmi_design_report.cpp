#include "resbed/lmi/design_report.hpp"

namespace resbed::lmi {

std::string design_failure(const std::string& lmi, const Solution& solution, const Verification& verification,
                           bool closed_loop_ok, double max_real_eigenvalue) {
  std::string out = lmi + ": solver " + to_string(solution.status) + " (CSDP code " +
                    std::to_string(solution.solver_code) + ": " + solution.solver_message + ")";
  if (solution.status == SolveStatus::kInfeasible) return out;
  if (!verification.passed) out += "; " + verification.summary();
  if (!closed_loop_ok) out += "; closed loop max Re lambda " + std::to_string(max_real_eigenvalue);
  return out;
}

nlohmann::ordered_json solver_facts(const Solution& solution) {
  return {{"name", "csdp"},
          {"status", to_string(solution.status)},
          {"code", solution.solver_code},
          {"message", solution.solver_message}};
}

nlohmann::ordered_json margin_facts(const Verification& verification, double max_real_eigenvalue,
                                    double required_max_real_eigenvalue) {
  nlohmann::ordered_json lmis = nlohmann::ordered_json::array();
  for (const auto& c : verification.checks) lmis.push_back({{"name", c.name}, {"slack", c.slack}, {"required", c.required}});
  return {{"verified", verification.passed},
          {"min_slack_over_required", verification.min_slack_over_required()},
          {"closed_loop_max_real_eigenvalue", max_real_eigenvalue},
          {"required_max_real_eigenvalue", required_max_real_eigenvalue},
          {"lmis", lmis}};
}

}  // namespace resbed::lmi
