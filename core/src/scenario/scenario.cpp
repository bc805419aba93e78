/// @file scenario.cpp
/// The Scenario's derived facts: steps, links, record sizes.
#include "resbed/scenario.hpp"

#include <algorithm>
#include <cmath>

#include "resbed/errors.hpp"
#include "resbed/messages.hpp"

namespace resbed {

std::string to_string(const LinkId& link) {
  switch (link.kind) {
    case LinkKind::kMeasurement: return "measurement:plant->" + std::to_string(link.to);
    case LinkKind::kEstimate: return "estimate:" + std::to_string(link.from) + "->" + std::to_string(link.to);
    case LinkKind::kActuation: return "actuation:" + std::to_string(link.from) + "->plant#" + std::to_string(link.channel);
  }
  return "?";
}

uint32_t Scenario::steps() const {
  if (!(step > 0.0)) return 0;
  return static_cast<uint32_t>(std::llround(duration / step)) + 1u;
}

std::vector<LinkId> Scenario::links() const {
  std::vector<LinkId> out;
  const Eigen::Index N = topology.adjacency.rows();
  for (const auto& a : agents)
    if (plant.descriptor.sensor_of(a.id) != nullptr) out.push_back({LinkKind::kMeasurement, node_id::kPlant, a.id, -1});
  for (Eigen::Index i = 0; i < N; ++i)
    for (Eigen::Index j = 0; j < N; ++j)
      if (i != j && topology.adjacency(i, j) > 0.0)
        out.push_back({LinkKind::kEstimate, static_cast<int>(j + 1), static_cast<int>(i + 1), -1});
  for (const auto& a : agents)
    for (const auto& act : a.actuations) out.push_back({LinkKind::kActuation, a.id, node_id::kPlant, act.channel});
  std::sort(out.begin(), out.end());
  return out;
}

const AgentSpec& Scenario::agent(int id) const {
  for (const AgentSpec& a : agents)
    if (a.id == id) return a;
  throw Error("Scenario: no agent " + std::to_string(id));
}

int Scenario::record_size(int id) const { return agent(id).record_size; }

}  // namespace resbed
