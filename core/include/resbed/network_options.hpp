/// @file network_options.hpp
/// Where a process's DDS traffic goes: the one network interface both
/// vendors bind to, the unicast discovery peers, and whether multicast is
/// used. The default is loopback only (interface `lo`, peer 127.0.0.1), so a
/// run never leaves the machine unless the scenario's `network:` section or
/// the command line says so (docs/hosts.md).
///
/// The transports (core/transport/{cyclone,fastdds}) turn a
/// ResolvedNetwork into each vendor's configuration; nothing else in resbed
/// names an interface or an address.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace resbed {

/// Multicast for discovery and data: follow the interface's MULTICAST flag,
/// or force it on or off.
enum class MulticastMode { kAuto, kOn, kOff };

/// "auto", "on", "off" (std::invalid_argument otherwise).
MulticastMode parse_multicast_mode(const std::string& text);
const char* multicast_mode_name(MulticastMode mode);

/// The network options of a run, as written by the user.
struct NetworkOptions {
  std::string interface = "lo";     ///< interface name ("eth0") or its IPv4 address
  std::vector<std::string> peers;   ///< IPv4 addresses of the other hosts (unicast discovery)
  MulticastMode multicast = MulticastMode::kAuto;

  bool is_default() const {
    return interface == "lo" && peers.empty() && multicast == MulticastMode::kAuto;
  }
};

/// A bad interface, peer or mode: bad input (exit 2), message names the value.
class NetworkConfigError : public std::invalid_argument {
 public:
  /// The option the error is about, so that the launcher can report it at
  /// the scenario key it came from (network.interface, network.multicast).
  enum class Option { kOther, kInterface, kMulticast };
  explicit NetworkConfigError(const std::string& message, Option option = Option::kOther)
      : std::invalid_argument(message), option_(option) {}
  Option option() const { return option_; }

 private:
  Option option_;
};

/// The options checked against this machine's interfaces.
struct ResolvedNetwork {
  std::string interface_name;     ///< e.g. "lo", "veth-a"
  std::string interface_address;  ///< its IPv4 address, e.g. "127.0.0.1"
  bool loopback = true;
  bool multicast = false;         ///< effective: the mode, or the interface's flag for kAuto
  /// Unicast discovery peers: the interface's own address first (processes
  /// on this host), then the given peers, without duplicates.
  std::vector<std::string> peers;
};

/// True if `text` is a dotted-quad IPv4 address (inet_pton).
bool is_ipv4_address(const std::string& text);

/// Looks the interface up (getifaddrs) by name or by address and checks
/// every peer. Throws NetworkConfigError naming the interface ("no such
/// interface 'eth7' (have: lo, eth0)"), an interface without an IPv4
/// address, a down interface, a peer that is not an IPv4 address, or
/// multicast forced on for an interface without MULTICAST.
ResolvedNetwork resolve_network(const NetworkOptions& options);

}  // namespace resbed
