// Cyclone DDS backend across processes: one exchange with a second process
// (the test binary re-executed as a peer), so that discovery and the loopback
// pinning are exercised between processes over real sockets. The contract
// every backend meets is test_transport_contract.cpp.
//
// Run both inside a network namespace with a multicast-capable lo and on the
// host loopback (no MULTICAST flag):
//   unshare --net sh -c 'ip link set lo up; ip link set lo multicast on; ./test_cyclone_transport'
//   ./test_cyclone_transport
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <map>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "resbed/errors.hpp"
#include "resbed/transport.hpp"
#include "resbed/transport_factory.hpp"
#include "tests/support/match_expectation.hpp"
#include "tests/support/message_equality.hpp"

extern char** environ;

namespace resbed {
namespace {

using namespace std::chrono_literals;
using test_support::readers_of;
using test_support::writers_of;

constexpr const char* kPeerEnv = "RESBED_CYCLONE_TEST_PEER_DOMAIN";

int test_domain() { return static_cast<int>(getpid() % 200) + 10; }

std::unique_ptr<Transport> make(const std::string& name, int domain = test_domain()) {
  TransportOptions options;
  options.domain_id = domain;
  options.participant = name;
  return make_cyclone_transport(options);
}

Header header(uint32_t step, int32_t sender) {
  Header h;
  h.step = step;
  h.sim_time = 0.01 * step + 1e-13;
  h.sender = sender;
  h.delivery_step = step + 1;
  return h;
}

/// A frame of step k whose payload depends on k (k doubles in one measurement).
StepFrame frame_of(uint32_t k) {
  StepFrame f;
  f.header = header(k, 0);
  f.receiver = 1000;
  f.measurements.push_back(Measurement{header(k, 0), 1, 2, std::vector<double>(k, 0.5 * k)});
  if (k % 2 == 0) f.messages.push_back(AgentMessage{header(k, 3), 4, AgentMessageKind::kAck, k, {}});
  return f;
}


// --- second process --------------------------------------------------------

/// Peer side (only active when re-executed by CrossProcessEcho): echoes
/// every StepFrame from kFrameSent to kFrameDelivered (qualified for agent 1).
TEST(CyclonePeer, Echo) {
  const char* domain_env = std::getenv(kPeerEnv);
  if (domain_env == nullptr) GTEST_SKIP() << "only run as the peer process of CrossProcessEcho";
  auto t = make("echo-peer", std::atoi(domain_env));
  const TopicKey to1(Topic::kFrameDelivered, 1);
  t->open({to1}, {Topic::kFrameSent});
  t->wait_matched(readers_of({to1}, 1), 10s);
  t->wait_matched(writers_of({Topic::kFrameSent}, 1), 10s);
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  for (;;) {
    auto r = t->inbox().pop_until(deadline);
    ASSERT_TRUE(r.has_value());
    auto m = std::get<StepFrame>(r->message);
    t->write(to1, m);
    if (m.header.step == 0) break;  // last one
  }
  // Deleting the writer lingers until the reliable echoes are acknowledged
  // (Cyclone's WriterLingerDuration), so the peer can simply exit.
}

TEST(CycloneTransport, CrossProcessEcho) {
  const int domain = test_domain();
  const std::string env_entry = std::string(kPeerEnv) + "=" + std::to_string(domain);
  std::vector<std::string> env_strings{env_entry};
  for (char** e = environ; *e != nullptr; ++e) env_strings.emplace_back(*e);
  std::vector<char*> envp;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::string exe = "/proc/self/exe";
  std::string filter = "--gtest_filter=CyclonePeer.Echo";
  char* argv[] = {exe.data(), filter.data(), nullptr};
  pid_t child = 0;
  ASSERT_EQ(posix_spawn(&child, exe.c_str(), nullptr, nullptr, argv, envp.data()), 0);

  {
    auto t = make("echo-parent", domain);
    const TopicKey to1(Topic::kFrameDelivered, 1);
    t->open({Topic::kFrameSent}, {to1});
    t->wait_matched(readers_of({Topic::kFrameSent}, 1), 10s);
    t->wait_matched(writers_of({to1}, 1), 10s);
    // The round trip in step first: a Cyclone reader that matches a writer
    // after the writer matched it skips the writer's earlier samples
    // (volatile), which lost the echo of the first frame once under ASan on
    // a loaded machine. Probes (no step 0) go until one comes back.
    constexpr uint32_t kProbe = 1000000;
    const auto probe_of = [](uint32_t k) { return StepFrame{header(k, 0), 1000, {}, {}, {}}; };
    const auto ready_by = std::chrono::steady_clock::now() + 10s;
    bool echoed = false;
    for (uint32_t i = 0; !echoed; ++i) {
      ASSERT_LT(std::chrono::steady_clock::now(), ready_by) << "no probe came back";
      t->write(Topic::kFrameSent, probe_of(kProbe + i));
      echoed = t->inbox().pop_until(std::chrono::steady_clock::now() + 20ms).has_value();
    }
    const uint32_t last_probe = kProbe + 100000000u;
    t->write(Topic::kFrameSent, probe_of(last_probe));
    for (;;) {
      auto r = t->inbox().pop_until(ready_by);
      ASSERT_TRUE(r.has_value()) << "the last probe did not come back";
      if (std::get<StepFrame>(r->message).header.step == last_probe) break;
    }
    constexpr uint32_t kCount = 20;
    for (uint32_t k = kCount; k-- > 0;)  // steps kCount-1 .. 0; 0 ends the peer
      t->write(Topic::kFrameSent, frame_of(k));
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    for (uint32_t k = kCount; k-- > 0;) {
      auto r = t->inbox().pop_until(deadline);
      ASSERT_TRUE(r.has_value()) << "echo of step " << k << " missing";
      EXPECT_EQ(r->topic, Topic::kFrameDelivered);
      test_support::expect_messages_equal(frame_of(k), r->message);
    }
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "peer process failed, status " << status;
}

}  // namespace
}  // namespace resbed
