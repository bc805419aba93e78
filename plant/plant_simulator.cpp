/// @file plant_simulator.cpp
#include "plant/plant_simulator.hpp"

#include <string>
#include <utility>

#include "resbed/errors.hpp"
#include "resbed/ode_system.hpp"

namespace resbed {

namespace {

/// x' = f(t, x, u, w) with u, w frozen: the ODE of one sample interval.
class HeldInputOde final : public OdeSystem {
 public:
  HeldInputOde(const PlantModel& m, const Eigen::VectorXd& u, const Eigen::VectorXd& w)
      : m_(m), u_(u), w_(w) {}
  int size() const override { return m_.state_size(); }
  void rhs(double t, const Eigen::VectorXd& x, Eigen::VectorXd& xdot) const override {
    m_.derivatives(t, x, u_, w_, xdot);
  }

 private:
  const PlantModel& m_;
  const Eigen::VectorXd& u_;
  const Eigen::VectorXd& w_;
};

const PlantModel& checked(const std::shared_ptr<const PlantModel>& m) {
  if (!m) throw Error("PlantSimulator: null model");
  return *m;
}

}  // namespace

PlantSimulator::PlantSimulator(std::shared_ptr<const PlantModel> model, const IntegratorSpec& integrator,
                               double t0)
    : model_(std::move(model)), integrator_(checked(model_).state_size(), integrator) {
  reset(t0, model_->initial_state());
}

void PlantSimulator::reset(double t0, const Eigen::VectorXd& x0) {
  integrator_.reset(t0, x0);
  t_ = t0;
  x_ = x0;
  fresh_ = true;
}

void PlantSimulator::advance(double t_next, const Eigen::VectorXd& u, const Eigen::VectorXd& w) {
  if (u.size() != model_->input_size() || w.size() != model_->noise_size())
    throw Error("PlantSimulator::advance: u has " + std::to_string(u.size()) + " entries, w " +
                std::to_string(w.size()) + "; the model expects " + std::to_string(model_->input_size()) +
                " and " + std::to_string(model_->noise_size()));
  if (!(t_next >= t_))
    throw Error("PlantSimulator::advance: t_next " + std::to_string(t_next) + " before time " +
                std::to_string(t_));
  if (t_next == t_) return;
  if (!fresh_ && (u != u_ || w != w_)) integrator_.reset(t_, x_);
  u_ = u;
  w_ = w;
  const HeldInputOde ode(*model_, u_, w_);
  integrator_.advance_to(ode, t_next, x_);
  fresh_ = false;
  t_ = t_next;
}

Eigen::VectorXd PlantSimulator::measure(int sensor, int channel) const {
  return model_->measure(t_, x_, sensor, channel);
}

}  // namespace resbed
