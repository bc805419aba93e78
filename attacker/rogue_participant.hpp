/// @file rogue_participant.hpp
/// The attack kind `rogue_participant` (docs/security.md "Outsiders"): an
/// outsider on the run's DDS domain, not the middlebox. It is not a
/// transform of the middlebox (AttackKind::outsider): the launcher starts
/// it as its own program (rogue/, resbed-rogue), outside the lockstep; the
/// run never waits for it. At the times `at` it forges measurement frames
/// to the agents of its links and/or reads the sent frames (the
/// measurements), with one of three identities, and writes what it tried
/// and what it achieved to RUN/rogue/<name>.json (its ground truth).
///
/// `expect` is the scenario's pass condition: `detected` (security off: the
/// run fails with exit 1 naming the forged topic and the rogue's writer, and
/// the launcher turns that into a pass), `rejected` (security on: the run
/// completes, the rogue achieved nothing, and the run's DDS security log
/// shows the rejection).
#pragma once

#include <string>
#include <vector>

#include "resbed/spec/choices.hpp"

namespace resbed {

class Registry;
struct AttackSpec;

enum class RogueIdentity {
  kForeignCa,         ///< a CA and certificate it makes itself: no run trusts them
  kNone,              ///< no security plugins at all (plain DDS)
  kRunCaUnpermitted,  ///< a certificate of the run's CA whose permissions grant nothing it tries
};
enum class RogueAction { kForge, kEavesdrop };
enum class RogueExpectation { kDetected, kRejected };
/// When the launcher starts it: with the run's processes (it is there
/// during discovery), or once the run passed its discovery barrier.
enum class RogueJoin { kDiscovery, kStepping };

const spec::Choices<RogueIdentity>& rogue_identities();
const spec::Choices<RogueAction>& rogue_actions();
const spec::Choices<RogueExpectation>& rogue_expectations();
const spec::Choices<RogueJoin>& rogue_joins();

struct RogueParticipantSpec {
  RogueIdentity identity = RogueIdentity::kForeignCa;
  std::vector<RogueAction> actions;  ///< distinct, at least one
  std::vector<double> at;            ///< sim times [s] of its attempts, ascending
  RogueExpectation expect = RogueExpectation::kDetected;
  double value = 1000.0;             ///< every entry of a forged measurement
  RogueJoin joins = RogueJoin::kDiscovery;

  bool does(RogueAction a) const;
};

/// Its participant name on the domain (and certificate CN): "rogue-<name>".
std::string rogue_participant_name(const std::string& attack_name);
/// Its ground truth file: <out_dir>/rogue/<attack name>.json.
std::string rogue_ground_truth_path(const std::string& out_dir, const std::string& attack_name);
/// The attacks of `scenario` that are outsiders (registry AttackKind::outsider).
std::vector<const AttackSpec*> outsider_attacks(const std::vector<AttackSpec>& attacks);

/// Registers rogue_participant.
void register_rogue_participant(Registry& registry);

}  // namespace resbed
