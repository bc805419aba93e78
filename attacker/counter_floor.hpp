/// @file counter_floor.hpp
/// The least of a fixed set of counters that only ever step up by one: the
/// middlebox's "every one of these agents has its frames of steps < s
/// decided" is floor() >= s. floor() is O(1) and step_up() amortised
/// O(log d), d the number of distinct counter values (a few steps apart in
/// lockstep), where checking every counter costs O(N) per received frame,
/// O(N^2) per step (docs/performance.md "Scale"). Pure.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>

namespace resbed {

class CounterFloor {
 public:
  /// `counters` counters, all at 0. No counters: floor() is "no bound"
  /// (UINT32_MAX), as "every one of none" holds for any step.
  explicit CounterFloor(std::size_t counters) {
    if (counters > 0) at_[0] = counters;
  }

  /// One counter goes from `from` to from + 1 (the caller keeps the
  /// counters themselves; this keeps how many are at each value).
  void step_up(uint32_t from) {
    auto it = at_.find(from);
    if (it == at_.end()) throw std::logic_error("CounterFloor: no counter at " + std::to_string(from));
    ++at_[from + 1];
    if (--it->second == 0) at_.erase(it);
  }

  /// The least counter.
  uint32_t floor() const { return at_.empty() ? UINT32_MAX : at_.begin()->first; }

 private:
  std::map<uint32_t, std::size_t> at_;  ///< value -> counters at it
};

}  // namespace resbed
