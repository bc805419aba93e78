/// @file rogue_outsider.hpp
/// resbed-rogue: the program of one `rogue_participant` attack
/// (attacker/rogue_participant.hpp). Started by the launcher on the run's
/// domain, not part of the lockstep: nobody waits for it and it waits for
/// nobody. It opens one participant per action, named
/// rogue_participant_name(): `forge` writes the delivered-frame topics of
/// its links' agents, `eavesdrop` reads the sent frames (the measurements).
///
/// With security off it follows the run by what it reads (the steps of the
/// sent frames) and forges the frame of step round(at/step) when the run
/// reaches the step before; it ends with the coordinator's stop command or
/// a signal. With security on it cannot read anything, so it acts on its
/// own clock (at [s] of wall time after its start, best effort) and ends
/// with the launcher's SIGTERM. Either way it writes its ground truth,
/// rogue_ground_truth_path(): what it tried (identity, times, topics) and
/// what it achieved (frames written, readers matched, samples read).
#pragma once

namespace resbed {

/// `resbed-rogue --scenario S --out RUN --transport cyclone|fastdds --domain D --attack NAME`:
/// 0 when it ran (whatever it achieved: that is in its ground truth), 2 for bad input, 1 otherwise.
int rogue_main(int argc, char** argv);

}  // namespace resbed
