#include "attacker/attack.hpp"

#include "resbed/errors.hpp"

namespace resbed {

DosAttack::DosAttack(std::string name, std::vector<LinkId> links, DosSchedule schedule, double step_size)
    : name_(std::move(name)), links_(links.begin(), links.end()), schedule_(std::move(schedule)), step_size_(step_size) {}

Verdict DosAttack::apply(LinkSample& sample) const {
  if (!links_.contains(sample.link)) return Verdict::kDeliver;
  return schedule_.active_at_step(sample.step, step_size_) ? Verdict::kDrop : Verdict::kDeliver;
}

AttackPipeline::AttackPipeline(const Scenario& scenario) {
  for (const AttackSpec& spec : scenario.attacks) {
    if (spec.kind == "dos") {
      attacks_.push_back(std::make_unique<DosAttack>(spec.name, spec.links, DosSchedule(spec.dos.intervals),
                                                     scenario.step));
    } else {
      throw ScenarioError(scenario.source_file, 0, "attacks." + spec.name + ".kind",
                          "attack kind '" + spec.kind + "' is not implemented by the middlebox");
    }
  }
}

PipelineOutcome AttackPipeline::process(LinkSample& sample) const {
  PipelineOutcome outcome;
  for (const auto& attack : attacks_) {
    const Verdict verdict = attack->apply(sample);
    if (verdict == Verdict::kDeliver) continue;
    outcome.acted.push_back(attack->name());
    if (verdict == Verdict::kDrop) {
      outcome.verdict = Verdict::kDrop;
      return outcome;
    }
    outcome.verdict = Verdict::kAlter;
  }
  return outcome;
}

}  // namespace resbed
