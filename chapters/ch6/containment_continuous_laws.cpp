#include "chapters/ch6/containment_continuous_laws.hpp"

#include <cmath>
#include <limits>

#include "chapters/ch6/nussbaum.hpp"
#include "chapters/ch6/output_regressors.hpp"
#include "chapters/ch6/vector_list.hpp"
#include "resbed/errors.hpp"

namespace resbed::ch6 {

namespace {

/// ∂ψ/∂η of an auxiliary filter: ψ = Σ_k ϱ_k η_{k+1} (q x ρ q).
Eigen::MatrixXd psi_jacobian(const AuxiliaryFilter& aux) {
  const int q = aux.q();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(q, aux.state_size());
  for (int k = 0; k < aux.rho(); ++k) M.middleCols(k * q, q) = aux.binomial(k) * Eigen::MatrixXd::Identity(q, q);
  return M;
}

}  // namespace

// ------------------------------------------------------------------ follower

ContainmentFollowerLaw::ContainmentFollowerLaw(const ContainmentFollowerSpec& spec, const AgentSetup& setup)
    : law_(setup.id, spec.params, std::make_shared<DoublePendulumRegressors>()),
      weights_(setup.in_weights),
      trigger_(spec.params.lambda, spec.params.sigma, spec.params.communication) {
  const std::string who = law_.who();
  if (setup.actuations.size() != 1)
    throw Error(who + ": needs exactly one actuation channel (its two torques), got " +
                std::to_string(setup.actuations.size()));
  if (setup.channel_sizes != std::vector<int>{2}) throw Error(who + ": needs a sensor with one channel of 2 entries");
  for (const auto& [j, a] : weights_)
    if (!(a > 0.0) || j == setup.id) throw Error(who + ": in-neighbour weights must be positive");
  channel_ = setup.actuations.front().channel;
  const int q = law_.q();
  record_ = Eigen::VectorXd::Zero(5 * q + 1);
  internals_ = Eigen::VectorXd::Zero(6);
  max_abs_z1_ = Eigen::VectorXd::Zero(q);
  beta_min_ = Eigen::VectorXd::Constant(q, std::numeric_limits<double>::infinity());
  beta_max_ = -beta_min_;
  beta_final_ = Eigen::VectorXd::Zero(q);
}

const Eigen::VectorXd& ContainmentFollowerLaw::measurement(const LawInputs& in) const {
  if (in.y == nullptr || in.y->size() != law_.q()) throw Error(law_.who() + ": no measurement of its angles");
  return *in.y;
}

void ContainmentFollowerLaw::sums(const LawInputs& in, double& degree, Eigen::VectorXd& weighted) const {
  degree = 0.0;
  weighted = Eigen::VectorXd::Zero(law_.q());
  if (in.neighbours == nullptr) return;
  for (const HeldNeighbour& n : *in.neighbours) {
    if (n.value.size() == 0) continue;
    const auto it = weights_.find(n.from);
    if (it == weights_.end()) throw Error(law_.who() + ": value from agent " + std::to_string(n.from) + ", not an in-neighbour");
    if (n.value.size() != law_.q())
      throw Error(law_.who() + ": value from agent " + std::to_string(n.from) + " has the wrong size");
    degree += it->second;
    weighted += it->second * n.value;
  }
}

void ContainmentFollowerLaw::evaluate(const LawInputs& in, const Eigen::VectorXd& s, LawRates& out) const {
  double degree = 0.0;
  Eigen::VectorXd weighted;
  sums(in, degree, weighted);
  ContainmentNussbaumLaw::ClosedLoopRates r;
  law_.closed_loop(in.t, measurement(in), s, degree, weighted, r);
  out.state_rate = std::move(r.state_rate);
  out.actuation = {{channel_, std::move(r.u)}};
}

void ContainmentFollowerLaw::jacobian(const LawInputs& in, const Eigen::VectorXd& s, LawJacobian& out) const {
  double degree = 0.0;
  Eigen::VectorXd weighted;
  sums(in, degree, weighted);
  Eigen::MatrixXd ds, du;  // columns [y (q) | s (n) | weighted (q)]
  law_.closed_loop_jacobian(in.t, measurement(in), s, degree, weighted, ds, du);
  const int q = law_.q(), n = law_.layout().size;
  // LawJacobian columns: [y | s | m_j for each neighbour holding a value]; ∂weighted/∂m_j = a_ij I.
  int held = 0;
  if (in.neighbours != nullptr)
    for (const HeldNeighbour& nb : *in.neighbours)
      if (nb.value.size() > 0) ++held;
  out.state_rate.resize(n, q + n + held * q);
  out.actuation.resize(q, q + n + held * q);
  out.state_rate.leftCols(q + n) = ds.leftCols(q + n);
  out.actuation.leftCols(q + n) = du.leftCols(q + n);
  int col = q + n;
  if (in.neighbours != nullptr)
    for (const HeldNeighbour& nb : *in.neighbours) {
      if (nb.value.size() == 0) continue;
      const double a = weights_.at(nb.from);
      out.state_rate.middleCols(col, q) = a * ds.rightCols(q);
      out.actuation.middleCols(col, q) = a * du.rightCols(q);
      col += q;
    }
}

LawCommunication ContainmentFollowerLaw::communication() const {
  return trigger_.mode() == EventTrigger::Mode::kEvent ? LawCommunication::kEvents : LawCommunication::kContinuous;
}

Eigen::VectorXd ContainmentFollowerLaw::message(double, const Eigen::VectorXd& s) const {
  const FollowerStateLayout& L = law_.layout();
  return law_.auxiliary_filter().psi(s.segment(L.eta, law_.auxiliary_filter().state_size()));
}

Eigen::MatrixXd ContainmentFollowerLaw::message_jacobian(double, const Eigen::VectorXd& s) const {
  const FollowerStateLayout& L = law_.layout();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(law_.q(), s.size());
  M.middleCols(L.eta, law_.auxiliary_filter().state_size()) = psi_jacobian(law_.auxiliary_filter());
  return M;
}

void ContainmentFollowerLaw::roots(const LawInputs& in, const Eigen::VectorXd& s, Eigen::Ref<Eigen::VectorXd> g) const {
  g[0] = trigger_.root(message(in.t, s));
}

bool ContainmentFollowerLaw::on_event(const LawInputs& in, Eigen::VectorXd& s, const std::vector<int>& fired,
                                      bool initial) {
  if (trigger_.mode() != EventTrigger::Mode::kEvent) return false;  // ψ is read live
  if (!initial && (fired.empty() || fired[0] <= 0)) return false;   // only a rising crossing is (6.13)
  trigger_.fire(in.t, message(in.t, s));
  return true;
}

void ContainmentFollowerLaw::note_extremes(double t, const Eigen::VectorXd& y, const Eigen::VectorXd& s,
                                           const Eigen::VectorXd& u) {
  const FollowerStateLayout& L = law_.layout();
  const int q = L.q;
  const Eigen::VectorXd z1 = (y - s.segment(L.eta, q)).cwiseAbs();
  if (z1.maxCoeff() > max_abs_z1_.maxCoeff()) t_max_abs_z1_ = t;
  max_abs_z1_ = max_abs_z1_.cwiseMax(z1);
  const double u_norm = u.cwiseAbs().maxCoeff();
  if (u_norm > max_abs_u_) t_max_abs_u_ = t;
  const double thresholds[3] = {1e3, 1e6, 1e9};
  if (t > t_observed_)
    for (int k = 0; k < 3; ++k)
      if (u_norm > thresholds[k]) u_above_s_[static_cast<std::size_t>(k)] += t - t_observed_;
  t_observed_ = std::max(t_observed_, t);
  const Eigen::VectorXd beta = s.segment(L.beta, q);
  beta_min_ = beta_min_.cwiseMin(beta);
  beta_max_ = beta_max_.cwiseMax(beta);
  max_abs_u_ = std::max(max_abs_u_, u_norm);
  for (int j = 1; j <= q; ++j) {
    const double gain = law_.params().gain_mode == GainMode::kNussbaum ? nussbaum_gain(q, j, beta[j - 1])
                                                                       : law_.params().fixed_sign[j - 1];
    max_abs_gain_ = std::max(max_abs_gain_, std::abs(gain));
  }
  phi_hat_max_ = std::max(phi_hat_max_, s[L.phi]);
}

void ContainmentFollowerLaw::observe(const LawInputs& in, const Eigen::VectorXd& s) {
  LawRates r;
  evaluate(in, s, r);
  note_extremes(in.t, measurement(in), s, r.actuation.front().value);
}

void ContainmentFollowerLaw::sample(const LawInputs& in, const Eigen::VectorXd& s, const SampleContext& context) {
  const FollowerStateLayout& L = law_.layout();
  const int q = L.q;
  const Eigen::VectorXd& y = measurement(in);
  double degree = 0.0;
  Eigen::VectorXd weighted;
  sums(in, degree, weighted);
  ContainmentNussbaumLaw::ClosedLoopRates r;
  law_.closed_loop(in.t, y, s, degree, weighted, r);
  const AuxiliaryFilter& aux = law_.auxiliary_filter();
  const Eigen::VectorXd eta = s.segment(L.eta, aux.state_size());
  const Eigen::VectorXd psi = aux.psi(eta);
  trigger_.on_sample(psi, aux.psi_rate(eta, degree, weighted));
  note_extremes(in.t, y, s, r.u);
  const Eigen::VectorXd beta = s.segment(L.beta, q);
  beta_final_ = beta;
  const bool event = context.transmissions_since_last > 0;
  record_ << eta.head(q), y - eta.head(q), r.u, beta, psi, event ? 1.0 : 0.0;
  Eigen::VectorXd gain(q);
  for (int j = 1; j <= q; ++j)
    gain[j - 1] = law_.params().gain_mode == GainMode::kNussbaum ? nussbaum_gain(q, j, beta[j - 1])
                                                                 : law_.params().fixed_sign[j - 1];
  internals_ << trigger_.last_gap(), trigger_.threshold(), event ? 1.0 : 0.0, gain[0], gain[1], s[L.phi];
}

std::vector<InternalColumn> ContainmentFollowerLaw::internal_columns() const {
  return {{"psi_gap", InternalRole::kSignal, ""},
          {"psi_threshold", InternalRole::kThreshold, "psi_gap"},
          {"event", InternalRole::kFlag, "psi_threshold"},
          {"gain_1", InternalRole::kSignal, ""},
          {"gain_2", InternalRole::kSignal, ""},
          {"phi_hat", InternalRole::kSignal, ""}};
}

nlohmann::json ContainmentFollowerLaw::final_stats() const {
  nlohmann::json j = trigger_.stats_json();
  j["max_abs_u"] = max_abs_u_;
  j["t_max_abs_u_s"] = t_max_abs_u_;
  j["u_above_s"] = {{"1e3", u_above_s_[0]}, {"1e6", u_above_s_[1]}, {"1e9", u_above_s_[2]}};
  j["max_abs_z1"] = to_list(max_abs_z1_);
  j["t_max_abs_z1_s"] = t_max_abs_z1_;
  j["beta_final_j"] = to_list(beta_final_);
  j["beta_max"] = std::max(beta_max_.cwiseAbs().maxCoeff(), beta_min_.cwiseAbs().maxCoeff());
  j["beta_min_j"] = to_list(beta_min_);
  j["beta_max_j"] = to_list(beta_max_);
  j["max_abs_gain"] = max_abs_gain_;
  j["phi_hat_max"] = phi_hat_max_;
  j["extremes_over"] = "every internal step of the reference integrator and every sample instant";
  return j;
}

// -------------------------------------------------------------------- leader

ContainmentLeaderLaw::ContainmentLeaderLaw(const ContainmentLeaderSpec& spec, const AgentSetup&)
    : reference_(spec.reference),
      q_(spec.reference.q()),
      initial_(leader_initial_state(spec.reference, spec.start)),
      trigger_(spec.lambda, spec.sigma, spec.communication) {
  record_ = Eigen::VectorXd::Zero(3 * q_ + 1);
  internals_ = Eigen::VectorXd::Zero(3);
}

std::vector<std::string> ContainmentLeaderLaw::state_names() const {
  std::vector<std::string> out;
  for (int c = 1; c <= q_; ++c) out.push_back("y_" + std::to_string(c));
  for (int c = 1; c <= q_; ++c) out.push_back("ydot_" + std::to_string(c));
  return out;
}

void ContainmentLeaderLaw::evaluate(const LawInputs& in, const Eigen::VectorXd& s, LawRates& out) const {
  out.state_rate.resize(2 * q_);
  out.state_rate.head(q_) = s.tail(q_);
  out.state_rate.tail(q_) = reference_.value(in.t) - 2.0 * s.tail(q_) - s.head(q_);
  out.actuation.clear();
}

void ContainmentLeaderLaw::jacobian(const LawInputs&, const Eigen::VectorXd&, LawJacobian& out) const {
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(q_, q_);
  out.state_rate = Eigen::MatrixXd::Zero(2 * q_, 2 * q_);  // no sensor, no in-neighbours: columns = s
  out.state_rate.topRightCorner(q_, q_) = I;
  out.state_rate.bottomLeftCorner(q_, q_) = -I;
  out.state_rate.bottomRightCorner(q_, q_) = -2.0 * I;
  out.actuation.resize(0, 2 * q_);
}

LawCommunication ContainmentLeaderLaw::communication() const {
  return trigger_.mode() == EventTrigger::Mode::kEvent ? LawCommunication::kEvents : LawCommunication::kContinuous;
}

Eigen::VectorXd ContainmentLeaderLaw::message(double, const Eigen::VectorXd& s) const { return s.head(q_) + s.tail(q_); }

Eigen::MatrixXd ContainmentLeaderLaw::message_jacobian(double, const Eigen::VectorXd&) const {
  Eigen::MatrixXd M(q_, 2 * q_);
  M << Eigen::MatrixXd::Identity(q_, q_), Eigen::MatrixXd::Identity(q_, q_);
  return M;
}

void ContainmentLeaderLaw::roots(const LawInputs& in, const Eigen::VectorXd& s, Eigen::Ref<Eigen::VectorXd> g) const {
  g[0] = trigger_.root(message(in.t, s));
}

bool ContainmentLeaderLaw::on_event(const LawInputs& in, Eigen::VectorXd& s, const std::vector<int>& fired,
                                    bool initial) {
  if (trigger_.mode() != EventTrigger::Mode::kEvent) return false;
  if (!initial && (fired.empty() || fired[0] <= 0)) return false;
  trigger_.fire(in.t, message(in.t, s));
  return true;
}

void ContainmentLeaderLaw::sample(const LawInputs& in, const Eigen::VectorXd& s, const SampleContext& context) {
  const Eigen::VectorXd psi = message(in.t, s);
  const Eigen::VectorXd psi_rate = reference_.value(in.t) - s.head(q_) - s.tail(q_);  // ψ̇ = ẏ + ÿ
  trigger_.on_sample(psi, psi_rate);
  const bool event = context.transmissions_since_last > 0;
  record_ << s.head(q_), s.tail(q_), psi, event ? 1.0 : 0.0;
  internals_ << trigger_.last_gap(), trigger_.threshold(), event ? 1.0 : 0.0;
}

std::vector<InternalColumn> ContainmentLeaderLaw::internal_columns() const {
  return {{"psi_gap", InternalRole::kSignal, ""},
          {"psi_threshold", InternalRole::kThreshold, "psi_gap"},
          {"event", InternalRole::kFlag, "psi_threshold"}};
}

}  // namespace resbed::ch6
