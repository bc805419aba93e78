#include "resbed/realtime_pacing.hpp"

#include <algorithm>
#include <charconv>
#include <sstream>
#include <cmath>
#include <stdexcept>

namespace resbed {

double parse_realtime_factor(const std::string& text) {
  double factor = 0.0;
  const char* first = text.data();
  const char* last = first + text.size();
  // std::from_chars: decimal only, no locale, no "0x", no leading '+' or space.
  const auto [end, error] = std::from_chars(first, last, factor, std::chars_format::general);
  if (text.empty() || error != std::errc() || end != last || !(factor > 0.0) || !std::isfinite(factor))
    throw std::invalid_argument("'" + text + "' is not a positive decimal number (e.g. 1, 2.5, 0.1)");
  return factor;
}

std::string realtime_problem(double factor, double step_size, uint64_t steps, double step_timeout_s) {
  auto text = [](double v) {
    std::ostringstream os;
    os << v;
    return os.str();
  };
  const std::string flag = "--realtime=" + text(factor) + ": ";
  if (!(factor > 0.0) || !std::isfinite(factor)) return flag + "FACTOR must be a positive number";
  const double period = step_size / factor;
  if (!(period < step_timeout_s))
    return flag + "a paced step takes h / FACTOR = " + text(period) + " s, not shorter than lockstep.step_timeout = " +
           text(step_timeout_s) + " s (the coordinator would take the wait for a stall); raise FACTOR or the step timeout";
  const double run = static_cast<double>(steps > 0 ? steps - 1 : 0) * period;
  if (!(run <= kMaxPacedRunSeconds))
    return flag + "the paced run would take (steps - 1) h / FACTOR = " + text(run) + " s, more than the limit of " +
           text(kMaxPacedRunSeconds) + " s";
  return "";
}

void parse_overrun_policy(const std::string& text, RealtimeOptions& options) {
  if (text == "continue") {
    options.overrun = OverrunPolicy::kContinue;
    return;
  }
  if (text == "fail") {
    options.overrun = OverrunPolicy::kFail;
    options.max_misses = 1;
    return;
  }
  const std::string prefix = "fail:";
  if (text.rfind(prefix, 0) == 0) {
    const std::string count = text.substr(prefix.size());
    const bool digits = !count.empty() && count.size() <= 9 &&
                        std::all_of(count.begin(), count.end(),
                                    [](char c) { return c >= '0' && c <= '9'; });
    if (digits && std::stoul(count) >= 1) {
      options.overrun = OverrunPolicy::kFail;
      options.max_misses = static_cast<uint32_t>(std::stoul(count));
      return;
    }
  }
  throw std::invalid_argument("overrun policy '" + text +
                              "': expected continue, fail or fail:N with N >= 1");
}

std::string overrun_policy_text(const RealtimeOptions& options) {
  return options.overrun == OverrunPolicy::kFail ? "fail:" + std::to_string(options.max_misses) : "continue";
}

RealtimeSchedule::RealtimeSchedule(double step_size, double factor) {
  if (!(step_size > 0.0) || !std::isfinite(step_size))
    throw std::invalid_argument("real-time schedule: step size must be positive and finite");
  if (!(factor > 0.0) || !std::isfinite(factor))
    throw std::invalid_argument("real-time schedule: factor must be positive and finite");
  period_ns_ = step_size / factor * 1e9;
}

std::chrono::nanoseconds RealtimeSchedule::release_offset(uint64_t step) const {
  const double offset = std::round(static_cast<double>(step) * period_ns_);
  // 2^63 as a double; llround() of anything at or beyond it is undefined.
  constexpr double kLimit = 9223372036854775808.0;
  if (!(offset < kLimit)) return std::chrono::nanoseconds::max();
  return std::chrono::nanoseconds(static_cast<int64_t>(offset));
}

void DeadlineRecord::record(uint64_t /*step*/, std::chrono::nanoseconds lateness) {
  lateness_ns_.push_back(lateness.count());
  if (lateness.count() > 0) {
    ++misses_;
    ++current_run_;
    longest_run_ = std::max(longest_run_, current_run_);
  } else {
    current_run_ = 0;
  }
}

bool DeadlineRecord::must_fail(const RealtimeOptions& options) const {
  return options.enabled() && options.overrun == OverrunPolicy::kFail &&
         misses_ >= options.max_misses;
}

namespace {
/// Nearest-rank percentile p in (0, 100] of `sorted` (non-empty).
int64_t nearest_rank(const std::vector<int64_t>& sorted, double p) {
  const auto n = sorted.size();
  auto rank = static_cast<size_t>(std::ceil(p / 100.0 * static_cast<double>(n)));
  rank = std::clamp<size_t>(rank, 1, n);
  return sorted[rank - 1];
}
}  // namespace

LatenessSummary DeadlineRecord::summary() const {
  LatenessSummary s;
  s.steps = lateness_ns_.size();
  s.misses = misses_;
  s.longest_miss_run = longest_run_;
  if (lateness_ns_.empty()) return s;
  std::vector<int64_t> sorted = lateness_ns_;
  std::sort(sorted.begin(), sorted.end());
  s.p50_s = static_cast<double>(nearest_rank(sorted, 50.0)) * 1e-9;
  s.p99_s = static_cast<double>(nearest_rank(sorted, 99.0)) * 1e-9;
  s.max_s = static_cast<double>(sorted.back()) * 1e-9;
  return s;
}

}  // namespace resbed
