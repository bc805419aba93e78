/// @file attack.hpp
/// The transforms of the built-in attack kinds (their specs and field lists:
/// attack_kinds.hpp) and the pipeline that applies a scenario's attacks in
/// declaration order (docs/attacks.md). Pure: no DDS, no clock, no I/O; the
/// interface they implement is resbed/attack.hpp.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "resbed/attack.hpp"
#include "resbed/time_expression.hpp"
#include "resbed/scenario.hpp"

namespace resbed {

/// DoS: in its windows no sample of its links crosses, in either direction
/// (acknowledgements included). With probability p < 1 each sample in a
/// window is dropped independently with probability p; the draw for a
/// sample comes from Rng(derive_seed(attack seed, link/channel/step/ack)),
/// so it does not depend on processing order.
class DosAttack final : public Attack {
 public:
  DosAttack(std::string name, AttackTarget target, DosSchedule windows, double step, double duration,
            double probability = 1.0, uint64_t seed = 0);
  std::string kind() const override { return "dos"; }
  Action apply(LinkSample& sample) override;
  std::vector<std::pair<double, double>> active_windows() const override;

 private:
  DosSchedule windows_;
  double step_, duration_, probability_;
  uint64_t seed_;
};

/// Deception on data samples (never on acks): y -> y + b, y + f(t), s * y
/// or v, elementwise on every value of the sample, while active. Kind "fdi",
/// or "sparse" for the additive signal on a fixed channel subset (chapter 5).
class FdiAttack final : public Attack {
 public:
  enum class Mode { kBias, kSignal, kScale, kValue };
  FdiAttack(std::string name, std::string kind, AttackTarget target, DosSchedule windows, double step,
            double duration, Mode mode, double value, std::optional<TimeExpression> signal);
  std::string kind() const override { return kind_; }
  Action apply(LinkSample& sample) override;
  std::vector<std::pair<double, double>> active_windows() const override;

 private:
  std::string kind_;
  DosSchedule windows_;
  double step_, duration_;
  Mode mode_;
  double value_;
  std::optional<TimeExpression> signal_;
};

/// Replay: records the data samples of its links during the steps of
/// [record.first, record.second) and, during as many steps from play_at,
/// replaces the live values by the recorded ones, in recorded order, per
/// link and channel. A step with nothing recorded (e.g. dropped before
/// replay saw it) lets the live sample pass.
class ReplayAttack final : public Attack {
 public:
  ReplayAttack(std::string name, AttackTarget target, std::pair<double, double> record, double play_at, double step,
               double duration);
  std::string kind() const override { return "replay"; }
  Action apply(LinkSample& sample) override;
  std::vector<std::pair<double, double>> active_windows() const override;
  /// Steps [begin, end) recorded and played.
  uint32_t record_begin() const { return rec_begin_; }
  uint32_t record_end() const { return rec_end_; }
  uint32_t play_begin() const { return play_begin_; }
  uint32_t play_end() const { return play_begin_ + (rec_end_ - rec_begin_); }

 private:
  uint32_t rec_begin_, rec_end_, play_begin_;
  double step_, duration_;
  std::map<std::tuple<LinkId, int, uint32_t>, std::vector<double>> recorded_;  // (link, channel, offset)
};

/// Actuator fault (6.3): from T the applied input on its actuation links
/// becomes delta * u, on every entry of the sample or on the listed entries
/// only (one actuator of a multi-input channel: u_e -> delta u_e).
class ActuatorFaultAttack final : public Attack {
 public:
  /// @param elements  the entries of each actuation sample it scales (empty: every entry)
  ActuatorFaultAttack(std::string name, AttackTarget target, double from, double delta, double step, double duration,
                      std::vector<int> elements = {});
  std::string kind() const override { return "actuator_fault"; }
  Action apply(LinkSample& sample) override;
  std::vector<std::pair<double, double>> active_windows() const override;

 private:
  DosSchedule windows_;
  double delta_, step_, duration_;
  std::vector<int> elements_;
};

/// Delay: while active, every sample of its links (acks included) is
/// consumed `steps` lockstep steps later than it would have been.
class DelayAttack final : public Attack {
 public:
  DelayAttack(std::string name, AttackTarget target, DosSchedule windows, uint32_t steps, double step, double duration);
  std::string kind() const override { return "delay"; }
  Action apply(LinkSample& sample) override;
  std::vector<std::pair<double, double>> active_windows() const override;

 private:
  DosSchedule windows_;
  uint32_t steps_;
  double step_, duration_;
};

/// The result of running every attack on one sample.
struct PipelineOutcome {
  bool dropped = false;
  bool altered = false;  ///< values changed (altered or replayed)
  bool delayed = false;  ///< delivery step moved
  std::vector<std::pair<std::size_t, Action>> acted;  ///< (attack index, action), in order
};

/// Every attack of the scenario, applied in declaration order: each sees
/// the sample as the previous ones left it; a drop ends the pipeline.
class AttackPipeline {
 public:
  explicit AttackPipeline(const Scenario& scenario);
  explicit AttackPipeline(std::vector<std::unique_ptr<Attack>> attacks) : attacks_(std::move(attacks)) {}
  PipelineOutcome process(LinkSample& sample);
  const std::vector<std::unique_ptr<Attack>>& attacks() const { return attacks_; }

 private:
  std::vector<std::unique_ptr<Attack>> attacks_;
};

}  // namespace resbed
