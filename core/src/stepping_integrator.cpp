/// @file stepping_integrator.cpp
#include "resbed/stepping_integrator.hpp"

#include <algorithm>

#include "resbed/arkode_integrator.hpp"
#include "resbed/cvode_integrator.hpp"
#include "resbed/errors.hpp"

namespace resbed {

namespace {

constexpr const char* kBdfPrefix = "CVODE_BDF_";

}  // namespace

std::vector<std::string> stepping_integrator_methods() {
  std::vector<std::string> out;
  for (int q = 1; q <= 5; ++q) out.push_back(kBdfPrefix + std::to_string(q));
  for (const std::string& m : arkode_l_stable_methods()) out.push_back(m);
  return out;
}

std::unique_ptr<SteppingIntegrator> make_stepping_integrator(int n, const SteppingIntegratorSpec& spec) {
  const std::string& m = spec.method;
  if (m.rfind(kBdfPrefix, 0) == 0 && m.size() == std::string(kBdfPrefix).size() + 1 && m.back() >= '1' &&
      m.back() <= '5') {
    IntegratorSpec s;
    s.rtol = spec.rtol;
    s.atol = spec.atol;
    s.max_internal_step = spec.max_internal_step;
    s.max_num_steps = static_cast<int>(std::min<long>(spec.max_num_steps, 2000000000L));
    CvodeOptions o;
    o.max_order = m.back() - '0';
    o.stability_limit_detection = o.max_order >= 3;  // orders 1 and 2 are A-stable
    o.max_nonlinear_iterations = spec.max_nonlinear_iterations;
    o.max_error_test_failures = spec.max_error_test_failures;
    o.max_convergence_failures = spec.max_convergence_failures;
    return std::make_unique<CvodeIntegrator>(n, s, o);
  }
  const auto& dirk = arkode_l_stable_methods();
  if (std::find(dirk.begin(), dirk.end(), m) != dirk.end()) {
    ArkodeSpec s;
    s.method = m;
    s.rtol = spec.rtol;
    s.atol = spec.atol;
    s.max_num_steps = spec.max_num_steps;
    s.max_internal_step = spec.max_internal_step;
    s.max_error_test_failures = spec.max_error_test_failures;
    s.max_convergence_failures = spec.max_convergence_failures;
    s.max_nonlinear_iterations = spec.max_nonlinear_iterations;
    s.predictor = spec.predictor;
    return std::make_unique<ArkodeIntegrator>(n, s);
  }
  std::string list;
  for (const std::string& name : stepping_integrator_methods()) list += (list.empty() ? "" : ", ") + name;
  throw SolverError("stepping integrator: unknown method '" + m + "' (supported: " + list + ")");
}

}  // namespace resbed
