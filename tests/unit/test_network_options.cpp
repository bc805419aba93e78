// Network options: parsing, peers, and resolution against this machine's
// interfaces (loopback always exists, and no interface is named
// "resbed-none0").
#include <gtest/gtest.h>

#include "resbed/network_options.hpp"
#include "resbed/participant_budget.hpp"

namespace resbed {
namespace {

std::string error_of(const NetworkOptions& options) {
  try {
    resolve_network(options);
  } catch (const NetworkConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(NetworkOptions, DefaultIsLoopbackWithItsOwnAddressAsThePeer) {
  const ResolvedNetwork resolved = resolve_network(NetworkOptions{});
  EXPECT_EQ(resolved.interface_name, "lo");
  EXPECT_EQ(resolved.interface_address, "127.0.0.1");
  EXPECT_TRUE(resolved.loopback);
  EXPECT_EQ(resolved.peers, std::vector<std::string>{"127.0.0.1"});
  EXPECT_TRUE(NetworkOptions{}.is_default());
}

TEST(NetworkOptions, InterfaceByAddressAndPeersWithoutDuplicates) {
  NetworkOptions options;
  options.interface = "127.0.0.1";
  options.peers = {"10.77.0.2", "127.0.0.1", "10.77.0.2"};
  options.multicast = MulticastMode::kOff;
  const ResolvedNetwork resolved = resolve_network(options);
  EXPECT_EQ(resolved.interface_name, "lo");
  EXPECT_FALSE(resolved.multicast);
  EXPECT_EQ(resolved.peers, (std::vector<std::string>{"127.0.0.1", "10.77.0.2"}));
}

TEST(NetworkOptions, UnknownInterfaceIsNamedWithTheOnesThatExist) {
  NetworkOptions options;
  options.interface = "resbed-none0";
  const std::string error = error_of(options);
  EXPECT_NE(error.find("no such interface 'resbed-none0'"), std::string::npos) << error;
  EXPECT_NE(error.find("lo"), std::string::npos) << error;
  options.interface = "192.0.2.77";  // TEST-NET-1, never configured here
  EXPECT_NE(error_of(options).find("no interface has the address '192.0.2.77'"), std::string::npos);
}

TEST(NetworkOptions, PeerThatIsNotAnAddressIsNamed) {
  NetworkOptions options;
  options.peers = {"10.0.0.1", "host-b"};
  EXPECT_EQ(error_of(options), "peer 'host-b' is not an IPv4 address");
  options.peers = {"10.0.0.256"};
  EXPECT_EQ(error_of(options), "peer '10.0.0.256' is not an IPv4 address");
}

TEST(NetworkOptions, MulticastModes) {
  EXPECT_EQ(parse_multicast_mode("auto"), MulticastMode::kAuto);
  EXPECT_EQ(parse_multicast_mode("on"), MulticastMode::kOn);
  EXPECT_EQ(parse_multicast_mode("off"), MulticastMode::kOff);
  EXPECT_THROW(parse_multicast_mode("sometimes"), NetworkConfigError);
  EXPECT_TRUE(is_ipv4_address("10.1.2.3"));
  EXPECT_FALSE(is_ipv4_address("10.1.2"));
  EXPECT_FALSE(is_ipv4_address("::1"));
}

// The participant budget (participant_budget.hpp): the transports of a run
// are sized from its participant count, and the one remaining limit is the
// UDP port range at the run's domain.
TEST(ParticipantBudget, IndicesAreTheRunsParticipantsPlusHeadroom) {
  EXPECT_EQ(participant_index_limit(7), 7 + kParticipantIndexHeadroom);
  EXPECT_EQ(participant_index_limit(131), 131 + kParticipantIndexHeadroom);
  // The standard RTPS mapping: 7400 + 250 d + 11 + 2 p.
  EXPECT_EQ(RtpsPortMapping::unicast_data_port(0, 0), 7411);
  EXPECT_EQ(RtpsPortMapping::unicast_data_port(139, 31), 7400 + 250 * 139 + 11 + 62);
}

TEST(ParticipantBudget, ARunFitsEveryDomainUpToTheHighestThatKeepsItsPortsBelow65536) {
  const int participants = 128 + 3;  // 128 agents, plant, middlebox, coordinator
  const int highest = highest_domain_for(participants);
  EXPECT_EQ(highest, 231);  // 7411 + 250 * 231 + 2 * 138 = 65437; 232 would reach 65687
  EXPECT_EQ(participant_port_problem(highest, participants), "");
  EXPECT_EQ(participant_port_problem(0, participants), "");
  // The default domains of a claimed run (100..199) fit any scenario (at most 256 agents).
  EXPECT_EQ(participant_port_problem(199, 256 + 3), "");
}

TEST(ParticipantBudget, TooManyParticipantsForTheDomainNameTheLimitAndTheWayOut) {
  const std::string why = participant_port_problem(232, 131);
  EXPECT_NE(why.find("131 DDS participants"), std::string::npos) << why;
  EXPECT_NE(why.find("up to 65687 in domain 232, above 65535"), std::string::npos) << why;
  EXPECT_NE(why.find("at most 55 participants fit domain 232"), std::string::npos) << why;
  EXPECT_NE(why.find("use --domain 231 or lower"), std::string::npos) << why;
  // The former fixed limit of 32 indices no longer applies: 40 agents fit domain 232's neighbour.
  EXPECT_EQ(participant_port_problem(231, 43), "");
}

}  // namespace
}  // namespace resbed
