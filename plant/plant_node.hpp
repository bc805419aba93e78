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

#include "resbed/plant_model.hpp"
#include "resbed/lockstep_node.hpp"

namespace resbed {

/// The model a scenario's plant section describes (its kind's factory),
/// checked against the plant descriptor the rest of the run was told.
/// `work_directory`: where the kind may unpack files (PlantSetup; the plant
/// node passes its run directory; "" lets the kind pick a temporary one).
/// @throws resbed::Error if the kind is not registered or the model does not
///         match the descriptor.
std::shared_ptr<const PlantModel> make_plant_model(const Scenario& scenario, const std::string& work_directory = "");

std::unique_ptr<LockstepNode> make_plant_node(const NodeContext& context);

}  // namespace resbed
