/// The launcher's verdict on a rogue_participant's `expect` (rogue_outcome.hpp):
/// a detection must name one of the rogue's own topics and its participant;
/// a rejection must come from a completed run in which the rogue achieved
/// nothing and the rejection is on record.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "attacker/rogue_participant.hpp"
#include "resbed/scenario.hpp"
#include "rogue_outcome.hpp"

namespace resbed {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class RogueOutcome : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") /
           ("rogue-outcome-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "rogue");
    fs::create_directories(dir_ / "logs");
  }
  Scenario scenario(const std::vector<std::string>& sets) const {
    return load_scenario(std::string(RESBED_SOURCE_DIR) + "/tests/fixtures/good/grid_rogue.yaml", sets);
  }
  void truth(const json& forge, const json& eavesdrop, const std::string& transport = "cyclone") const {
    std::ofstream(dir_ / "rogue" / "outsider.json")
        << json{{"transport", transport}, {"forge", forge}, {"eavesdrop", eavesdrop}}.dump();
  }
  void log(const std::string& name, const std::string& line) const {
    std::ofstream(dir_ / "logs" / (name + ".dds-security.log"), std::ios::app) << line << "\n";
  }
  fs::path dir_;
};

const json kForged = {{"topics", {"resbed_frame_delivered_to_1"}}, {"frames_written", 1}, {"readers_matched", true}};
const json kRead = {{"samples_read", 40}, {"writers_matched", true}};
const json kNothingForged = {{"topics", {"resbed_frame_delivered_to_1"}}, {"frames_written", 2}, {"readers_matched", false}};
const json kNothingRead = {{"samples_read", 0}, {"writers_matched", false}};

TEST_F(RogueOutcome, ADetectionNamesItsTopicItsStepAndItsWriter) {
  const Scenario sc = scenario({});
  truth(kForged, kRead);
  const RogueVerdict v = judge_rogue(
      sc.attacks[1], dir_.string(),
      "agent-1 (pid 7) exited with code 1: cyclone: topic 'resbed_frame_delivered_to_1': step 50: a sample from foreign "
      "writer 0110719a.020d9645.f044d4f6|00000203 (participant 'rogue-outsider', not 'attacker'): refused");
  EXPECT_TRUE(v.met) << v.why;
  EXPECT_EQ(v.outcome, "detected");
  EXPECT_EQ(v.entry["topic"], "resbed_frame_delivered_to_1");
  EXPECT_EQ(v.entry["step"], 50);
  EXPECT_EQ(v.entry["guid"], "0110719a.020d9645.f044d4f6|00000203");
}

TEST_F(RogueOutcome, AnythingElseIsNotADetection) {
  const Scenario sc = scenario({});
  truth(kForged, kRead);
  // The run completed: the forgery went unnoticed.
  EXPECT_EQ(judge_rogue(sc.attacks[1], dir_.string(), "").outcome, "not detected");
  // Another writer, another failure, or a topic the rogue did not forge.
  EXPECT_EQ(judge_rogue(sc.attacks[1], dir_.string(),
                        "topic 'resbed_frame_delivered_to_1': step 5: a sample from foreign writer 01.02|0.0.1.3 "
                        "(participant 'someone', not 'attacker')")
                .outcome,
            "failed otherwise");
  EXPECT_EQ(judge_rogue(sc.attacks[1], dir_.string(), "step 0 (t = 0 s) did not complete within 10 s").outcome,
            "failed otherwise");
  const RogueVerdict v = judge_rogue(sc.attacks[1], dir_.string(),
                                     "topic 'resbed_frame_delivered_to_2': step 5: a sample from foreign writer "
                                     "01.02|0.0.1.3 (participant 'rogue-outsider', not 'attacker')");
  EXPECT_FALSE(v.met);
  EXPECT_NE(v.why.find("which it did not forge"), std::string::npos) << v.why;
}

TEST_F(RogueOutcome, ARejectionNeedsACompletedRunNothingAchievedAndARecord) {
  const Scenario sc = scenario({"security.mode=encrypt", "attacks[1].expect=rejected"});
  const AttackSpec& rogue = sc.attacks[1];
  truth(kNothingForged, kNothingRead);
  // Nothing achieved, but nothing on record either.
  EXPECT_EQ(judge_rogue(rogue, dir_.string(), "").outcome, "no rejection logged");
  // A line that is not about the rogue is no record.
  log("agent-1", "dq.builtin: Remote secure participant 808939d7:9de9e24f:16b01cf7:1c1 not allowed");
  EXPECT_EQ(judge_rogue(rogue, dir_.string(), "").outcome, "no rejection logged");
  // Its own log does not count; the run's does, naming it by the prefix its discovery data carried.
  log("rogue-outsider", "fsm: Begin handshake reply failed: Certificate not valid; subject: /CN=rogue-outsider");
  EXPECT_EQ(judge_rogue(rogue, dir_.string(), "").outcome, "no rejection logged");
  log("agent-2", "SPDP ST0 110deb4:17c33002:3300869d:1c1 bes fc3f NEW QOS={entity_name=\"rogue-outsider\"}");
  log("agent-2", "Non secure remote reader 110deb4:17c33002:3300869d:4c7 is not allowed.connect_writer_with_proxy_reader");
  RogueVerdict v = judge_rogue(rogue, dir_.string(), "");
  EXPECT_TRUE(v.met) << v.why;
  EXPECT_EQ(v.outcome, "rejected");
  EXPECT_NE(v.why.find("agent-2.dds-security.log: Non secure remote reader 110deb4"), std::string::npos) << v.why;
  // A run that failed, or a rogue that achieved something, is no rejection.
  EXPECT_EQ(judge_rogue(rogue, dir_.string(), "the discovery barrier timed out").outcome, "run failed");
  truth(kNothingForged, kRead);
  v = judge_rogue(rogue, dir_.string(), "");
  EXPECT_EQ(v.outcome, "not rejected");
  EXPECT_NE(v.why.find("40 samples read"), std::string::npos) << v.why;
}

TEST_F(RogueOutcome, ARefusedCertificateOrItsOwnRefusalIsARecord) {
  const Scenario sc = scenario({"security.mode=sign", "attacks[1].expect=rejected"});
  truth(kNothingForged, kNothingRead, "fastdds");
  log("agent-3", "[WARNING] 01.0f.7f.01|0.0.1.c1 128 PKIDH::begin_handshake_reply : Error verifying certificate");
  RogueVerdict v = judge_rogue(sc.attacks[1], dir_.string(), "");
  EXPECT_TRUE(v.met) << v.why;
  EXPECT_NE(v.why.find("a certificate the run's CA did not sign"), std::string::npos) << v.why;
  fs::remove(dir_ / "logs" / "agent-3.dds-security.log");
  json refused = kNothingForged;
  refused["open_refused"] = "fastdds: create_datawriter for topic 'resbed_frame_delivered_to_1' failed";
  truth(refused, kNothingRead, "fastdds");
  v = judge_rogue(sc.attacks[1], dir_.string(), "");
  EXPECT_TRUE(v.met) << v.why;
  EXPECT_NE(v.why.find("refused by its own access control"), std::string::npos) << v.why;
}

// Fast DDS 2.9.1 logs nothing of a participant without security: the backend
// writes its refusal into the security log (fastdds_transport.cpp
// record_authentication); without that line there is no record.
TEST_F(RogueOutcome, AFastDdsRefusalIsTheBackendsLine) {
  const Scenario sc = scenario({"security.mode=encrypt", "attacks[1].expect=rejected", "attacks[1].identity=none"});
  truth(kNothingForged, kNothingRead, "fastdds");
  EXPECT_EQ(judge_rogue(sc.attacks[1], dir_.string(), "").outcome, "no rejection logged");
  log("agent-2", "resbed fastdds: participant 'agent-2': DDS Security: remote participant 'rogue-other' (GUID prefix "
                 "01.0f.7f.01.3a.4b.67.06.00.00.00.00) not allowed: its authentication was refused "
                 "(UNAUTHORIZED_PARTICIPANT), not authorized at 171 ms");
  EXPECT_EQ(judge_rogue(sc.attacks[1], dir_.string(), "").outcome, "no rejection logged") << "another outsider";
  log("agent-2", "resbed fastdds: participant 'agent-2': DDS Security: remote participant 'rogue-outsider' (GUID prefix "
                 "01.0f.7f.01.3a.4b.67.06.01.00.00.00) not allowed: its authentication was refused "
                 "(UNAUTHORIZED_PARTICIPANT), not authorized at 128 ms");
  const RogueVerdict v = judge_rogue(sc.attacks[1], dir_.string(), "");
  EXPECT_TRUE(v.met) << v.why;
  EXPECT_NE(v.why.find("agent-2.dds-security.log: resbed fastdds: participant 'agent-2': DDS Security: remote "
                       "participant 'rogue-outsider'"),
            std::string::npos)
      << v.why;
}

TEST_F(RogueOutcome, NoGroundTruthIsNoVerdict) {
  const Scenario sc = scenario({});
  const RogueVerdict v = judge_rogue(sc.attacks[1], dir_.string(), "some failure");
  EXPECT_FALSE(v.met);
  EXPECT_EQ(v.outcome, "no ground truth");
}

}  // namespace
}  // namespace resbed
