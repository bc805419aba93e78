/// @file fault_injection.hpp
/// Faults the multi-process tests make happen on purpose, where waiting for
/// the real one would make a test depend on luck. Each is armed by an
/// environment variable named RESBED_TEST_*; unset (every normal run), it
/// does nothing.
///
/// RESBED_TEST_AUTHENTICATION_STALL="PROCESS:PEER:FLAG": the process named
/// PROCESS fails its discovery as the Fast DDS backend fails it when
/// Fast DDS 2.9.1's handshake with PEER stalls (kAuthenticationNeverCompleted,
/// transport.hpp), once: only if the file FLAG does not exist yet, which it
/// then creates; FLAG "-" plays it in every attempt. The launcher's restart
/// of such a run (tools/launcher/authentication_restart.hpp) is tested with
/// it (mp_security_restart); the real stall remains the Fast DDS backend's
/// to detect.
#pragma once

#include <string>

namespace resbed {

/// Throws the TransportError of a stalled authentication if
/// RESBED_TEST_AUTHENTICATION_STALL names `process` (see above); returns
/// otherwise. A malformed value is a TransportError too (a test's mistake).
void play_authentication_stall(const std::string& process);

}  // namespace resbed
