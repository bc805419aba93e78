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
///
/// A middlebox split into M processes (deployment.middleboxes,
/// process_layout.hpp): middlebox m reads every sent frame but decides only
/// the samples delivered to the receivers it owns and writes only their
/// delivered frames; the actuations of the plant it follows without logging
/// them when another middlebox owns the plant (an early frame of the plant
/// is settled by the actuation delivered for its step, so every middlebox
/// must know it). Its rows go to traces/attack_log.part-<m>.csv and
/// traces/transmissions.part-<m>.csv with a last column `order` (their
/// place in the canonical order), its counters to
/// stats/attacker.part-<m>.json; the launcher merges them
/// (middlebox_merge.hpp) into the files of one middlebox.
#pragma once

#include <map>
#include <memory>

#include "attacker/attack.hpp"
#include "resbed/csv_trace.hpp"
#include "resbed/lockstep_node.hpp"

namespace resbed {

/// `middlebox`: which of the scenario's deployment.middleboxes (1..M) this is.
std::unique_ptr<LockstepNode> make_attacker_node(const NodeContext& context, int middlebox = 1);

}  // namespace resbed
