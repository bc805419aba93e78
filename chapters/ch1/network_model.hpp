/// @file network_model.hpp
/// The network estimation model of the Luenberger designs
/// (luenberger_design.hpp) from a validated scenario.
#pragma once

#include "chapters/ch1/luenberger_design.hpp"
#include "resbed/scenario.hpp"

namespace resbed::lmi {

/// Builds the model from a validated scenario (linear_exosystem plant,
/// Luenberger agents that all share `augmented`); throws resbed::Error otherwise.
NetworkEstimatorModel network_model(const Scenario& sc);

}  // namespace resbed::lmi
