/// @file kfilter_design.hpp
/// The constants of the high-gain K-filters of thesis section 5.3, computed
/// from (n, K0, mu) and the system class (5.1) (chain_form_system.hpp):
///   A0 = A - K0 E^T                        (Hurwitz by choice of K0),
///   K_mu = [mu k1, mu^2 k2, ..., mu^n kn]^T,  A_mu = A - K_mu E^T   (5.7)-(5.9),
///   W = diag{1, mu^-1, ..., mu^{1-n}},  W A_mu W^-1 = mu A0          (5.13),
///   P0 = P0^T > 0 solving A0^T P0 + P0 A0 = -2 I_n  (Lemma 5.3.1; solved here
///        by Kronecker vectorisation, never typed in),
///   f = ||P0||^2 bbar^2 dbar^2                                        (5.14),
///   (5.14)  ||x~(t)||^2 <= [mu^{2n-2} e^{-(2mu-1)(t-t*)/lmax} V0(t*) + lmax f/(2mu-1)] / lmin,
///           V0 = eps^T P0 eps, eps = W x~,
///   (5.24)  lmax f / ((2mu-1) lmin) <= beta^2,
///   (5.25)  lim ||x~|| <= sqrt(lmax f / ((2mu-1) lmin)),
/// with lmin, lmax the extreme eigenvalues of P0 and ||P0|| its spectral norm.
///
/// It also computes the L1 norms of the impulse responses from the error
/// dynamics' inputs to x~1 = E^T x~ (x~' = A_mu x~ + v, (5.11)-(5.12)):
///   G_j = int_0^inf |E^T e^{A_mu t} e_j| dt   (input on component j),
///   G_K = int_0^inf |E^T e^{A_mu t} K_mu| dt  (input K_mu delta),
/// so that |x~1| <= sum_j G_j ||v_j||_inf (+ the decaying homogeneous part):
/// the derived floor of the model-residual monitoring (monitoring_function.hpp).
/// For n = 2 and k1^2 >= 4 k2 (real poles), G_2 = 1 / (mu^2 k2) exactly; for
/// k1 = 2, k2 = 1 (double pole at -mu), G_K = 1 + 2 e^{-2}.
/// The integrals are evaluated by the trapezoidal rule on e^{A_mu t} sampled
/// at 4e5 points over [0, 60 / |spectral abscissa|] (relative error < 1e-8
/// for these cases, checked in tests/test_kfilter_design.cpp).
#pragma once

#include <Eigen/Dense>

#include "chapters/ch5/chain_form_system.hpp"

namespace resbed::ch5 {

class KFilterDesign {
 public:
  /// @pre system.validate() passes; K0.size() == n and A - K0 E^T Hurwitz;
  ///      mu >= 1 finite. Violations throw resbed::Error.
  KFilterDesign(const ChainFormSystem& system, const Eigen::VectorXd& K0, double mu);

  int n() const { return n_; }
  double mu() const { return mu_; }
  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::MatrixXd& A0() const { return A0_; }
  const Eigen::MatrixXd& Amu() const { return Amu_; }
  const Eigen::VectorXd& K0() const { return K0_; }
  const Eigen::VectorXd& Kmu() const { return Kmu_; }
  const Eigen::VectorXd& b() const { return b_; }
  const Eigen::VectorXd& E() const { return E_; }
  /// W = diag{1, mu^-1, ..., mu^{1-n}}.
  const Eigen::MatrixXd& W() const { return W_; }
  const Eigen::MatrixXd& P0() const { return P0_; }
  double lambda_min() const { return lmin_; }
  double lambda_max() const { return lmax_; }
  /// Spectral norm ||P0|| (= lambda_max for P0 > 0).
  double P0_norm() const { return P0_norm_; }
  /// f = ||P0||^2 bbar^2 dbar^2 of (5.14).
  double f() const { return f_; }
  double bbar() const { return bbar_; }
  double dbar() const { return dbar_; }

  /// Decay rate (2 mu - 1) / lambda_max [1/s] of (5.14) and (5.21).
  double decay_rate() const { return (2.0 * mu_ - 1.0) / lmax_; }
  /// lambda_max f / (2 mu - 1): the constant term of (5.14)*lmin, (5.20), (5.21).
  double printed_floor() const { return lmax_ * f_ / (2.0 * mu_ - 1.0); }
  /// (5.25): sqrt(lambda_max f / ((2 mu - 1) lambda_min)).
  double asymptotic_error_bound() const;
  /// (5.24) for beta: lambda_max f / ((2 mu - 1) lambda_min) <= beta^2.
  bool satisfies_mu_condition(double beta) const;
  /// The smallest mu >= 1 satisfying (5.24) for beta (> 0):
  /// max(1, (lambda_max f / (lambda_min beta^2) + 1) / 2). P0 does not depend on mu.
  double minimal_mu(double beta) const;

  /// V0 = eps^T P0 eps with eps = W x~.  @pre x_tilde.size() == n.
  double V0(const Eigen::VectorXd& x_tilde) const;
  /// Right-hand side of (5.14) at elapsed time dt = t - t* >= 0 given V0(t*).
  double lemma_bound_sq(double dt, double V0_at_start) const;

  /// G_j = ||E^T e^{A_mu t} e_j||_1 for j = 0..n-1 (0-based component).
  const Eigen::VectorXd& output_l1_gains() const { return G_; }
  /// G_K = ||E^T e^{A_mu t} K_mu||_1.
  double output_l1_gain_Kmu() const { return G_K_; }

 private:
  int n_ = 0;
  double mu_ = 1.0, bbar_ = 1.0, dbar_ = 0.0;
  Eigen::MatrixXd A_, A0_, Amu_, W_, P0_;
  Eigen::VectorXd K0_, Kmu_, b_, E_, G_;
  double lmin_ = 0, lmax_ = 0, P0_norm_ = 0, f_ = 0, G_K_ = 0;
};

/// Solves A^T P + P A = -Q for P (A Hurwitz, Q symmetric) by the Kronecker
/// form (I (x) A^T + A^T (x) I) vec(P) = -vec(Q), LU with full pivoting;
/// the result is symmetrised. @pre A square Hurwitz, Q same size (else resbed::Error).
Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);

/// int_0^inf |c^T e^{M t} v| dt for Hurwitz M (trapezoidal rule, see above).
double impulse_response_l1(const Eigen::MatrixXd& M, const Eigen::VectorXd& c, const Eigen::VectorXd& v);

}  // namespace resbed::ch5
