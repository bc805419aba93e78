/// @file run_permissions.hpp
/// What each participant of a run may publish and subscribe, derived from
/// the one description of the roles' endpoints (lockstep.hpp endpoints_of),
/// so the permissions documents grant exactly the topics a role opens: the
/// plant its sent frames and its own delivered topic, the middlebox the sent
/// frames and every delivered topic, agent i the sent frames and its own
/// delivered topic, all of them the lockstep topics of their side.
#pragma once

#include <vector>

#include "resbed/process_layout.hpp"
#include "resbed/security_material.hpp"

namespace resbed {

/// The grants of the coordinator, the plant, the middlebox and agents 1..N,
/// in that order, each named by its participant name (node_name()).
std::vector<ParticipantGrant> run_grants(int agent_count);
/// The grants of a run whose agents are grouped (process_layout.hpp): one per
/// agent process ("agents-1-8"), with every hosted agent's delivered topic.
std::vector<ParticipantGrant> run_grants(const ProcessLayout& layout);

}  // namespace resbed
