/// @file agent_setup.hpp
/// What an agent algorithm's factory gets to build one agent: its place in
/// the graph, its sensor's channel sizes, its actuation channels, its step
/// and seed, and (for model-based agents) the scenario's plant spec. Never
/// the true state, the noise realisations or the attack schedule.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "resbed/scenario.hpp"

namespace resbed {

struct AgentSetup {
  int id = 0;
  double step = 0.0;                      ///< h [s]
  std::map<int, double> in_weights;       ///< in-neighbour j -> a_ij > 0
  std::vector<int> out_neighbours;        ///< ascending
  std::vector<int> channel_sizes;         ///< the own sensor's channels (empty: no sensor)
  std::vector<ActuationSpec> actuations;  ///< declared actuation channels, ascending
  uint64_t seed = 0;                      ///< derive_seed(root seed, "agent-<id>")
  const PlantSpec* plant_spec = nullptr;  ///< the scenario's plant (model knowledge), if any

  /// Everything of agent `id` in a validated scenario (which must outlive it).
  static AgentSetup of(const Scenario& scenario, int id);

  /// The plant kind's spec (model knowledge of model-based agents).
  /// @throws resbed::Error if the plant is of another kind.
  template <class T>
  const T& plant() const {
    if (plant_spec == nullptr) throw Error(name() + ": no plant model given");
    // A plant the agents cannot read (an FMU) with the model they are designed with (plant.agents_model).
    if (!plant_spec->spec.holds<T>() && plant_spec->agents_model_spec.holds<T>()) return plant_spec->agents_model_spec.as<T>();
    return plant_spec->as<T>();
  }
  /// "agent-<id>".
  std::string name() const { return "agent-" + std::to_string(id); }
};

}  // namespace resbed
