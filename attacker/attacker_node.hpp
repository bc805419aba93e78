/// @file attacker_node.hpp
/// The attacker middlebox process shell. Every link sample of the run
/// crosses it: it reads the "sent" frames, runs the AttackPipeline on each
/// sample as soon as its frame is in, and writes each receiver one
/// "delivered" frame per delivery step (its input set) as soon as every
/// sample that frame can hold is decided: the measurements of that step and
/// the frames of the step before from the agents the receiver shares a link
/// with (docs/lockstep.md). Every decision is logged (traces/attack_log.csv,
/// traces/transmissions.csv, per step in canonical order, whatever the
/// arrival order) and counted per link (stats/attacker.json).
#pragma once

#include <map>
#include <memory>

#include "attacker/attack.hpp"
#include "resbed/csv_trace.hpp"
#include "resbed/lockstep_node.hpp"

namespace resbed {

std::unique_ptr<LockstepNode> make_attacker_node(const NodeContext& context);

}  // namespace resbed
