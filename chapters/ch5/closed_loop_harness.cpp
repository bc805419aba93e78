/// @file closed_loop_harness.cpp
#include "ch5/closed_loop_harness.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "resbed/cvode_integrator.hpp"
#include "resbed/errors.hpp"
#include "resbed/ode_system.hpp"
#include "resbed/rng.hpp"

namespace resbed::ch5 {

namespace {

/// (5.4) with u and w held over the interval.
class HeldArmOde final : public OdeSystem {
 public:
  explicit HeldArmOde(const RobotArmModel& model) : model_(model), u_(1), w_(1) {}
  void hold(double u, double w) {
    u_(0) = u;
    w_(0) = w;
  }
  int size() const override { return 2; }
  void rhs(double t, const Eigen::VectorXd& x, Eigen::VectorXd& xdot) const override {
    model_.derivatives(t, x, u_, w_, xdot);
  }

 private:
  const RobotArmModel& model_;
  Eigen::VectorXd u_, w_;
};

}  // namespace

ClosedLoopResult run_closed_loop(const ClosedLoopCase& c) {
  const double h = c.agent.estimator.monitoring.step;
  if (!(c.duration > 0.0) || !(h > 0.0)) throw Error("run_closed_loop: duration and step must be > 0");
  const RobotArmModel model(c.arm);
  SecureArmAgent agent(c.arm, c.agent);
  const int l = c.arm.encoder_count;
  const auto steps = static_cast<int64_t>(std::llround(c.duration / h));
  const double tail_start = 0.8 * c.duration;

  Rng noise(derive_seed(c.seed, "plant.noise"));
  CvodeIntegrator cvode(2, c.integrator);
  HeldArmOde ode(model);
  Eigen::VectorXd x = model.initial_state();

  ClosedLoopResult r;
  r.error_bound = agent.estimator().design().asymptotic_error_bound();
  r.mu_condition = agent.estimator().mu_condition_holds();
  r.residual_floor = agent.estimator().monitor().residual_floor();
  const bool control = c.agent.law == ControlLaw::kBackstepping;
  double sum_u2 = 0.0, track_tail = 0.0;
  Eigen::VectorXd y(l);
  for (int64_t k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * h;
    const Eigen::VectorXd a = c.attack ? c.attack->value(l, t) : Eigen::VectorXd::Zero(l);
    for (int i = 0; i < l; ++i) y(i) = x(0) + a(i);
    agent.update(t, y, x(0));  // x(0) is read only by the labelled diagnostic monitoring
    const double u = agent.actuation();
    const Eigen::VectorXd xhat = agent.estimator().estimate();
    const double e1 = x(0) - xhat(0), e2 = x(1) - xhat(1);
    r.max_abs_x2 = std::max(r.max_abs_x2, std::abs(x(1)));
    r.max_abs_u = std::max(r.max_abs_u, std::abs(u));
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
    if (k == steps) break;
    sum_u2 += u * u;
    const double w = c.arm.disturbance_bound * (2.0 * noise.uniform01() - 1.0);
    ode.hold(u, w);
    cvode.reset(t, x);
    cvode.advance_to(ode, static_cast<double>(k + 1) * h, x);
    if (!x.allFinite()) throw SolverError("run_closed_loop: plant state is not finite");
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
  r.control_rms = std::sqrt(sum_u2 / static_cast<double>(std::max<int64_t>(steps, 1)));
  return r;
}

}  // namespace resbed::ch5
