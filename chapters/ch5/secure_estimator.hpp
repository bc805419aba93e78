/// @file secure_estimator.hpp
/// The secure state estimator of thesis section 5.3 as a sampled-data object:
/// high-gain K-filters (5.7)-(5.10) on the switched measurement y_eta (5.6),
/// the attack modes in the order of (5.5) (attack_modes.hpp), the monitoring
/// function psi against varpi (monitoring_function.hpp) and the switching law
///   t_q = inf{t > t_{q-1} : varpi(t) = psi(t^-)}                           (5.23)
/// evaluated at the sample instants t_k = k h: the first t_k > t_{q-1} with
/// varpi(t_k) >= psi(t_k) (psi of the current interval) is t_q, where
/// varpi = lmin m^2 with m = MonitoringFunction::monitored(r, spread). At a switch,
/// q <- q + 1, eta <- mod(q - 1, C) + 1 and psi is re-anchored at t_q with the
/// residual of the new mode, so psi(t_q) >= mu^{2n-2} lmax (r^2 + alpha(q-1))
/// > lmin r^2: the new mode is not left at t_q on its own residual. The law is
/// evaluated once per sample, so there is at most one switch per sample.
///
/// Per step k the driver calls, in this order:
///   update(t_k, y_k)   files the held encoder samples y(t_k) (l entries, rad)
///                      and makes the decisions of t_k (switch, eta, y_eta);
///   ... reads estimate(), y_eta() etc. (e.g. a controller computes u_k) ...
///   advance(u_k)       integrates the filters from t_k to t_k + h with y_eta(t_k)
///                      and u_k held (exact zero-order hold).
/// No DDS, clock or I/O. The only state is the filter state, the switching
/// counter and the anchor of psi.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <vector>

#include "chapters/ch5/attack_modes.hpp"
#include "chapters/ch5/chain_form_system.hpp"
#include "chapters/ch5/high_gain_kfilters.hpp"
#include "chapters/ch5/kfilter_design.hpp"
#include "chapters/ch5/monitoring_function.hpp"

namespace resbed::ch5 {

struct SecureEstimatorConfig {
  int sensors = 4;   ///< l
  int attacked = 2;  ///< s (0 <= s <= l - 1); s = 0 keeps every sensor
  ModeOrder order = ModeOrder::kLexicographic;
  std::vector<std::vector<int>> explicit_order;  ///< non-empty: this order instead of `order`
  double mu = 50.0;                               ///< section 5.5
  Eigen::VectorXd K0 = Eigen::Vector2d(2.0, 1.0);  ///< [k1, k2] of section 5.5
  double beta = 0.1;  ///< beta of Assumption 5.3.1 [rad], for the (5.24) check only
  MonitoringParameters monitoring;  ///< its step is the sample step h
  bool switching_enabled = true;    ///< false: eta stays 1 (ablation)
};

class SecureEstimator {
 public:
  /// @pre config consistent with system (K0 of size n, 0 <= s < l, ...); else resbed::Error.
  SecureEstimator(const ChainFormSystem& system, const SecureEstimatorConfig& config);

  /// Decisions of t_k from the held samples y(t_k) (l entries).
  /// @param true_x1  the true angle, required by kTrueStateDiagnostic (throws
  ///                 resbed::Error if missing there) and ignored otherwise.
  /// @pre t_k increases by h between calls (the first call is t_0).
  void update(double t, const Eigen::VectorXd& y, std::optional<double> true_x1 = std::nullopt);
  /// Filters t_k -> t_k + h with y_eta(t_k) and u_k held. @pre update() was called for t_k.
  void advance(double u);

  /// xhat(t_k) = xi1 + xi2 + xi3.
  Eigen::VectorXd estimate() const { return filters_.estimate(); }
  const HighGainKFilters& filters() const { return filters_; }
  /// y_eta(t_k) of the current mode (after the decision of t_k).
  double y_eta() const { return y_eta_; }
  /// The monitored residual r(t_k) (y_eta - xhat1, or x1 - xhat1 in the diagnostic).
  double residual() const { return residual_; }
  /// max pairwise |y_i - y_j| over the encoders the current mode keeps.
  double kept_spread() const { return spread_; }
  double psi() const { return psi_; }
  double varpi() const { return varpi_; }
  /// psi(t_k^-) before a switch at t_k (= psi() when no switch happened).
  double psi_before_switch() const { return psi_left_; }
  /// eta (1-based) after the decision of t_k.
  int mode() const { return eta_; }
  /// q - 1: the number of switchings so far.
  int switch_count() const { return monitor_.q() - 1; }
  /// A switch happened at the current t_k.
  bool switched() const { return switched_; }
  const std::vector<double>& switch_times() const { return switch_times_; }
  /// S_eta of the current mode (1-based sensor ids).
  const std::vector<int>& excluded_sensors() const { return modes_.excluded(eta_); }
  const AttackModes& modes() const { return modes_; }
  const KFilterDesign& design() const { return design_; }
  const MonitoringFunction& monitor() const { return monitor_; }
  const SecureEstimatorConfig& config() const { return config_; }
  /// (5.24) for config.beta.
  bool mu_condition_holds() const { return design_.satisfies_mu_condition(config_.beta); }

  /// The monitored residual for y_η and x̂: y_η − x̂1, or x1 − x̂1 with the
  /// diagnostic monitoring (true_x1 required there).
  double residual_for(double y_eta, const Eigen::VectorXd& xhat, std::optional<double> true_x1) const;
  /// max pairwise |y_i − y_j| over the encoders mode η keeps.
  double spread_of(const Eigen::VectorXd& y, int eta) const;

 private:

  SecureEstimatorConfig config_;
  KFilterDesign design_;
  AttackModes modes_;
  HighGainKFilters filters_;
  MonitoringFunction monitor_;
  int eta_ = 1;
  bool started_ = false, updated_ = false, switched_ = false;
  double t_ = 0.0, y_eta_ = 0.0, residual_ = 0.0, spread_ = 0.0, psi_ = 0.0, psi_left_ = 0.0, varpi_ = 0.0;
  std::vector<double> switch_times_;
};

}  // namespace resbed::ch5
