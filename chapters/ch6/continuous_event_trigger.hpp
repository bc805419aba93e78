/// @file continuous_event_trigger.hpp
/// The event-triggering mechanism (6.13)-(6.14) in continuous time, for the
/// sample-free reference (the sampled-data rule is event_trigger.hpp):
///
///   (6.13) t_{j,p+1} = inf{ t > t_{j,p} : ||ψ̄_j(t)|| >= λ_j / σ },  t_{j,0} = 0
///   (6.14) ψ̄_j(t) = ψ_j(t) − ψ_j(t_{j,p})
///
/// as the root function g(t) = ||ψ̄_j(t)||² − (λ_j/σ)², which is −(λ_j/σ)² just
/// after every event and whose rising zero crossing is the next event; the
/// integrator locates it (continuous_law.hpp). Mode kContinuous: no events,
/// the out-neighbours read ψ_j live.
///
/// It keeps the figures of Lemma 6.3.1 like EventTrigger: events, the exact
/// minimum inter-event time, and ι̂_j = max |2 ψ̄_jᵀ ψ̇_j| over the sample
/// instants t_k (the same estimate as the sampled rule, so the two runs'
/// bounds λ²/(σ² ι̂) compare like with like); decisions = sample instants
/// (what continuous communication would send in the sampled run).
/// Pure: no clock, no I/O.
#pragma once

#include <Eigen/Dense>
#include <limits>
#include <nlohmann/json.hpp>

#include "chapters/ch6/event_trigger.hpp"

namespace resbed::ch6 {

class ContinuousEventTrigger {
 public:
  /// @pre lambda > 0, sigma > 0 (throws resbed::Error).
  ContinuousEventTrigger(double lambda, double sigma, EventTrigger::Mode mode);

  EventTrigger::Mode mode() const { return mode_; }
  double threshold() const { return lambda_ / sigma_; }
  /// g(ψ) = ||ψ − ψ(t_{j,p})||² − (λ/σ)².
  double root(const Eigen::VectorXd& psi) const;
  /// An event at t with ψ(t): ψ(t_{j,p}) := psi. The first call is t_{j,0}.
  void fire(double t, const Eigen::VectorXd& psi);
  /// At a sample instant: ||ψ̄|| and the ι̂ estimate with ψ̇.
  void on_sample(const Eigen::VectorXd& psi, const Eigen::VectorXd& psi_rate);

  const Eigen::VectorXd& transmitted() const { return sent_; }
  /// ||ψ̄(t_k)|| at the last sample.
  double last_gap() const { return last_gap_; }
  long events() const { return events_; }
  long decisions() const { return decisions_; }
  double min_inter_event() const { return min_gap_; }
  double iota_estimate() const { return iota_; }
  /// transmissions, continuous_equivalent, min_inter_event_s, iota_estimated,
  /// inter_event_bound_estimated_s, event_threshold, communication (the keys of
  /// the sampled agents' event_stats_json).
  nlohmann::json stats_json() const;

 private:
  double lambda_, sigma_;
  EventTrigger::Mode mode_;
  Eigen::VectorXd sent_;
  double last_gap_ = 0.0, last_event_ = 0.0;
  double min_gap_ = std::numeric_limits<double>::infinity();
  double iota_ = 0.0;
  long events_ = 0, decisions_ = 0;
};

}  // namespace resbed::ch6
