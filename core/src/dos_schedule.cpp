/// @file dos_schedule.cpp
#include "resbed/dos_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "resbed/errors.hpp"

namespace resbed {

DosSchedule::DosSchedule(std::vector<std::pair<double, double>> intervals)
    : intervals_(std::move(intervals)) {
  for (const auto& [s, e] : intervals_)
    if (!std::isfinite(s) || !std::isfinite(e) || !(s < e))
      throw Error("DosSchedule: interval [" + std::to_string(s) + ", " + std::to_string(e) +
                  ") must be finite with start < end");
  std::sort(intervals_.begin(), intervals_.end());
}

bool DosSchedule::active(double t) const {
  return std::any_of(intervals_.begin(), intervals_.end(),
                     [t](const auto& iv) { return iv.first <= t && t < iv.second; });
}

bool DosSchedule::active_at_step(uint32_t k, double h) const {
  if (!(h > 0.0)) throw Error("DosSchedule::active_at_step: h must be > 0");
  const double t = static_cast<double>(k) * h;
  const double tol = kStepTolerance * h;
  return std::any_of(intervals_.begin(), intervals_.end(), [&](const auto& iv) {
    return iv.first - tol <= t && t < iv.second - tol;
  });
}

}  // namespace resbed
