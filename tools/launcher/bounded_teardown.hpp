/// @file bounded_teardown.hpp
/// Closing the coordinator's DDS participant within a time limit.
///
/// Fast DDS 2.9.1 can deadlock while a participant is deleted and the remote
/// participants that just left are removed: PDP::remove_remote_participant
/// (on a receive thread) holds the PDP mutex and waits for the timer
/// thread in ResourceEvent::unregister_timer, while the timer thread waits
/// for that mutex in PDP::check_remote_participant_liveliness (gdb on a
/// launcher that hung for minutes after a 64-agent Fast DDS run, one agent
/// per process, had completed and written every output; docs/failure-modes.md).
/// The launcher's last DDS act is that deletion: bounded here, so a run whose
/// outputs are all written ends with its own exit code instead of hanging.
#pragma once

#include <chrono>
#include <memory>

#include "resbed/transport.hpp"

namespace resbed {

/// How long the launcher waits for its coordinator's participant to close.
inline constexpr std::chrono::seconds kCoordinatorTeardownLimit{30};

/// Deletes `transport` on a thread of its own and waits at most `limit`.
/// True when it was deleted in time; false when not: the thread is left to
/// it (detached, the transport leaked) and abandoned_teardowns() counts it.
bool delete_within(std::unique_ptr<Transport> transport, std::chrono::milliseconds limit);

/// delete_within(kCoordinatorTeardownLimit) of the launcher's coordinator
/// transport; past the limit it says so on stderr (every output is written
/// by then) and leaves it.
void close_coordinator_transport(std::unique_ptr<Transport> transport);

/// The deletions delete_within() gave up on in this process. The launcher
/// then ends with std::_Exit (main.cpp): the vendor's static destructors
/// could wait for the locks the abandoned thread holds.
int abandoned_teardowns();

}  // namespace resbed
