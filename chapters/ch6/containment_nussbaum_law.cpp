#include "chapters/ch6/containment_nussbaum_law.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <type_traits>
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

namespace {

template <typename S>
using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;

/// A zero like v: +0.0 in double; for an AutoDiff scalar a constant whose
/// derivatives keep v's layout, so that sums with it stay coherent.
template <typename S>
S zero_like(const S& v) {
  if constexpr (std::is_same_v<S, double>) {
    (void)v;
    return 0.0;
  } else {
    S z = v;
    z.value() = zero_like(v.value());
    for (Eigen::Index i = 0; i < z.derivatives().size(); ++i) z.derivatives()[i] = zero_like(v.derivatives()[i]);
    return z;
  }
}
template <typename S>
using Mat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;

/// α_{i,1} (6.50)-(6.52) in any scalar type (the value, or AutoDiff through it).
template <typename S>
void alpha1_terms(const ContainmentNussbaumLaw& law, const Vec<S>& y, const Vec<S>& s, Vec<S>& alpha,
                  Vec<S>& alpha_bar, Vec<S>& mu1, Vec<S>& gain) {
  const FollowerStateLayout& L = law.layout();
  const ContainmentNussbaumParams& P = law.params();
  const int q = L.q, qbar = L.qbar;
  std::vector<Vec<S>> f1;
  law.regressors().first_blocks(y, f1);
  Vec<S> z1(q);
  for (int c = 0; c < q; ++c) z1[c] = y[c] - s[L.eta + c];
  // μ_{i,1} = [ϖ_{i,1}; f_{ν,1} + ω_{ν,2}; …; f_{1,1} + ω_{1,2}]
  mu1.resize(qbar);
  for (int c = 0; c < q; ++c) mu1[c] = P.gamma1 * z1[c] + s[L.omega0 + q + c] - s[L.eta + q + c];
  for (int p = L.nu, row = q; p >= 1; --p, row += q)
    for (int c = 0; c < q; ++c) mu1[row + c] = f1[static_cast<size_t>(p - 1)][c] + s[L.omega_offset(p) + q + c];
  const S& phi = s[L.phi];
  alpha.resize(q);
  alpha_bar.resize(q);
  gain.resize(q);
  for (int j = q; j >= 1; --j) {  // X_{i,j} needs α_{i,1,j+1..q}
    S ab = -(P.c1 + phi) * z1[j - 1];
    for (int r = 0; r < qbar; ++r) ab -= s[L.Theta + (j - 1) * qbar + r] * mu1[r];
    if (j < q) {
      const int off = L.theta_offset(j);
      for (int r = 0; r < q - j; ++r) ab -= s[off + r] * alpha[j + r];
    }
    alpha_bar[j - 1] = ab;
    if (P.gain_mode == GainMode::kNussbaum)
      gain[j - 1] = nussbaum_gain(q, j, s[L.beta + j - 1]);
    else
      gain[j - 1] = S(P.fixed_sign[j - 1]);
    alpha[j - 1] = gain[j - 1] * ab;
  }
}

/// α_{i,1} with ∂α_{i,1}/∂y (q unit directions) and, if direction != nullptr,
/// ∂α_{i,1}/∂s · direction (one more), by AutoDiff over T.
template <typename T>
struct Alpha1 {
  Vec<T> alpha, alpha_bar, mu1, z1, gain, d_alpha_dir;
  Mat<T> d_alpha_dy;
};

template <typename T>
Alpha1<T> alpha1_of(const ContainmentNussbaumLaw& law, const Vec<T>& y, const Vec<T>& s, const Vec<T>* direction) {
  using In = InnerScalar<T>;
  using Der = InnerDerivatives<T>;
  const FollowerStateLayout& L = law.layout();
  const int q = L.q;
  const int dirs = q + (direction != nullptr ? 1 : 0);
  Vec<In> ya(q), sa(L.size);
  for (int i = 0; i < q; ++i) ya[i] = In(y[i], Der::Unit(dirs, i));
  for (int k = 0; k < L.size; ++k) {
    Der d = Der::Zero(dirs);
    if (direction != nullptr) d[q] = (*direction)[k];
    sa[k] = In(s[k], d);
  }
  Vec<In> alpha, alpha_bar, mu1, gain;
  alpha1_terms<In>(law, ya, sa, alpha, alpha_bar, mu1, gain);
  Alpha1<T> out;
  out.alpha.resize(q);
  out.alpha_bar.resize(q);
  out.gain.resize(q);
  out.mu1.resize(L.qbar);
  out.z1 = y - s.segment(L.eta, q);
  out.d_alpha_dy = Mat<T>::Zero(q, q);
  if (direction != nullptr) out.d_alpha_dir = Vec<T>::Zero(q);
  for (int k = 0; k < q; ++k) {
    out.alpha[k] = alpha[k].value();
    out.alpha_bar[k] = alpha_bar[k].value();
    out.gain[k] = gain[k].value();
    const Der& d = alpha[k].derivatives();
    if (d.size() == 0) continue;  // a constant: all derivatives zero
    for (int i = 0; i < q; ++i) out.d_alpha_dy(k, i) = d[i];
    if (direction != nullptr) out.d_alpha_dir[k] = d[q];
  }
  for (int r = 0; r < L.qbar; ++r) out.mu1[r] = mu1[r].value();
  return out;
}

/// ṡ of (6.11), (6.15), (6.29)-(6.31), (6.47), (6.48), (6.53), (6.64) at (y, s)
/// with α_{i,1} already evaluated (pass 1) and ξ̇ driven by u.
template <typename T>
void state_rate_of(const ContainmentNussbaumLaw& law, const Vec<T>& y, const Vec<T>& s, double degree,
                   const Vec<T>& weighted, const Vec<T>& u, const Alpha1<T>& a, Vec<T>& s_dot) {
  const FollowerStateLayout& L = law.layout();
  const ContainmentNussbaumParams& P = law.params();
  const int q = L.q, qbar = L.qbar;
  s_dot.resize(L.size);
  // (6.11), (6.15)
  Vec<T> part;
  law.auxiliary_filter().derivatives_of<T>(s.segment(L.eta, law.auxiliary_filter().state_size()), degree, weighted,
                                           part);
  s_dot.segment(L.eta, law.auxiliary_filter().state_size()) = part;
  // (6.29)-(6.31)
  std::vector<Vec<T>> f;
  law.regressors().values(y, f);
  law.k_filters().derivatives_of<T>(s.segment(L.omega0, law.k_filters().state_size()), y, f, u, part);
  s_dot.segment(L.omega0, law.k_filters().state_size()) = part;
  // Step 1: (6.47), (6.48), (6.53)
  s_dot[L.phi] = P.g * a.z1.squaredNorm();
  for (int j = 1; j <= q; ++j) {
    s_dot.segment(L.Theta + (j - 1) * qbar, qbar) =
        P.Xi[static_cast<size_t>(j - 1)].template cast<T>() * a.mu1 * a.z1[j - 1];
    // (6.53); frozen in the fixed-sign ablation, where β_{i,j} is not part of the law
    if (P.gain_mode == GainMode::kNussbaum)
      s_dot[L.beta + j - 1] = P.gamma_bar[j - 1] * a.z1[j - 1] * a.alpha_bar[j - 1];
    else
      s_dot[L.beta + j - 1] = zero_like(a.z1[j - 1]);
  }
  for (int j = 1; j < q; ++j)
    s_dot.segment(L.theta_offset(j), q - j) =
        P.Gamma[static_cast<size_t>(j - 1)].template cast<T>() * a.alpha.segment(j, q - j) * a.z1[j - 1];
  // Step 2: (6.64) with τ_{i,1,j}
  const Vec<T> z2 = s.segment(L.xi + q, q) - a.alpha;
  Vec<T> mu2(qbar);
  mu2 << a.mu1.tail(qbar - q), s.segment(L.xi + q, q);
  const Vec<T> weights = a.d_alpha_dy.transpose() * z2;  // Σ_k ∂α_{1,k}/∂y_j z_{2,k}
  for (int j = 1; j <= q; ++j)
    s_dot.segment(L.Omega + (j - 1) * qbar, qbar) =
        P.Lambda[static_cast<size_t>(j - 1)].template cast<T>() * mu2 * weights[j - 1];
}

/// Step 2 of the design at (y, s) with ṡ known (pass 2 of α_{i,1} along ṡ):
/// α_{i,2} (6.58) and the terms it is made of.
template <typename T>
struct Control {
  Alpha1<T> step1;
  Vec<T> z2, mu2, varpi2, alpha2;
};

template <typename T>
Control<T> control_of(const ContainmentNussbaumLaw& law, const Vec<T>& y, const Vec<T>& s, const Vec<T>& s_dot) {
  const FollowerStateLayout& L = law.layout();
  const ContainmentNussbaumParams& P = law.params();
  const int q = L.q, qbar = L.qbar;
  Control<T> c;
  c.step1 = alpha1_of<T>(law, y, s, &s_dot);
  const Mat<T>& J = c.step1.d_alpha_dy;
  const Vec<T> xi1 = s.segment(L.xi, q), xi2 = s.segment(L.xi + q, q);
  c.z2 = xi2 - c.step1.alpha;
  c.mu2.resize(qbar);
  c.mu2 << c.step1.mu1.tail(qbar - q), xi2;
  Mat<T> omega_hat(q, qbar);
  for (int j = 0; j < q; ++j) omega_hat.row(j) = s.segment(L.Omega + j * qbar, qbar).transpose();
  c.varpi2 = P.kbar[1] * xi1 + J * s.segment(L.omega0 + q, q) + c.step1.d_alpha_dir;
  c.alpha2 = -(P.c2 + 0.25) * c.z2 + c.varpi2 - J * (omega_hat * c.mu2) - P.gamma2 * (J * (J.transpose() * c.z2));
  return c;
}

/// The closed loop in T: ū (6.65) and ṡ with ξ̇ driven by ū.
template <typename T>
void closed_loop_of(const ContainmentNussbaumLaw& law, const Vec<T>& y, const Vec<T>& s, double degree,
                    const Vec<T>& weighted, Vec<T>& u, Vec<T>& s_dot) {
  const int q = law.q();
  const Alpha1<T> a = alpha1_of<T>(law, y, s, nullptr);
  // ξ̇ does not enter ∂α_{i,1}/∂s · ṡ (α_{i,1} does not depend on ξ for m_i = 0):
  // any ū will do for pass 2; the ξ̇ returned is the one of the ū computed there.
  const Vec<T> no_u = Vec<T>::Constant(q, zero_like(y[0]));
  state_rate_of<T>(law, y, s, degree, weighted, no_u, a, s_dot);
  const Control<T> c = control_of<T>(law, y, s, s_dot);
  u = c.alpha2;  // (6.65): ū = α_{i,2} − ζ_{i,0,3}, ζ_{i,0,3} := 0 for n_i = 2
  const FollowerStateLayout& L = law.layout();
  const int n = law.k_filters().n();
  s_dot.segment(L.xi + (n - 1) * q, q) += u;  // (6.31): ξ̇ = A_c ξ + E_n ū
}

}  // namespace

Eigen::VectorXd ContainmentNussbaumLaw::alpha1_value(const Eigen::VectorXd& y, const Eigen::VectorXd& s) const {
  Eigen::VectorXd alpha, alpha_bar, mu1, gain;
  alpha1_terms<double>(*this, y, s, alpha, alpha_bar, mu1, gain);
  return alpha;
}

Alpha1Evaluation ContainmentNussbaumLaw::alpha1(const Eigen::VectorXd& y, const Eigen::VectorXd& s,
                                                const Eigen::VectorXd* direction) const {
  const int q = layout_.q;
  if (y.size() != q || s.size() != layout_.size || (direction != nullptr && direction->size() != layout_.size))
    throw Error(who() + ": alpha1: wrong sizes");
  Alpha1<double> a = alpha1_of<double>(*this, y, s, direction);
  Alpha1Evaluation out;
  out.alpha = std::move(a.alpha);
  out.alpha_bar = std::move(a.alpha_bar);
  out.mu1 = std::move(a.mu1);
  out.z1 = std::move(a.z1);
  out.gain = std::move(a.gain);
  out.d_alpha_dy = std::move(a.d_alpha_dy);
  out.d_alpha_dir = std::move(a.d_alpha_dir);
  return out;
}

void ContainmentNussbaumLaw::check_finite(double t, const Eigen::VectorXd& v, const char* what,
                                          const std::vector<std::string>* names) const {
  for (int k = 0; k < v.size(); ++k) {
    if (std::isfinite(v[k])) continue;
    const std::string quantity = names != nullptr ? (*names)[static_cast<size_t>(k)] : std::to_string(k + 1);
    throw NonFiniteError(who() + " at t = " + format_double(t) + " s: " + what + " " + quantity + " is " +
                         format_double(v[k]) + " (numeric blow-up; the Nussbaum gains grow like e^{beta^2})");
  }
}

void ContainmentNussbaumLaw::derivatives(double t, const Eigen::VectorXd& s, const FollowerHeldInputs& held,
                                         Eigen::VectorXd& s_dot) const {
  const FollowerStateLayout& L = layout_;
  const int q = L.q;
  if (s.size() != L.size || held.y.size() != q || held.u.size() != q || held.weighted.size() != q)
    throw Error(who() + ": derivatives: wrong sizes");
  // A non-finite state can only be a CVODE trial point after an earlier overflow.
  check_finite(t, s, "CVODE trial state", &names_);
  const Alpha1<double> a = alpha1_of<double>(*this, held.y, s, nullptr);
  state_rate_of<double>(*this, held.y, s, held.degree, held.weighted, held.u, a, s_dot);
  check_finite(t, s_dot, "d/dt", &names_);
}

ControlEvaluation ContainmentNussbaumLaw::control(double t, const Eigen::VectorXd& s,
                                                  const FollowerHeldInputs& held) const {
  ControlEvaluation c;
  derivatives(t, s, held, c.state_rate);
  Control<double> k = control_of<double>(*this, held.y, s, c.state_rate);
  c.step1.alpha = std::move(k.step1.alpha);
  c.step1.alpha_bar = std::move(k.step1.alpha_bar);
  c.step1.mu1 = std::move(k.step1.mu1);
  c.step1.z1 = std::move(k.step1.z1);
  c.step1.gain = std::move(k.step1.gain);
  c.step1.d_alpha_dy = std::move(k.step1.d_alpha_dy);
  c.step1.d_alpha_dir = std::move(k.step1.d_alpha_dir);
  c.z2 = std::move(k.z2);
  c.mu2 = std::move(k.mu2);
  c.varpi2 = std::move(k.varpi2);
  c.alpha2 = std::move(k.alpha2);
  c.u = c.alpha2;  // (6.65): ū = α_{i,2} − ζ_{i,0,3}, ζ_{i,0,3} := 0 for n_i = 2
  check_finite(t, c.u, "control u", nullptr);
  return c;
}

void ContainmentNussbaumLaw::closed_loop(double t, const Eigen::VectorXd& y, const Eigen::VectorXd& s, double degree,
                                         const Eigen::VectorXd& weighted, ClosedLoopRates& out) const {
  const int q = layout_.q;
  if (s.size() != layout_.size || y.size() != q || weighted.size() != q)
    throw Error(who() + ": closed_loop: wrong sizes");
  check_finite(t, s, "trial state", &names_);
  if (!y.allFinite()) throw NonFiniteError(who() + " at t = " + format_double(t) + " s: the measurement is not finite");
  closed_loop_of<double>(*this, y, s, degree, weighted, out.u, out.state_rate);
  check_finite(t, out.state_rate, "d/dt", &names_);
  check_finite(t, out.u, "control u", nullptr);
}

void ContainmentNussbaumLaw::closed_loop_jacobian(double t, const Eigen::VectorXd& y, const Eigen::VectorXd& s,
                                                  double degree, const Eigen::VectorXd& weighted,
                                                  Eigen::MatrixXd& d_state_rate, Eigen::MatrixXd& d_u) const {
  const int q = layout_.q, n = layout_.size, D = q + n + q;
  if (s.size() != n || y.size() != q || weighted.size() != q) throw Error(who() + ": closed_loop_jacobian: wrong sizes");
  if (!has_closed_loop_jacobian())
    throw Error(who() + ": closed_loop_jacobian: " + std::to_string(D) + " inputs, more than the " +
                std::to_string(kMaxJacobianDirections) + " the AutoDiff scalar holds");
  check_finite(t, s, "trial state", &names_);
  JacVector ya(q), sa(n), wa(q);
  for (int i = 0; i < q; ++i) ya[i] = JacScalar(y[i], JacDerivatives::Unit(D, i));
  for (int k = 0; k < n; ++k) sa[k] = JacScalar(s[k], JacDerivatives::Unit(D, q + k));
  for (int i = 0; i < q; ++i) wa[i] = JacScalar(weighted[i], JacDerivatives::Unit(D, q + n + i));
  JacVector u, s_dot;
  closed_loop_of<JacScalar>(*this, ya, sa, degree, wa, u, s_dot);
  auto rows = [&](const JacVector& v, Eigen::MatrixXd& out) {
    out = Eigen::MatrixXd::Zero(v.size(), D);
    for (Eigen::Index r = 0; r < v.size(); ++r)
      if (v[r].derivatives().size() == D) out.row(r) = v[r].derivatives().transpose();
  };
  rows(s_dot, d_state_rate);
  rows(u, d_u);
  if (!d_state_rate.allFinite() || !d_u.allFinite())
    throw NonFiniteError(who() + " at t = " + format_double(t) + " s: the Jacobian of the closed loop is not finite");
}

}  // namespace resbed::ch6
