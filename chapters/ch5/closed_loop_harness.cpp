/// @file closed_loop_harness.cpp
#include "chapters/ch5/closed_loop_harness.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "plant/noise_source.hpp"
#include "plant/plant_simulator.hpp"
#include "resbed/errors.hpp"
#include "resbed/rng.hpp"

namespace resbed::ch5 {

ClosedLoopResult run_closed_loop(const ClosedLoopCase& c) {
  const double h = c.agent.estimator.monitoring.step;
  if (!(c.duration > 0.0) || !(h > 0.0)) throw Error("run_closed_loop: duration and step must be > 0");
  const RobotArmModel model(c.arm);
  SecureArmAgent agent(c.arm, c.agent);
  const int l = c.arm.encoder_count;
  const auto steps = static_cast<int64_t>(std::llround(c.duration / h));
  const double tail_start = 0.8 * c.duration;

  // The plant node's own parts (plant/plant_node.cpp): the noise stream of
  // the descriptor and PlantSimulator, so that this loop and a DDS run agree
  // sample for sample (tests/test_ch5_scenario.cpp compares them).
  NoiseSpec noise_spec;
  if (c.arm.disturbance_bound > 0.0) noise_spec = {NoiseSpec::Kind::kUniformBall, c.arm.disturbance_bound * c.arm.disturbance_bound};
  NoiseSource noise(noise_spec, 1, derive_seed(c.seed, "plant.noise"));
  PlantSimulator plant(std::make_shared<RobotArmModel>(c.arm), c.integrator, 0.0);
  const int sensor = c.arm.sensor_agent;

  ClosedLoopResult r;
  r.error_bound = agent.estimator().design().asymptotic_error_bound();
  r.mu_condition = agent.estimator().mu_condition_holds();
  r.residual_floor = agent.estimator().monitor().residual_floor();
  const bool control = c.agent.law != ControlLaw::kOpenLoop;
  double sum_u2 = 0.0, track_tail = 0.0;
  Eigen::VectorXd y(l), u_held = Eigen::VectorXd::Zero(1), w_held = Eigen::VectorXd::Zero(1);
  // Samples k = 0 .. steps at t_k = k h (steps + 1 samples), as the lockstep shells run them.
  for (int64_t k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * h;
    if (k > 0) plant.advance(t, u_held, w_held);
    const Eigen::VectorXd x = plant.state();
    if (!x.allFinite()) throw SolverError("run_closed_loop: plant state is not finite");
    const Eigen::VectorXd a = c.attack ? c.attack->value(l, t) : Eigen::VectorXd::Zero(l);
    for (int i = 0; i < l; ++i) y(i) = plant.measure(sensor, i)(0) + a(i);
    agent.update(t, y, x(0));  // x(0) is read only by the labelled diagnostic monitoring
    const double u = agent.actuation();
    const Eigen::VectorXd xhat = agent.estimator().estimate();
    const double e1 = x(0) - xhat(0), e2 = x(1) - xhat(1);
    r.max_abs_x2 = std::max(r.max_abs_x2, std::abs(x(1)));
    r.max_abs_u = std::max(r.max_abs_u, std::abs(u));
    sum_u2 += u * u;
    if (t >= tail_start) {
      r.error_tail = std::max(r.error_tail, std::hypot(e1, e2));
      r.error_tail_x1 = std::max(r.error_tail_x1, std::abs(e1));
      r.residual_tail = std::max(r.residual_tail, std::abs(agent.estimator().residual()));
      if (control) track_tail = std::max(track_tail, std::abs(x(0) - agent.desired_angle(t)));
    }
    if (c.keep_trace) {
      const SecureEstimator& e = agent.estimator();
      r.trace.push_back(TraceRow{t, x(0), x(1), xhat(0), xhat(1), u, e.y_eta(), agent.desired_angle(t), e.psi(),
                                 e.varpi(), e.residual(), e.mode(), e.switched()});
    }
    u_held(0) = u;
    w_held = noise.draw();
    agent.advance();
  }
  const SecureEstimator& e = agent.estimator();
  r.switch_times = e.switch_times();
  r.switch_count = e.switch_count();
  r.final_excluded = e.excluded_sensors();
  std::vector<int> attacked = c.attack ? c.attack->sensors : std::vector<int>{};
  r.final_mode_attack_free = std::all_of(attacked.begin(), attacked.end(), [&](int i) {
    return std::find(r.final_excluded.begin(), r.final_excluded.end(), i) != r.final_excluded.end();
  });
  if (r.final_mode_attack_free && c.attack) r.identified_at = r.switch_times.empty() ? 0.0 : r.switch_times.back();
  if (control) r.tracking_error_tail = track_tail;
  r.control_rms = std::sqrt(sum_u2 / static_cast<double>(steps + 1));
  return r;
}

}  // namespace resbed::ch5
