/// @file attacker_node.hpp
/// The attacker middlebox process shell. Every link sample of the run
/// crosses it: it reads the "sent" topics, runs the AttackPipeline on each
/// sample, writes the survivors to the "delivered" topics, and tells each
/// receiver how many samples it delivered for each delivery step. Every
/// decision is logged (traces/attack_log.csv, traces/transmissions.csv) and
/// counted per link (stats/attacker.json).
#pragma once

#include <map>
#include <memory>

#include "attacker/attack.hpp"
#include "resbed/csv_trace.hpp"
#include "resbed/lockstep_node.hpp"

namespace resbed {

std::unique_ptr<LockstepNode> make_attacker_node(const NodeContext& context);

}  // namespace resbed
