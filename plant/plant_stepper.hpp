/// @file plant_stepper.hpp
/// What the plant node steps: the plant's state over the lockstep intervals
/// [t_k, t_{k+1}] with u and w held. PlantSimulator (CVODE on a PlantModel's
/// f) is one; a model that integrates itself (an FMU: plant/fmu/) brings its
/// own through SelfSteppingPlantModel.
#pragma once

#include <Eigen/Dense>
#include <memory>

#include "resbed/errors.hpp"
#include "resbed/integrator_spec.hpp"
#include "resbed/plant_model.hpp"

namespace resbed {

class PlantStepper {
 public:
  virtual ~PlantStepper() = default;
  /// Integrates [time(), t_next] with u and w held; afterwards time() == t_next.
  virtual void advance(double t_next, const Eigen::VectorXd& u, const Eigen::VectorXd& w) = 0;
  /// The next interval ahead of its input (PlantSimulator::speculate); a
  /// stepper that cannot do so returns false and does nothing.
  virtual bool speculate(double t_next, const Eigen::VectorXd& w) {
    (void)t_next, (void)w;
    return false;
  }
  virtual bool speculating() const { return false; }
  virtual bool speculation_ready() const { return false; }
  virtual Eigen::VectorXd measure_speculated(int sensor, int channel) const {
    (void)sensor, (void)channel;
    throw Error("PlantStepper::measure_speculated: no speculated interval to measure");
  }
  /// The recorded true state at time() (PlantModel::state_names()).
  virtual const Eigen::VectorXd& state() const = 0;
  virtual double time() const = 0;
  /// y_{sensor,channel} at time().
  virtual Eigen::VectorXd measure(int sensor, int channel) const = 0;
};

/// A PlantModel that is not integrated by resbed's CVODE from outside but
/// steps itself (it owns state the PlantModel interface cannot carry).
class SelfSteppingPlantModel : public PlantModel {
 public:
  /// Its stepper, starting at t0 = 0 in the model's initial state. One per model.
  virtual std::unique_ptr<PlantStepper> make_stepper(const IntegratorSpec& integrator) const = 0;
};

/// The stepper of `model`: its own when it is a SelfSteppingPlantModel,
/// else a PlantSimulator with `integrator`.
std::unique_ptr<PlantStepper> make_plant_stepper(const std::shared_ptr<const PlantModel>& model,
                                                 const IntegratorSpec& integrator);

}  // namespace resbed
