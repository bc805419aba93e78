#include "chapters/ch6/actuator_fault_schedule.hpp"

#include <set>
#include <string>
#include <utility>

#include "resbed/errors.hpp"

namespace resbed::ch6 {

namespace {
constexpr double kTimeTolerance = 1e-9;  // [s]
}

ActuatorFaultSchedule::ActuatorFaultSchedule(std::vector<ActuatorFault> faults) : faults_(std::move(faults)) {
  std::set<std::pair<int, int>> seen;
  for (const auto& f : faults_) {
    const std::string where = "actuator fault (" + std::to_string(f.agent) + ", " + std::to_string(f.element) + ")";
    if (f.agent < 1 || f.element < 1) throw Error(where + ": agent and element are 1-based");
    if (f.factor == 0.0) throw Error(where + ": delta must be nonzero (6.3)");
    if (!(f.time >= 0.0)) throw Error(where + ": time must be >= 0");
    if (!seen.insert({f.agent, f.element}).second) throw Error(where + ": one fault per actuator (6.3)");
  }
}

ActuatorFaultSchedule ActuatorFaultSchedule::thesis_section_6_5() {
  return ActuatorFaultSchedule({{1, 1, 1.0, -1.0}, {1, 2, 5.0, 0.7}, {2, 1, 10.0, 0.3}, {3, 1, 2.0, -1.0},
                                {3, 2, 20.0, 0.5}});
}

Eigen::VectorXd ActuatorFaultSchedule::effectiveness(int agent, int q, double t) const {
  Eigen::VectorXd d = Eigen::VectorXd::Ones(q);
  for (const auto& f : faults_) {
    if (f.agent != agent) continue;
    if (f.element > q)
      throw Error("actuator fault (" + std::to_string(f.agent) + ", " + std::to_string(f.element) +
                  "): agent has only " + std::to_string(q) + " actuators");
    if (t >= f.time - kTimeTolerance) d[f.element - 1] = f.factor;
  }
  return d;
}

Eigen::VectorXd ActuatorFaultSchedule::apply(int agent, double t, const Eigen::VectorXd& commanded) const {
  return effectiveness(agent, static_cast<int>(commanded.size()), t).cwiseProduct(commanded);
}

}  // namespace resbed::ch6
