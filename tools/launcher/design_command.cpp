// `resbed design`: see design_command.hpp.
#include "design_command.hpp"

#include <iostream>

#include "resbed/design_outcome.hpp"
#include "resbed/errors.hpp"
#include "resbed/output_file.hpp"
#include "resbed/registry.hpp"
#include "resbed/scenario.hpp"
#include "resbed/spec/node.hpp"
#include "resbed/warning_log.hpp"

namespace resbed {

int design_scenario(const DesignOptions& o) {
  Scenario sc;
  try {
    sc = load_scenario_for_design(o.scenario_path, o.overrides);
    warning_log().print(sc.warnings, std::cerr, "resbed design: ");
  } catch (const ScenarioError& e) {
    std::cerr << "resbed design: " << e.what() << "\n";
    return 2;
  }
  if (!sc.design) {
    std::cerr << "resbed design: " << spec::printable(o.scenario_path, 4096) << ":0: design: the scenario has no 'design:' section (docs/lmi.md)\n";
    return 2;
  }
  const DesignKindEntry* kind = registry().design(sc.design->kind);
  if (kind == nullptr) {
    std::cerr << "resbed design: design kind '" << sc.design->kind << "' is not registered\n";
    return 2;
  }
  // A design that cannot take the scenario (sizes, kinds, data the solver
  // rejects) is bad input: reported at the design: section.
  const std::string where = spec::printable(sc.design->file, 4096) + ":" + std::to_string(sc.design->line) + ": design: ";
  DesignOutcome outcome;
  try {
    outcome = kind->run(sc, sc.design->spec);
  } catch (const ScenarioError& e) {
    std::cerr << "resbed design: " << e.what() << "\n";
    return 2;
  } catch (const Error& e) {
    std::cerr << "resbed design: " << where << spec::printable(e.what(), 2000) << "\n";
    return 2;
  }
  std::cout << outcome.report;
  try {
    if (!o.export_sdp.empty()) {
      if (outcome.sdp.is_null()) {
        std::cerr << "resbed design: design kind '" << sc.design->kind << "' offers no SDP export for this problem\n";
      } else {
        write_file(o.export_sdp, outcome.sdp.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
        std::cout << "  SDP written to " << o.export_sdp << "\n";
      }
    }
    if (!outcome.ok) {
      std::cerr << "resbed design: no verified design: " << outcome.failure << "\n";
      return 1;
    }
    const std::string out = o.out_path.empty() ? sc.name + ".gains.yaml" : o.out_path;
    // Atomic: a run reading the gains file sees the old one or the new one.
    write_file_atomically(out, gains_file_yaml(outcome, o.scenario_path, sc.name));
    std::cout << "  gains written to " << out << "\n";
  } catch (const OutputError& e) {
    std::cout.flush();
    std::cerr << "resbed design: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace resbed
