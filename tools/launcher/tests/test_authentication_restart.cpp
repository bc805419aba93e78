// When a secured run's processes are started again (authentication_restart.hpp),
// and the names a discovery timeout gives (transport.hpp).
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "authentication_restart.hpp"
#include "resbed/transport.hpp"

namespace resbed {
namespace {

// The tail of a Fast DDS discovery timeout of a stalled pair, as the backend writes it.
const std::string kStalledPlant =
    "fastdds: participant 'plant' timed out after 20000 ms waiting for matches: writer resbed_frame_sent: 0 of 1 "
    "matched readers (DDS Security: 5 remote participants authenticated, not (yet) authenticated: attacker "
    "(dc.85.38.b4): discovered at 282 ms; authentication never completed with: attacker)";

TEST(AuthenticationNeverCompleted, TheNamesAfterTheMarkerAreRead) {
  EXPECT_EQ(participants_never_authenticated(kStalledPlant), std::vector<std::string>{"attacker"});
  EXPECT_EQ(participants_never_authenticated(std::string("x; ") + kAuthenticationNeverCompleted +
                                             "agent-1, attacker.part-2, coordinator)"),
            (std::vector<std::string>{"agent-1", "attacker.part-2", "coordinator"}));
  EXPECT_EQ(participants_never_authenticated(std::string(kAuthenticationNeverCompleted) + "plant"),
            std::vector<std::string>{"plant"});
}

TEST(AuthenticationNeverCompleted, ATextWithoutTheMarkerNamesNobody) {
  EXPECT_TRUE(participants_never_authenticated("").empty());
  // A refused or merely slow participant's timeout: no marker.
  EXPECT_TRUE(participants_never_authenticated(
                  "(DDS Security: 4 remote participants authenticated, not (yet) authenticated: rogue-x (01.02): "
                  "discovered at 10 ms, not authorized at 40 ms)")
                  .empty());
  EXPECT_TRUE(participants_never_authenticated(std::string(kAuthenticationNeverCompleted) + ")").empty());
}

TEST(AuthenticationRestart, TheNamesComeFromTheLaunchersFailureAndEveryChild) {
  const std::set<std::string> names = never_authenticated_in(
      "step 0: no Ready from agent-2", {"", kStalledPlant,
                                        std::string("agent-2 exited with 1: ") + kAuthenticationNeverCompleted + "plant"});
  EXPECT_EQ(names, (std::set<std::string>{"attacker", "plant"}));
  EXPECT_TRUE(never_authenticated_in("agent-3 was killed by SIGSEGV", {"", "step 12: timed out"}).empty());
}

AttemptEnd stalled_first_attempt() {
  AttemptEnd end;
  end.attempt = 1;
  end.attempts_allowed = 4;
  end.secured = true;
  end.never_authenticated = {"attacker", "plant"};
  return end;
}

TEST(AuthenticationRestart, AStalledSecuredDiscoveryIsStartedAgainWhileAttemptsAreLeft) {
  AttemptEnd end = stalled_first_attempt();
  EXPECT_TRUE(start_again(end));
  end.attempt = 3;
  EXPECT_TRUE(start_again(end));
  end.attempt = 4;
  EXPECT_FALSE(start_again(end)) << "the last attempt's failure is the run's";
  end = stalled_first_attempt();
  end.attempts_allowed = 1;
  EXPECT_FALSE(start_again(end)) << "authentication_attempts: 1 turns it off";
}

TEST(AuthenticationRestart, EveryOtherEndIsTheRunsEnd) {
  const auto changed = [](auto change) {
    AttemptEnd end = stalled_first_attempt();
    change(end);
    return start_again(end);
  };
  EXPECT_FALSE(changed([](AttemptEnd& e) { e.never_authenticated.clear(); })) << "another failure";
  EXPECT_FALSE(changed([](AttemptEnd& e) { e.barrier_passed = true; })) << "steps were taken";
  EXPECT_FALSE(changed([](AttemptEnd& e) { e.secured = false; }));
  EXPECT_FALSE(changed([](AttemptEnd& e) { e.spawned = false; })) << "--no-spawn: the user starts them";
  EXPECT_FALSE(changed([](AttemptEnd& e) { e.interrupted = true; })) << "a signal asked to stop";
  EXPECT_FALSE(changed([](AttemptEnd& e) { e.process_stopped = true; })) << "a stopped process is the cause";
}

}  // namespace
}  // namespace resbed
