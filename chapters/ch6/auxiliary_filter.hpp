/// @file auxiliary_filter.hpp
/// The auxiliary filter of follower i, thesis (6.11), (6.15)-(6.16), which
/// estimates r_i of (6.10) from the neighbours' event-triggered ψ_j:
///
///   (6.11) η̇_{i,k} = η_{i,k+1} (k = 1..ρ−1),  η̇_{i,ρ} = v̄_i,  η_{i,k} ∈ R^q
///   ψ_i = Σ_{k=0}^{ρ−1} ϱ_k η_{i,k+1},  ϱ_k = (ρ−1)! / ((ρ−1−k)! k!)
///   (6.15) v̄_i = −σ Σ_j a_ij Δ_{i,j} − Σ_{k=0}^{ρ−2} ϱ_k η_{i,k+2}
///   (6.16) Δ_{i,j}(t) = ψ_i(t) − ψ_j(t_{j,p})   (ψ_j as last transmitted by j)
///
/// so that ψ̇_i = −σ Σ_j a_ij Δ_{i,j}. The neighbours enter only through the
/// held sums  degree = Σ_j a_ij  and  weighted = Σ_j a_ij ψ_j(t_{j,p})  over
/// the neighbours whose first value has arrived (docs/thesis-notes.md row 206).
/// State η = [η_{i,1}; …; η_{i,ρ}] (ρ q entries). σ [1/s] > 0.
#pragma once

#include <Eigen/Dense>
#include <type_traits>

#include "resbed/errors.hpp"

namespace resbed::ch6 {

class AuxiliaryFilter {
 public:
  /// @pre q >= 1, rho >= 1, sigma > 0 (throws resbed::Error).
  AuxiliaryFilter(int q, int rho, double sigma);

  int q() const { return q_; }
  int rho() const { return rho_; }
  double sigma() const { return sigma_; }
  int state_size() const { return rho_ * q_; }
  /// ϱ_k, k = 0..ρ−1.
  double binomial(int k) const;

  /// ψ_i(η).
  Eigen::VectorXd psi(const Eigen::VectorXd& eta) const { return psi_of(eta); }
  /// v̄_i (6.15).
  Eigen::VectorXd input(const Eigen::VectorXd& eta, double degree, const Eigen::VectorXd& weighted) const {
    return input_of(eta, degree, weighted);
  }
  /// ψ̇_i = −σ (degree ψ_i − weighted).
  Eigen::VectorXd psi_rate(const Eigen::VectorXd& eta, double degree, const Eigen::VectorXd& weighted) const {
    return psi_rate_of(eta, degree, weighted);
  }
  /// η̇ of (6.11) with (6.15); eta_dot resized to state_size().
  void derivatives(const Eigen::VectorXd& eta, double degree, const Eigen::VectorXd& weighted,
                   Eigen::VectorXd& eta_dot) const {
    derivatives_of(eta, degree, weighted, eta_dot);
  }

  /// The same for any scalar type S (double or an AutoDiff scalar: the
  /// reference's exact Jacobian differentiates through them).
  template <typename S>
  Eigen::Matrix<S, Eigen::Dynamic, 1> psi_of(const Eigen::Matrix<S, Eigen::Dynamic, 1>& eta) const {
    if (eta.size() != state_size()) throw Error("AuxiliaryFilter::psi: eta has the wrong size");
    Eigen::Matrix<S, Eigen::Dynamic, 1> p = eta.head(q_) * 0.0;
    if constexpr (std::is_same_v<S, double>) p.setZero();
    for (int k = 0; k < rho_; ++k) p += binomial(k) * eta.segment(k * q_, q_);
    return p;
  }
  template <typename S>
  Eigen::Matrix<S, Eigen::Dynamic, 1> psi_rate_of(const Eigen::Matrix<S, Eigen::Dynamic, 1>& eta, double degree,
                                                 const Eigen::Matrix<S, Eigen::Dynamic, 1>& weighted) const {
    if (weighted.size() != q_) throw Error("AuxiliaryFilter: weighted has the wrong size");
    return -sigma_ * (degree * psi_of(eta) - weighted);
  }
  template <typename S>
  Eigen::Matrix<S, Eigen::Dynamic, 1> input_of(const Eigen::Matrix<S, Eigen::Dynamic, 1>& eta, double degree,
                                              const Eigen::Matrix<S, Eigen::Dynamic, 1>& weighted) const {
    Eigen::Matrix<S, Eigen::Dynamic, 1> v = psi_rate_of(eta, degree, weighted);
    for (int k = 0; k <= rho_ - 2; ++k) v -= binomial(k) * eta.segment((k + 1) * q_, q_);
    return v;
  }
  template <typename S>
  void derivatives_of(const Eigen::Matrix<S, Eigen::Dynamic, 1>& eta, double degree,
                      const Eigen::Matrix<S, Eigen::Dynamic, 1>& weighted,
                      Eigen::Matrix<S, Eigen::Dynamic, 1>& eta_dot) const {
    eta_dot.resize(state_size());
    for (int k = 0; k + 1 < rho_; ++k) eta_dot.segment(k * q_, q_) = eta.segment((k + 1) * q_, q_);
    eta_dot.segment((rho_ - 1) * q_, q_) = input_of(eta, degree, weighted);
  }

 private:
  int q_, rho_;
  double sigma_;
};

}  // namespace resbed::ch6
