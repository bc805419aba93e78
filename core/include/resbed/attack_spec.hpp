/// @file attack_spec.hpp
/// The adversaries of a scenario (`attacks:`, docs/attacks.md): which links
/// an attack touches, when it is active and what it does. The pure transforms
/// that carry them out are in attacker/attack.hpp.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "resbed/link.hpp"

namespace resbed {

/// A DoS attack: during each [start, end) interval no sample crosses the
/// selected links, in either direction (acknowledgements included).
/// `intervals` holds the explicit windows (activation mode kIntervals).
struct DosAttackSpec {
  std::vector<std::pair<double, double>> intervals;
};

/// When an attack is active (docs/attacks.md). Windows are half-open [start, end).
struct ActivationSpec {
  enum class Mode {
    kAlways,     ///< the whole run (no activation key given)
    kIntervals,  ///< `intervals: [[s, e], ...]` (kept in AttackSpec::dos.intervals)
    kFrom,       ///< `from: T`: [T, end of run)
    kRandom,     ///< `random: {...}`: aperiodic windows drawn from the attack's own generator
    kPeriodic,   ///< `periodic: {...}`: jamming, on for `on` s every `period` s
  };
  Mode mode = Mode::kAlways;
  double from = 0.0;
  /// kRandom: window durations uniform in [min_duration, max_duration], the
  /// gaps between windows (and before the first, from `start`) uniform in
  /// [min_gap, max_gap]; windows are generated until `end` (0: end of run).
  double min_duration = 0.0, max_duration = 0.0, min_gap = 0.0, max_gap = 0.0;
  /// kPeriodic: windows [start + phase + j period, ... + on) while < end (0: end of run).
  double period = 0.0, on = 0.0, phase = 0.0;
  double start = 0.0, end = 0.0;  ///< kRandom / kPeriodic horizon
};

/// The attack kinds (AttackSpec::kind), as written in the scenario.
inline const std::vector<std::string>& attack_kinds() {
  static const std::vector<std::string> kinds{"dos", "fdi", "sparse", "replay", "actuator_fault", "delay"};
  return kinds;
}

struct AttackSpec {
  std::string name;
  std::string kind;             ///< dos | fdi | sparse | replay | actuator_fault | delay
  std::vector<LinkId> links;    ///< resolved selectors
  /// Sensor channels attacked on the measurement links (empty: all channels).
  std::vector<int> channels;
  ActivationSpec activation;
  DosAttackSpec dos;            ///< explicit windows (activation kIntervals), any kind
  /// dos: drop each sample inside the active windows with this probability
  /// (1 = every sample; < 1: Bernoulli, drawn per sample from the attack's generator).
  double drop_probability = 1.0;
  /// fdi: exactly one of these modes. sparse: "signal".
  std::string fdi_mode;         ///< "bias" | "signal" | "scale" | "value"
  double fdi_value = 0.0;       ///< bias b (y + b), scale s (s * y) or replacement value v
  std::string signal;           ///< muparser expression of t [s] (pi defined), added to y
  /// replay: record [record.first, record.second), play back from play_at.
  std::pair<double, double> record{0.0, 0.0};
  double play_at = 0.0;
  double delta = 1.0;           ///< actuator_fault: u -> delta * u from activation.from
  /// actuator_fault: the entries (0-based) of each actuation sample it scales
  /// (one actuator of a multi-input channel, (6.3)); empty: every entry.
  std::vector<int> elements;
  int delay_steps = 0;          ///< delay: delivery moves this many steps later
};

}  // namespace resbed
