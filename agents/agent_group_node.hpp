/// @file agent_group_node.hpp
/// The process shell around several agents (deployment.agents_per_process,
/// process_layout.hpp): one transport participant, one reactor, and inside it
/// one AgentNode per hosted agent, each exactly as in a process of its own:
/// its own delivered topic and frames through the middlebox, traces, stats,
/// Ready and Progress. A delivered frame goes to the agent it is addressed
/// to, which does every step it completes; the hosted agents begin, report
/// and end in ascending id order, and the stop command ends them all. What
/// an agent computes depends only on its own frames, so grouping changes no
/// output. A failure of a hosted agent names the agent and its process.
#pragma once

#include <memory>
#include <vector>

#include "resbed/lockstep_node.hpp"

namespace resbed {

/// The node of agent group `group` (1-based) of the scenario's layout; a
/// group of one is the plain agent node (make_agent_node()).
std::unique_ptr<LockstepNode> make_agent_group_node(const NodeContext& context, int group);

}  // namespace resbed
