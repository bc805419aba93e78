/// @file middlebox_merge.hpp
/// The outputs of a middlebox split into M processes (deployment.middleboxes,
/// process_layout.hpp) made into those of one middlebox: each middlebox m
/// writes traces/attack_log.part-<m>.csv and traces/transmissions.part-<m>.csv
/// (the rows of the samples it decided, in canonical order, each with a last
/// cell `order`: step, phase, sample key) and stats/attacker.part-<m>.json
/// (its counters, zero for the links it does not own). The merge interleaves
/// the rows by `order` (a stable k-way merge: the rows of one sample stay
/// together and in their order), drops the column, and sums the counters,
/// so traces/attack_log.csv, traces/transmissions.csv and stats/attacker.json
/// are byte for byte those of one middlebox. The parts of the traces are
/// removed; the parts of the stats stay (each middlebox's own record).
#pragma once

#include <string>

namespace resbed {

/// Merges the parts of `middleboxes` middleboxes in `out_dir`; returns the
/// first error ("" if none). A missing part (a middlebox that died before
/// its first row) merges as empty, and the stats' steps_completed is the
/// least of the parts'.
std::string merge_middlebox_outputs(const std::string& out_dir, int middleboxes);

}  // namespace resbed
