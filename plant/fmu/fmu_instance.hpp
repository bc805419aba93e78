/// @file fmu_instance.hpp
/// One loaded FMU: its shared library (dlopen, RAII), the FMI 2.0 functions
/// resolved from it (fmi2_functions.h), and one instance (fmi2Instantiate ...
/// fmi2FreeInstance) whose logger writes the FMU's messages to the plant's
/// log. Every call's status is checked: fmi2Error, fmi2Fatal (and
/// fmi2Discard, which resbed cannot act on) throw RunError naming the
/// function, the time and the FMU's last logged message.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "plant/fmu/fmi2_functions.h"
#include "plant/fmu/model_description.hpp"

namespace resbed::fmu {

/// The FMI 2.0 functions of one shared library.
struct Fmi2Api {
  decltype(&fmi2GetVersion) GetVersion = nullptr;
  decltype(&fmi2Instantiate) Instantiate = nullptr;
  decltype(&fmi2FreeInstance) FreeInstance = nullptr;
  decltype(&fmi2SetupExperiment) SetupExperiment = nullptr;
  decltype(&fmi2EnterInitializationMode) EnterInitializationMode = nullptr;
  decltype(&fmi2ExitInitializationMode) ExitInitializationMode = nullptr;
  decltype(&fmi2Terminate) Terminate = nullptr;
  decltype(&fmi2GetReal) GetReal = nullptr;
  decltype(&fmi2SetReal) SetReal = nullptr;
  // Model Exchange
  decltype(&fmi2EnterEventMode) EnterEventMode = nullptr;
  decltype(&fmi2NewDiscreteStates) NewDiscreteStates = nullptr;
  decltype(&fmi2EnterContinuousTimeMode) EnterContinuousTimeMode = nullptr;
  decltype(&fmi2CompletedIntegratorStep) CompletedIntegratorStep = nullptr;
  decltype(&fmi2SetTime) SetTime = nullptr;
  decltype(&fmi2SetContinuousStates) SetContinuousStates = nullptr;
  decltype(&fmi2GetDerivatives) GetDerivatives = nullptr;
  decltype(&fmi2GetEventIndicators) GetEventIndicators = nullptr;
  decltype(&fmi2GetContinuousStates) GetContinuousStates = nullptr;
  // Co-Simulation
  decltype(&fmi2DoStep) DoStep = nullptr;
};

/// dlopen'ed library, closed with dlclose.
class SharedLibrary {
 public:
  /// @throws RunError naming dlerror().
  explicit SharedLibrary(const std::string& path);
  ~SharedLibrary();
  SharedLibrary(const SharedLibrary&) = delete;
  SharedLibrary& operator=(const SharedLibrary&) = delete;
  /// The symbol `name`. @throws RunError when the library does not export it.
  void* symbol(const std::string& name) const;

 private:
  void* handle_ = nullptr;
  std::string path_;
};

class FmuInstance {
 public:
  /// Loads `folder`/binaries/linux64/<modelIdentifier>.so of `iface`,
  /// resolves its functions and instantiates it (not visible, logging on),
  /// with resources at `folder`/resources.
  /// @throws RunError when a function is missing or fmi2Instantiate fails.
  FmuInstance(const std::string& folder, const ModelDescription& md, Interface iface, const std::string& instance_name);
  ~FmuInstance();
  FmuInstance(const FmuInstance&) = delete;
  FmuInstance& operator=(const FmuInstance&) = delete;

  const Fmi2Api& api() const { return api_; }
  fmi2Component component() const { return component_; }
  /// Throws RunError unless `status` is fmi2OK or fmi2Warning:
  /// "FMU '<model>': <function> returned fmi2Error at t = <t> s: <logged message>".
  void check(fmi2Status status, const char* function, double t) const;

  /// fmi2GetReal / fmi2SetReal of the value references `vrs`.
  void get(const std::vector<fmi2ValueReference>& vrs, double* values, double t) const;
  void set(const std::vector<fmi2ValueReference>& vrs, const double* values, double t) const;

  /// The logger's sink: the FMU's message, to the plant's log; kept as the last message.
  void log(fmi2Status status, const char* category, const std::string& message);

 private:
  std::string model_;
  SharedLibrary library_;
  Fmi2Api api_;
  fmi2CallbackFunctions callbacks_;
  fmi2Component component_ = nullptr;
  std::string last_message_;  ///< the FMU's last logged message at status fmi2Warning or worse (or any, if none)
  bool last_is_problem_ = false;
};

}  // namespace resbed::fmu
