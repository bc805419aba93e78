/// @file attack.cpp
#include "attacker/attack.hpp"

#include <algorithm>
#include <cmath>

#include "resbed/errors.hpp"
#include "resbed/rng.hpp"

namespace resbed {

const char* action_name(Action action) {
  switch (action) {
    case Action::kNone: return "";
    case Action::kDrop: return "dropped";
    case Action::kAlter: return "altered";
    case Action::kReplay: return "replayed";
    case Action::kDelay: return "delayed";
  }
  return "?";
}

bool AttackTarget::matches(const LinkSample& s) const {
  if (!links.contains(s.link)) return false;
  if (s.link.kind == LinkKind::kMeasurement && !channels.empty()) return channels.contains(s.channel);
  return true;
}

// ------------------------------------------------------------------ windows

std::vector<std::pair<double, double>> random_windows(const ActivationSpec& a, double horizon, uint64_t seed) {
  const double end = a.end > 0.0 ? a.end : horizon;
  if (!(a.min_gap > 0.0) || !(a.min_duration > 0.0) || a.max_gap < a.min_gap || a.max_duration < a.min_duration)
    throw Error("random_windows: need 0 < min_gap <= max_gap and 0 < min_duration <= max_duration");
  Rng rng(seed);
  std::vector<std::pair<double, double>> out;
  double t = a.start + rng.uniform(a.min_gap, a.max_gap);
  while (t < end) {
    const double d = rng.uniform(a.min_duration, a.max_duration);
    out.emplace_back(t, std::min(t + d, end));
    t += d + rng.uniform(a.min_gap, a.max_gap);
  }
  return out;
}

std::vector<std::pair<double, double>> periodic_windows(const ActivationSpec& a, double horizon) {
  const double end = a.end > 0.0 ? a.end : horizon;
  if (!(a.period > 0.0) || !(a.on > 0.0) || !(a.on < a.period))
    throw Error("periodic_windows: need 0 < on < period");
  std::vector<std::pair<double, double>> out;
  for (uint64_t j = 0;; ++j) {
    const double s = a.start + a.phase + static_cast<double>(j) * a.period;
    if (!(s < end)) break;
    out.emplace_back(s, std::min(s + a.on, end));
  }
  return out;
}

std::vector<std::pair<double, double>> activation_windows(const AttackSpec& spec, const AttackContext& ctx) {
  const double past_end = ctx.duration + ctx.step;  // covers the last sample t_K = duration
  const ActivationSpec& a = spec.activation;
  switch (a.mode) {
    case ActivationSpec::Mode::kAlways: return {{0.0, past_end}};
    case ActivationSpec::Mode::kIntervals: return spec.dos.intervals;
    case ActivationSpec::Mode::kFrom:
      if (a.from < past_end) return {{a.from, past_end}};
      return {};
    case ActivationSpec::Mode::kRandom:
      return random_windows(a, past_end, derive_seed(ctx.seed, "attack." + spec.name));
    case ActivationSpec::Mode::kPeriodic: return periodic_windows(a, past_end);
  }
  return {};
}

std::vector<std::pair<double, double>> clip_windows(const std::vector<std::pair<double, double>>& w, double duration) {
  std::vector<std::pair<double, double>> out;
  for (const auto& [s, e] : w)
    if (s <= duration) out.emplace_back(s, std::min(e, duration));
  return out;
}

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

std::unique_ptr<Attack> make_attack(const AttackSpec& spec, const AttackContext& ctx) {
  AttackTarget target{{spec.links.begin(), spec.links.end()}, {spec.channels.begin(), spec.channels.end()}};
  const double h = ctx.step, T = ctx.duration;
  if (spec.kind == "dos")
    return std::make_unique<DosAttack>(spec.name, target, DosSchedule(activation_windows(spec, ctx)), h, T,
                                       spec.drop_probability, derive_seed(ctx.seed, "attack." + spec.name));
  if (spec.kind == "fdi" || spec.kind == "sparse") {
    FdiAttack::Mode mode = spec.fdi_mode == "bias"    ? FdiAttack::Mode::kBias
                           : spec.fdi_mode == "scale" ? FdiAttack::Mode::kScale
                           : spec.fdi_mode == "value" ? FdiAttack::Mode::kValue
                                                      : FdiAttack::Mode::kSignal;
    std::optional<TimeExpression> signal;
    if (mode == FdiAttack::Mode::kSignal) signal.emplace(spec.signal);
    return std::make_unique<FdiAttack>(spec.name, spec.kind, target, DosSchedule(activation_windows(spec, ctx)), h, T,
                                       mode, spec.fdi_value, std::move(signal));
  }
  if (spec.kind == "replay") return std::make_unique<ReplayAttack>(spec.name, target, spec.record, spec.play_at, h, T);
  if (spec.kind == "actuator_fault")
    return std::make_unique<ActuatorFaultAttack>(spec.name, target, spec.activation.from, spec.delta, h, T,
                                                 spec.elements);
  if (spec.kind == "delay")
    return std::make_unique<DelayAttack>(spec.name, target, DosSchedule(activation_windows(spec, ctx)),
                                         static_cast<uint32_t>(spec.delay_steps), h, T);
  throw Error("attack '" + spec.name + "': kind '" + spec.kind + "' is not implemented by the middlebox");
}

AttackPipeline::AttackPipeline(const Scenario& scenario) {
  const AttackContext ctx{scenario.step, scenario.duration, scenario.seed};
  for (const AttackSpec& spec : scenario.attacks) attacks_.push_back(make_attack(spec, ctx));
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
