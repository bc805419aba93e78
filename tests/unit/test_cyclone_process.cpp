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

extern char** environ;

namespace resbed {
namespace {

using namespace std::chrono_literals;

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

void expect_header_eq(const Header& a, const Header& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.sim_time, b.sim_time);
  EXPECT_EQ(a.sender, b.sender);
  EXPECT_EQ(a.delivery_step, b.delivery_step);
}

void expect_message_eq(const AnyMessage& sent, const AnyMessage& got) {
  ASSERT_EQ(sent.index(), got.index());
  std::visit(
      [&](const auto& s) {
        using Msg = std::decay_t<decltype(s)>;
        const Msg& g = std::get<Msg>(got);
        expect_header_eq(s.header, g.header);
        if constexpr (std::is_same_v<Msg, Measurement>) {
          EXPECT_EQ(s.sensor, g.sensor);
          EXPECT_EQ(s.channel, g.channel);
          EXPECT_EQ(s.values, g.values);
        } else if constexpr (std::is_same_v<Msg, AgentMessage>) {
          EXPECT_EQ(s.receiver, g.receiver);
          EXPECT_EQ(s.kind, g.kind);
          EXPECT_EQ(s.acked_step, g.acked_step);
          EXPECT_EQ(s.values, g.values);
        } else if constexpr (std::is_same_v<Msg, Actuation>) {
          EXPECT_EQ(s.channel, g.channel);
          EXPECT_EQ(s.values, g.values);
        } else if constexpr (std::is_same_v<Msg, StepCommand>) {
          EXPECT_EQ(s.stop, g.stop);
        } else if constexpr (std::is_same_v<Msg, StepAck>) {
          EXPECT_EQ(s.sent, g.sent);
        } else if constexpr (std::is_same_v<Msg, DeliveryReport>) {
          EXPECT_EQ(s.receiver, g.receiver);
          EXPECT_EQ(s.measurements, g.measurements);
          EXPECT_EQ(s.messages, g.messages);
          EXPECT_EQ(s.actuations, g.actuations);
        } else if constexpr (std::is_same_v<Msg, Ready>) {
          EXPECT_EQ(s.role, g.role);
        }
      },
      sent);
}

MatchExpectation expect_readers(const std::vector<TopicKey>& topics, int n) {
  MatchExpectation e;
  for (const TopicKey& t : topics) e.readers_per_written_topic[t] = n;
  return e;
}
MatchExpectation expect_writers(const std::vector<TopicKey>& topics, int n) {
  MatchExpectation e;
  for (const TopicKey& t : topics) e.writers_per_read_topic[t] = n;
  return e;
}

// --- second process --------------------------------------------------------

/// Peer side (only active when re-executed by CrossProcessEcho): echoes
/// every Measurement from kMeasurementSent to kMeasurementDelivered.
TEST(CyclonePeer, Echo) {
  const char* domain_env = std::getenv(kPeerEnv);
  if (domain_env == nullptr) GTEST_SKIP() << "only run as the peer process of CrossProcessEcho";
  auto t = make("echo-peer", std::atoi(domain_env));
  t->open({Topic::kMeasurementDelivered}, {Topic::kMeasurementSent});
  t->wait_matched(expect_readers({Topic::kMeasurementDelivered}, 1), 10s);
  t->wait_matched(expect_writers({Topic::kMeasurementSent}, 1), 10s);
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  for (;;) {
    auto r = t->inbox().pop_until(deadline);
    ASSERT_TRUE(r.has_value());
    auto m = std::get<Measurement>(r->message);
    t->write(Topic::kMeasurementDelivered, m);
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
    t->open({Topic::kMeasurementSent}, {Topic::kMeasurementDelivered});
    t->wait_matched(expect_readers({Topic::kMeasurementSent}, 1), 10s);
    t->wait_matched(expect_writers({Topic::kMeasurementDelivered}, 1), 10s);
    constexpr uint32_t kCount = 20;
    for (uint32_t k = kCount; k-- > 0;)  // steps kCount-1 .. 0; 0 ends the peer
      t->write(Topic::kMeasurementSent, Measurement{header(k, 0), 1, 2, std::vector<double>(k, 0.5 * k)});
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    for (uint32_t k = kCount; k-- > 0;) {
      auto r = t->inbox().pop_until(deadline);
      ASSERT_TRUE(r.has_value()) << "echo of step " << k << " missing";
      EXPECT_EQ(r->topic, Topic::kMeasurementDelivered);
      expect_message_eq(Measurement{header(k, 0), 1, 2, std::vector<double>(k, 0.5 * k)}, r->message);
    }
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "peer process failed, status " << status;
}

}  // namespace
}  // namespace resbed
