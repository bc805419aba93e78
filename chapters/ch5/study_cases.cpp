/// @file study_cases.cpp
#include "chapters/ch5/study_cases.hpp"

#include "resbed/errors.hpp"

namespace resbed::ch5 {

namespace {

ClosedLoopCase base_case() {
  ClosedLoopCase c;
  c.arm = RobotArmParameters{};
  c.agent = SecureArmAgentConfig{};
  c.agent.estimator.monitoring.step = 1e-4;
  c.attack = SparseAttack{};
  c.duration = 20.0;
  return c;
}

/// The variations shared by both families, applied to `c` by suffix.
std::vector<ClosedLoopCase> variants(const ClosedLoopCase& base, const std::string& prefix) {
  std::vector<ClosedLoopCase> out;
  auto add = [&](const std::string& suffix, auto&& edit) {
    ClosedLoopCase c = base;
    c.name = prefix + suffix;
    edit(c);
    out.push_back(c);
  };
  add("", [](ClosedLoopCase&) {});
  add("_diagnostic",
      [](ClosedLoopCase& c) { c.agent.estimator.monitoring.quantity = MonitoringQuantity::kTrueStateDiagnostic; });
  add("_residual_only", [](ClosedLoopCase& c) { c.agent.estimator.monitoring.kept_set_consistency = false; });
  add("_printed_floor", [](ClosedLoopCase& c) {
    c.agent.estimator.monitoring.quantity = MonitoringQuantity::kOutputResidualPrintedFloor;
  });
  add("_torque", [](ClosedLoopCase& c) { c.arm.disturbance_scale = DisturbanceScale::kTorque; });
  add("_h1ms", [](ClosedLoopCase& c) { c.agent.estimator.monitoring.step = 1e-3; });
  add("_no_switching", [](ClosedLoopCase& c) {
    c.agent.estimator.attacked = 0;
    c.agent.estimator.switching_enabled = false;
  });
  add("_mu5", [](ClosedLoopCase& c) { c.agent.estimator.mu = 5.0; });
  add("_s3", [](ClosedLoopCase& c) { c.agent.estimator.attacked = 3; });
  add("_s3_three_attacked", [](ClosedLoopCase& c) {
    c.agent.estimator.attacked = 3;
    c.attack->sensors = {2, 3, 4};
  });
  add("_ramp", [](ClosedLoopCase& c) { c.attack->slope = 2.0; });
  add("_late_attack", [](ClosedLoopCase& c) { c.attack->start = 10.0; });
  return out;
}

}  // namespace

ClosedLoopCase simulation_study_case() {
  ClosedLoopCase c = base_case();
  c.name = "sim";
  c.arm.x0 = Eigen::Vector2d(0.6, 0.0);
  c.agent.law = ControlLaw::kOpenLoop;
  return c;
}

ClosedLoopCase experiment2_attacked_case() {
  ClosedLoopCase c = base_case();
  c.name = "exp2";
  c.arm.x0 = Eigen::Vector2d(0.2, 0.0);
  c.agent.law = ControlLaw::kBackstepping;
  return c;
}

std::vector<ClosedLoopCase> study_cases() {
  std::vector<ClosedLoopCase> out = variants(simulation_study_case(), "sim");
  ClosedLoopCase free = experiment2_attacked_case();
  free.name = "exp2_attack_free";
  free.attack.reset();
  out.push_back(free);
  for (ClosedLoopCase& c : variants(experiment2_attacked_case(), "exp2")) {
    out.push_back(c);
    if (c.name == "exp2_mu5") {
      ClosedLoopCase z = experiment2_attacked_case();
      z.name = "exp2_z1_estimate";
      z.agent.gains.z1_source = Z1Source::kEstimate;
      out.push_back(z);
    }
  }
  // Robustness beyond section 5.5's single set-up: other initial angles,
  // attack sizes and desired trajectories.
  auto robust = [&](ClosedLoopCase c, const std::string& name, auto&& edit) {
    c.name = name;
    edit(c);
    out.push_back(c);
  };
  robust(simulation_study_case(), "sim_x0_1.0", [](ClosedLoopCase& c) { c.arm.x0 = Eigen::Vector2d(1.0, 0.0); });
  robust(simulation_study_case(), "sim_x0_-0.3", [](ClosedLoopCase& c) { c.arm.x0 = Eigen::Vector2d(-0.3, 0.0); });
  robust(simulation_study_case(), "sim_attack_1", [](ClosedLoopCase& c) { c.attack->offset = 1.0; });
  robust(simulation_study_case(), "sim_attack_-3", [](ClosedLoopCase& c) { c.attack->offset = -3.0; });
  robust(experiment2_attacked_case(), "exp2_attack_1", [](ClosedLoopCase& c) { c.attack->offset = 1.0; });
  robust(experiment2_attacked_case(), "exp2_attack_-3", [](ClosedLoopCase& c) { c.attack->offset = -3.0; });
  robust(experiment2_attacked_case(), "exp2_x1d_0.1", [](ClosedLoopCase& c) { c.agent.desired.amplitude = 0.1; });
  robust(experiment2_attacked_case(), "exp2_x1d_1.0_2t", [](ClosedLoopCase& c) {
    c.agent.desired.amplitude = 1.0;
    c.agent.desired.angular_frequency = 2.0;
  });
  robust(experiment2_attacked_case(), "exp2_x1d_step_0.5", [](ClosedLoopCase& c) {
    c.agent.desired = Sinusoid{0.5, 0.0, 1.0, 0.0};  // constant x1d = 0.5 rad
  });
  // A constant x1d = (pi + 2.5) / 2 = 2.82 rad makes the first mode (bias c = 2.5)
  // gravity-consistent at rest: sin(x1 + c) = sin(x1) at x1 = (pi - c) / 2.
  robust(experiment2_attacked_case(), "exp2_x1d_stealthy", [](ClosedLoopCase& c) {
    c.agent.desired = Sinusoid{(3.141592653589793 + 2.5) / 2.0, 0.0, 1.0, 0.0};
  });
  robust(experiment2_attacked_case(), "exp2_x1d_stealthy_residual_only", [](ClosedLoopCase& c) {
    c.agent.desired = Sinusoid{(3.141592653589793 + 2.5) / 2.0, 0.0, 1.0, 0.0};
    c.agent.estimator.monitoring.kept_set_consistency = false;
  });
  return out;
}

ClosedLoopCase study_case(const std::string& name) {
  for (ClosedLoopCase& c : study_cases())
    if (c.name == name) return c;
  throw Error("no chapter-5 study case named '" + name + "'");
}

}  // namespace resbed::ch5
