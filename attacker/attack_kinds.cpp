/// @file attack_kinds.cpp
/// The built-in attack kinds' field lists and factories (attack_kinds.hpp).
#include "attacker/attack_kinds.hpp"

#include <algorithm>

#include "attacker/attack.hpp"
#include "attacker/continuous_attacks.hpp"
#include "attacker/rogue_participant.hpp"
#include "resbed/registry.hpp"
#include "resbed/spec/reader.hpp"

namespace resbed {

using spec::field;
using Mode = ActivationSpec::Mode;

const spec::Choices<FdiMode>& fdi_modes() {
  static const spec::Choices<FdiMode> modes{
      "fdi mode", {{"bias", FdiMode::kBias}, {"signal", FdiMode::kSignal}, {"scale", FdiMode::kScale}, {"value", FdiMode::kValue}}};
  return modes;
}

namespace {

FdiAttack::Mode transform_mode(FdiMode m) {
  switch (m) {
    case FdiMode::kBias: return FdiAttack::Mode::kBias;
    case FdiMode::kSignal: return FdiAttack::Mode::kSignal;
    case FdiMode::kScale: return FdiAttack::Mode::kScale;
    case FdiMode::kValue: return FdiAttack::Mode::kValue;
  }
  return FdiAttack::Mode::kBias;
}

std::unique_ptr<Attack> injection(const AttackSetup& s, FdiMode mode, double value, const std::string& signal) {
  std::optional<TimeExpression> expression;
  if (mode == FdiMode::kSignal) expression.emplace(signal);
  return std::make_unique<FdiAttack>(s.name, s.kind, s.target, s.windows, s.step, s.duration, transform_mode(mode), value,
                                     std::move(expression));
}

// ---------------------------------------------------------------------- dos

void dos_fields(spec::Archive& a, DosAttackSpec& s, const AttackParseContext& ctx) {
  if (a.reading())
    a.check(ctx.attack.activation.mode != Mode::kAlways || a.present("probability"), "",
            "a dos attack needs one of intervals, from, random, periodic (or probability for the whole run)");
  a.visit("probability", s.probability,
          field("drop each sample inside the windows with this probability, drawn per sample from the attack's "
                "generator (1: every sample)")
              .greater_than(0.0)
              .at_most(1.0)
              .omit_if(s.probability == 1.0));
}

// ---------------------------------------------------------------------- fdi

void fdi_fields(spec::Archive& a, FdiAttackSpec& s, const AttackParseContext&) {
  if (a.reading()) {
    int count = 0;
    for (const auto& name : fdi_modes().names()) count += a.present(name) ? 1 : 0;
    a.check(count == 1, "", "an fdi attack needs exactly one of bias, signal, scale, value (got " + std::to_string(count) + ")");
  }
  struct Number {
    const char* key;
    FdiMode mode;
    const char* doc;
  };
  for (const Number& n : {Number{"bias", FdiMode::kBias, "y -> y + b"}, Number{"scale", FdiMode::kScale, "y -> s y"},
                          Number{"value", FdiMode::kValue, "y -> v"}}) {
    // Written and compared only in its own mode (the others read as 0).
    double v = s.mode == n.mode ? s.value : 0.0;
    a.visit(n.key, v, field(std::string(n.doc) + " (exactly one of bias, signal, scale, value)").omit_if(s.mode != n.mode));
    if (a.reading() && a.present(n.key)) s.mode = n.mode, s.value = v;
  }
  std::string signal = s.mode == FdiMode::kSignal ? s.signal : "";
  a.visit("signal", signal,
          field("y -> y + f(t), a muparser expression of t [s] (pi defined)").omit_if(s.mode != FdiMode::kSignal).muparser_expression());
  if (a.reading() && a.present("signal")) s.mode = FdiMode::kSignal, s.signal = signal;
}

// ------------------------------------------------------------------- sparse

void sparse_fields(spec::Archive& a, SparseAttackSpec& s, const AttackParseContext&) {
  a.visit("signal", s.signal, field("f(t) added to the attacked channels, a muparser expression of t [s]").required().muparser_expression());
}

// ------------------------------------------------------------------- replay

void replay_fields(spec::Archive& a, ReplayAttackSpec& s, const AttackParseContext&) {
  a.visit_as<std::vector<double>>(
      "record", [&] { return std::vector<double>{s.record.first, s.record.second}; },
      [&](const std::vector<double>& v) {
        if (v.size() == 2) s.record = {v[0], v[1]};
      },
      field("the recorded window [start, end) [s]").required().entries(2, "[start, end]"));
  if (a.reading()) {
    a.check(s.record.first >= 0.0, "record", "start must be >= 0, got " + spec::fmt(s.record.first));
    a.check(s.record.second > s.record.first, "record",
            "start must be < end, got [" + spec::fmt(s.record.first) + ", " + spec::fmt(s.record.second) + "]");
  }
  a.visit("play_at", s.play_at, field("the playback start [s]").required().non_negative());
  a.check(s.play_at >= s.record.second, "play_at",
          "playback [" + spec::fmt(s.play_at) + ", " + spec::fmt(s.play_at + s.record.second - s.record.first) +
              ") overlaps the recording window [" + spec::fmt(s.record.first) + ", " + spec::fmt(s.record.second) +
              "); play_at must be >= " + spec::fmt(s.record.second));
}

// ----------------------------------------------------------- actuator fault

void actuator_fault_fields(spec::Archive& a, ActuatorFaultAttackSpec& s, const AttackParseContext& ctx) {
  if (a.reading())
    a.check(ctx.attack.activation.mode == Mode::kFrom, "from", "missing required key 'from' (the fault time T)");
  a.visit("delta", s.delta, field("u -> delta u from `from` (negative: a reversed actuator)").required());
  a.check(s.delta != 0.0, "delta", "must be non-zero (u -> delta * u; a lost actuator is a dos)");
  a.visit_list(
      "elements", s.elements,
      [&](spec::Archive& a, int& e, std::size_t i) {
        a.visit("", e);
        if (!a.reading()) return;
        for (const LinkId& l : ctx.attack.links) {
          const int size = ctx.scenario.plant.descriptor.input_channel_sizes.at(static_cast<size_t>(l.channel));
          a.check(e >= 0 && e < size, "",
                  "element " + std::to_string(e) + " out of range: input channel " + std::to_string(l.channel) +
                      " has entries 0.." + std::to_string(size - 1));
        }
        for (std::size_t j = 0; j < i; ++j) a.check(s.elements[j] != e, "", "duplicate element " + std::to_string(e));
      },
      field("the entries (0-based) of each actuation sample it scales (one actuator of a multi-input channel); "
            "absent: every entry")
          .omit_if(s.elements.empty()));
  if (a.reading())
    a.check(!a.present("elements") || !s.elements.empty(), "elements",
            "give at least one element, or leave 'elements' out for all");
}

// -------------------------------------------------------------------- delay

void delay_fields(spec::Archive& a, DelayAttackSpec& s, const AttackParseContext&) {
  a.visit("steps", s.steps, field("delivery moves this many lockstep steps later").required().in_range(1, 1000000));
}

}  // namespace

void register_attack_kinds(Registry& registry) {
  const std::vector<Mode> every_activation{Mode::kIntervals, Mode::kFrom, Mode::kRandom, Mode::kPeriodic};

  AttackKind<DosAttackSpec> dos;
  dos.name = "dos";
  dos.summary = "denial of service: no sample of its links crosses in its windows, acknowledgements included";
  dos.fields = dos_fields;
  dos.activations = every_activation;
  dos.make = [](const DosAttackSpec& s, const AttackSetup& a) -> std::unique_ptr<Attack> {
    return std::make_unique<DosAttack>(a.name, a.target, a.windows, a.step, a.duration, s.probability, a.seed);
  };
  dos.continuous = continuous_denial;
  registry.add_attack(dos);

  AttackKind<FdiAttackSpec> fdi;
  fdi.name = "fdi";
  fdi.summary = "false data injection on data samples: y + b, y + f(t), s y or v";
  fdi.fields = fdi_fields;
  fdi.make = [](const FdiAttackSpec& s, const AttackSetup& a) { return injection(a, s.mode, s.value, s.signal); };
  fdi.continuous = [](const FdiAttackSpec& s, const AttackSetup& a) {
    return continuous_injection(s.mode, s.value, s.signal, a);
  };
  registry.add_attack(fdi);

  AttackKind<SparseAttackSpec> sparse;
  sparse.name = "sparse";
  sparse.summary = "sparse sensor attack (chapter 5): y + f(t) on a fixed subset of channels";
  sparse.fields = sparse_fields;
  sparse.link_kinds = {LinkKind::kMeasurement};
  sparse.link_kinds_reason = "a sparse sensor attack targets measurement links only";
  sparse.channels_required = "a sparse attack acts on a fixed subset of channels";
  sparse.make = [](const SparseAttackSpec& s, const AttackSetup& a) { return injection(a, FdiMode::kSignal, 0.0, s.signal); };
  sparse.continuous = [](const SparseAttackSpec& s, const AttackSetup& a) {
    return continuous_injection(FdiMode::kSignal, 0.0, s.signal, a);
  };
  registry.add_attack(sparse);

  AttackKind<ReplayAttackSpec> replay;
  replay.name = "replay";
  replay.summary = "records the data samples of [record) and plays them back from play_at";
  replay.fields = replay_fields;
  replay.activations = {};
  replay.make = [](const ReplayAttackSpec& s, const AttackSetup& a) -> std::unique_ptr<Attack> {
    return std::make_unique<ReplayAttack>(a.name, a.target, s.record, s.play_at, a.step, a.duration);
  };
  registry.add_attack(replay);

  AttackKind<ActuatorFaultAttackSpec> fault;
  fault.name = "actuator_fault";
  fault.summary = "actuator fault (6.3): u -> delta u from `from`, on every entry or the listed ones";
  fault.fields = actuator_fault_fields;
  fault.validate = [](ActuatorFaultAttackSpec& s, const AttackParseContext&, const spec::FieldOrigins&) {
    std::sort(s.elements.begin(), s.elements.end());
  };
  fault.activations = {Mode::kFrom};
  fault.link_kinds = {LinkKind::kActuation};
  fault.link_kinds_reason = "an actuator fault targets actuation links only";
  fault.make = [](const ActuatorFaultAttackSpec& s, const AttackSetup& a) -> std::unique_ptr<Attack> {
    const std::vector<std::pair<double, double>>& w = a.windows.windows();
    const double from = w.empty() ? a.duration + a.step : w.front().first;
    return std::make_unique<ActuatorFaultAttack>(a.name, a.target, from, s.delta, a.step, a.duration, s.elements);
  };
  fault.continuous = continuous_actuator_fault;
  registry.add_attack(fault);

  AttackKind<DelayAttackSpec> delay;
  delay.name = "delay";
  delay.summary = "delivery of every sample of its links (acknowledgements included) `steps` steps later";
  delay.fields = delay_fields;
  delay.make = [](const DelayAttackSpec& s, const AttackSetup& a) -> std::unique_ptr<Attack> {
    return std::make_unique<DelayAttack>(a.name, a.target, a.windows, static_cast<uint32_t>(s.steps), a.step, a.duration);
  };
  registry.add_attack(delay);

  register_rogue_participant(registry);  // an outsider: its own program (rogue/), not a transform
}

}  // namespace resbed
