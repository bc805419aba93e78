/// @file plant_node.hpp
/// The plant process shell: integrates the plant with CVODE between sample
/// instants (PlantSimulator), holds the delivered actuation on
/// [t_k, t_{k+1}) (a channel never delivered is zero; a channel whose
/// sample was dropped keeps its last delivered value), publishes every
/// sensor channel each step and records the true state
/// (traces/true_state.csv). Process noise w_k is drawn from the stream
/// derive_seed(root, "plant.noise") and held on [t_k, t_{k+1}).
#pragma once

#include <cstdint>
#include <memory>

#include "plant/plant_model.hpp"
#include "resbed/node.hpp"

namespace resbed {

/// The model a scenario's plant section describes. `step` and `root_seed`
/// index and seed the chapter-3 measurement noise (stream
/// "plant.measurement_noise"); the linear model ignores them.
std::shared_ptr<const PlantModel> make_plant_model(const PlantSpec& spec, double step = 1.0, uint64_t root_seed = 0);

std::unique_ptr<Node> make_plant_node(const NodeContext& context);

}  // namespace resbed
