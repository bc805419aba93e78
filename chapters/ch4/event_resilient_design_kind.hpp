/// @file event_resilient_design_kind.hpp
/// The spec of design kind `event_resilient` (Theorem 4.5.1) and the design
/// model of a scenario.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "chapters/ch4/event_resilient_design.hpp"
#include "resbed/scenario.hpp"

namespace resbed {

/// `design:` of kind event_resilient: the LMI parameters and the W_i
/// (the m_i entries of row W_i per agent by id; empty with design_W).
struct EventResilientDesignSpec {
  lmi::EventResilientDesignParams params;
  std::vector<Eigen::VectorXd> W;
};

namespace lmi {

/// Builds the model from a validated scenario with a design of kind
/// event_resilient: A, B, S, F from the linear_exosystem plant (F must be
/// n_x x 1), C_i, D_i from the sensors (channels stacked), adjacency from the
/// topology, W_i from the design (empty with design_W).
/// Throws resbed::Error if the scenario does not fit.
EventResilientModel event_resilient_model(const Scenario& sc);

}  // namespace lmi
}  // namespace resbed
