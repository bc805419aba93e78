/// @file fmu_plant.cpp
#include "plant/fmu/fmu_plant.hpp"

#include <algorithm>
#include <limits>

#include "plant/fmu/fmu_archive.hpp"
#include "resbed/cvode_integrator.hpp"
#include "resbed/ode_system.hpp"
#include "resbed/spec/reader.hpp"

namespace resbed::fmu {

namespace {

constexpr double kNever = std::numeric_limits<double>::infinity();

fmi2ValueReference vr_of(const ModelDescription& md, const std::string& name) {
  const ScalarVariable* v = md.find(name);
  if (v == nullptr) throw Error("fmu plant: no variable '" + name + "' (the spec was not validated)");
  return v->value_reference;
}

std::vector<fmi2ValueReference> vrs_of(const ModelDescription& md, const std::vector<std::string>& names) {
  std::vector<fmi2ValueReference> out;
  for (const std::string& n : names) out.push_back(vr_of(md, n));
  return out;
}

}  // namespace

FmuPlantModel::FmuPlantModel(const FmuSpec& spec, const std::string& folder, double stop_time) : spec_(spec) {
  const ModelDescription& md = spec_.description;
  FmuArchive(spec_.path).extract_to(folder);
  instance_ = std::make_unique<FmuInstance>(folder, md, spec_.chosen(), "plant");
  state_vrs_ = vrs_of(md, spec_.state_names);
  for (const auto& channel : spec_.inputs)
    for (const std::string& n : channel) input_vrs_.push_back(vr_of(md, n));
  noise_vrs_ = vrs_of(md, spec_.noise.inputs);
  for (const FmuSensorSpec& s : spec_.sensors) {
    auto& entry = sensors_.emplace_back(s.agent, std::vector<std::vector<fmi2ValueReference>>{});
    for (const auto& channel : s.channels) entry.second.push_back(vrs_of(md, channel));
  }
  const Fmi2Api& api = instance_->api();
  fmi2Component c = instance_->component();
  instance_->check(api.SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, stop_time), "fmi2SetupExperiment", 0.0);
  for (const FmuParameter& p : spec_.parameters) {
    const fmi2ValueReference vr = vr_of(md, p.name);
    instance_->check(api.SetReal(c, &vr, 1, &p.value), "fmi2SetReal", 0.0);
  }
  instance_->check(api.EnterInitializationMode(c), "fmi2EnterInitializationMode", 0.0);
  instance_->check(api.ExitInitializationMode(c), "fmi2ExitInitializationMode", 0.0);
  first_time_event_ = spec_.chosen() == Interface::kModelExchange ? discrete_states(0.0) : kNever;
  initial_state_.resize(state_size());
  instance_->get(state_vrs_, initial_state_.data(), 0.0);
}

double FmuPlantModel::discrete_states(double t) const {
  const Fmi2Api& api = instance_->api();
  fmi2Component c = instance_->component();
  fmi2EventInfo info{};
  info.newDiscreteStatesNeeded = fmi2True;
  while (info.newDiscreteStatesNeeded == fmi2True) {
    instance_->check(api.NewDiscreteStates(c, &info), "fmi2NewDiscreteStates", t);
    if (info.terminateSimulation == fmi2True)
      throw RunError("plant: FMU '" + spec_.description.model_name + "' asked to terminate the simulation at t = " +
                     spec::fmt(t) + " s (fmi2NewDiscreteStates)");
  }
  instance_->check(api.EnterContinuousTimeMode(c), "fmi2EnterContinuousTimeMode", t);
  return info.nextEventTimeDefined == fmi2True ? info.nextEventTime : kNever;
}

void FmuPlantModel::derivatives(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                                const Eigen::VectorXd& w, Eigen::VectorXd& xdot) const {
  if (spec_.chosen() != Interface::kModelExchange)
    throw Error("fmu plant: a co_simulation FMU has no derivatives (use interface: model_exchange)");
  const Fmi2Api& api = instance_->api();
  fmi2Component c = instance_->component();
  const std::size_t n = spec_.description.states.size();
  if (static_cast<std::size_t>(x.size()) != n)
    throw Error("fmu plant: derivatives of " + std::to_string(x.size()) + " entries, the FMU has " +
                std::to_string(n) + " continuous states");
  instance_->check(api.SetTime(c, t), "fmi2SetTime", t);
  instance_->set(input_vrs_, u.data(), t);
  instance_->set(noise_vrs_, w.data(), t);
  instance_->check(api.SetContinuousStates(c, x.data(), n), "fmi2SetContinuousStates", t);
  xdot.resize(static_cast<Eigen::Index>(n));
  instance_->check(api.GetDerivatives(c, xdot.data(), n), "fmi2GetDerivatives", t);
}

std::vector<int> FmuPlantModel::sensor_ids() const {
  std::vector<int> ids;
  for (const auto& s : sensors_) ids.push_back(s.first);
  return ids;
}

const std::vector<fmi2ValueReference>& FmuPlantModel::channel_vrs(int sensor, int channel) const {
  for (const auto& s : sensors_)
    if (s.first == sensor && channel >= 0 && channel < static_cast<int>(s.second.size()))
      return s.second[static_cast<std::size_t>(channel)];
  throw Error("fmu plant: no channel " + std::to_string(channel) + " of sensor " + std::to_string(sensor));
}

std::vector<int> FmuPlantModel::channel_sizes(int sensor) const {
  for (const auto& s : sensors_)
    if (s.first == sensor) {
      std::vector<int> sizes;
      for (const auto& ch : s.second) sizes.push_back(static_cast<int>(ch.size()));
      return sizes;
    }
  throw Error("fmu plant: no sensor " + std::to_string(sensor));
}

Eigen::VectorXd FmuPlantModel::measure(double t, const Eigen::VectorXd& /*x*/, int sensor, int channel) const {
  const std::vector<fmi2ValueReference>& vrs = channel_vrs(sensor, channel);
  Eigen::VectorXd y(static_cast<Eigen::Index>(vrs.size()));
  instance_->get(vrs, y.data(), t);
  return y;
}

namespace {

/// x' = fmi2GetDerivatives at (t, x) with the interval's inputs already set;
/// the event indicators as root functions.
class FmuOde final : public OdeSystem {
 public:
  explicit FmuOde(const FmuPlantModel& m) : m_(m), n_(m.continuous_state_count()) {}
  int size() const override { return n_; }
  std::string entry_name(int i) const override {
    const ModelDescription& md = m_.spec().description;
    return md.variables[static_cast<std::size_t>(md.states[static_cast<std::size_t>(i)])].name;
  }
  void rhs(double t, const Eigen::VectorXd& x, Eigen::VectorXd& xdot) const override {
    at(t, x);
    m_.instance().check(m_.instance().api().GetDerivatives(m_.instance().component(), xdot.data(), n_),
                        "fmi2GetDerivatives", t);
  }
  int root_count() const override { return m_.spec().description.event_indicators; }
  void roots(double t, const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> g) const override {
    at(t, x);
    Eigen::VectorXd z(root_count());
    m_.instance().check(m_.instance().api().GetEventIndicators(m_.instance().component(), z.data(), z.size()),
                        "fmi2GetEventIndicators", t);
    g = z;
  }
  /// fmi2SetTime, fmi2SetContinuousStates.
  void at(double t, const Eigen::VectorXd& x) const {
    FmuInstance& f = m_.instance();
    f.check(f.api().SetTime(f.component(), t), "fmi2SetTime", t);
    f.check(f.api().SetContinuousStates(f.component(), x.data(), static_cast<std::size_t>(n_)),
            "fmi2SetContinuousStates", t);
  }

 private:
  const FmuPlantModel& m_;
  int n_;
};

}  // namespace

/// Model Exchange: CVODE one internal step at a time (see fmu_plant.hpp).
class FmuModelExchangeStepper final : public PlantStepper {
 public:
  FmuModelExchangeStepper(const FmuPlantModel& m, const IntegratorSpec& integrator)
      : m_(m), ode_(m), cvode_(m.continuous_state_count(), integrator), next_event_(m.first_time_event_) {
    x_.resize(m.continuous_state_count());
    FmuInstance& f = m_.instance();
    f.check(f.api().GetContinuousStates(f.component(), x_.data(), static_cast<std::size_t>(x_.size())),
            "fmi2GetContinuousStates", 0.0);
    cvode_.reset(0.0, x_);
    recorded_ = m.initial_state();
  }

  void advance(double t_next, const Eigen::VectorXd& u, const Eigen::VectorXd& w) override {
    if (!(t_next >= t_)) throw Error("fmu plant: t_next " + spec::fmt(t_next) + " before time " + spec::fmt(t_));
    if (t_next == t_) return;
    // A jump of f: restart at (t, x), as PlantSimulator does.
    if (!fresh_ && (u != u_ || w != w_)) cvode_.reset(t_, x_);
    u_ = u;
    w_ = w;
    FmuInstance& f = m_.instance();
    f.set(m_.input_vrs(), u.data(), t_);
    f.set(m_.noise_vrs(), w.data(), t_);
    while (t_ < t_next) {
      if (next_event_ <= t_) {
        event();
        continue;
      }
      const IntegrationStep s = cvode_.step(ode_, std::min(t_next, next_event_));
      t_ = s.t;
      x_ = cvode_.state();
      ode_.at(t_, x_);
      fmi2Boolean enter = fmi2False, terminate = fmi2False;
      f.check(f.api().CompletedIntegratorStep(f.component(), fmi2True, &enter, &terminate),
              "fmi2CompletedIntegratorStep", t_);
      if (terminate == fmi2True)
        throw RunError("plant: FMU '" + m_.spec().description.model_name + "' asked to terminate the simulation at t = " +
                       spec::fmt(t_) + " s (fmi2CompletedIntegratorStep)");
      if (enter == fmi2True || !s.roots.empty() || t_ >= next_event_) event();
    }
    fresh_ = false;
    f.get(m_.state_vrs(), recorded_.data(), t_);
  }

  const Eigen::VectorXd& state() const override { return recorded_; }
  double time() const override { return t_; }
  Eigen::VectorXd measure(int sensor, int channel) const override { return m_.measure(t_, x_, sensor, channel); }

 private:
  /// An event at t_: event mode, the discrete-states loop, the states as the
  /// FMU left them, and CVODE restarted there.
  void event() {
    FmuInstance& f = m_.instance();
    f.check(f.api().EnterEventMode(f.component()), "fmi2EnterEventMode", t_);
    next_event_ = m_.discrete_states(t_);
    if (next_event_ <= t_)
      throw RunError("plant: FMU '" + m_.spec().description.model_name + "': its next time event (t = " +
                     spec::fmt(next_event_) + " s) is not after the event it just handled at t = " + spec::fmt(t_) + " s");
    f.check(f.api().GetContinuousStates(f.component(), x_.data(), static_cast<std::size_t>(x_.size())),
            "fmi2GetContinuousStates", t_);
    cvode_.reset(t_, x_);
    ++events_;
  }

  const FmuPlantModel& m_;
  FmuOde ode_;
  CvodeIntegrator cvode_;
  double t_ = 0.0;
  double next_event_;
  Eigen::VectorXd x_, recorded_, u_, w_;
  bool fresh_ = true;
  long events_ = 0;
};

namespace {

/// Co-Simulation: fmi2DoStep over each lockstep interval.
class FmuCoSimulationStepper final : public PlantStepper {
 public:
  explicit FmuCoSimulationStepper(const FmuPlantModel& m) : m_(m), recorded_(m.initial_state()) {}

  void advance(double t_next, const Eigen::VectorXd& u, const Eigen::VectorXd& w) override {
    if (!(t_next >= t_)) throw Error("fmu plant: t_next " + spec::fmt(t_next) + " before time " + spec::fmt(t_));
    if (t_next == t_) return;
    FmuInstance& f = m_.instance();
    f.set(m_.input_vrs(), u.data(), t_);
    f.set(m_.noise_vrs(), w.data(), t_);
    f.check(f.api().DoStep(f.component(), t_, t_next - t_, fmi2True), "fmi2DoStep", t_);
    t_ = t_next;
    f.get(m_.state_vrs(), recorded_.data(), t_);
  }
  const Eigen::VectorXd& state() const override { return recorded_; }
  double time() const override { return t_; }
  Eigen::VectorXd measure(int sensor, int channel) const override {
    return m_.measure(t_, recorded_, sensor, channel);
  }

 private:
  const FmuPlantModel& m_;
  double t_ = 0.0;
  Eigen::VectorXd recorded_;
};

}  // namespace

std::unique_ptr<PlantStepper> FmuPlantModel::make_stepper(const IntegratorSpec& integrator) const {
  if (stepper_made_) throw Error("fmu plant: the FMU instance has a stepper already (one per model)");
  stepper_made_ = true;
  if (spec_.chosen() == Interface::kModelExchange) return std::make_unique<FmuModelExchangeStepper>(*this, integrator);
  return std::make_unique<FmuCoSimulationStepper>(*this);
}

}  // namespace resbed::fmu
