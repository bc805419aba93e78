/// @file continuous_attacks.hpp
/// The continuous-time forms (continuous_attack.hpp) of the built-in attack
/// kinds, for the sample-free reference (`resbed reference`), built from the
/// same specs and setup the middlebox uses, so the reference reads the
/// scenario's `attacks:` and never a private copy:
///
///   actuator_fault  on actuation links: u_e -> δ u_e on its elements (all
///                   entries if none are listed) from `from` (6.3)
///   fdi, sparse     on measurement and actuation links while active:
///                   bias y + b, signal y + f(t), scale s y, value v; on
///                   estimate links the same on each transmission
///   dos             on estimate links: a transmission inside a window is
///                   dropped (with probability < 1, each transmission
///                   independently, drawn from derive_seed(attack seed, "<n>")
///                   for the n-th transmission it sees while active, in time
///                   order);
///                   no form on measurement or actuation links (a DoS there
///                   holds the last sample: a sampled-data notion)
///   replay, delay   no continuous form (they need samples)
///
/// Windows are the attack's activation windows (attack.hpp), half-open.
#pragma once

#include <memory>
#include <string>

#include "attacker/attack_kinds.hpp"
#include "resbed/attack.hpp"
#include "resbed/continuous_attack.hpp"

namespace resbed {

std::unique_ptr<ContinuousAttack> continuous_actuator_fault(const ActuatorFaultAttackSpec& spec, const AttackSetup& setup);
/// y + b, y + f(t) (`signal`), s y or v, elementwise.
std::unique_ptr<ContinuousAttack> continuous_injection(FdiMode mode, double value, const std::string& signal,
                                                       const AttackSetup& setup);
std::unique_ptr<ContinuousAttack> continuous_denial(const DosAttackSpec& spec, const AttackSetup& setup);

}  // namespace resbed
