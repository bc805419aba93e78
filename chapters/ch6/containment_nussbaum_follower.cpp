#include "chapters/ch6/containment_nussbaum_follower.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

#include "resbed/errors.hpp"
#include "resbed/ode_system.hpp"

namespace resbed::ch6 {

namespace {

/// ṡ = F(t, s; held) for CVODE.
class FollowerOde final : public OdeSystem {
 public:
  FollowerOde(const ContainmentNussbaumLaw& law, const FollowerHeldInputs& held) : law_(law), held_(held) {}
  int size() const override { return law_.layout().size; }
  void rhs(double t, const Eigen::VectorXd& x, Eigen::VectorXd& xdot) const override {
    law_.derivatives(t, x, held_, xdot);
  }

 private:
  const ContainmentNussbaumLaw& law_;
  const FollowerHeldInputs& held_;
};

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string vector_text(const Eigen::VectorXd& v) {
  std::string out = "[";
  for (int k = 0; k < v.size(); ++k) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s%.6g", k ? ", " : "", v[k]);
    out += buf;
  }
  return out + "]";
}

}  // namespace

ContainmentNussbaumFollower::ContainmentNussbaumFollower(int agent, ContainmentNussbaumParams params,
                                                         std::shared_ptr<const OutputRegressors> regressors,
                                                         std::map<int, double> in_neighbours)
    : law_(agent, std::move(params), std::move(regressors)),
      weights_(std::move(in_neighbours)),
      trigger_(law_.params().lambda, law_.params().sigma, law_.params().communication),
      integrator_(law_.layout().size, law_.params().integrator) {
  for (const auto& [j, a] : weights_)
    if (!(a > 0.0) || j == agent)
      throw Error(law_.who() + ": in-neighbour weights must be positive and exclude the agent itself");
  s_ = law_.initial_state();
  u_ = Eigen::VectorXd::Zero(law_.q());
  held_.u = u_;
  held_.weighted = Eigen::VectorXd::Zero(law_.q());
  record_ = Eigen::VectorXd::Zero(5 * law_.q() + 1);
}

std::vector<std::string> ContainmentNussbaumFollower::record_names() const {
  std::vector<std::string> out;
  for (const char* base : {"eta1", "z1", "u", "beta", "psi"})
    for (int c = 1; c <= law_.q(); ++c) out.push_back(std::string(base) + "_" + std::to_string(c));
  out.push_back("event");
  return out;
}

void ContainmentNussbaumFollower::fail(const std::string& what) const {
  const FollowerStateLayout& L = law_.layout();
  Eigen::Index largest = 0;
  s_.cwiseAbs().maxCoeff(&largest);
  throw SolverError(what + " [" + law_.who() + " at t_k = " + number(t_) + " s: beta = " +
                    vector_text(s_.segment(L.beta, L.q)) + ", u = " + vector_text(u_) + ", largest state " +
                    L.names()[static_cast<size_t>(largest)] + " = " + number(s_[largest]) + "]");
}

void ContainmentNussbaumFollower::check_state(double t) const {
  const FollowerStateLayout& L = law_.layout();
  for (int k = 0; k < s_.size(); ++k)
    if (!std::isfinite(s_[k]))
      fail(law_.who() + " at t = " + number(t) + " s: state " + L.names()[static_cast<size_t>(k)] +
           " is not finite (numeric blow-up)");
  for (int j = 0; j < L.q; ++j)
    if (std::abs(s_[L.beta + j]) > law_.params().beta_limit)
      fail(law_.who() + " at t = " + number(t) + " s: beta" + std::to_string(j + 1) + " = " + number(s_[L.beta + j]) +
           " exceeds beta_limit " + number(law_.params().beta_limit) + " (Nussbaum gain ~ e^{beta^2} = " +
           number(std::exp(s_[L.beta + j] * s_[L.beta + j])) + ")");
}

void ContainmentNussbaumFollower::sample(double t, const Eigen::VectorXd& y,
                                         const std::vector<NeighbourPsi>& deliveries) {
  const int q = law_.q();
  if (std::abs(t - t_) > 1e-12 * std::max(1.0, std::abs(t)))
    throw Error(law_.who() + ": sample at t = " + std::to_string(t) + " but the agent is at " + std::to_string(t_));
  if (y.size() != q || !y.allFinite()) throw Error(law_.who() + ": measurement must have q finite entries");
  for (const NeighbourPsi& d : deliveries) {
    if (!weights_.count(d.from))
      throw Error(law_.who() + ": value from agent " + std::to_string(d.from) + ", not an in-neighbour");
    if (d.psi.size() != q) throw Error(law_.who() + ": value from agent " + std::to_string(d.from) + " has the wrong size");
    latest_[d.from] = d.psi;
  }
  held_.y = y;
  held_.degree = 0.0;
  held_.weighted.setZero(q);
  for (const auto& [j, psi] : latest_) {
    held_.degree += weights_.at(j);
    held_.weighted += weights_.at(j) * psi;
  }
  held_.u = u_;  // the previous command; α_{i,1} does not depend on ξ_i (m_i = 0)
  const FollowerStateLayout& L = law_.layout();
  const AuxiliaryFilter& aux = law_.auxiliary_filter();
  const Eigen::VectorXd eta = s_.segment(L.eta, aux.state_size());
  const Eigen::VectorXd psi = aux.psi(eta);
  const Eigen::VectorXd psi_rate = aux.psi_rate(eta, held_.degree, held_.weighted);
  const bool event = trigger_.decide(t, psi, psi_rate);
  try {
    control_ = law_.control(t, s_, held_);
  } catch (const SolverError& e) {
    fail(e.what());
  }
  u_ = control_.u;
  held_.u = u_;
  sampled_ = true;

  diag_.t = t;
  diag_.eta1 = eta.head(q);
  diag_.psi = psi;
  diag_.psi_rate = psi_rate;
  diag_.z1 = control_.step1.z1;
  diag_.z2 = control_.z2;
  diag_.beta = s_.segment(L.beta, q);
  diag_.gain = control_.step1.gain;
  diag_.u = u_;
  diag_.phi_hat = s_[L.phi];
  diag_.alpha_gradient = control_.step1.d_alpha_dy.operatorNorm();
  diag_.step2_rate = law_.params().c2 + 0.25 + law_.params().gamma2 * diag_.alpha_gradient * diag_.alpha_gradient;
  diag_.event = event;
  diag_.gap = trigger_.last_gap();
  record_ << diag_.eta1, diag_.z1, u_, diag_.beta, psi, event ? 1.0 : 0.0;
}

std::optional<Eigen::VectorXd> ContainmentNussbaumFollower::transmission() const {
  if (!sampled_ || !trigger_.last_was_event()) return std::nullopt;
  return trigger_.transmitted();
}

void ContainmentNussbaumFollower::advance(double t_next) {
  if (!sampled_) throw Error(law_.who() + ": advance without a sample at t = " + std::to_string(t_));
  if (!(t_next > t_)) throw Error(law_.who() + ": advance must move forward in time");
  const FollowerOde ode(law_, held_);
  try {
    Eigen::VectorXd next;
    integrator_.advance(ode, t_, s_, t_next, next);
    s_ = std::move(next);
  } catch (const SolverError& e) {
    fail(law_.who() + " while integrating [" + number(t_) + ", " + number(t_next) + "] s: " + e.what());
  }
  t_ = t_next;
  sampled_ = false;
  check_state(t_);
}

void ContainmentNussbaumFollower::adopt_state(double t_next, const Eigen::VectorXd& s) {
  if (!sampled_) throw Error(law_.who() + ": adopt_state without a sample at t = " + std::to_string(t_));
  if (!(t_next > t_) || s.size() != s_.size()) throw Error(law_.who() + ": adopt_state: bad time or size");
  s_ = s;
  t_ = t_next;
  sampled_ = false;
  check_state(t_);
}

}  // namespace resbed::ch6
