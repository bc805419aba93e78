/// @file dos_schedule.hpp
/// When an attack is active (a DoS blocks its links, an injection alters
/// them): a union of half-open time intervals [start, end). Pure.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>


namespace resbed {

class DosSchedule {
 public:
  /// Relative tolerance of active_at_step(): a sample instant within
  /// kStepTolerance * h of an interval end point counts as lying exactly on it.
  static constexpr double kStepTolerance = 1e-9;

  DosSchedule() = default;
  /// @pre every interval finite with start < end (throws resbed::Error).
  ///      Intervals may overlap or touch; they are kept sorted by start.
  explicit DosSchedule(std::vector<std::pair<double, double>> intervals);

  /// True iff start <= t < end for some interval (exact comparison).
  bool active(double t) const;

  /// Whether the attack is active at the sample instant t_k = k h, decided
  /// robustly against the rounding of k h and of the interval end points:
  /// active iff  start - tol <= k h < end - tol  for some interval, with
  /// tol = kStepTolerance * h. So an instant that is (up to rounding) equal
  /// to a start is attacked, one equal to an end is not (half-open), and
  /// e.g. [1.54, 2.49) with h = 1e-3 covers exactly steps 1540..2489.
  /// @pre h > 0.
  bool active_at_step(uint32_t k, double h) const;

  /// The intervals, sorted by start.
  const std::vector<std::pair<double, double>>& windows() const { return intervals_; }

 private:
  std::vector<std::pair<double, double>> intervals_;
};

}  // namespace resbed
