/// @file attack_kinds.hpp
/// The built-in attack kinds (docs/attacks.md): each one's spec, registered
/// with its field list, factory and, where it has one, continuous form by
/// register_attack_kinds() (called by chapters/all.cpp like the reference
/// plant and agent kinds).
///
///   dos             drop every sample of its links in its windows (with
///                   probability < 1: each sample independently)
///   fdi             y -> y + b | y + f(t) | s y | v on data samples
///   sparse          y + f(t) on a fixed subset of sensor channels (chapter 5)
///   replay          record [r0, r1), play back from play_at
///   actuator_fault  u -> delta u from `from` (6.3), optionally on some entries
///   delay           consume every sample `steps` steps later
///   rogue_participant  an outsider on the domain (rogue_participant.hpp), not a transform
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "resbed/spec/choices.hpp"

namespace resbed {

class Registry;

struct DosAttackSpec {
  /// Drop each sample inside the windows with this probability (1: every sample).
  double probability = 1.0;
};

enum class FdiMode { kBias, kSignal, kScale, kValue };
/// The scenario keys of the modes: `bias`, `signal`, `scale`, `value`.
const spec::Choices<FdiMode>& fdi_modes();

struct FdiAttackSpec {
  FdiMode mode = FdiMode::kBias;  ///< which one of the keys bias, signal, scale, value is given
  double value = 0.0;             ///< bias b (y + b), scale s (s y) or replacement v
  std::string signal;             ///< kSignal: muparser expression of t [s] (pi defined), added to y
};

struct SparseAttackSpec {
  std::string signal;  ///< muparser expression of t [s], added to the attacked channels
};

struct ReplayAttackSpec {
  std::pair<double, double> record{0.0, 0.0};  ///< recorded [start, end) [s]
  double play_at = 0.0;                        ///< playback start [s], >= record end
};

struct ActuatorFaultAttackSpec {
  double delta = 1.0;         ///< u -> delta u from activation.from
  /// The entries (0-based) of each actuation sample it scales (one actuator
  /// of a multi-input channel, (6.3)); empty: every entry.
  std::vector<int> elements;
};

struct DelayAttackSpec {
  int steps = 1;  ///< delivery moves this many steps later
};

/// Registers dos, fdi, sparse, replay, actuator_fault, delay and rogue_participant, in this order.
void register_attack_kinds(Registry& registry);

}  // namespace resbed
