#include "chapters/ch6/containment_nussbaum_law.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "chapters/ch6/nussbaum.hpp"
#include "resbed/errors.hpp"

namespace resbed::ch6 {

namespace {

std::string format_double(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

ContainmentNussbaumParams ContainmentNussbaumParams::thesis_section_6_5() {
  ContainmentNussbaumParams p;
  constexpr int q = 2, qbar = 6;
  p.rho = 2;
  p.sigma = 1.0;
  p.lambda = 0.05;
  p.kbar = Eigen::Vector2d(2.0, 1.0);
  p.c1 = p.c2 = 5.0;
  p.gamma1 = p.gamma2 = 1.0;
  p.gamma_bar = Eigen::VectorXd::Ones(q);
  p.g = 5.0;
  p.Gamma = {Eigen::MatrixXd::Constant(1, 1, 2.0)};
  p.Xi = {Eigen::MatrixXd::Identity(qbar, qbar), Eigen::MatrixXd::Identity(qbar, qbar)};
  p.Lambda = p.Xi;
  p.fixed_sign = Eigen::VectorXd::Ones(q);
  return p;
}

FollowerStateLayout::FollowerStateLayout(int q_, int n_, int nu_, int rho_)
    : q(q_), n(n_), nu(nu_), rho(rho_), qbar(q_ * (nu_ + 1)) {
  const int qn = q * n;
  eta = 0;
  omega0 = eta + rho * q;
  omega = omega0 + qn;
  xi = omega + nu * qn;
  phi = xi + qn;
  Theta = phi + 1;
  theta = Theta + q * qbar;
  beta = theta + q * (q - 1) / 2;
  Omega = beta + q;
  size = Omega + q * qbar;
}

int FollowerStateLayout::theta_offset(int j) const {
  int off = theta;
  for (int l = 1; l < j; ++l) off += q - l;
  return off;
}

std::vector<std::string> FollowerStateLayout::names() const {
  std::vector<std::string> out;
  auto add = [&](const std::string& base, int count) {
    for (int r = 1; r <= count; ++r) out.push_back(base + "_" + std::to_string(r));
  };
  for (int k = 1; k <= rho; ++k) add("eta" + std::to_string(k), q);
  for (int p = 0; p <= nu; ++p) add("omega" + std::to_string(p), q * n);
  add("xi", q * n);
  out.push_back("phi_hat");
  for (int j = 1; j <= q; ++j) add("Theta_hat" + std::to_string(j), qbar);
  for (int j = 1; j < q; ++j) add("theta_hat" + std::to_string(j), q - j);
  for (int j = 1; j <= q; ++j) out.push_back("beta" + std::to_string(j));
  for (int j = 1; j <= q; ++j) add("Omega_hat" + std::to_string(j), qbar);
  return out;
}

ContainmentNussbaumLaw::ContainmentNussbaumLaw(int agent, ContainmentNussbaumParams params,
                                               std::shared_ptr<const OutputRegressors> regressors)
    : agent_(agent),
      params_(std::move(params)),
      regressors_(std::move(regressors)),
      aux_(regressors_ ? regressors_->q() : 1, params_.rho, params_.sigma),
      kf_(regressors_ ? regressors_->q() : 1, params_.kbar.size() > 0 ? params_.kbar : Eigen::VectorXd::Ones(1),
          regressors_ ? regressors_->count() : 0) {
  const std::string where = "ContainmentNussbaumLaw (" + who() + "): ";
  if (!regressors_) throw Error(where + "no regressors");
  const int q = regressors_->q(), n = regressors_->order(), nu = regressors_->count();
  if (n != 2) throw Error(where + "implemented for n_i = 2 (relative degree 2, m_i = 0), got n_i = " + std::to_string(n));
  if (q < 1 || q > kMaxDirections - 1) throw Error(where + "q must be in 1.." + std::to_string(kMaxDirections - 1));
  if (params_.rho < 2) throw Error(where + "rho must be >= rho_i = 2 (Assumption 6.2.3)");
  if (params_.kbar.size() != n) throw Error(where + "kbar needs " + std::to_string(n) + " entries");
  if (params_.gamma_bar.size() != q) throw Error(where + "gamma_bar needs q entries");
  layout_ = FollowerStateLayout(q, n, nu, params_.rho);
  const int qbar = layout_.qbar;
  if (static_cast<int>(params_.Gamma.size()) != q - 1) throw Error(where + "Gamma needs q - 1 matrices");
  for (int j = 1; j < q; ++j)
    if (params_.Gamma[static_cast<size_t>(j - 1)].rows() != q - j || params_.Gamma[static_cast<size_t>(j - 1)].cols() != q - j)
      throw Error(where + "Gamma_" + std::to_string(j) + " must be " + std::to_string(q - j) + "x" + std::to_string(q - j));
  for (const auto* set : {&params_.Xi, &params_.Lambda}) {
    if (static_cast<int>(set->size()) != q) throw Error(where + "Xi and Lambda need q matrices each");
    for (const auto& m : *set)
      if (m.rows() != qbar || m.cols() != qbar)
        throw Error(where + "Xi_j and Lambda_j must be " + std::to_string(qbar) + "x" + std::to_string(qbar));
  }
  if (params_.gain_mode == GainMode::kFixedSign && params_.fixed_sign.size() != q)
    throw Error(where + "fixed_sign needs q entries");
  if (!(params_.lambda > 0.0)) throw Error(where + "lambda must be positive");
  if (!(params_.beta_limit > 0.0)) throw Error(where + "beta_limit must be positive");
  names_ = layout_.names();
}

std::string ContainmentNussbaumLaw::who() const {
  return "agent " + std::to_string(agent_) + " (containment_nussbaum)";
}

template <typename S>
void ContainmentNussbaumLaw::alpha1_terms(const Eigen::Matrix<S, Eigen::Dynamic, 1>& y,
                                          const Eigen::Matrix<S, Eigen::Dynamic, 1>& s,
                                          Eigen::Matrix<S, Eigen::Dynamic, 1>& alpha,
                                          Eigen::Matrix<S, Eigen::Dynamic, 1>& alpha_bar,
                                          Eigen::Matrix<S, Eigen::Dynamic, 1>& mu1,
                                          Eigen::Matrix<S, Eigen::Dynamic, 1>& gain) const {
  using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;
  const FollowerStateLayout& L = layout_;
  const int q = L.q, qbar = L.qbar;
  std::vector<Vec> f1;
  regressors_->first_blocks(y, f1);
  Vec z1(q);
  for (int c = 0; c < q; ++c) z1[c] = y[c] - s[L.eta + c];
  // μ_{i,1} = [ϖ_{i,1}; f_{ν,1} + ω_{ν,2}; …; f_{1,1} + ω_{1,2}]
  mu1.resize(qbar);
  for (int c = 0; c < q; ++c) mu1[c] = params_.gamma1 * z1[c] + s[L.omega0 + q + c] - s[L.eta + q + c];
  for (int p = L.nu, row = q; p >= 1; --p, row += q)
    for (int c = 0; c < q; ++c) mu1[row + c] = f1[static_cast<size_t>(p - 1)][c] + s[L.omega_offset(p) + q + c];
  const S& phi = s[L.phi];
  alpha.resize(q);
  alpha_bar.resize(q);
  gain.resize(q);
  for (int j = q; j >= 1; --j) {  // X_{i,j} needs α_{i,1,j+1..q}
    S ab = -(params_.c1 + phi) * z1[j - 1];
    for (int r = 0; r < qbar; ++r) ab -= s[L.Theta + (j - 1) * qbar + r] * mu1[r];
    if (j < q) {
      const int off = L.theta_offset(j);
      for (int r = 0; r < q - j; ++r) ab -= s[off + r] * alpha[j + r];
    }
    alpha_bar[j - 1] = ab;
    if (params_.gain_mode == GainMode::kNussbaum)
      gain[j - 1] = nussbaum_gain(q, j, s[L.beta + j - 1]);
    else
      gain[j - 1] = S(params_.fixed_sign[j - 1]);
    alpha[j - 1] = gain[j - 1] * ab;
  }
}

Eigen::VectorXd ContainmentNussbaumLaw::alpha1_value(const Eigen::VectorXd& y, const Eigen::VectorXd& s) const {
  Eigen::VectorXd alpha, alpha_bar, mu1, gain;
  alpha1_terms<double>(y, s, alpha, alpha_bar, mu1, gain);
  return alpha;
}

Alpha1Evaluation ContainmentNussbaumLaw::alpha1(const Eigen::VectorXd& y, const Eigen::VectorXd& s,
                                                const Eigen::VectorXd* direction) const {
  const int q = layout_.q;
  if (y.size() != q || s.size() != layout_.size || (direction != nullptr && direction->size() != layout_.size))
    throw Error(who() + ": alpha1: wrong sizes");
  const int dirs = q + (direction != nullptr ? 1 : 0);
  AdVector ya(q), sa(layout_.size);
  for (int i = 0; i < q; ++i) ya[i] = AdScalar(y[i], AdDerivatives::Unit(dirs, i));
  for (int k = 0; k < layout_.size; ++k) {
    AdDerivatives d = AdDerivatives::Zero(dirs);
    if (direction != nullptr) d[q] = (*direction)[k];
    sa[k] = AdScalar(s[k], d);
  }
  AdVector alpha, alpha_bar, mu1, gain;
  alpha1_terms<AdScalar>(ya, sa, alpha, alpha_bar, mu1, gain);
  Alpha1Evaluation out;
  out.alpha.resize(q);
  out.alpha_bar.resize(q);
  out.gain.resize(q);
  out.mu1.resize(layout_.qbar);
  out.z1 = y - s.segment(layout_.eta, q);
  out.d_alpha_dy = Eigen::MatrixXd::Zero(q, q);
  if (direction != nullptr) out.d_alpha_dir = Eigen::VectorXd::Zero(q);
  for (int k = 0; k < q; ++k) {
    out.alpha[k] = alpha[k].value();
    out.alpha_bar[k] = alpha_bar[k].value();
    out.gain[k] = gain[k].value();
    const AdDerivatives& d = alpha[k].derivatives();
    if (d.size() == 0) continue;  // a constant: all derivatives zero
    for (int i = 0; i < q; ++i) out.d_alpha_dy(k, i) = d[i];
    if (direction != nullptr) out.d_alpha_dir[k] = d[q];
  }
  for (int r = 0; r < layout_.qbar; ++r) out.mu1[r] = mu1[r].value();
  return out;
}

void ContainmentNussbaumLaw::check_finite(double t, const Eigen::VectorXd& v, const char* what,
                                          const std::vector<std::string>* names) const {
  for (int k = 0; k < v.size(); ++k) {
    if (std::isfinite(v[k])) continue;
    const std::string quantity = names != nullptr ? (*names)[static_cast<size_t>(k)] : std::to_string(k + 1);
    throw SolverError(who() + " at t = " + format_double(t) + " s: " + what + " " + quantity + " is " +
                      format_double(v[k]) + " (numeric blow-up; the Nussbaum gains grow like e^{beta^2})");
  }
}

void ContainmentNussbaumLaw::derivatives(double t, const Eigen::VectorXd& s, const FollowerHeldInputs& held,
                                         Eigen::VectorXd& s_dot) const {
  const FollowerStateLayout& L = layout_;
  const int q = L.q, qbar = L.qbar;
  if (s.size() != L.size || held.y.size() != q || held.u.size() != q || held.weighted.size() != q)
    throw Error(who() + ": derivatives: wrong sizes");
  // A non-finite state can only be a CVODE trial point after an earlier overflow.
  check_finite(t, s, "CVODE trial state", &names_);
  s_dot.resize(L.size);
  // (6.11), (6.15)
  Eigen::VectorXd part;
  aux_.derivatives(s.segment(L.eta, aux_.state_size()), held.degree, held.weighted, part);
  s_dot.segment(L.eta, aux_.state_size()) = part;
  // (6.29)-(6.31)
  std::vector<Eigen::VectorXd> f;
  regressors_->values(held.y, f);
  kf_.derivatives(s.segment(L.omega0, kf_.state_size()), held.y, f, held.u, part);
  s_dot.segment(L.omega0, kf_.state_size()) = part;
  // Step 1: (6.47), (6.48), (6.53)
  const Alpha1Evaluation a = alpha1(held.y, s);
  s_dot[L.phi] = params_.g * a.z1.squaredNorm();
  for (int j = 1; j <= q; ++j) {
    s_dot.segment(L.Theta + (j - 1) * qbar, qbar) = params_.Xi[static_cast<size_t>(j - 1)] * a.mu1 * a.z1[j - 1];
    // (6.53); frozen in the fixed-sign ablation, where β_{i,j} is not part of the law
    s_dot[L.beta + j - 1] =
        params_.gain_mode == GainMode::kNussbaum ? params_.gamma_bar[j - 1] * a.z1[j - 1] * a.alpha_bar[j - 1] : 0.0;
  }
  for (int j = 1; j < q; ++j)
    s_dot.segment(L.theta_offset(j), q - j) =
        params_.Gamma[static_cast<size_t>(j - 1)] * a.alpha.segment(j, q - j) * a.z1[j - 1];
  // Step 2: (6.64) with τ_{i,1,j}
  const Eigen::VectorXd z2 = s.segment(L.xi + q, q) - a.alpha;
  Eigen::VectorXd mu2(qbar);
  mu2 << a.mu1.tail(qbar - q), s.segment(L.xi + q, q);
  const Eigen::VectorXd weights = a.d_alpha_dy.transpose() * z2;  // Σ_k ∂α_{1,k}/∂y_j z_{2,k}
  for (int j = 1; j <= q; ++j)
    s_dot.segment(L.Omega + (j - 1) * qbar, qbar) = params_.Lambda[static_cast<size_t>(j - 1)] * mu2 * weights[j - 1];
  check_finite(t, s_dot, "d/dt", &names_);
}

ControlEvaluation ContainmentNussbaumLaw::control(double t, const Eigen::VectorXd& s,
                                                  const FollowerHeldInputs& held) const {
  const FollowerStateLayout& L = layout_;
  const int q = L.q, qbar = L.qbar;
  ControlEvaluation c;
  derivatives(t, s, held, c.state_rate);
  c.step1 = alpha1(held.y, s, &c.state_rate);
  const Eigen::MatrixXd& J = c.step1.d_alpha_dy;
  const Eigen::VectorXd xi1 = s.segment(L.xi, q), xi2 = s.segment(L.xi + q, q);
  c.z2 = xi2 - c.step1.alpha;
  c.mu2.resize(qbar);
  c.mu2 << c.step1.mu1.tail(qbar - q), xi2;
  Eigen::MatrixXd omega_hat(q, qbar);
  for (int j = 0; j < q; ++j) omega_hat.row(j) = s.segment(L.Omega + j * qbar, qbar).transpose();
  c.varpi2 = params_.kbar[1] * xi1 + J * s.segment(L.omega0 + q, q) + c.step1.d_alpha_dir;
  c.alpha2 = -(params_.c2 + 0.25) * c.z2 + c.varpi2 - J * (omega_hat * c.mu2) -
             params_.gamma2 * (J * (J.transpose() * c.z2));
  c.u = c.alpha2;  // (6.65): ū = α_{i,2} − ζ_{i,0,3}, ζ_{i,0,3} := 0 for n_i = 2
  check_finite(t, c.u, "control u", nullptr);
  return c;
}

}  // namespace resbed::ch6
