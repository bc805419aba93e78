/// @file stealthy_ramp.cpp
#include <algorithm>

#include "example_kinds.hpp"
#include "resbed/registry.hpp"

namespace resbed::example {

StealthyRamp::StealthyRamp(const StealthyRampSpec& spec, const AttackSetup& setup)
    : Attack(setup.name, setup.target), spec_(spec), setup_(setup) {
  if (!setup_.windows.windows().empty()) t0_ = setup_.windows.windows().front().first;
}

Action StealthyRamp::apply(LinkSample& sample) {
  if (sample.is_ack || !target_.matches(sample) || !setup_.windows.active_at_step(sample.step, setup_.step))
    return Action::kNone;
  const double injection = std::min(spec_.rate * (sample.time - t0_), spec_.cap);
  for (double& v : sample.values) v += injection;
  return Action::kAlter;
}

std::vector<std::pair<double, double>> StealthyRamp::active_windows() const {
  return clip_windows(setup_.windows.windows(), setup_.duration);
}

void register_stealthy_ramp(resbed::Registry& registry) {
  AttackKind<StealthyRampSpec> kind;
  kind.name = "stealthy_ramp";
  kind.summary = "y -> y + min(rate (t - t0), cap): a slow injection that stays below a detector's threshold";
  kind.fields = [](spec::Archive& a, StealthyRampSpec& s, const AttackParseContext&) {
    a.visit("rate", s.rate, spec::field("growth of the injection [unit/s]").required().positive());
    a.visit("cap", s.cap, spec::field("the largest injection (keep it below the detector's threshold)").required().positive());
  };
  kind.make = [](const StealthyRampSpec& s, const AttackSetup& setup) -> std::unique_ptr<Attack> {
    return std::make_unique<StealthyRamp>(s, setup);
  };
  registry.add_attack(kind);
}

}  // namespace resbed::example
