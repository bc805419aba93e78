/// @file monitoring_function.hpp
/// The monitoring function psi (5.21), the monitored quantity varpi (5.22)
/// and the threshold that the switching law (5.23) compares them with, in
/// three labelled variants (MonitoringQuantity).
///
/// As printed (thesis section 5.3), on [t_{q-1}, t_q):
///   psi(t) = mu^{2n-2} e^{-(2mu-1)(t - t_{q-1})/lmax} lmax
///            [x~1^2(t_{q-1}) + 2 sum_{i=2..n} xhat_i^2(t_{q-1}) mu^{2-2i} + alpha(q-1)]
///            + lmax f / (2mu - 1),                                       (5.21)
///   varpi(t) = lmin x~1^2(t),                                            (5.22)
///   t_q = inf{t > t_{q-1} : varpi(t) = psi(t^-)},                        (5.23)
/// alpha(j) = j + 1 (section 5.5). Write T(t) for the first (transient) term
/// and r for the monitored residual. The variants:
///
/// kTrueStateDiagnostic: r = x~1 = x1 - xhat1, exactly (5.21)-(5.22). Needs
///   the true angle x1, which no agent has: a labelled diagnostic mode only
///   (the caller passes x1 as an oracle value).
///
/// kOutputResidualPrintedFloor (ablation, "the simple choice"): r = y_eta -
///   xhat1 in varpi and at the anchor t_{q-1}; psi as printed. In the attack-free
///   mode y_eta = x1, so r = x~1 and the proof of Theorem 5.4.1 (5.28)-(5.29)
///   is unchanged. But under a wrong mode the high-gain filter follows the
///   biased y_eta: with z = [y_eta - xhat1, y_eta' - xhat2] and a constant bias
///   c = y_eta - x1, (5.7)-(5.10) give
///     z' = A_mu z + e_n (varphi_n(y_eta) - varphi_n(x1) + bbar d),
///   so r is the unexplained acceleration  Delta = varphi_n(x1 + c) - varphi_n(x1)
///   (for the arm (m g phi / J)(sin x1 - sin(x1 + c)), up to 1000 rad/s^2)
///   low-passed with DC gain 1 / (mu^2 k2): a few hundredths of a rad. The
///   printed floor lmax f / (2mu - 1) bounds the whole ||x~||^2 through a
///   Lyapunov argument; as a level for r it is sqrt(floor / lmin) = 0.083 rad
///   for the arm at mu = 50, above that residual in closed loop (Experiment 2),
///   so Assumption 5.3.1 fails for r and no switch ever happens.
///
/// kModelResidual (default, observable): the same residual r = y_eta - xhat1,
///   which by the identity above IS a model residual: the gravity term's
///   dependence on the absolute angle makes a biased y_eta dynamically
///   inconsistent even when the biased encoders agree with each other
///   (a = [0 5 0 5]: the pairs {1,3} and {2,4} are each self-consistent, so
///   encoder disagreement alone cannot tell which pair lies; the dynamics can).
///   What changes is the level psi it is compared with: psi keeps (5.21)'s
///   transient term T(t) (with x~1(t_{q-1}) replaced by r(t_{q-1}), equal to it
///   in the attack-free mode), and replaces the Lyapunov floor by a bound on
///   x~1 alone derived from the same error dynamics (5.11) of the sampled-data
///   implementation, in the attack-free mode:
///     x~' = A_mu x~ + K_mu delta + (varphi(x1) - varphi(y_k)) + b d,
///     delta = x1(t) - y_k,  |delta| <= h xbar2  (measurement held over a step h,
///     |x2| <= xbar2 by Assumption 5.3.2),
///   hence, with the L1 gains G of kfilter_design.hpp,
///     |x~1(t)| <= sqrt(T(t) / lmin) + rho,
///     rho = G_n bbar dbar + h xbar2 (G_K + sum_j G_j L_j),
///   and psi = (sqrt(T(t)) + sqrt(lmin) rho)^2 (the square of a sum of the two
///   bounds, which is rigorous where (5.21)'s sum of squares is not). For the
///   arm at mu = 50, h = 1e-4 s, xbar2 = 20 rad/s: rho = 3.0e-3 rad, against
///   the wrong-mode residual of ~4e-2 rad in closed loop. The same argument as
///   Theorem 5.4.1 gives finitely many switchings; Assumption 5.3.1 is needed
///   for r, which the gravity term provides unless the arm rests where
///   sin(x1 + c) = sin(x1).
///
/// Kept-set consistency (kModelResidual only, on by default): the encoders a
///   mode keeps must agree, since in the attack-free mode each reads x1. With
///   spread = max_{i,j kept} |y_i - y_j| and the encoder noise bound nu (0 for
///   the thesis' noise-free encoders), the monitored value becomes
///     varpi = lmin max(r^2, max(0, spread - 2 nu)^2),
///   which is unchanged in the attack-free mode (spread <= 2 nu), so the bound
///   above still rules out a switch there. It exposes modes whose kept
///   encoders carry different injections even where the gravity term cannot:
///   at rest at x1 = (pi - c)/2, a bias c gives sin(x1 + c) = sin(x1) and r -> 0
///   (tests/test_ch5_monitoring.cpp, and exp2_x1d_stealthy in chapters/ch5/README.md). It adds
///   nothing for s = l - 1 (one kept encoder) or for kept encoders that are
///   all attacked with the same injection: there only the dynamics tell.
///   Such a mode is indistinguishable from the attack-free one at rest when
///   the biased reading is gravity-consistent: a fundamental limit that
///   Assumption 5.3.1 excludes.
///
/// Units: r in rad, psi and varpi in rad^2 (lmin, lmax are dimensionless
/// because P0 solves A0^T P0 + P0 A0 = -2 I with the dimensionless A0).
#pragma once

#include <Eigen/Dense>
#include <string>

#include "chapters/ch5/chain_form_system.hpp"
#include "chapters/ch5/kfilter_design.hpp"
#include "resbed/spec/choices.hpp"

namespace resbed::ch5 {

enum class MonitoringQuantity {
  kModelResidual,                ///< default: y_eta - xhat1 against the derived floor
  kOutputResidualPrintedFloor,   ///< ablation: y_eta - xhat1 against (5.21) as printed
  kTrueStateDiagnostic,          ///< diagnostic only: x1 - xhat1 (true x1) against (5.21) as printed
};
inline const spec::Choices<MonitoringQuantity> kMonitoringQuantities{
    "monitoring quantity",
    {{"model_residual", MonitoringQuantity::kModelResidual},
     {"output_residual_printed_floor", MonitoringQuantity::kOutputResidualPrintedFloor},
     {"true_state_diagnostic", MonitoringQuantity::kTrueStateDiagnostic}}};

struct MonitoringParameters {
  MonitoringQuantity quantity = MonitoringQuantity::kModelResidual;
  double alpha_offset = 1.0;  ///< alpha(j) = alpha_offset + alpha_slope j  (section 5.5: j + 1)
  double alpha_slope = 1.0;
  /// xbar2 [rad/s, for n = 2; generally the bound of |x2| = |x1'|] of
  /// Assumption 5.3.2, for the sampled-data allowance of kModelResidual.
  double velocity_bound = 20.0;
  /// Sample step h [s] of the held measurement (> 0); kModelResidual only.
  double step = 1e-4;
  /// kModelResidual only: also monitor the disagreement of the kept encoders.
  bool kept_set_consistency = true;
  /// nu [rad]: |encoder noise| <= nu (0: the thesis' noise-free encoders).
  double encoder_noise_bound = 0.0;
  /// Throws resbed::Error unless alpha is positive and increasing, bounds >= 0, step > 0.
  void validate() const;
};

class MonitoringFunction {
 public:
  MonitoringFunction(const ChainFormSystem& system, const KFilterDesign& design, const MonitoringParameters& params);

  /// Starts the interval [t_{q-1}, t_q) of the q-th mode (q >= 1) at t_anchor,
  /// with the residual r(t_{q-1}) and xhat(t_{q-1}). Called with q = 1 at t_0.
  void anchor(int q, double t_anchor, double residual, const Eigen::VectorXd& xhat);

  /// alpha(j).
  double alpha(int j) const { return params_.alpha_offset + params_.alpha_slope * j; }
  /// The transient term T(t) of (5.21), t >= the anchor time.
  double transient(double t) const;
  /// psi(t) on the current interval (the left limit psi(t^-) at a switching instant).
  double psi(double t) const;
  /// varpi = lmin r^2.
  double varpi(double residual) const { return lmin_ * residual * residual; }
  /// The monitored magnitude: |r|, or with kept-set consistency
  /// max(|r|, max(0, spread - 2 nu)). @param spread max pairwise |y_i - y_j| of the kept encoders.
  double monitored(double residual, double spread) const;
  /// The constant term: lmax f / (2mu-1) (printed variants) or lmin rho^2 (kModelResidual).
  double floor() const;
  /// rho [rad] of kModelResidual (0 for the printed variants).
  double residual_floor() const { return rho_; }
  /// The current q (>= 1) and anchor time t_{q-1}.
  int q() const { return q_; }
  double anchor_time() const { return t_anchor_; }
  const MonitoringParameters& parameters() const { return params_; }

 private:
  MonitoringParameters params_;
  int n_ = 0;
  double mu_ = 1, lmin_ = 0, lmax_ = 0, rate_ = 0, printed_floor_ = 0, rho_ = 0;
  int q_ = 0;
  double t_anchor_ = 0.0, bracket_ = 0.0;  ///< [x~1^2 + 2 sum xhat_i^2 mu^{2-2i} + alpha(q-1)]
};

}  // namespace resbed::ch5
