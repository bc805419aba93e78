/// @file containment_nussbaum_follower.hpp
/// Follower i of thesis chapter 6 as a sampled-data agent: the equations of
/// ContainmentNussbaumLaw, the own event rule (6.13)-(6.14) and CVODE between
/// the sample instants. What a thin lockstep adapter drives, per step k:
///
///   sample(t_k, y_i(t_k), deliveries)  files the held measurement (its own
///       angles) and the neighbours' ψ_j delivered at t_k, decides whether t_k
///       is an event of ψ_i (6.13) and computes ū_i(t_k) (6.65);
///   actuation()      ū_i(t_k), to be held by the plant on [t_k, t_{k+1});
///   transmission()   ψ_i(t_k) if t_k was an event, to be sent to the
///       out-neighbours (delivered one step later in lockstep);
///   advance(t_{k+1}) integrates the controller state from t_k to t_{k+1}
///       with y_i(t_k), ū_i(t_k) and the neighbours' last ψ_j held
///       (IntervalIntegrator: an explicit Runge-Kutta method, one or two steps
///       per interval, and CVODE's BDF at orders 1-2 for an interval that is
///       stiff; restarted at every t_k because the held inputs jump);
///   record(), diagnostics()  what to trace at t_k.
///
/// The agent sees only its own output, its own command and what its
/// in-neighbours transmitted; never the plant state, the faults (6.3) or the
/// leaders' trajectories. A neighbour enters Σ_j a_ij Δ_{i,j} once its first
/// value has arrived (docs/thesis-notes.md row 206).
///
/// Failures: a non-finite derivative or control, |β_{i,j}| above
/// params.beta_limit, or a CVODE failure throw resbed::SolverError whose
/// message names the agent, t, the quantity and the current β_i.
#pragma once

#include <Eigen/Dense>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "chapters/ch6/containment_nussbaum_law.hpp"
#include "chapters/ch6/event_trigger.hpp"
#include "resbed/interval_integrator.hpp"

namespace resbed::ch6 {

/// ψ_j(t_{j,p}) as delivered from agent `from`.
struct NeighbourPsi {
  int from = 0;
  Eigen::VectorXd psi;
};

/// One follower's per-step diagnostics at t_k.
struct FollowerDiagnostics {
  double t = 0.0;
  Eigen::VectorXd eta1, psi, psi_rate, z1, z2, beta, gain, u;
  double phi_hat = 0.0;
  double alpha_gradient = 0.0;  ///< ||∂α_{i,1}/∂y_i|| (spectral norm)
  double step2_rate = 0.0;      ///< c_{i,2} + ¼ + γ_{i,2} ||∂α_{i,1}/∂y_i||² [1/s]: the z_{i,2} loop's rate
  bool event = false;
  double gap = 0.0;  ///< ||ψ̄_i(t_k)|| before the decision
};

class ContainmentNussbaumFollower {
 public:
  /// @param in_neighbours a_ij > 0 for every in-neighbour j (agent ids)
  /// @pre as ContainmentNussbaumLaw; weights positive (throws resbed::Error).
  ContainmentNussbaumFollower(int agent, ContainmentNussbaumParams params,
                              std::shared_ptr<const OutputRegressors> regressors, std::map<int, double> in_neighbours);

  int agent() const { return law_.agent(); }
  const ContainmentNussbaumLaw& law() const { return law_; }

  /// Step k at t = t_k (see the file comment). @pre t == time(), y.size() == q;
  /// every delivery from an in-neighbour with q entries (throws resbed::Error).
  void sample(double t, const Eigen::VectorXd& y, const std::vector<NeighbourPsi>& deliveries);
  const Eigen::VectorXd& actuation() const { return u_; }
  std::optional<Eigen::VectorXd> transmission() const;
  /// Integrates to t_next > time(). @pre sample() was called at time().
  void advance(double t_next);

  /// Adopts s as the state at t_next, integrated outside (the harness's
  /// continuous-control reference, where plant and controller form one ODE).
  /// @pre sample() was called at time(), t_next > time(), s finite of the right size.
  void adopt_state(double t_next, const Eigen::VectorXd& s);
  /// The inputs held over [t_k, t_{k+1}) since the last sample().
  const FollowerHeldInputs& held_inputs() const { return held_; }

  double time() const { return t_; }
  const Eigen::VectorXd& state() const { return s_; }
  const EventTrigger& trigger() const { return trigger_; }
  const FollowerDiagnostics& diagnostics() const { return diag_; }
  /// [η_{i,1}, z_{i,1}, ū_i, β_i, ψ_i, event] at the last sample (5q + 1 entries).
  const Eigen::VectorXd& record() const { return record_; }
  std::vector<std::string> record_names() const;
  /// The last control evaluation (all terms of (6.58)).
  const ControlEvaluation& last_control() const { return control_; }

 private:
  [[noreturn]] void fail(const std::string& what) const;
  void check_state(double t) const;

  ContainmentNussbaumLaw law_;
  std::map<int, double> weights_;
  std::map<int, Eigen::VectorXd> latest_;  ///< ψ_j(t_{j,p}) per in-neighbour heard from
  EventTrigger trigger_;
  IntervalIntegrator integrator_;
  double t_ = 0.0;
  bool sampled_ = false;
  Eigen::VectorXd s_, u_;
  FollowerHeldInputs held_;
  ControlEvaluation control_;
  FollowerDiagnostics diag_;
  Eigen::VectorXd record_;
};

}  // namespace resbed::ch6
