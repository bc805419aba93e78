/// @file attack.hpp
/// The interface of an attack transform in the middlebox: pure, no DDS, no
/// clock, no I/O. A transform sees one link sample at a time (its link,
/// channel, lockstep step and sim time, delivery step and values) and drops
/// it, alters its values, replaces them by recorded ones, delays it, or
/// leaves it alone. An attack kind's factory (registry.hpp, AttackKind)
/// builds one from its spec and an AttackSetup; the pipeline
/// (attacker/attack.hpp) applies them in declaration order and the
/// middlebox shell logs every action (docs/attacks.md).
#pragma once

#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "resbed/attack_spec.hpp"
#include "resbed/continuous_attack.hpp"
#include "resbed/dos_schedule.hpp"
#include "resbed/link.hpp"

namespace resbed {

/// One sample crossing a link, as an attack sees it.
struct LinkSample {
  LinkId link;               ///< the link (acks travel on their estimate link, reversed)
  int channel = -1;          ///< sensor or input channel; -1 for agent messages
  bool is_ack = false;       ///< an acknowledgement travelling back on `link`
  uint32_t step = 0;         ///< step in which it was written
  double time = 0.0;         ///< sim time of that step [s]
  std::vector<double> values;
  uint32_t delivery_step = 0;  ///< step in which the receiver consumes it (a delay moves it)
};

/// What one attack did to one sample.
enum class Action { kNone, kDrop, kAlter, kReplay, kDelay };
/// "dropped", "altered", "replayed", "delayed" ("" for kNone).
const char* action_name(Action action);

/// Which samples an attack may touch: its links and, on measurement links,
/// its sensor channels (empty: all).
struct AttackTarget {
  std::set<LinkId> links;
  std::set<int> channels;
  bool matches(const LinkSample& s) const;
  /// The same for a continuous signal or transmission (channel -1 off measurement links).
  bool matches(const LinkId& link, int channel) const;
};

class Attack {
 public:
  Attack(std::string name, AttackTarget target) : name_(std::move(name)), target_(std::move(target)) {}
  virtual ~Attack() = default;
  const std::string& name() const { return name_; }
  virtual std::string kind() const = 0;
  /// Applies the attack to `sample` (may change its values or delivery
  /// step). Samples arrive in a deterministic order (step by step, each
  /// step's links in a fixed order), so state kept across calls stays reproducible.
  virtual Action apply(LinkSample& sample) = 0;
  /// [start, end] windows in which the attack acts [s], clipped to the run.
  virtual std::vector<std::pair<double, double>> active_windows() const = 0;
  const AttackTarget& target() const { return target_; }

 protected:
  std::string name_;
  AttackTarget target_;
};

/// Run context every attack needs: step size, run length, root seed.
struct AttackContext {
  double step = 1e-3;
  double duration = 1.0;
  uint64_t seed = 0;
};

/// What an attack kind's factory gets besides its own spec: the shared keys
/// resolved (target, activation windows) and the attack's own seed.
struct AttackSetup {
  std::string name;
  std::string kind;
  AttackTarget target;
  /// The activation windows, half-open [start, end) (activation_windows()).
  DosSchedule windows;
  double step = 1e-3;     ///< h [s]
  double duration = 1.0;  ///< [s]
  /// The attack's own seed, derive_seed(root seed, "attack.<name>"): draw
  /// from it (derive further seeds by name), never from a shared generator.
  uint64_t seed = 0;
};

/// The setup of `spec` in a run: target, windows, seed.
AttackSetup attack_setup(const AttackSpec& spec, const AttackContext& ctx);

/// Windows of an activation spec, as half-open [start, end) intervals:
/// always -> [0, duration + step), from T -> [T, duration + step),
/// intervals as given, random / periodic generated (see below).
std::vector<std::pair<double, double>> activation_windows(const AttackSpec& spec, const AttackContext& ctx);

/// Aperiodic random windows: from `start`, alternately a gap uniform in
/// [min_gap, max_gap] and a window uniform in [min_duration, max_duration],
/// until `end` (0: ctx duration); the last window is cut at `end`. Draws from
/// Rng(seed) only, so the same seed gives the same windows. Bounds: at most
/// one window start per min_gap + min_duration seconds, each window at most
/// max_duration long.
std::vector<std::pair<double, double>> random_windows(const ActivationSpec& a, double horizon, uint64_t seed);

/// Periodic jamming: [start + phase + j period, ... + on) for j = 0, 1, ...
/// while the start is before `end` (0: horizon); the last window is cut at `end`.
std::vector<std::pair<double, double>> periodic_windows(const ActivationSpec& a, double horizon);

/// Windows clipped to [0, duration] for reporting.
std::vector<std::pair<double, double>> clip_windows(const std::vector<std::pair<double, double>>& w, double duration);

/// Builds one attack from its validated spec through its registered kind.
/// @throws resbed::Error if the kind is not registered.
std::unique_ptr<Attack> make_attack(const AttackSpec& spec, const AttackContext& ctx);

/// The continuous-time form of `spec` for `resbed reference`
/// (continuous_attack.hpp), or nullptr if its kind has none.
std::unique_ptr<ContinuousAttack> make_continuous_attack(const AttackSpec& spec, const AttackContext& ctx);

}  // namespace resbed
