#include "resbed/deployment_spec.hpp"

#include <algorithm>
#include <stdexcept>

namespace resbed {

const HostSpec* DeploymentSpec::host_of(const std::string& process) const {
  for (const auto& host : hosts)
    if (std::find(host.processes.begin(), host.processes.end(), process) != host.processes.end())
      return &host;
  return nullptr;
}

NetworkOptions DeploymentSpec::network_of(const std::string& process) const {
  NetworkOptions options = network;
  if (const HostSpec* host = host_of(process)) options.interface = host->address;
  std::vector<std::string> peers;
  auto add = [&](const std::string& peer) {
    if (is_ipv4_address(peer) && std::find(peers.begin(), peers.end(), peer) == peers.end())
      peers.push_back(peer);
  };
  for (const auto& host : hosts) add(host.address);
  if (!hosts.empty()) add(network.interface);  // the launcher, when given as an address
  for (const auto& peer : network.peers) add(peer);
  options.peers = peers;
  return options;
}

std::string expand_template(const std::string& text,
                            const std::vector<std::pair<std::string, std::string>>& values) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '{' && i + 1 < text.size() && text[i + 1] == '{') {
      out += '{';
      ++i;
    } else if (c == '}' && i + 1 < text.size() && text[i + 1] == '}') {
      out += '}';
      ++i;
    } else if (c == '{') {
      const size_t close = text.find('}', i);
      if (close == std::string::npos)
        throw std::invalid_argument("unbalanced '{' in '" + text + "'");
      const std::string name = text.substr(i + 1, close - i - 1);
      const auto it = std::find_if(values.begin(), values.end(),
                                   [&](const auto& v) { return v.first == name; });
      if (it == values.end()) {
        std::string known;
        for (const auto& v : values) known += (known.empty() ? "{" : ", {") + v.first + "}";
        throw std::invalid_argument("unknown placeholder {" + name + "} in '" + text +
                                    "' (known: " + known + ")");
      }
      out += it->second;
      i = close;
    } else if (c == '}') {
      throw std::invalid_argument("unbalanced '}' in '" + text + "'");
    } else {
      out += c;
    }
  }
  return out;
}

std::string shell_word(const std::string& word) {
  if (!word.empty() && word.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789"
                                              "_-./=:@%+,") == std::string::npos)
    return word;
  std::string out = "'";
  for (const char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string shell_line(const std::vector<std::string>& argv) {
  std::string line;
  for (const std::string& arg : argv) line += (line.empty() ? "" : " ") + shell_word(arg);
  return line;
}

}  // namespace resbed
