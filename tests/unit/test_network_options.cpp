// Network options: parsing, peers, and resolution against this machine's
// interfaces (loopback always exists, and no interface is named
// "resbed-none0").
#include <gtest/gtest.h>

#include "resbed/network_options.hpp"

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

}  // namespace
}  // namespace resbed
