/// @file realtime_pacing.hpp
/// Real-time mode (`resbed run --realtime[=FACTOR]`): the wall-clock schedule
/// of a lockstep run and the record of how well it was held.
///
/// With step size h [s] and speed-up FACTOR F > 0 (F = 1: real time, F = 2:
/// twice as fast as real time), step k is *released* at
///
///     r_k = t0 + k h / F                                  (absolute, monotonic clock)
///
/// and its *deadline* is the release of the next step, d_k = r_{k+1}. Both
/// are computed from k (never accumulated), so sleeping until r_k does not
/// drift however long the run is. A step whose work ends at e_k has the
/// *lateness* e_k - d_k (negative: slack); e_k > d_k is a *deadline miss*.
///
/// Pacing only delays the start of steps; it never changes what a step
/// computes, so a paced run is bit-identical to the unpaced one. These
/// classes hold no clock: the shell passes time points in, which makes them
/// testable with hand-made times.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace resbed {

/// What a run does when a step misses its deadline.
enum class OverrunPolicy {
  kContinue,  ///< count the miss and go on
  kFail,      ///< fail the run once `max_misses` steps have missed
};

/// The real-time options of a run. factor == 0 means unpaced (as fast as
/// possible); no deadlines are then recorded.
struct RealtimeOptions {
  double factor = 0.0;
  OverrunPolicy overrun = OverrunPolicy::kContinue;
  uint32_t max_misses = 1;  ///< for kFail: the number of misses that fails the run
  bool enabled() const { return factor > 0.0; }
};

/// Parses the FACTOR of `--realtime=FACTOR`: a positive, finite decimal
/// number ("1", "2.5", "1e-3"); hexadecimal ("0x10"), "inf", "nan", a sign
/// other than none, and trailing text are rejected. Throws
/// std::invalid_argument naming the text.
double parse_realtime_factor(const std::string& text);

/// The longest paced run resbed accepts: (steps - 1) h / FACTOR at most
/// this many seconds (about 3 years), so every release instant is a
/// nanosecond count far inside 64 bits.
constexpr double kMaxPacedRunSeconds = 1e8;

/// Why `factor` cannot pace a run of `steps` steps of `step_size` seconds
/// whose lockstep.step_timeout is `step_timeout_s`, or "": the paced step
/// h / FACTOR must be shorter than the step timeout (the coordinator would
/// take the wait for a stall), and the paced run no longer than
/// kMaxPacedRunSeconds. E.g. "--realtime=1e-09: a paced step takes h /
/// FACTOR = 1e+06 s, not shorter than lockstep.step_timeout = 10 s".
std::string realtime_problem(double factor, double step_size, uint64_t steps, double step_timeout_s);

/// Parses the policy of `--overrun`: "continue" or "fail" or "fail:N"
/// (N >= 1 misses). Throws std::invalid_argument naming the bad text.
void parse_overrun_policy(const std::string& text, RealtimeOptions& options);

/// The text parse_overrun_policy() reads back: "continue" or "fail:N".
std::string overrun_policy_text(const RealtimeOptions& options);

/// The release instants of a paced run, as offsets from its start t0.
class RealtimeSchedule {
 public:
  /// Preconditions: step_size > 0 and factor > 0 (std::invalid_argument).
  RealtimeSchedule(double step_size, double factor);

  /// r_k - t0 = k h / F, rounded to the nearest nanosecond; beyond the
  /// range of 64-bit nanoseconds (far beyond what realtime_problem()
  /// accepts) it stays at the largest count, never wraps.
  std::chrono::nanoseconds release_offset(uint64_t step) const;
  /// d_k - t0 = r_{k+1} - t0.
  std::chrono::nanoseconds deadline_offset(uint64_t step) const {
    return release_offset(step + 1);
  }

 private:
  double period_ns_;  ///< h / F in nanoseconds
};

/// Lateness statistics of a paced run (summary.json `realtime`).
struct LatenessSummary {
  uint64_t steps = 0;               ///< steps recorded
  uint64_t misses = 0;              ///< steps with lateness > 0
  uint64_t longest_miss_run = 0;    ///< most consecutive misses
  double p50_s = 0.0;               ///< median lateness [s] (negative: slack)
  double p99_s = 0.0;               ///< 99th percentile (nearest rank) [s]
  double max_s = 0.0;               ///< largest lateness [s]
};

/// The record of every step's lateness. Percentiles are nearest-rank over
/// all recorded steps (8 bytes per step).
class DeadlineRecord {
 public:
  /// Files step `step`'s lateness; steps are expected in increasing order
  /// (a run of misses is broken by any non-missing step).
  void record(uint64_t step, std::chrono::nanoseconds lateness);

  uint64_t misses() const { return misses_; }
  uint64_t current_miss_run() const { return current_run_; }
  /// True if `options` says the run must fail now (kFail and misses >=
  /// max_misses).
  bool must_fail(const RealtimeOptions& options) const;
  LatenessSummary summary() const;

 private:
  std::vector<int64_t> lateness_ns_;
  uint64_t misses_ = 0;
  uint64_t current_run_ = 0;
  uint64_t longest_run_ = 0;
};

}  // namespace resbed
