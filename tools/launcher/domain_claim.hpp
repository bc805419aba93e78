/// @file domain_claim.hpp
/// Keeps concurrent runs apart: a run that talks DDS holds an exclusive
/// flock() on a lock file of its domain id for as long as it runs, so no
/// second run on the same machine (and network namespace) can use that
/// domain. The lock files live in $XDG_RUNTIME_DIR/resbed/ (or
/// /tmp/resbed-<uid>/) and are named domain-<id>.net-<netns inode>.lock:
/// DDS traffic stays on loopback, so runs in different network namespaces
/// cannot meet and do not exclude each other. The kernel drops the lock
/// when the launcher exits, however it exits.
#pragma once

#include <string>
#include <vector>

#include "resbed/errors.hpp"

namespace resbed {

/// The requested domain is held by another run.
class DomainInUse : public Error {
 public:
  using Error::Error;
};

class DomainClaim {
 public:
  /// Claims `requested` (0..232), or with -1 the first free id from
  /// 1 + pid % highest on (then the next, ..., `highest`, 1, ...), never
  /// above `highest` (the launcher passes the highest domain whose ports
  /// stay below the kernel's ephemeral range, participant_budget.hpp). Throws DomainInUse ("domain 17 is in use by
  /// another resbed run (pid 4242)") if a requested id is taken, Error if
  /// every id is taken or the lock folder is unusable.
  /// `span` > 1: the run's ports reach the next span - 1 domains' too
  /// (participant_budget.hpp domains_spanned(): more than 120 participant
  /// indices, 113 participants), which are held with it, and a domain whose span is not all
  /// free is not taken (DomainInUse for a requested one, naming the domain).
  static DomainClaim claim(int requested, int highest = 232, int span = 1);

  DomainClaim(DomainClaim&& other) noexcept;
  DomainClaim& operator=(DomainClaim&&) = delete;
  DomainClaim(const DomainClaim&) = delete;
  ~DomainClaim();

  int id() const { return id_; }
  const std::string& lock_path() const { return path_; }

 private:
  DomainClaim(int id, int fd, std::string path, std::vector<int> spanned_fds)
      : id_(id), fd_(fd), path_(std::move(path)), spanned_fds_(std::move(spanned_fds)) {}
  int id_;
  int fd_;
  std::string path_;
  std::vector<int> spanned_fds_;  ///< the locks of the domains the run's ports reach into
};

}  // namespace resbed
