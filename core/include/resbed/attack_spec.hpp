/// @file attack_spec.hpp
/// The adversaries of a scenario (`attacks:`, docs/attacks.md): the keys
/// every attack shares (name, kind, links, channels, activation) and the
/// attack kind's own spec. An attack kind is a registry entry
/// (registry.hpp, `AttackKind<Spec>`) with its own field list; the built-in
/// kinds are in attacker/attack_kinds.hpp, the pure transforms behind the
/// interface of attack.hpp.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "resbed/link.hpp"
#include "resbed/spec/any_spec.hpp"

namespace resbed {

/// When an attack is active (docs/attacks.md). Windows are half-open [start, end).
struct ActivationSpec {
  enum class Mode {
    kAlways,     ///< the whole run (no activation key given)
    kIntervals,  ///< `intervals: [[s, e], ...]` (kept in `intervals`)
    kFrom,       ///< `from: T`: [T, end of run)
    kRandom,     ///< `random: {...}`: aperiodic windows drawn from the attack's own generator
    kPeriodic,   ///< `periodic: {...}`: jamming, on for `on` s every `period` s
  };
  Mode mode = Mode::kAlways;
  /// kIntervals: the explicit windows, sorted, not overlapping.
  std::vector<std::pair<double, double>> intervals;
  double from = 0.0;
  /// kRandom: window durations uniform in [min_duration, max_duration], the
  /// gaps between windows (and before the first, from `start`) uniform in
  /// [min_gap, max_gap]; windows are generated until `end` (0: end of run).
  double min_duration = 0.0, max_duration = 0.0, min_gap = 0.0, max_gap = 0.0;
  /// kPeriodic: windows [start + phase + j period, ... + on) while < end (0: end of run).
  double period = 0.0, on = 0.0, phase = 0.0;
  double start = 0.0, end = 0.0;  ///< kRandom / kPeriodic horizon
};

/// The scenario key of an activation mode ("intervals", "from", "random",
/// "periodic"; "" for kAlways).
const char* activation_key(ActivationSpec::Mode mode);

struct AttackSpec {
  std::string name;
  std::string kind;             ///< a registered attack kind (`resbed kinds`)
  std::vector<LinkId> links;    ///< resolved selectors
  /// Sensor channels attacked on the measurement links (empty: all channels).
  std::vector<int> channels;
  ActivationSpec activation;
  AnySpec spec;                 ///< the kind's own spec (its field list's keys)

  template <class T>
  const T& as() const {
    return spec.as<T>();
  }
  template <class T>
  T& as_mut() {
    return spec.as_mut<T>();
  }
};

}  // namespace resbed
