#include "chapters/ch6/k_filters.hpp"

#include <string>
#include <utility>

#include "resbed/errors.hpp"

namespace resbed::ch6 {

KFilters::KFilters(int q, Eigen::VectorXd kbar, int nu) : q_(q), kbar_(std::move(kbar)), nu_(nu) {
  if (q < 1 || kbar_.size() < 1 || nu < 0) throw Error("KFilters: need q >= 1, n >= 1, nu >= 0");
}

Eigen::MatrixXd KFilters::ac() const {
  const int qn = q_ * n();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(qn, qn);
  for (int k = 0; k < n(); ++k) {
    a.block(k * q_, 0, q_, q_) -= kbar_[k] * Eigen::MatrixXd::Identity(q_, q_);
    if (k + 1 < n()) a.block(k * q_, (k + 1) * q_, q_, q_) += Eigen::MatrixXd::Identity(q_, q_);
  }
  return a;
}

Eigen::MatrixXd KFilters::kc() const {
  Eigen::MatrixXd k(q_ * n(), q_);
  for (int b = 0; b < n(); ++b) k.block(b * q_, 0, q_, q_) = kbar_[b] * Eigen::MatrixXd::Identity(q_, q_);
  return k;
}

Eigen::VectorXd KFilters::state_estimate(const Eigen::VectorXd& w, const std::vector<Eigen::MatrixXd>& a_p,
                                         const std::vector<Eigen::MatrixXd>& b_delta) const {
  const int qn = q_ * n();
  if (w.size() != state_size() || static_cast<int>(a_p.size()) != nu_ || b_delta.empty() ||
      static_cast<int>(b_delta.size()) > n())
    throw Error("KFilters::state_estimate: wrong sizes");
  auto blockwise = [&](const Eigen::MatrixXd& m, const Eigen::VectorXd& v) {
    Eigen::VectorXd out(qn);
    for (int b = 0; b < n(); ++b) out.segment(b * q_, q_) = m * v.segment(b * q_, q_);
    return out;
  };
  Eigen::VectorXd xhat = w.head(qn);
  for (int p = 1; p <= nu_; ++p) xhat += blockwise(a_p[static_cast<size_t>(p - 1)], w.segment(p * qn, qn));
  Eigen::VectorXd zeta = w.segment((nu_ + 1) * qn, qn);  // ζ_0 = ξ
  for (const auto& bd : b_delta) {
    xhat += blockwise(bd, zeta);
    zeta = apply_ac(zeta);  // ζ_{j+1} = A_c ζ_j
  }
  return xhat;
}

}  // namespace resbed::ch6
