/// @file agent_node.hpp
/// The agent process shell around one estimator. In step k it consumes its
/// complete delivery set (measurement sampled at t_k, neighbour messages
/// sent in step k-1), records its estimate, advances the estimator to
/// t_{k+1}, sends the new estimate to its out-neighbours (delivered in step
/// k+1), acknowledges every estimate it received, and sends its actuation.
/// What it knows about the network is only what arrives: a dropped sample
/// is simply absent, and a blocked transmission shows as a missing ack.
#pragma once

#include <memory>

#include "resbed/lockstep_node.hpp"

namespace resbed {

std::unique_ptr<LockstepNode> make_agent_node(const NodeContext& context, int agent_id);

}  // namespace resbed
