#include "chapters/ch6/continuous_event_trigger.hpp"

#include <algorithm>
#include <cmath>

#include "resbed/errors.hpp"

namespace resbed::ch6 {

ContinuousEventTrigger::ContinuousEventTrigger(double lambda, double sigma, EventTrigger::Mode mode)
    : lambda_(lambda), sigma_(sigma), mode_(mode) {
  if (!(lambda > 0.0) || !(sigma > 0.0)) throw Error("ContinuousEventTrigger: lambda and sigma must be positive");
}

double ContinuousEventTrigger::root(const Eigen::VectorXd& psi) const {
  const double thr = threshold();
  if (sent_.size() != psi.size()) return -thr * thr;
  return (psi - sent_).squaredNorm() - thr * thr;
}

void ContinuousEventTrigger::fire(double t, const Eigen::VectorXd& psi) {
  if (events_ > 0) min_gap_ = std::min(min_gap_, t - last_event_);
  last_event_ = t;
  sent_ = psi;
  ++events_;
}

void ContinuousEventTrigger::on_sample(const Eigen::VectorXd& psi, const Eigen::VectorXd& psi_rate) {
  ++decisions_;
  if (sent_.size() != psi.size()) return;
  const Eigen::VectorXd gap = psi - sent_;
  last_gap_ = gap.norm();
  iota_ = std::max(iota_, std::abs(2.0 * gap.dot(psi_rate)));
}

nlohmann::json ContinuousEventTrigger::stats_json() const {
  const bool events = mode_ == EventTrigger::Mode::kEvent;
  auto finite_or_null = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json j;
  j["communication"] = events ? "event" : "continuous";
  j["transmissions"] = events ? nlohmann::json(events_) : nlohmann::json(nullptr);
  j["continuous_equivalent"] = decisions_;
  j["min_inter_event_s"] = events ? finite_or_null(min_gap_) : nlohmann::json(nullptr);
  j["iota_estimated"] = iota_;
  j["inter_event_bound_estimated_s"] =
      events ? finite_or_null(inter_event_lower_bound(lambda_, sigma_, iota_)) : nlohmann::json(nullptr);
  j["event_threshold"] = threshold();
  return j;
}

}  // namespace resbed::ch6
