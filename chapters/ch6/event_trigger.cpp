#include "chapters/ch6/event_trigger.hpp"

#include <algorithm>
#include <cmath>

#include "resbed/errors.hpp"

namespace resbed::ch6 {

EventTrigger::EventTrigger(double lambda, double sigma, Mode mode) : lambda_(lambda), sigma_(sigma), mode_(mode) {
  if (!(lambda > 0.0) || !(sigma > 0.0))
    throw Error("EventTrigger: lambda and sigma must be positive (got " + std::to_string(lambda) + ", " +
                std::to_string(sigma) + ")");
}

bool EventTrigger::decide(double t, const Eigen::VectorXd& psi, const Eigen::VectorXd& psi_rate) {
  if (psi.size() != psi_rate.size() || (held_.size() != 0 && held_.size() != psi.size()))
    throw Error("EventTrigger::decide: psi and psi_rate sizes differ from each other or from earlier calls");
  const bool first = decisions_ == 0;
  ++decisions_;
  max_rate_ = std::max(max_rate_, psi_rate.norm());
  if (first) {
    last_gap_ = 0.0;
  } else {
    const Eigen::VectorXd gap = psi - held_;
    last_gap_ = gap.norm();
    iota_hat_ = std::max(iota_hat_, std::abs(2.0 * gap.dot(psi_rate)));
  }
  last_event_ = first || mode_ == Mode::kContinuous || last_gap_ >= threshold();
  if (last_event_) {
    if (!first) min_gap_time_ = std::min(min_gap_time_, t - last_event_time_);
    last_event_time_ = t;
    held_ = psi;
    ++events_;
  }
  return last_event_;
}

double inter_event_lower_bound(double lambda, double sigma, double iota) {
  if (!(lambda > 0.0) || !(sigma > 0.0) || !(iota >= 0.0))
    throw Error("inter_event_lower_bound: need lambda > 0, sigma > 0, iota >= 0");
  if (iota == 0.0) return std::numeric_limits<double>::infinity();
  return lambda * lambda / (sigma * sigma * iota);
}

}  // namespace resbed::ch6
