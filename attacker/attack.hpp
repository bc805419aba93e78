/// @file attack.hpp
/// Pure attack transforms of the middlebox: no DDS, no clock, no I/O. A
/// transform sees one link sample at a time (its link, channel, lockstep
/// step and sim time, and its values) and decides whether it is delivered
/// unchanged, dropped or altered. The middlebox shell applies the pipeline
/// in declaration order (docs/attacks.md) and logs every decision.
#pragma once

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "attacker/dos_schedule.hpp"
#include "resbed/scenario.hpp"

namespace resbed {

/// One sample crossing a link, as an attack sees it.
struct LinkSample {
  LinkId link;               ///< the link (acks travel on their estimate link, reversed)
  int channel = -1;          ///< sensor or input channel; -1 for agent messages
  bool is_ack = false;       ///< an acknowledgement travelling back on `link`
  uint32_t step = 0;         ///< step in which it was written
  double time = 0.0;         ///< sim time of that step [s]
  std::vector<double> values;
};

enum class Verdict { kDeliver, kDrop, kAlter };

class Attack {
 public:
  virtual ~Attack() = default;
  virtual const std::string& name() const = 0;
  virtual std::string kind() const = 0;
  /// Applies the attack to `sample` (may change its values). kDeliver means
  /// this attack left the sample alone.
  virtual Verdict apply(LinkSample& sample) const = 0;
  /// [start, end] windows in which the attack is active [s].
  virtual std::vector<std::pair<double, double>> active_windows() const = 0;
};

/// DoS on a set of links: while active, no sample crosses them in either
/// direction (acknowledgements included). Activity is decided on the step
/// index so that it is exact in logical time (DosSchedule::active_at_step).
class DosAttack final : public Attack {
 public:
  DosAttack(std::string name, std::vector<LinkId> links, DosSchedule schedule, double step_size);
  const std::string& name() const override { return name_; }
  std::string kind() const override { return "dos"; }
  Verdict apply(LinkSample& sample) const override;
  std::vector<std::pair<double, double>> active_windows() const override { return schedule_.windows(); }

 private:
  std::string name_;
  std::set<LinkId> links_;
  DosSchedule schedule_;
  double step_size_;
};

/// The result of running every attack on one sample.
struct PipelineOutcome {
  Verdict verdict = Verdict::kDeliver;
  std::vector<std::string> acted;  ///< names of the attacks that dropped/altered it
};

class AttackPipeline {
 public:
  /// Builds every attack of the scenario, in declaration order.
  explicit AttackPipeline(const Scenario& scenario);
  /// Applies the attacks in order; a drop ends the pipeline.
  PipelineOutcome process(LinkSample& sample) const;
  const std::vector<std::unique_ptr<Attack>>& attacks() const { return attacks_; }

 private:
  std::vector<std::unique_ptr<Attack>> attacks_;
};

}  // namespace resbed
