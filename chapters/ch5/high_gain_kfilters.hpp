/// @file high_gain_kfilters.hpp
/// The high-gain K-filters (5.7)-(5.10) of thesis section 5.3:
///   xi1' = A_mu xi1 + K_mu y_eta,        (5.7)
///   xi2' = A_mu xi2 + varphi(y_eta),     (5.8)
///   xi3' = A_mu xi3 + b u,               (5.9)
///   xhat = xi1 + xi2 + xi3,              (5.10)
/// driven by the switched measurement y_eta (5.6) [rad] and the control input
/// u [N m for the arm]; A_mu, K_mu, b from kfilter_design.hpp.
///
/// Sampled data: between sample instants the agent holds y_eta(t_k) and u_k,
/// so varphi(y_eta) is constant too and the three filters are linear
/// time-invariant systems with constant inputs. advance_held() therefore uses
/// the exact zero-order-hold solution (resbed::zoh_discretise, computed once):
///   xi_{k+1} = Phi xi_k + Gamma v,  Phi = e^{A_mu h}, Gamma = int_0^h e^{A_mu s} ds,
/// with v = K_mu y_eta, varphi(y_eta) or b u. No integration tolerance is
/// involved; the only error is floating-point rounding of Phi and Gamma
/// (Pade scaling and squaring, ~1e-15 relative).
/// derivative() is the continuous-time right-hand side, for integrating the
/// filters together with a plant (tests of (5.11)-(5.14)).
#pragma once

#include <Eigen/Dense>

#include "chapters/ch5/chain_form_system.hpp"
#include "chapters/ch5/kfilter_design.hpp"

namespace resbed::ch5 {

class HighGainKFilters {
 public:
  /// Filters at xi1 = xi2 = xi3 = 0 (section 5.5: "initial conditions of the
  /// high-gain K-filters are set to be zero").
  /// @pre system and design agree on n; step > 0 finite (else resbed::Error).
  HighGainKFilters(const ChainFormSystem& system, const KFilterDesign& design, double step);

  /// xhat = xi1 + xi2 + xi3 (5.10).
  Eigen::VectorXd estimate() const { return xi1_ + xi2_ + xi3_; }
  const Eigen::VectorXd& xi1() const { return xi1_; }
  const Eigen::VectorXd& xi2() const { return xi2_; }
  const Eigen::VectorXd& xi3() const { return xi3_; }
  /// [xi1; xi2; xi3] (3n entries).
  Eigen::VectorXd stacked() const;
  /// Sets [xi1; xi2; xi3]. @pre 3n finite entries.
  void set_stacked(const Eigen::VectorXd& xi);

  /// d/dt [xi1; xi2; xi3] of (5.7)-(5.9) at (xi, y_eta, u). @pre xi.size() == 3n.
  Eigen::VectorXd derivative(const Eigen::VectorXd& xi, double y_eta, double u) const;

  /// Exact solution over one step h with y_eta and u held.
  void advance_held(double y_eta, double u);

  double step() const { return h_; }
  int n() const { return n_; }

 private:
  int n_ = 0;
  double h_ = 0.0;
  ChainFormSystem system_;
  Eigen::MatrixXd Amu_, Phi_, Gamma_;  ///< Gamma = int_0^h e^{A_mu s} ds (n x n)
  Eigen::VectorXd Kmu_, b_;
  Eigen::VectorXd xi1_, xi2_, xi3_;
};

}  // namespace resbed::ch5
