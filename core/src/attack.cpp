/// @file attack.cpp
/// The generic parts of the attack interface (attack.hpp): targets,
/// activation windows, and the factories that dispatch through the registry.
#include "resbed/attack.hpp"

#include <algorithm>

#include "resbed/errors.hpp"
#include "resbed/registry.hpp"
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

const char* activation_key(ActivationSpec::Mode mode) {
  switch (mode) {
    case ActivationSpec::Mode::kAlways: return "";
    case ActivationSpec::Mode::kIntervals: return "intervals";
    case ActivationSpec::Mode::kFrom: return "from";
    case ActivationSpec::Mode::kRandom: return "random";
    case ActivationSpec::Mode::kPeriodic: return "periodic";
  }
  return "";
}

bool AttackTarget::matches(const LinkId& link, int channel) const {
  if (!links.contains(link)) return false;
  if (link.kind == LinkKind::kMeasurement && !channels.empty()) return channels.contains(channel);
  return true;
}

bool AttackTarget::matches(const LinkSample& s) const { return matches(s.link, s.channel); }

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
    case ActivationSpec::Mode::kIntervals: return a.intervals;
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

// ---------------------------------------------------------------- factories

AttackSetup attack_setup(const AttackSpec& spec, const AttackContext& ctx) {
  AttackSetup s;
  s.name = spec.name;
  s.kind = spec.kind;
  s.target = AttackTarget{{spec.links.begin(), spec.links.end()}, {spec.channels.begin(), spec.channels.end()}};
  s.windows = DosSchedule(activation_windows(spec, ctx));
  s.step = ctx.step;
  s.duration = ctx.duration;
  s.seed = derive_seed(ctx.seed, "attack." + spec.name);
  return s;
}

namespace {
const AttackKindEntry& attack_kind(const AttackSpec& spec) {
  const AttackKindEntry* kind = registry().attack(spec.kind);
  if (kind == nullptr) throw Error("attack '" + spec.name + "': kind '" + spec.kind + "' is not registered");
  return *kind;
}
}  // namespace

std::unique_ptr<Attack> make_attack(const AttackSpec& spec, const AttackContext& ctx) {
  const AttackKindEntry& kind = attack_kind(spec);
  if (kind.outsider)
    throw Error("attack '" + spec.name + "': kind '" + spec.kind + "' is an outsider (its own program), not a transform");
  std::unique_ptr<Attack> attack = kind.make(spec.spec, attack_setup(spec, ctx));
  if (!attack) throw Error("attack '" + spec.name + "': kind '" + spec.kind + "' made no attack");
  return attack;
}

std::unique_ptr<ContinuousAttack> make_continuous_attack(const AttackSpec& spec, const AttackContext& ctx) {
  const AttackKindEntry& kind = attack_kind(spec);
  if (!kind.continuous) return nullptr;  // an outsider has none either
  return kind.continuous(spec.spec, attack_setup(spec, ctx));
}

}  // namespace resbed
