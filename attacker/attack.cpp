/// @file attack.cpp
#include "attacker/attack.hpp"

#include <algorithm>
#include <cmath>

#include "resbed/errors.hpp"
#include "resbed/registry.hpp"
#include "resbed/rng.hpp"

namespace resbed {

namespace {

/// First step k with k h >= t (up to DosSchedule's tolerance).
uint32_t first_step_at(double t, double h) {
  return static_cast<uint32_t>(std::max(0.0, std::ceil(t / h - DosSchedule::kStepTolerance)));
}

}  // namespace

// ---------------------------------------------------------------------- dos

DosAttack::DosAttack(std::string name, AttackTarget target, DosSchedule windows, double step, double duration,
                     double probability, uint64_t seed)
    : Attack(std::move(name), std::move(target)),
      windows_(std::move(windows)),
      step_(step),
      duration_(duration),
      probability_(probability),
      seed_(seed) {}

Action DosAttack::apply(LinkSample& sample) {
  if (!target_.matches(sample) || !windows_.active_at_step(sample.step, step_)) return Action::kNone;
  if (probability_ >= 1.0) return Action::kDrop;
  const std::string key = to_string(sample.link) + "/" + std::to_string(sample.channel) + "/" +
                          std::to_string(sample.step) + (sample.is_ack ? "/ack" : "/data");
  Rng rng(derive_seed(seed_, key));
  return rng.uniform01() < probability_ ? Action::kDrop : Action::kNone;
}

std::vector<std::pair<double, double>> DosAttack::active_windows() const {
  return clip_windows(windows_.windows(), duration_);
}

// ---------------------------------------------------------------------- fdi

FdiAttack::FdiAttack(std::string name, std::string kind, AttackTarget target, DosSchedule windows, double step,
                     double duration, Mode mode, double value, std::optional<TimeExpression> signal)
    : Attack(std::move(name), std::move(target)),
      kind_(std::move(kind)),
      windows_(std::move(windows)),
      step_(step),
      duration_(duration),
      mode_(mode),
      value_(value),
      signal_(std::move(signal)) {
  if (mode_ == Mode::kSignal && !signal_) throw Error("FdiAttack '" + name_ + "': signal mode needs an expression");
}

Action FdiAttack::apply(LinkSample& sample) {
  if (sample.is_ack || !target_.matches(sample) || !windows_.active_at_step(sample.step, step_)) return Action::kNone;
  const double a = mode_ == Mode::kSignal ? (*signal_)(sample.time) : value_;
  for (double& v : sample.values) {
    switch (mode_) {
      case Mode::kBias:
      case Mode::kSignal: v = v + a; break;
      case Mode::kScale: v = a * v; break;
      case Mode::kValue: v = a; break;
    }
  }
  return Action::kAlter;
}

std::vector<std::pair<double, double>> FdiAttack::active_windows() const {
  return clip_windows(windows_.windows(), duration_);
}

// ------------------------------------------------------------------- replay

ReplayAttack::ReplayAttack(std::string name, AttackTarget target, std::pair<double, double> record, double play_at,
                           double step, double duration)
    : Attack(std::move(name), std::move(target)),
      rec_begin_(first_step_at(record.first, step)),
      rec_end_(first_step_at(record.second, step)),
      play_begin_(first_step_at(play_at, step)),
      step_(step),
      duration_(duration) {
  if (play_begin_ < rec_end_) throw Error("ReplayAttack '" + name_ + "': playback starts before the recording ends");
}

Action ReplayAttack::apply(LinkSample& sample) {
  if (sample.is_ack || !target_.matches(sample)) return Action::kNone;
  if (sample.step >= rec_begin_ && sample.step < rec_end_) {
    recorded_[{sample.link, sample.channel, sample.step - rec_begin_}] = sample.values;
    return Action::kNone;
  }
  if (sample.step >= play_begin_ && sample.step < play_end()) {
    auto it = recorded_.find({sample.link, sample.channel, sample.step - play_begin_});
    if (it == recorded_.end()) return Action::kNone;
    sample.values = it->second;
    return Action::kReplay;
  }
  return Action::kNone;
}

std::vector<std::pair<double, double>> ReplayAttack::active_windows() const {
  return clip_windows({{play_begin_ * step_, play_end() * step_}}, duration_);
}

// ----------------------------------------------------------- actuator fault

ActuatorFaultAttack::ActuatorFaultAttack(std::string name, AttackTarget target, double from, double delta,
                                         double step, double duration, std::vector<int> elements)
    : Attack(std::move(name), std::move(target)),
      windows_(from < duration + step ? std::vector<std::pair<double, double>>{{from, duration + step}}
                                      : std::vector<std::pair<double, double>>{}),
      delta_(delta),
      step_(step),
      duration_(duration),
      elements_(std::move(elements)) {
  if (delta_ == 0.0) throw Error("ActuatorFaultAttack '" + name_ + "': delta must be non-zero");
}

Action ActuatorFaultAttack::apply(LinkSample& sample) {
  if (sample.link.kind != LinkKind::kActuation || !target_.matches(sample) ||
      !windows_.active_at_step(sample.step, step_))
    return Action::kNone;
  if (elements_.empty()) {
    for (double& v : sample.values) v = delta_ * v;
    return Action::kAlter;
  }
  bool altered = false;
  for (int e : elements_)
    if (e >= 0 && static_cast<std::size_t>(e) < sample.values.size()) {
      sample.values[static_cast<std::size_t>(e)] *= delta_;
      altered = true;
    }
  return altered ? Action::kAlter : Action::kNone;
}

std::vector<std::pair<double, double>> ActuatorFaultAttack::active_windows() const {
  return clip_windows(windows_.windows(), duration_);
}

// -------------------------------------------------------------------- delay

DelayAttack::DelayAttack(std::string name, AttackTarget target, DosSchedule windows, uint32_t steps, double step,
                         double duration)
    : Attack(std::move(name), std::move(target)), windows_(std::move(windows)), steps_(steps), step_(step), duration_(duration) {}

Action DelayAttack::apply(LinkSample& sample) {
  if (!target_.matches(sample) || !windows_.active_at_step(sample.step, step_)) return Action::kNone;
  sample.delivery_step += steps_;
  return Action::kDelay;
}

std::vector<std::pair<double, double>> DelayAttack::active_windows() const {
  return clip_windows(windows_.windows(), duration_);
}

// ----------------------------------------------------------------- pipeline

AttackPipeline::AttackPipeline(const Scenario& scenario) {
  const AttackContext ctx{scenario.step, scenario.duration, scenario.seed};
  for (const AttackSpec& spec : scenario.attacks)
    if (const AttackKindEntry* kind = registry().attack(spec.kind); kind == nullptr || !kind->outsider)
      attacks_.push_back(make_attack(spec, ctx));  // an outsider is its own program (resbed-rogue), not a transform
}

PipelineOutcome AttackPipeline::process(LinkSample& sample) {
  PipelineOutcome outcome;
  for (std::size_t i = 0; i < attacks_.size(); ++i) {
    const Action action = attacks_[i]->apply(sample);
    if (action == Action::kNone) continue;
    outcome.acted.emplace_back(i, action);
    if (action == Action::kDrop) {
      outcome.dropped = true;
      return outcome;
    }
    if (action == Action::kDelay) outcome.delayed = true;
    else outcome.altered = true;
  }
  return outcome;
}

}  // namespace resbed
