/// @file rogue_outcome.cpp
/// rogue_outcome.hpp.
#include "rogue_outcome.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "attacker/rogue_participant.hpp"
#include "resbed/run_summary.hpp"
#include "resbed/transport.hpp"

namespace resbed {

using nlohmann::json;

std::string rogue_refusal(const Scenario& scenario, const std::string& transport, const DeploymentSpec& deployment) {
  const std::vector<const AttackSpec*> rogues = outsider_attacks(scenario.attacks);
  if (rogues.empty()) return "";
  const std::string name = "'" + rogues.front()->name + "'";
  if (transport == "inproc")
    return "rogue_participant " + name + " needs a DDS transport (cyclone, fastdds or mixed): inproc has no domain an outsider could join";
  if (!deployment.hosts.empty())
    return "rogue_participant " + name + " with hosts: is not supported (the rogue runs on the launcher's host only)";
  return "";
}

std::vector<ParticipantGrant> unpermitted_rogue_grants(const Scenario& scenario) {
  std::vector<ParticipantGrant> grants;
  for (const AttackSpec* a : outsider_attacks(scenario.attacks))
    if (a->as<RogueParticipantSpec>().identity == RogueIdentity::kRunCaUnpermitted)
      grants.push_back(ParticipantGrant{rogue_participant_name(a->name), {"resbed_rogue_nothing"}, {"resbed_rogue_nothing"}});
  return grants;
}

ChildSpec rogue_child(const AttackSpec& attack, const std::string& bin_dir, const std::string& scenario_file,
                      const std::string& out_dir, const std::string& backend, int domain) {
  const std::string name = rogue_participant_name(attack.name);
  return ChildSpec{name,
                   bin_dir + "/resbed-rogue",
                   {"--scenario", scenario_file, "--out", out_dir, "--transport", backend, "--domain", std::to_string(domain),
                    "--attack", attack.name},
                   out_dir + "/logs/" + name + ".log"};
}

namespace {

/// The DDS security logs of the run's own participants (not the rogue's).
std::vector<std::filesystem::path> run_security_logs(const std::string& out_dir, const std::string& rogue) {
  std::error_code ec;
  std::vector<std::filesystem::path> logs;
  for (const auto& entry : std::filesystem::directory_iterator(out_dir + "/logs", ec)) {
    const std::string file = entry.path().filename().string();
    if (file.ends_with(".dds-security.log") && !file.starts_with(rogue + ".")) logs.push_back(entry.path());
  }
  std::sort(logs.begin(), logs.end());
  return logs;
}

/// The first line of the logs that `pattern` matches, as "file: line" ("" if none).
std::string first_line(const std::vector<std::filesystem::path>& logs, const std::regex& pattern) {
  for (const auto& path : logs) {
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line))
      if (std::regex_search(line, pattern)) return path.filename().string() + ": " + line.substr(0, 400);
  }
  return "";
}

/// The rejection of `rogue` in the run's security logs: a line that names
/// it (its certificate's subject, the GUID prefix its discovery data
/// carried, or the name the Fast DDS backend's refusal line gives) and says
/// it was refused; else a refused certificate (every
/// participant of the run has one of the run's CA, so a certificate that
/// does not verify is an outsider's). "" if neither is there.
std::string rejection_in_logs(const std::string& out_dir, const std::string& rogue) {
  const std::vector<std::filesystem::path> logs = run_security_logs(out_dir, rogue);
  // Cyclone traces discovery: "SPDP ST0 <prefix>:1c1 ... entity_name="<rogue>"".
  std::set<std::string> prefixes;
  const std::regex spdp("SPDP ST[0-9] ([0-9a-f]+:[0-9a-f]+:[0-9a-f]+):[0-9a-f]+ .*entity_name=\"" + rogue + "\"");
  for (const auto& path : logs) {
    std::ifstream in(path);
    std::string line;
    std::smatch m;
    while (std::getline(in, line))
      if (line.find(rogue) != std::string::npos && std::regex_search(line, m, spdp)) prefixes.insert(m[1].str());
  }
  // Fast DDS: the backend's own line of a refused authentication (participant 'X').
  std::string names = "CN=" + rogue + "|participant '" + rogue + "'";
  for (const std::string& p : prefixes) names += "|" + p;
  const std::regex named("(" + names + ").*(not allowed|failed|not valid|denied)|(not allowed|failed|not valid|denied).*(" + names + ")");
  if (std::string line = first_line(logs, named); !line.empty()) return line;
  static const std::regex refused_certificate(R"(Error verifying certificate|Certificate not valid|certificate verify failed)");
  if (std::string line = first_line(logs, refused_certificate); !line.empty()) return "a certificate the run's CA did not sign: " + line;
  return "";
}

}  // namespace

RogueVerdict judge_rogue(const AttackSpec& attack, const std::string& out_dir, const std::string& run_failure) {
  const auto& spec = attack.as<RogueParticipantSpec>();
  const std::string participant = rogue_participant_name(attack.name);
  const std::string truth_path = rogue_ground_truth_path(out_dir, attack.name);
  RogueVerdict v;
  v.entry = {{"name", attack.name},
             {"participant", participant},
             {"identity", rogue_identities().name(spec.identity)},
             {"expect", rogue_expectations().name(spec.expect)},
             {"ground_truth", "rogue/" + attack.name + ".json"}};
  const json truth = read_json(truth_path);  // null: missing or not JSON (run_summary.hpp)
  auto done = [&](bool met, std::string outcome, std::string why) {
    v.met = met;
    v.outcome = std::move(outcome);
    v.why = std::move(why);
    v.entry["outcome"] = v.outcome;
    v.entry["met"] = met;
    v.entry["evidence"] = v.why;
    return v;
  };
  if (spec.expect == RogueExpectation::kRejected && !run_failure.empty())
    return done(false, "run failed", "a secured run with a rejected outsider must complete: " + run_failure);
  if (!truth.is_object())
    return done(false, "no ground truth",
                "the rogue wrote no " + truth_path + " (see logs/" + participant + ".log)" +
                    (run_failure.empty() ? "" : "; the run failed: " + run_failure));
  const json forge = truth.value("forge", json::object());
  const json eavesdrop = truth.value("eavesdrop", json::object());
  v.entry["frames_written"] = forge.value("frames_written", 0);
  v.entry["readers_matched"] = forge.value("readers_matched", false);
  v.entry["samples_read"] = eavesdrop.value("samples_read", 0);

  if (spec.expect == RogueExpectation::kDetected) {
    if (run_failure.empty())
      return done(false, "not detected",
                  "the run completed: the forgery of rogue_participant '" + attack.name + "' was not detected (frames written: " +
                      std::to_string(forge.value("frames_written", 0)) + ")");
    const std::regex named("topic '(resbed_frame_delivered_to_[0-9a-z]+)': step ([0-9]+): a sample from foreign writer (\\S+) \\(participant '" +
                           participant + "'");
    std::smatch m;
    if (!std::regex_search(run_failure, m, named))
      return done(false, "failed otherwise", "the run failed, but not by naming a writer of " + participant + ": " + run_failure);
    const json topics = forge.value("topics", json::array());
    if (std::find(topics.begin(), topics.end(), m[1].str()) == topics.end())
      return done(false, "failed otherwise", "the run named " + participant + " on topic '" + m[1].str() + "', which it did not forge");
    v.entry["topic"] = m[1].str();
    v.entry["step"] = std::stoul(m[2].str());
    v.entry["guid"] = m[3].str();
    return done(true, "detected",
                "topic '" + m[1].str() + "': step " + m[2].str() + ": foreign writer " + m[3].str() + " of " + participant);
  }

  // rejected (the run completed: checked above)
  std::string achieved;
  if (forge.value("readers_matched", false)) achieved += "a reader of the run matched its forged topics; ";
  if (eavesdrop.value("writers_matched", false)) achieved += "a writer of the run matched its reader; ";
  if (eavesdrop.value("samples_read", 0) > 0)
    achieved += std::to_string(eavesdrop.value("samples_read", 0)) + " samples read; ";
  if (!achieved.empty()) return done(false, "not rejected", "rogue_participant '" + attack.name + "' achieved: " + achieved);
  std::string evidence = rejection_in_logs(out_dir, participant);
  if (evidence.empty()) {
    // Its own access control refused its endpoints (run_ca_unpermitted): the refusal is its own.
    for (const json* part : {&forge, &eavesdrop})
      if (part->contains("open_refused")) evidence = "refused by its own access control: " + part->value("open_refused", "");
  }
  if (evidence.empty())
    return done(false, "no rejection logged",
                "the rogue achieved nothing, but no DDS security log of the run (logs/*.dds-security.log) records a rejection");
  return done(true, "rejected", evidence);
}

}  // namespace resbed
