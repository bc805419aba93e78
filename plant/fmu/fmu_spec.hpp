/// @file fmu_spec.hpp
/// The spec of plant kind `fmu`: an FMI 2.0 FMU (Model Exchange or
/// Co-Simulation) behind resbed's sensors, middlebox and agents
/// (docs/scenarios.md "A plant from an FMU").
#pragma once

#include <string>
#include <vector>

#include "plant/fmu/model_description.hpp"
#include "resbed/plant_descriptor.hpp"
#include "resbed/spec/choices.hpp"

namespace resbed {

enum class FmuInterfaceChoice { kDefault, kModelExchange, kCoSimulation };
inline const spec::Choices<FmuInterfaceChoice> kFmuInterfaces{
    "FMU interface",
    {{"default", FmuInterfaceChoice::kDefault},
     {"model_exchange", FmuInterfaceChoice::kModelExchange},
     {"co_simulation", FmuInterfaceChoice::kCoSimulation}}};

/// A variable set before initialisation (fmi2SetReal before fmi2EnterInitializationMode).
struct FmuParameter {
  std::string name;
  double value = 0.0;
};

/// The sensor of one agent: each channel a list of FMU output variables.
struct FmuSensorSpec {
  int agent = 0;
  std::vector<std::vector<std::string>> channels;
};

struct FmuNoiseSpec {
  NoiseSpec noise;                  ///< w, drawn by the plant node as for the built-in plants
  std::vector<std::string> inputs;  ///< the FMU input variables w is written to (w has one entry per input)
};

struct FmuSpec {
  std::string path;  ///< the .fmu; relative to the scenario file as written, absolute once read
  FmuInterfaceChoice interface = FmuInterfaceChoice::kDefault;  ///< resolved by validate: never kDefault after it
  std::vector<FmuParameter> parameters;
  std::vector<std::vector<std::string>> inputs;  ///< per actuation channel: FMU input variables
  std::vector<FmuSensorSpec> sensors;            ///< ascending by agent
  std::vector<std::string> state_names;          ///< the recorded true state (default: the continuous states)
  int compared_states = 0;                       ///< leading state_names entries the agents estimate
  FmuNoiseSpec noise;
  /// The parsed modelDescription.xml (set by validate; not a key).
  fmu::ModelDescription description;

  fmu::Interface chosen() const {
    return interface == FmuInterfaceChoice::kCoSimulation ? fmu::Interface::kCoSimulation : fmu::Interface::kModelExchange;
  }
};

}  // namespace resbed
