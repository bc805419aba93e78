/// @file fmu_plant.hpp
/// The plant of an FMU (plant kind `fmu`): the FMU unpacked into a folder,
/// loaded and initialised (FMI 2.0: fmi2Instantiate, fmi2SetupExperiment,
/// the scenario's parameters, fmi2EnterInitializationMode,
/// fmi2ExitInitializationMode; Model Exchange: the fmi2NewDiscreteStates
/// loop and fmi2EnterContinuousTimeMode), stepped by its stepper:
///
/// * Model Exchange: resbed's CVODE (CvodeIntegrator::step, the plant's
///   `integrator:`) on x' = fmi2GetDerivatives(t, x, u, w), one internal step
///   at a time, each followed by fmi2CompletedIntegratorStep. The event
///   indicators are CVODE's root functions; a located root, a time event
///   (nextEventTime) or a step that asks for one ends the step there and is
///   handled by fmi2EnterEventMode, the fmi2NewDiscreteStates loop and
///   fmi2EnterContinuousTimeMode, after which CVODE restarts at the
///   (possibly re-initialised) states. As PlantSimulator, CVODE restarts
///   where u or w change.
/// * Co-Simulation: fmi2DoStep(t_k, h) per lockstep step with u_k, w_k set.
///
/// u and w are written to the FMU's input variables (fmi2SetReal) at the
/// start of every interval; the measurements are output variables read with
/// fmi2GetReal; the recorded state is `state_names` read with fmi2GetReal.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "plant/fmu/fmu_instance.hpp"
#include "plant/fmu/fmu_spec.hpp"
#include "plant/plant_stepper.hpp"

namespace resbed::fmu {

class FmuPlantModel final : public SelfSteppingPlantModel {
 public:
  /// Unpacks spec.path into `folder`, loads and initialises the FMU.
  /// @pre spec validated (plant kind `fmu`). @throws RunError, FmuError.
  FmuPlantModel(const FmuSpec& spec, const std::string& folder, double stop_time);

  int state_size() const override { return static_cast<int>(state_vrs_.size()); }
  int input_size() const override { return static_cast<int>(input_vrs_.size()); }
  int noise_size() const override { return static_cast<int>(noise_vrs_.size()); }
  std::vector<std::string> state_names() const override { return spec_.state_names; }
  Eigen::VectorXd initial_state() const override { return initial_state_; }
  /// Model Exchange only (the sample-free reference): fmi2SetTime,
  /// fmi2SetContinuousStates of x (the recorded state must be the continuous
  /// states), u and w, fmi2GetDerivatives. @throws Error for Co-Simulation.
  void derivatives(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, const Eigen::VectorXd& w,
                   Eigen::VectorXd& xdot) const override;
  std::vector<int> sensor_ids() const override;
  std::vector<int> channel_sizes(int sensor) const override;
  /// The outputs of the channel at the FMU's current point (its stepper's
  /// time()): the FMU's state is its own, so (t, x) must be that point.
  Eigen::VectorXd measure(double t, const Eigen::VectorXd& x, int sensor, int channel) const override;

  std::unique_ptr<PlantStepper> make_stepper(const IntegratorSpec& integrator) const override;

  const FmuSpec& spec() const { return spec_; }
  FmuInstance& instance() const { return *instance_; }
  /// Value references of the recorded state, u, w, and of each sensor channel.
  const std::vector<fmi2ValueReference>& state_vrs() const { return state_vrs_; }
  const std::vector<fmi2ValueReference>& input_vrs() const { return input_vrs_; }
  const std::vector<fmi2ValueReference>& noise_vrs() const { return noise_vrs_; }
  const std::vector<fmi2ValueReference>& channel_vrs(int sensor, int channel) const;
  int continuous_state_count() const { return static_cast<int>(spec_.description.states.size()); }
  /// The event loop of FMI 2.0 section 3.2.2 at t (in event mode on entry):
  /// fmi2NewDiscreteStates until no new discrete states are needed, then
  /// fmi2EnterContinuousTimeMode. Returns the next time event, or +inf.
  /// @throws RunError when the FMU asks to terminate.
  double discrete_states(double t) const;

 private:
  FmuSpec spec_;
  std::unique_ptr<FmuInstance> instance_;
  std::vector<fmi2ValueReference> state_vrs_, input_vrs_, noise_vrs_;
  std::vector<std::pair<int, std::vector<std::vector<fmi2ValueReference>>>> sensors_;
  Eigen::VectorXd initial_state_;
  double first_time_event_ = 0.0;  ///< the time event after initialisation (+inf: none)
  mutable bool stepper_made_ = false;
  friend class FmuModelExchangeStepper;
};

}  // namespace resbed::fmu
