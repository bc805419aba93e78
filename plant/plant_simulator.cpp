/// @file plant_simulator.cpp
#include "plant/plant_simulator.hpp"

#include <cstring>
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
  std::string entry_name(int i) const override {
    const std::vector<std::string> names = m_.state_names();
    return i >= 0 && i < static_cast<int>(names.size()) ? names[static_cast<std::size_t>(i)] : OdeSystem::entry_name(i);
  }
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
  speculation_.reset();
}

namespace {
void check_sizes(const PlantModel& model, const Eigen::VectorXd& u, const Eigen::VectorXd& w, const char* who) {
  if (u.size() != model.input_size() || w.size() != model.noise_size())
    throw Error(std::string("PlantSimulator::") + who + ": u has " + std::to_string(u.size()) + " entries, w " +
                std::to_string(w.size()) + "; the model expects " + std::to_string(model.input_size()) +
                " and " + std::to_string(model.noise_size()));
}
bool bitwise_equal(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         (a.size() == 0 || std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0);
}
}  // namespace

void PlantSimulator::integrate(double t_next, const Eigen::VectorXd& u, const Eigen::VectorXd& w,
                               Eigen::VectorXd& x_out) {
  if (!fresh_ && (u != u_ || w != w_)) integrator_.reset(t_, x_);
  u_ = u;
  w_ = w;
  const HeldInputOde ode(*model_, u_, w_);
  integrator_.advance_to(ode, t_next, x_out);
  fresh_ = false;
}

void PlantSimulator::advance(double t_next, const Eigen::VectorXd& u, const Eigen::VectorXd& w) {
  check_sizes(*model_, u, w, "advance");
  if (!(t_next >= t_))
    throw Error("PlantSimulator::advance: t_next " + std::to_string(t_next) + " before time " +
                std::to_string(t_));
  if (speculation_) {
    Speculation guess = std::move(*speculation_);
    speculation_.reset();
    if (t_next == guess.t_next && bitwise_equal(u, u_) && bitwise_equal(w, guess.w)) {
      if (guess.failure) {
        fresh_ = true;  // after a failure CVODE restarts at (t_, x_)
        integrator_.reset(t_, x_);
        std::rethrow_exception(guess.failure);
      }
      x_ = std::move(guess.x_next);
      t_ = t_next;
      return;
    }
    // Wrong guess. The guessed interval restarted CVODE; the actual one must
    // restart too (u_, w_ are the last interval's again) or it would have
    // continued a history the speculation overwrote.
    w_ = std::move(guess.last_w);
    if (t_next == t_ || (u == u_ && w == w_))
      throw Error("PlantSimulator::advance: the interval after t = " + std::to_string(t_) +
                  " is not the one speculated (t_next or w differ) and cannot be reproduced");
    integrator_.reset(t_, x_);
    fresh_ = true;
  }
  if (t_next == t_) return;
  integrate(t_next, u, w, x_);
  t_ = t_next;
}

bool PlantSimulator::speculate(double t_next, const Eigen::VectorXd& w) {
  if (w.size() != model_->noise_size())
    throw Error("PlantSimulator::speculate: w has " + std::to_string(w.size()) + " entries; the model expects " +
                std::to_string(model_->noise_size()));
  if (!(t_next > t_))
    throw Error("PlantSimulator::speculate: t_next " + std::to_string(t_next) + " not after time " +
                std::to_string(t_));
  if (speculation_) throw Error("PlantSimulator::speculate: an interval is already speculated");
  if (fresh_ || !(w != w_)) return false;  // nothing to guess from, or no restart to rely on
  Speculation guess{t_next, w, Eigen::VectorXd(), w_, nullptr};
  try {
    const Eigen::VectorXd held = u_;  // integrate() assigns u_ from its argument
    integrate(t_next, held, w, guess.x_next);
  } catch (...) {
    guess.failure = std::current_exception();
  }
  speculation_ = std::move(guess);
  return true;
}

Eigen::VectorXd PlantSimulator::measure(int sensor, int channel) const {
  return model_->measure(t_, x_, sensor, channel);
}

Eigen::VectorXd PlantSimulator::measure_speculated(int sensor, int channel) const {
  if (!speculation_ready()) throw Error("PlantSimulator::measure_speculated: no speculated interval to measure");
  return model_->measure(speculation_->t_next, speculation_->x_next, sensor, channel);
}

std::unique_ptr<PlantStepper> make_plant_stepper(const std::shared_ptr<const PlantModel>& model,
                                                 const IntegratorSpec& integrator) {
  if (const auto* self = dynamic_cast<const SelfSteppingPlantModel*>(model.get())) return self->make_stepper(integrator);
  return std::make_unique<PlantSimulator>(model, integrator, 0.0);
}

}  // namespace resbed
