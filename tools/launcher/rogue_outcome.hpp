/// @file rogue_outcome.hpp
/// The launcher's side of `rogue_participant` attacks
/// (attacker/rogue_participant.hpp): whether a run may have them, the
/// program each one runs as (resbed-rogue, outside the lockstep), and,
/// after the run, whether each one's `expect` was met.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "process_supervisor.hpp"
#include "resbed/deployment_spec.hpp"
#include "resbed/scenario.hpp"
#include "resbed/security_material.hpp"

namespace resbed {

/// Why this run cannot have its rogue participants ("" if it can, or has none):
/// inproc (no domain to join), hosts: (the rogue runs on the launcher's host only).
std::string rogue_refusal(const Scenario& scenario, const std::string& transport, const DeploymentSpec& deployment);

/// The grants the run's CA signs for its run_ca_unpermitted rogues: a
/// grant for the domain on a topic no run uses, so nothing it tries is allowed.
std::vector<ParticipantGrant> unpermitted_rogue_grants(const Scenario& scenario);

/// The child of one rogue attack (its log: logs/rogue-<name>.log).
ChildSpec rogue_child(const AttackSpec& attack, const std::string& bin_dir, const std::string& scenario_file,
                      const std::string& out_dir, const std::string& backend, int domain);

/// One attack's verdict after the run: `entry` goes into summary.json's
/// `rogue_participants`; `met` says whether its expect holds.
struct RogueVerdict {
  bool met = false;
  std::string outcome;  ///< "detected", "rejected", or what happened instead
  std::string why;      ///< one line: the evidence, or why the expectation failed
  nlohmann::json entry;
};

/// Judges `attack` from the run's result (`run_failure` empty: it completed)
/// and the rogue's ground truth. detected: the run failed naming one of the
/// rogue's topics and a writer of participant rogue-<name>. rejected: the
/// run completed, the rogue matched no reader or writer and read nothing,
/// and a DDS security log of the run (logs/*.dds-security.log) or the
/// rogue's own refusal records the rejection.
RogueVerdict judge_rogue(const AttackSpec& attack, const std::string& out_dir, const std::string& run_failure);

}  // namespace resbed
