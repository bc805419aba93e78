/// @file model_description.hpp
/// What resbed reads of an FMU's modelDescription.xml (FMI 2.0 chapter 2.2):
/// the version, the GUID, the interfaces offered (ModelExchange,
/// CoSimulation) with their model identifiers, the scalar variables and the
/// continuous states (ModelStructure/Derivatives). Parsed with pugixml.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace resbed::fmu {

enum class Interface { kModelExchange, kCoSimulation };
const char* interface_name(Interface i);  ///< "model_exchange", "co_simulation"

struct ScalarVariable {
  std::string name;
  unsigned value_reference = 0;
  std::string causality = "local";        ///< parameter, calculatedParameter, input, output, local, independent
  std::string variability = "continuous"; ///< constant, fixed, tunable, discrete, continuous
  std::string initial;                    ///< exact, approx, calculated, or "" (not given)
  bool real = false;                      ///< a <Real> (the only type resbed exchanges)
  std::optional<double> start;
};

struct InterfaceInfo {
  std::string model_identifier;  ///< binaries/linux64/<model_identifier>.so
  bool needs_execution_tool = false;
  bool can_handle_variable_step = false;  ///< CoSimulation only
};

struct ModelDescription {
  std::string fmi_version, model_name, guid;
  std::optional<InterfaceInfo> model_exchange, co_simulation;
  std::vector<ScalarVariable> variables;  ///< in document order (index i: the XML's index i + 1)
  std::vector<int> states;                ///< per continuous state: its variable's index into `variables`
  std::vector<int> derivatives;           ///< per continuous state: its derivative's index
  int event_indicators = 0;

  const InterfaceInfo* offers(Interface i) const;
  /// The variable called `name`, or nullptr.
  const ScalarVariable* find(const std::string& name) const;
  std::vector<std::string> names() const;
};

/// Parses the XML text. @throws FmuError naming what is missing or wrong
/// (not XML, not fmiModelDescription, FMI version other than 2.0, no
/// interface, a variable without name or value reference).
ModelDescription parse_model_description(const std::string& xml);

}  // namespace resbed::fmu
