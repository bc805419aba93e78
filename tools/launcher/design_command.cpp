// `resbed design`: see design_command.hpp.
#include "design_command.hpp"

#include <fstream>
#include <iostream>

#include "resbed/design_outcome.hpp"
#include "resbed/errors.hpp"
#include "resbed/registry.hpp"
#include "resbed/scenario.hpp"

namespace resbed {

int design_scenario(const DesignOptions& o) {
  Scenario sc;
  try {
    sc = load_scenario_for_design(o.scenario_path, o.overrides);
  } catch (const ScenarioError& e) {
    std::cerr << "resbed design: " << e.what() << "\n";
    return 2;
  }
  if (!sc.design) {
    std::cerr << "resbed design: " << o.scenario_path << " has no 'design:' section (docs/lmi.md)\n";
    return 2;
  }
  const DesignKindEntry* kind = registry().design(sc.design->kind);
  if (kind == nullptr) {
    std::cerr << "resbed design: design kind '" << sc.design->kind << "' is not registered\n";
    return 2;
  }
  DesignOutcome outcome;
  try {
    outcome = kind->run(sc, sc.design->spec);
  } catch (const Error& e) {  // the scenario does not fit the design (sizes, kinds)
    std::cerr << "resbed design: " << e.what() << "\n";
    return 2;
  }
  std::cout << outcome.report;
  if (!o.export_sdp.empty()) {
    if (outcome.sdp.is_null()) {
      std::cerr << "resbed design: design kind '" << sc.design->kind << "' offers no SDP export for this problem\n";
    } else {
      std::ofstream f(o.export_sdp);
      f << outcome.sdp.dump() << "\n";
      if (!f) {
        std::cerr << "resbed design: cannot write " << o.export_sdp << "\n";
        return 2;
      }
      std::cout << "  SDP written to " << o.export_sdp << "\n";
    }
  }
  if (!outcome.ok) {
    std::cerr << "resbed design: no verified design: " << outcome.failure << "\n";
    return 1;
  }
  const std::string out = o.out_path.empty() ? sc.name + ".gains.yaml" : o.out_path;
  std::ofstream f(out);
  f << gains_file_yaml(outcome, o.scenario_path, sc.name);
  f.close();
  if (!f) {
    std::cerr << "resbed design: cannot write " << out << "\n";
    return 2;
  }
  std::cout << "  gains written to " << out << "\n";
  return 0;
}

}  // namespace resbed
