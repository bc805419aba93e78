/// @file authentication_restart.hpp
/// When the launcher starts a secured run's processes again (docs/security.md,
/// "Fast DDS: a handshake that never completes").
///
/// Fast DDS 2.9.1 now and then leaves one pair of a secured run's
/// participants unauthenticated for good: neither side ever gets the
/// authentication callback, discovery times out, and the run fails before
/// step 0. The backend names such participants in its discovery timeout
/// (kAuthenticationNeverCompleted, transport.hpp). The launcher then stops
/// every process, keeps that attempt's outputs in attempts/<k>/ and starts
/// all of them again, with new participants, up to
/// SecuritySpec::authentication_attempts times. No step is taken before the
/// barrier, so the run that completes has the traces a first attempt would
/// have had; summary.json lists the attempts started again
/// (`authentication_restarts`).
#pragma once

#include <set>
#include <string>
#include <vector>

namespace resbed {

/// How an attempt of a run ended, as far as starting it again goes.
struct AttemptEnd {
  int attempt = 1;           ///< 1 for the first
  int attempts_allowed = 1;  ///< SecuritySpec::authentication_attempts
  bool secured = false;      ///< security.mode is sign or encrypt
  bool spawned = true;       ///< the launcher started the processes (not --no-spawn)
  bool barrier_passed = false;
  bool interrupted = false;      ///< a signal asked the launcher to stop
  bool process_stopped = false;  ///< a child was stopped (SIGSTOP, a debugger) during the attempt
  /// Run participants whose authentication the failure and the children's
  /// last error lines say never completed (never_authenticated_in).
  std::set<std::string> never_authenticated;
};

/// The run participants named after kAuthenticationNeverCompleted in
/// `failure` (the launcher's own) or in any of `child_messages` (each
/// child's last error line).
std::set<std::string> never_authenticated_in(const std::string& failure, const std::vector<std::string>& child_messages);

/// Whether the attempt is started again: a secured run the launcher
/// started, ended before its barrier with a participant whose
/// authentication never completed, with attempts left, and neither
/// interrupted nor held up by a stopped process (which is the cause then).
bool start_again(const AttemptEnd& end);

}  // namespace resbed
