/// @file k_filters.hpp
/// The K-filters of follower i, thesis (6.29)-(6.33), for a system in
/// output-feedback form (6.1) with q outputs, order n_i and ν_i regressors:
///
///   K_c = [k̄_1 I_q; …; k̄_n I_q],  A_c = A_o − K_c C   (Hurwitz for suitable k̄)
///   (6.29) ω̇_0 = A_c ω_0 + K_c y
///   (6.30) ω̇_p = A_c ω_p + f_p(y),   p = 1..ν
///   (6.31) ξ̇   = A_c ξ + E_n ū,       E_n = e_n ⊗ I_q
///   ζ_j = A_c^j ξ,  j = 0..m   ((6.32): ζ̇_j = A_c ζ_j + E_{n−j} ū)
///   (6.33) x̂ = ω_0 + Σ_p (I_n ⊗ A_p) ω_p + Σ_j (I_n ⊗ B_j δ) ζ_j
///
/// (6.34): between fault instants ε = x − x̂ obeys ε̇ = A_c ε. x̂ needs the
/// unknown A_p, B_j and δ: state_estimate() is for analysis and tests only,
/// never for the controller. State w = [ω_0; ω_1; …; ω_ν; ξ], each q n entries
/// (block k of a q n vector is entries (k−1) q .. k q − 1).
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "resbed/errors.hpp"
#include <vector>

namespace resbed::ch6 {

class KFilters {
 public:
  /// @pre q >= 1, kbar.size() = n >= 1, nu >= 0 (throws resbed::Error).
  /// Hurwitz-ness of A_c is the caller's choice (Remark 6.4.3), not checked.
  KFilters(int q, Eigen::VectorXd kbar, int nu);

  int q() const { return q_; }
  int n() const { return static_cast<int>(kbar_.size()); }
  int nu() const { return nu_; }
  int state_size() const { return (nu_ + 2) * q_ * n(); }
  const Eigen::VectorXd& kbar() const { return kbar_; }

  Eigen::MatrixXd ac() const;  ///< A_c (q n × q n)
  Eigen::MatrixXd kc() const;  ///< K_c (q n × q)
  /// A_c v without forming A_c: (A_c v)_k = v_{k+1} − k̄_k v_1, (A_c v)_n = −k̄_n v_1.
  Eigen::VectorXd apply_ac(const Eigen::VectorXd& v) const { return apply_ac_of(v); }

  /// ẇ; f holds f_p(y), p = 1..ν (q n entries each); ubar q entries.
  void derivatives(const Eigen::VectorXd& w, const Eigen::VectorXd& y, const std::vector<Eigen::VectorXd>& f,
                   const Eigen::VectorXd& ubar, Eigen::VectorXd& w_dot) const {
    derivatives_of(w, y, f, ubar, w_dot);
  }

  /// The same for any scalar type S (double or an AutoDiff scalar).
  template <typename S>
  Eigen::Matrix<S, Eigen::Dynamic, 1> apply_ac_of(const Eigen::Matrix<S, Eigen::Dynamic, 1>& v) const {
    const int qn = q_ * n();
    if (v.size() != qn) throw Error("KFilters::apply_ac: wrong size");
    Eigen::Matrix<S, Eigen::Dynamic, 1> out(qn);
    for (int k = 0; k < n(); ++k) {
      out.segment(k * q_, q_) = -kbar_[k] * v.head(q_);
      if (k + 1 < n()) out.segment(k * q_, q_) += v.segment((k + 1) * q_, q_);
    }
    return out;
  }
  template <typename S>
  void derivatives_of(const Eigen::Matrix<S, Eigen::Dynamic, 1>& w, const Eigen::Matrix<S, Eigen::Dynamic, 1>& y,
                      const std::vector<Eigen::Matrix<S, Eigen::Dynamic, 1>>& f,
                      const Eigen::Matrix<S, Eigen::Dynamic, 1>& ubar, Eigen::Matrix<S, Eigen::Dynamic, 1>& w_dot) const {
    const int qn = q_ * n();
    if (w.size() != state_size() || y.size() != q_ || ubar.size() != q_ || static_cast<int>(f.size()) != nu_)
      throw Error("KFilters::derivatives: wrong sizes");
    w_dot.resize(state_size());
    Eigen::Matrix<S, Eigen::Dynamic, 1> block = apply_ac_of<S>(w.head(qn));
    for (int b = 0; b < n(); ++b) block.segment(b * q_, q_) += kbar_[b] * y;
    w_dot.head(qn) = block;
    for (int p = 1; p <= nu_; ++p) {
      if (f[static_cast<size_t>(p - 1)].size() != qn) throw Error("KFilters::derivatives: f_p has the wrong size");
      w_dot.segment(p * qn, qn) = apply_ac_of<S>(w.segment(p * qn, qn)) + f[static_cast<size_t>(p - 1)];
    }
    const int xi = (nu_ + 1) * qn;
    w_dot.segment(xi, qn) = apply_ac_of<S>(w.segment(xi, qn));
    w_dot.segment(xi + (n() - 1) * q_, q_) += ubar;
  }

  /// x̂ of (6.33): a_p = A_p (q × q, p = 1..ν), b_delta[j] = B_j δ (q × q, j = 0..m).
  Eigen::VectorXd state_estimate(const Eigen::VectorXd& w, const std::vector<Eigen::MatrixXd>& a_p,
                                 const std::vector<Eigen::MatrixXd>& b_delta) const;

 private:
  int q_;
  Eigen::VectorXd kbar_;
  int nu_;
};

}  // namespace resbed::ch6
