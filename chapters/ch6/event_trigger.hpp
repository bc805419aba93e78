/// @file event_trigger.hpp
/// The event-triggering mechanism of thesis chapter 6, (6.13)-(6.14), for
/// one agent j (follower or leader) with out-neighbours:
///
///   (6.13) t_{j,p+1} = inf{ t > t_{j,p} : ||ψ̄_j(t)|| >= λ_j / σ },  t_{j,0} = 0
///   (6.14) ψ̄_j(t) = ψ_j(t) − ψ_j(t_{j,p})  on [t_{j,p}, t_{j,p+1})
///
/// Sampled data: the condition is checked at the instants the caller passes
/// to decide() (the lockstep instants t_k), so an inter-event time is a whole
/// number of steps. The first decide() call is always an event (t_{j,0}).
/// Mode kContinuous is the ablation "continuous communication": every call
/// is an event.
///
/// Besides the decision it keeps what Lemma 6.3.1 is about: the number of
/// events against the number of decisions (the continuous equivalent), the
/// minimum inter-event time, and an estimate of ι_j in (6.25),
///   ι̂_j = max over decisions of |2 ψ̄_j(t_k)ᵀ ψ̇_j(t_k)|
/// (ψ̄_j before a reset, ψ̇_j supplied by the caller), so that the bound
/// λ_j² / (σ² ι̂_j) can be compared with the measured minimum. ι̂_j is an
/// estimate from the sample instants, not the supremum over continuous time.
/// Pure: no clock, no I/O.
#pragma once

#include <Eigen/Dense>
#include <limits>

namespace resbed::ch6 {

class EventTrigger {
 public:
  enum class Mode { kEvent, kContinuous };

  /// @pre lambda > 0, sigma > 0 (throws resbed::Error).
  EventTrigger(double lambda, double sigma, Mode mode);

  /// Decides whether t is an event instant of the own ψ (6.13); on an event
  /// the transmitted value becomes psi. psi_rate is ψ̇(t) for the ι̂ estimate.
  /// @pre psi.size() == psi_rate.size(), constant over calls; t increasing.
  bool decide(double t, const Eigen::VectorXd& psi, const Eigen::VectorXd& psi_rate);

  /// λ_j / σ.
  double threshold() const { return lambda_ / sigma_; }
  double lambda() const { return lambda_; }
  double sigma() const { return sigma_; }
  Mode mode() const { return mode_; }

  /// ψ_j(t_{j,p}): the last transmitted value (empty before the first call).
  const Eigen::VectorXd& transmitted() const { return held_; }
  /// ||ψ̄_j|| at the last decision, before any reset.
  double last_gap() const { return last_gap_; }
  /// Whether the last decision was an event.
  bool last_was_event() const { return last_event_; }

  long events() const { return events_; }
  long decisions() const { return decisions_; }
  /// Minimum time between consecutive events; +inf with fewer than two.
  double min_inter_event() const { return min_gap_time_; }
  double last_event_time() const { return last_event_time_; }
  /// ι̂_j (see the file comment); 0 before the second decision.
  double iota_estimate() const { return iota_hat_; }
  /// max ||ψ̇_j(t_k)|| over the decisions.
  double max_rate() const { return max_rate_; }

 private:
  double lambda_, sigma_;
  Mode mode_;
  Eigen::VectorXd held_;
  double last_gap_ = 0.0;
  bool last_event_ = false;
  long events_ = 0, decisions_ = 0;
  double last_event_time_ = 0.0;
  double min_gap_time_ = std::numeric_limits<double>::infinity();
  double iota_hat_ = 0.0, max_rate_ = 0.0;
};

/// The lower bound on the inter-event time of Lemma 6.3.1,
///   t_{j,p+1} − t_{j,p} >= λ_j² / (σ² ι_j)   [s],
/// with ι_j [1/s] a bound on |d/dt ||ψ̄_j||²| (6.25). +inf for iota == 0.
/// @pre lambda > 0, sigma > 0, iota >= 0.
double inter_event_lower_bound(double lambda, double sigma, double iota);

}  // namespace resbed::ch6
