/// @file continuous_attack.hpp
/// An attack's continuous-time form, for the sample-free reference run
/// (reference_loop.hpp). In a lockstep run the middlebox transforms samples
/// (attacker/attack.hpp); without samples an attack acts on
///   - a continuous signal crossing a measurement or actuation link, as an
///     affine map per entry while it is active: v -> a(t) ⊙ v + b(t)
///     (actuator faults (6.3), additive injections y + a(t), scalings,
///     replacements);
///   - an event-triggered transmission crossing an estimate link at its
///     instant: dropped (DoS) or altered.
/// An attack kind without such a form (a replay or a delay needs samples)
/// has none, and the reference refuses a scenario that uses it.
/// Pure: no clock, no I/O.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <utility>
#include <vector>

#include "resbed/link.hpp"

namespace resbed {

class ContinuousAttack {
 public:
  virtual ~ContinuousAttack() = default;
  virtual const std::string& name() const = 0;
  virtual std::string kind() const = 0;

  /// Whether it acts on this link and (measurement links) sensor channel.
  virtual bool targets(const LinkId& link, int channel) const = 0;
  /// Its active windows [start, end) [s]; the instants where its effect
  /// jumps are their ends (the reference integrates up to each and restarts).
  virtual const std::vector<std::pair<double, double>>& windows() const = 0;
  bool active_at(double t) const {
    for (const auto& [s, e] : windows())
      if (t >= s && t < e) return true;
    return false;
  }

  /// Whether it has an affine form on continuous signals (measurement and
  /// actuation links).
  virtual bool acts_on_signals() const = 0;
  /// While active: values -> scale ⊙ values + offset, in place; `scale`
  /// (resized to values.size()) receives ∂out/∂in per entry, for Jacobians.
  virtual void apply_to_signal(double t, Eigen::VectorXd& values, Eigen::VectorXd& scale) const = 0;

  /// Whether it acts on event-triggered transmissions (estimate links).
  virtual bool acts_on_transmissions() const = 0;
  /// While active, on one transmission at t: false = dropped; else `values` may be altered.
  virtual bool apply_to_transmission(double t, Eigen::VectorXd& values) const = 0;
};

}  // namespace resbed
