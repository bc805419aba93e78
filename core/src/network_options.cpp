#include "resbed/network_options.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <memory>

namespace resbed {

MulticastMode parse_multicast_mode(const std::string& text) {
  if (text == "auto") return MulticastMode::kAuto;
  if (text == "on" || text == "true") return MulticastMode::kOn;
  if (text == "off" || text == "false") return MulticastMode::kOff;
  throw NetworkConfigError("multicast '" + text + "': expected auto, on or off");
}

const char* multicast_mode_name(MulticastMode mode) {
  switch (mode) {
    case MulticastMode::kAuto: return "auto";
    case MulticastMode::kOn: return "on";
    case MulticastMode::kOff: return "off";
  }
  return "auto";
}

bool is_ipv4_address(const std::string& text) {
  in_addr parsed{};
  return text.size() <= 15 && ::inet_pton(AF_INET, text.c_str(), &parsed) == 1;
}

namespace {

struct IfaddrsDeleter {
  void operator()(ifaddrs* list) const { ::freeifaddrs(list); }
};

struct InterfaceFacts {
  std::string name;
  std::string address;  // empty: no IPv4 address
  unsigned flags = 0;
};

std::vector<InterfaceFacts> list_interfaces() {
  ifaddrs* raw = nullptr;
  if (::getifaddrs(&raw) != 0)
    throw NetworkConfigError(std::string("cannot list network interfaces: ") + std::strerror(errno));
  std::unique_ptr<ifaddrs, IfaddrsDeleter> owner(raw);
  std::vector<InterfaceFacts> found;
  for (ifaddrs* entry = raw; entry != nullptr; entry = entry->ifa_next) {
    if (entry->ifa_name == nullptr) continue;
    auto it = std::find_if(found.begin(), found.end(),
                           [&](const InterfaceFacts& f) { return f.name == entry->ifa_name; });
    if (it == found.end()) {
      found.push_back({entry->ifa_name, "", entry->ifa_flags});
      it = std::prev(found.end());
    }
    if (entry->ifa_addr != nullptr && entry->ifa_addr->sa_family == AF_INET && it->address.empty()) {
      char text[INET_ADDRSTRLEN] = {};
      const auto* in = reinterpret_cast<const sockaddr_in*>(entry->ifa_addr);
      if (::inet_ntop(AF_INET, &in->sin_addr, text, sizeof text) != nullptr) it->address = text;
    }
  }
  return found;
}

std::string names_of(const std::vector<InterfaceFacts>& interfaces) {
  std::string names;
  for (const auto& f : interfaces) names += (names.empty() ? "" : ", ") + f.name;
  return names.empty() ? "none" : names;
}

}  // namespace

ResolvedNetwork resolve_network(const NetworkOptions& options) {
  if (options.interface.empty()) throw NetworkConfigError("interface: empty name", NetworkConfigError::Option::kInterface);
  for (const auto& peer : options.peers)
    if (!is_ipv4_address(peer))
      throw NetworkConfigError("peer '" + peer + "' is not an IPv4 address");

  const auto interfaces = list_interfaces();
  const bool by_address = is_ipv4_address(options.interface);
  const auto it = std::find_if(interfaces.begin(), interfaces.end(), [&](const InterfaceFacts& f) {
    return by_address ? f.address == options.interface : f.name == options.interface;
  });
  if (it == interfaces.end())
    throw NetworkConfigError(std::string(by_address ? "no interface has the address '"
                                                    : "no such interface '") +
                             options.interface + "' (have: " + names_of(interfaces) + ")",
                             NetworkConfigError::Option::kInterface);
  if (it->address.empty())
    throw NetworkConfigError("interface '" + it->name + "' has no IPv4 address", NetworkConfigError::Option::kInterface);
  if ((it->flags & IFF_UP) == 0)
    throw NetworkConfigError("interface '" + it->name + "' is down", NetworkConfigError::Option::kInterface);
  const bool capable = (it->flags & IFF_MULTICAST) != 0;
  if (options.multicast == MulticastMode::kOn && !capable)
    throw NetworkConfigError("multicast on, but interface '" + it->name +
                             "' has no MULTICAST flag (ip link set " + it->name + " multicast on)",
                             NetworkConfigError::Option::kMulticast);

  ResolvedNetwork resolved;
  resolved.interface_name = it->name;
  resolved.interface_address = it->address;
  resolved.loopback = (it->flags & IFF_LOOPBACK) != 0;
  resolved.multicast = options.multicast == MulticastMode::kOn ||
                       (options.multicast == MulticastMode::kAuto && capable);
  resolved.peers.push_back(it->address);
  for (const auto& peer : options.peers)
    if (std::find(resolved.peers.begin(), resolved.peers.end(), peer) == resolved.peers.end())
      resolved.peers.push_back(peer);
  return resolved;
}

}  // namespace resbed
