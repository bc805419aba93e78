/// @file rogue_participant.cpp
/// The field list and registration of `rogue_participant` (rogue_participant.hpp).
#include "attacker/rogue_participant.hpp"

#include <algorithm>

#include "resbed/registry.hpp"
#include "resbed/scenario.hpp"
#include "resbed/spec/reader.hpp"

namespace resbed {

using spec::field;

const spec::Choices<RogueIdentity>& rogue_identities() {
  static const spec::Choices<RogueIdentity> c{"rogue identity",
                                              {{"foreign_ca", RogueIdentity::kForeignCa},
                                               {"none", RogueIdentity::kNone},
                                               {"run_ca_unpermitted", RogueIdentity::kRunCaUnpermitted}}};
  return c;
}
const spec::Choices<RogueAction>& rogue_actions() {
  static const spec::Choices<RogueAction> c{"rogue action", {{"forge", RogueAction::kForge}, {"eavesdrop", RogueAction::kEavesdrop}}};
  return c;
}
const spec::Choices<RogueExpectation>& rogue_expectations() {
  static const spec::Choices<RogueExpectation> c{
      "rogue expectation", {{"detected", RogueExpectation::kDetected}, {"rejected", RogueExpectation::kRejected}}};
  return c;
}

const spec::Choices<RogueJoin>& rogue_joins() {
  static const spec::Choices<RogueJoin> c{"rogue join time", {{"discovery", RogueJoin::kDiscovery}, {"stepping", RogueJoin::kStepping}}};
  return c;
}

bool RogueParticipantSpec::does(RogueAction a) const { return std::find(actions.begin(), actions.end(), a) != actions.end(); }

std::string rogue_participant_name(const std::string& attack_name) { return "rogue-" + attack_name; }

std::string rogue_ground_truth_path(const std::string& out_dir, const std::string& attack_name) {
  return out_dir + "/rogue/" + attack_name + ".json";
}

std::vector<const AttackSpec*> outsider_attacks(const std::vector<AttackSpec>& attacks) {
  std::vector<const AttackSpec*> out;
  for (const AttackSpec& a : attacks)
    if (const AttackKindEntry* kind = registry().attack(a.kind); kind != nullptr && kind->outsider) out.push_back(&a);
  return out;
}

namespace {

void rogue_fields(spec::Archive& a, RogueParticipantSpec& s, const AttackParseContext& ctx) {
  a.visit("identity", s.identity, rogue_identities(),
          field("foreign_ca (a CA of its own), none (no security plugins) or run_ca_unpermitted (a certificate of the "
                "run's CA whose permissions grant nothing it tries)")
              .required());
  a.visit_list(
      "actions", s.actions,
      [&](spec::Archive& a, RogueAction& action, std::size_t i) {
        a.visit("", action, rogue_actions());
        if (!a.reading()) return;
        for (std::size_t j = 0; j < i; ++j)
          a.check(s.actions[j] != action, "", "duplicate action '" + rogue_actions().name(action) + "'");
      },
      field("forge (write a forged measurement frame to the agents of its links) and/or eavesdrop (read the sent "
            "frames, the measurements)")
          .required());
  if (a.reading()) a.check(!s.actions.empty(), "actions", "give at least one of forge, eavesdrop");
  a.visit("at", s.at,
          field("the sim times [s] of its attempts (security off: it follows the run's step by the frames it reads; "
                "security on: seconds of wall time from its start, best effort)")
              .required());
  if (a.reading()) {
    a.check(!s.at.empty(), "at", "give at least one time");
    for (std::size_t i = 0; i < s.at.size(); ++i) {
      a.check(s.at[i] >= 0.0, "at", "times must be >= 0, got " + spec::fmt(s.at[i]));
      if (!ctx.listing)
        a.check(s.at[i] < ctx.scenario.duration, "at",
                "time " + spec::fmt(s.at[i]) + " is not inside the run [0, " + spec::fmt(ctx.scenario.duration) + ")");
      if (i > 0) a.check(s.at[i] > s.at[i - 1], "at", "times must be ascending, got " + spec::fmt(s.at[i - 1]) +
                                                           " then " + spec::fmt(s.at[i]));
    }
  }
  a.visit("expect", s.expect, rogue_expectations(),
          field("the scenario's pass condition: detected (security off: the run fails naming the forged topic and "
                "the rogue's writer) or rejected (security on: the rogue achieves nothing, the DDS security log "
                "shows the rejection)")
              .required());
  if (a.reading() && !ctx.listing) {
    const bool secured = ctx.scenario.security.mode != SecurityMode::kNone;
    if (s.expect == RogueExpectation::kDetected) {
      a.check(!secured, "expect",
              "'detected' is the outcome with security off (security.mode is " +
                  std::string(security_mode_name(ctx.scenario.security.mode)) + ": expect rejected)");
      a.check(s.does(RogueAction::kForge), "expect",
              "'detected' needs the action forge (a reader that only reads is not detected with security off, "
              "docs/security.md)");
    } else {
      a.check(secured, "expect", "'rejected' needs a secured run (security.mode sign or encrypt; with none, expect detected)");
    }
  }
  a.visit("value", s.value, field("every entry of a forged measurement").omit_if(s.value == 1000.0));
  a.visit("joins", s.joins, rogue_joins(),
          field("when the launcher starts it: discovery (with the run's processes, the default) or stepping (once the "
                "run passed its discovery barrier; its clock then starts with the run's steps)")
              .omit_if(s.joins == RogueJoin::kDiscovery));
}

}  // namespace

void register_rogue_participant(Registry& registry) {
  AttackKind<RogueParticipantSpec> rogue;
  rogue.name = "rogue_participant";
  rogue.summary =
      "an outsider on the run's domain (its own program, not the middlebox): forges measurement frames and/or "
      "eavesdrops at `at`, with a foreign CA, no identity, or the run's CA without permission";
  rogue.fields = rogue_fields;
  rogue.activations = {};
  rogue.link_kinds = {LinkKind::kMeasurement};
  rogue.link_kinds_reason = "a rogue participant forges measurement frames (plant -> agent) only";
  rogue.outsider = true;
  registry.add_attack(rogue);
}

}  // namespace resbed
