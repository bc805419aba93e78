#include "chapters/ch6/containment_agents.hpp"

#include <cmath>
#include <limits>

#include "chapters/ch6/output_regressors.hpp"
#include "chapters/ch6/vector_list.hpp"
#include "resbed/errors.hpp"

namespace resbed::ch6 {

namespace {

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

nlohmann::json event_stats_json(const EventTrigger& trigger) {
  const bool events = trigger.mode() == EventTrigger::Mode::kEvent;
  nlohmann::json j;
  j["communication"] = events ? "event" : "continuous";
  j["transmissions"] = trigger.events();
  j["continuous_equivalent"] = trigger.decisions();
  j["min_inter_event_s"] = finite_or_null(trigger.min_inter_event());
  j["iota_estimated"] = trigger.iota_estimate();
  // Lemma 6.3.1 bounds the inter-event times of the event rule only.
  j["inter_event_bound_estimated_s"] =
      events ? finite_or_null(inter_event_lower_bound(trigger.lambda(), trigger.sigma(), trigger.iota_estimate()))
             : nlohmann::json(nullptr);
  j["event_threshold"] = trigger.threshold();
  return j;
}

// ------------------------------------------------------------------ follower

ContainmentFollowerAgent::ContainmentFollowerAgent(const ContainmentFollowerSpec& spec, const AgentSetup& setup)
    : SampledAgent(setup, 2, "containment_nussbaum follower of agent " + std::to_string(setup.id)),
      follower_(setup.id, spec.params, std::make_shared<DoublePendulumRegressors>(), setup.in_weights) {
  require(setup.actuations.size() == 1, "needs exactly one actuation channel (its two torques), got " +
                                            std::to_string(setup.actuations.size()));
  require(setup.channel_sizes == std::vector<int>{2}, "needs a sensor with one channel of 2 entries (y_1, y_2)");
  channel_ = setup.actuations.front().channel;
  internals_ = Eigen::VectorXd::Zero(6);
  beta_min_ = Eigen::VectorXd::Constant(2, std::numeric_limits<double>::infinity());
  beta_max_ = -beta_min_;
  beta_final_ = Eigen::VectorXd::Zero(2);
  max_abs_z1_ = Eigen::VectorXd::Zero(2);
}

void ContainmentFollowerAgent::on_sample(uint32_t, double t) {
  require(has_measurement(), "no measurement of its angles at t = " + std::to_string(t) + " s");
  std::vector<NeighbourPsi> held;
  for (const auto& [j, n] : neighbours())
    if (n.value) held.push_back({j, *n.value});
  follower_.sample(t, measurement(), held);
  pending_ = follower_.transmission();  // the pure class answers only until advance()
  const FollowerDiagnostics& d = follower_.diagnostics();
  internals_ << d.gap, follower_.trigger().threshold(), d.event ? 1.0 : 0.0, d.gain[0], d.gain[1], d.phi_hat;
  max_abs_u_ = std::max(max_abs_u_, d.u.cwiseAbs().maxCoeff());
  max_abs_gain_ = std::max(max_abs_gain_, d.gain.cwiseAbs().maxCoeff());
  phi_hat_max_ = std::max(phi_hat_max_, d.phi_hat);
  beta_min_ = beta_min_.cwiseMin(d.beta);
  beta_max_ = beta_max_.cwiseMax(d.beta);
  beta_final_ = d.beta;
  max_abs_z1_ = max_abs_z1_.cwiseMax(d.z1.cwiseAbs());
}

std::vector<ActuationOutput> ContainmentFollowerAgent::driven_actuation() const {
  return {{channel_, follower_.actuation()}};
}

void ContainmentFollowerAgent::advance(uint32_t k) { follower_.advance((k + 1) * h()); }

std::optional<Eigen::VectorXd> ContainmentFollowerAgent::transmission(uint32_t) {
  return std::exchange(pending_, std::nullopt);
}

std::vector<InternalColumn> ContainmentFollowerAgent::internal_columns() const {
  return {{"psi_gap", InternalRole::kSignal, ""},
          {"psi_threshold", InternalRole::kThreshold, "psi_gap"},
          {"event", InternalRole::kFlag, "psi_threshold"},
          {"gain_1", InternalRole::kSignal, ""},
          {"gain_2", InternalRole::kSignal, ""},
          {"phi_hat", InternalRole::kSignal, ""}};
}

nlohmann::json ContainmentFollowerAgent::final_stats() const {
  nlohmann::json j = event_stats_json(follower_.trigger());
  j["max_abs_u"] = max_abs_u_;
  j["beta_max"] = std::max(beta_max_.cwiseAbs().maxCoeff(), beta_min_.cwiseAbs().maxCoeff());
  j["beta_min_j"] = to_list(beta_min_);
  j["beta_max_j"] = to_list(beta_max_);
  j["beta_final_j"] = to_list(beta_final_);  // at the last sample instant
  j["max_abs_z1"] = to_list(max_abs_z1_);     // over the sample instants (the reference: over its internal steps)
  j["max_abs_gain"] = max_abs_gain_;
  j["phi_hat_max"] = phi_hat_max_;
  return j;
}

// -------------------------------------------------------------------- leader

ContainmentLeaderAgent::ContainmentLeaderAgent(const ContainmentLeaderSpec& spec, const AgentSetup& setup)
    : SampledAgent(setup, -1, "containment leader " + std::to_string(setup.id)),
      leader_(setup.id, spec.reference, spec.lambda, spec.sigma, spec.communication, spec.start, spec.integrator) {
  record_ = Eigen::VectorXd::Zero(3 * leader_.q() + 1);
  internals_ = Eigen::VectorXd::Zero(3);
}

void ContainmentLeaderAgent::on_sample(uint32_t, double t) {
  leader_.sample(t);
  pending_ = leader_.transmission();  // the pure class answers only until advance()
  const bool event = leader_.trigger().last_was_event();
  record_ << leader_.output(), leader_.output_rate(), leader_.psi(), event ? 1.0 : 0.0;
  internals_ << leader_.trigger().last_gap(), leader_.trigger().threshold(), event ? 1.0 : 0.0;
}

void ContainmentLeaderAgent::advance(uint32_t k) { leader_.advance((k + 1) * h()); }

std::vector<InternalColumn> ContainmentLeaderAgent::internal_columns() const {
  return {{"psi_gap", InternalRole::kSignal, ""},
          {"psi_threshold", InternalRole::kThreshold, "psi_gap"},
          {"event", InternalRole::kFlag, "psi_threshold"}};
}

}  // namespace resbed::ch6
