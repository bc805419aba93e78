/// @file agent_test_setup.hpp
/// Unit-test helpers: an AgentSetup without a scenario.
#pragma once

#include <map>
#include <vector>

#include "plant/linear_exosystem/linear_exosystem_spec.hpp"
#include "resbed/agent_setup.hpp"

namespace resbed::test_support {

/// Agent `id` with sample period h, in-neighbours j -> a_ij and the given sensor channels.
inline AgentSetup agent_setup(int id, double h, std::map<int, double> in_weights, std::vector<int> channel_sizes) {
  AgentSetup s;
  s.id = id;
  s.step = h;
  s.in_weights = std::move(in_weights);
  s.channel_sizes = std::move(channel_sizes);
  return s;
}

/// As above, with the channels of agent `id`'s sensor in a linear plant (none if it has no sensor).
inline AgentSetup agent_setup(const LinearExosystemSpec& plant, int id, std::map<int, double> in_weights, double h) {
  std::vector<int> sizes;
  for (const SensorSpec& s : plant.sensors)
    if (s.agent == id)
      for (const ChannelSpec& c : s.channels) sizes.push_back(static_cast<int>(c.C.rows()));
  return agent_setup(id, h, std::move(in_weights), std::move(sizes));
}

}  // namespace resbed::test_support
