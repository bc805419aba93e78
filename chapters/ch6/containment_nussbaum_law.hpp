/// @file containment_nussbaum_law.hpp
/// The continuous-time equations of one follower i of thesis chapter 6
/// (`containment_nussbaum`), as a const evaluator: auxiliary filter
/// (6.11)/(6.15), K-filters (6.29)-(6.31), the adaptive backstepping design
/// (6.36)-(6.65) with the Nussbaum functions (6.27). Implemented for
/// relative degree ρ_i = 2 with m_i = 0 (n_i = 2; the chapter's example), any
/// q (<= 7) and any number ν_i of regressors. Notation as in the thesis;
/// block k of a vector in R^{q n} is written (·)_k.
///
/// Step 1 (z_{i,1} = y_i − η_{i,1}):
///   ϖ_{i,1} = γ_{i,1} z_{i,1} + ω_{i,0,2} − η_{i,2}
///   μ_{i,1} = [ϖ_{i,1}; f_{i,ν,1}(y) + ω_{i,ν,2}; …; f_{i,1,1}(y) + ω_{i,1,2}]  ∈ R^{q̄},  q̄ = q(ν_i + 1)
///   (6.50) ᾱ_{i,1,j} = −c_{i,1} z_{i,1,j} − φ̂_i z_{i,1,j} − Θ̂_{i,j}ᵀ μ_{i,1} − θ̂_{i,j}ᵀ X_{i,j}   (j < q)
///   (6.51) ᾱ_{i,1,q} = −c_{i,1} z_{i,1,q} − φ̂_i z_{i,1,q} − Θ̂_{i,q}ᵀ μ_{i,1}
///          X_{i,j} = [α_{i,1,j+1}, …, α_{i,1,q}]ᵀ   (so α_{i,1} is built from j = q down to 1)
///   (6.52) α_{i,1,j} = H_j(β_{i,j}) ᾱ_{i,1,j}
///   (6.53) β̇_{i,j} = γ̄_{i,j} z_{i,1,j} ᾱ_{i,1,j}
///   (6.47) φ̂̇_i = g_i z_{i,1}ᵀ z_{i,1},   Θ̂̇_{i,j} = Ξ_{i,j} μ_{i,1} z_{i,1,j}
///   (6.48) θ̂̇_{i,j} = Γ_{i,j} X_{i,j} z_{i,1,j}   (j = 1..q−1)
/// Step 2 = last step (z_{i,2} = ζ_{i,0,2} − α_{i,1} = ξ_{i,2} − α_{i,1}):
///   μ_{i,2} = [f_{i,ν,1}(y) + ω_{i,ν,2}; …; f_{i,1,1}(y) + ω_{i,1,2}; ζ_{i,0,2}]  ∈ R^{q̄}
///   ϖ_{i,2} = k̄_{i,2} ζ_{i,0,1} + (∂α_{i,1}/∂y_i) ω_{i,0,2} + (∂α_{i,1}/∂Ψ_{i,1}) Ψ̇_{i,1}
///   (6.58) α_{i,2} = −c_{i,2} z_{i,2} − ¼ z_{i,2} + ϖ_{i,2} − (∂α_{i,1}/∂y_i) Ω̂_i μ_{i,2}
///                    − γ_{i,2} (∂α_{i,1}/∂y_i)(∂α_{i,1}/∂y_i)ᵀ z_{i,2}
///   (6.64) Ω̂̇_{i,j} = τ_{i,1,j} = Λ_{i,j} μ_{i,2} Σ_k (∂α_{i,1,k}/∂y_{i,j}) z_{i,2,k}
///          (Ω̂_{i,j} ∈ R^{q̄} is the j-th row of Ω̂_i ∈ R^{q×q̄})
///   (6.65) ū_i = α_{i,2} − ζ_{i,0,3},  ζ_{i,0,3} := 0 because n_i = 2 (reading N9)
///
/// Derivatives of α_{i,1}: by Eigen AutoDiff (autodiff.hpp), forward mode,
/// with q unit directions in y and one direction along Ψ̇ (the whole
/// controller-state derivative ṡ; α_{i,1} does not depend on the states
/// outside Ψ_{i,1}, so ∂α/∂s ṡ = ∂α/∂Ψ Ψ̇). For m_i = 0, α_{i,1} does not
/// depend on ξ_i, hence not on ū_i: no algebraic loop.
///
/// Variants (docs/thesis-notes.md row 218): GainMode::kFixedSign replaces H_j(β_{i,j}) by a fixed
/// sign s_j (the ablation "Nussbaum replaced by +1": s_j = +1); β_{i,j} is
/// then frozen at its initial value (β̇ = 0).
///
/// Controller state s (FollowerStateLayout): [η_1..η_ρ, ω_0, ω_1..ω_ν, ξ, φ̂,
/// Θ̂_1..Θ̂_q, θ̂_1..θ̂_{q−1}, β_1..β_q, Ω̂_1..Ω̂_q]; 48 entries for the pendulum.
/// Initial state zero (reading N10). Units: those of y (rad) for η, ω_0, ξ;
/// the adaptive estimates are dimensionless or in the units their products
/// need; β dimensionless.
///
/// Numerical failures: derivatives() throws resbed::SolverError naming the
/// agent, the quantity (state name) and t when a derivative is not finite
/// (e.g. e^{β²} overflowing), never returns NaN.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "chapters/ch6/autodiff.hpp"
#include "chapters/ch6/auxiliary_filter.hpp"
#include "chapters/ch6/event_trigger.hpp"
#include "chapters/ch6/k_filters.hpp"
#include "chapters/ch6/output_regressors.hpp"
#include "resbed/cvode_integrator.hpp"  // IntegratorSpec

namespace resbed::ch6 {

enum class GainMode {
  kNussbaum,   ///< α_{i,1,j} = H_j(β_{i,j}) ᾱ_{i,1,j} (6.52)
  kFixedSign,  ///< α_{i,1,j} = s_j ᾱ_{i,1,j} (ablation: a known control direction)
};

struct ContainmentNussbaumParams {
  int rho = 2;                   ///< ρ of Assumption 6.2.3 (auxiliary filter order), >= 2
  double sigma = 1.0;            ///< σ [1/s]
  double lambda = 0.05;          ///< λ_i of the own event rule (6.13)
  Eigen::VectorXd kbar;          ///< k̄_{i,1..n} (K-filters)
  double c1 = 5.0, c2 = 5.0;     ///< c_{i,1}, c_{i,2}
  double gamma1 = 1.0, gamma2 = 1.0;  ///< γ_{i,1}, γ_{i,2}
  Eigen::VectorXd gamma_bar;     ///< γ̄_{i,1..q}
  double g = 5.0;                ///< g_i
  std::vector<Eigen::MatrixXd> Gamma;   ///< Γ_{i,j} ((q−j)×(q−j)), j = 1..q−1
  std::vector<Eigen::MatrixXd> Xi;      ///< Ξ_{i,j} (q̄×q̄), j = 1..q
  std::vector<Eigen::MatrixXd> Lambda;  ///< Λ_{i,j} (q̄×q̄), j = 1..q
  GainMode gain_mode = GainMode::kNussbaum;
  Eigen::VectorXd fixed_sign;    ///< s_j for kFixedSign (q entries, ±1)
  EventTrigger::Mode communication = EventTrigger::Mode::kEvent;
  /// |β_{i,j}| above this ends the run with SolverError (e^{β²} ~ 5e173 at 20).
  double beta_limit = 20.0;
  /// CVODE for the controller state between samples (docs/thesis-notes.md row 220).
  IntegratorSpec integrator{1e-8, 1e-10, 0.0, 100000};

  /// §6.5 for q = 2, ν = 2: k̄ = (2, 1), c = 5, γ = γ̄ = 1, g = 5, Γ_1 = 2,
  /// Ξ = Λ = I_6, σ = 1, λ = 0.05, ρ = 2.
  static ContainmentNussbaumParams thesis_section_6_5();
};

/// Offsets of the blocks of the controller state s.
struct FollowerStateLayout {
  int q = 0, n = 0, nu = 0, rho = 0, qbar = 0;
  int eta = 0, omega0 = 0, omega = 0, xi = 0, phi = 0, Theta = 0, theta = 0, beta = 0, Omega = 0, size = 0;
  FollowerStateLayout() = default;
  FollowerStateLayout(int q, int n, int nu, int rho);
  /// Offset of θ̂_{i,j} (q − j entries), j = 1..q−1.
  int theta_offset(int j) const;
  /// Offset of ω_{i,p} (q n entries), p = 0..ν.
  int omega_offset(int p) const { return p == 0 ? omega0 : omega + (p - 1) * q * n; }
  std::vector<std::string> names() const;
};

/// The held inputs over [t_k, t_{k+1}): y_i(t_k), ū_i(t_k) and the
/// neighbour sums of auxiliary_filter.hpp.
struct FollowerHeldInputs {
  Eigen::VectorXd y, u;
  double degree = 0.0;
  Eigen::VectorXd weighted;
};

/// α_{i,1} with what it is built from (one evaluation).
struct Alpha1Evaluation {
  Eigen::VectorXd alpha, alpha_bar, mu1, z1, gain;  ///< gain: H_j(β_j) or s_j
  Eigen::MatrixXd d_alpha_dy;    ///< ∂α_{i,1}/∂y_i (q×q), row k = α_{i,1,k}
  Eigen::VectorXd d_alpha_dir;   ///< ∂α_{i,1}/∂s · direction (empty without a direction)
};

/// Everything the control law uses at t_k (diagnostics).
struct ControlEvaluation {
  Alpha1Evaluation step1;
  Eigen::VectorXd z2, mu2, varpi2, alpha2, u;
  Eigen::VectorXd state_rate;  ///< ṡ at t_k (the Ψ̇ direction)
};

class ContainmentNussbaumLaw {
 public:
  /// @param agent follower id (messages only)
  /// @pre regressors non-null with order() == 2 (ρ_i = 2, m_i = 0) and
  /// q() <= kMaxDirections − 1; parameter sizes as documented. Violations
  /// throw resbed::Error.
  ContainmentNussbaumLaw(int agent, ContainmentNussbaumParams params, std::shared_ptr<const OutputRegressors> regressors);

  int agent() const { return agent_; }
  int q() const { return layout_.q; }
  const FollowerStateLayout& layout() const { return layout_; }
  const ContainmentNussbaumParams& params() const { return params_; }
  const AuxiliaryFilter& auxiliary_filter() const { return aux_; }
  const KFilters& k_filters() const { return kf_; }
  Eigen::VectorXd initial_state() const { return Eigen::VectorXd::Zero(layout_.size); }

  /// α_{i,1} at (y, s) with ∂α/∂y and, if direction != nullptr, ∂α/∂s · direction (AutoDiff).
  Alpha1Evaluation alpha1(const Eigen::VectorXd& y, const Eigen::VectorXd& s,
                          const Eigen::VectorXd* direction = nullptr) const;
  /// The same without derivatives, in double (for finite-difference checks).
  Eigen::VectorXd alpha1_value(const Eigen::VectorXd& y, const Eigen::VectorXd& s) const;

  /// ṡ = F(t, s; held) (all filters and adaptive laws). Throws SolverError
  /// naming the quantity if an entry is not finite.
  void derivatives(double t, const Eigen::VectorXd& s, const FollowerHeldInputs& held, Eigen::VectorXd& s_dot) const;

  /// ū_i at t_k (6.58), (6.65), with held.u the previous ū (it only enters
  /// ξ̇, on which α_{i,1} does not depend). Throws SolverError if not finite.
  ControlEvaluation control(double t, const Eigen::VectorXd& s, const FollowerHeldInputs& held) const;

  /// The continuous-time closed loop (the sample-free reference): at (y, s)
  /// with the neighbour sums held, ū = α_{i,2} (6.58), (6.65) on y itself and
  /// ṡ with ξ̇ driven by that ū (6.31); the same equations as control() and
  /// derivatives(), without the hold. Throws NonFiniteError if a value is
  /// not finite (recoverable for the integrator).
  struct ClosedLoopRates {
    Eigen::VectorXd u, state_rate;
  };
  void closed_loop(double t, const Eigen::VectorXd& y, const Eigen::VectorXd& s, double degree,
                   const Eigen::VectorXd& weighted, ClosedLoopRates& out) const;
  /// Its exact Jacobian: d_state_rate = ∂ṡ/∂(y, s, weighted) (n x (q + n + q)) and
  /// d_u = ∂ū/∂(y, s, weighted) (q x (q + n + q)), by forward AutoDiff over
  /// the q + n + q inputs, nested over the AutoDiff of α_{i,1} that the law
  /// itself needs (JacScalar, NestedScalar of autodiff.hpp).
  void closed_loop_jacobian(double t, const Eigen::VectorXd& y, const Eigen::VectorXd& s, double degree,
                            const Eigen::VectorXd& weighted, Eigen::MatrixXd& d_state_rate, Eigen::MatrixXd& d_u) const;
  /// Whether closed_loop_jacobian() is available: its q + n + q inputs fit
  /// the stack-allocated AutoDiff scalar (kMaxJacobianDirections; 52 for the
  /// pendulum). Otherwise the reference uses difference quotients.
  bool has_closed_loop_jacobian() const { return 2 * layout_.q + layout_.size <= kMaxJacobianDirections; }

  const OutputRegressors& regressors() const { return *regressors_; }
  const std::vector<std::string>& state_names() const { return names_; }

  /// "agent <i> (containment_nussbaum)".
  std::string who() const;

 private:
  void check_finite(double t, const Eigen::VectorXd& v, const char* what, const std::vector<std::string>* names) const;

  int agent_;
  ContainmentNussbaumParams params_;
  std::shared_ptr<const OutputRegressors> regressors_;
  FollowerStateLayout layout_;
  AuxiliaryFilter aux_;
  KFilters kf_;
  std::vector<std::string> names_;
};

}  // namespace resbed::ch6
