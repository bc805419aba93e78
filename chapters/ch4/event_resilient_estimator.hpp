/// @file event_resilient_estimator.hpp
/// Chapter 4's event-based resilient distributed estimator of one agent i
/// (thesis §4.3-4.4), on the plant x' = A x + B d + F f(t), d' = S d + gamma,
/// y_i = C_i x + D_i d:
///
///   (4.17) xhat_i' = A xhat_i + K_i delta_i + M_i xi*_i + B dhat_i + F v_i
///          dhat_i' = S dhat_i + G_i delta_i + J_i xi*_i
///   (4.18) delta_i = y_i - C_i xhat_i - D_i dhat_i
///   (4.21) v_i = c * epshat_i^2 phi^2 / sqrt(|W_i delta_i|^2 epshat_i^2 phi^2 + eps_i) * W_i delta_i
///   (4.22) epshat_i' = -a1 epshat_i + 2 a2 phi(t) |W_i delta_i|
///   (4.4)  s_i = xhat_i + B dhat_i            (the transmitted signal, n_x entries)
///   (4.5)  sbar_i = s_i(t_i,k) on [t_i,k, t_i,k+1)   (value at the last event)
///   (4.6)  mu_i = s_i - sbar_i
///   (4.8)  varpi_i' = -rho varpi_i - q ||mu_i||^2 + varsigma
///   (4.7)  next event: the first step with ||mu_i||^2 >= varpi_i while the
///          last event was delivered; t_i,k + sigma while it was blocked (DoS)
///   (4.13) s*_j: the last value delivered from neighbour j (held); s*_i: the
///          own last value known delivered (a blocked transmission reverts it;
///          before any delivery the initial s_i(t_0) stands in)
///   (4.16) xi*_i = sum_j a_ij (s*_i - s*_j)
///
/// with c = EventResilientSpec::compensation_sign (-1 as printed in (4.21);
/// docs/thesis-notes.md explains why the proof needs +1).
///
/// Sampled data. The shell delivers y_i and the neighbours' values at the
/// lockstep instants t_k = k h. Over [t_k, t_{k+1}) y_i, xi*_i and sbar_i are
/// held, and the nonlinear ODE of w = [xhat; dhat; epshat; varpi] is
/// integrated with CVODE (BDF, restarted at every t_k because the held inputs
/// jump there). Events are decided at the instants t_k (so an inter-event
/// time is a whole number of steps; one step means "would fire continuously").
/// Before the first measurement there is no local innovation (delta = 0);
/// neighbour j enters xi* once its first value arrived; the very first
/// transmission is made after the first step (t_i,0 = t_1), so that every
/// neighbour gets a value.
///
/// DoS. The agent does not know the attack schedule: a transmission whose
/// acknowledgements did not all come back (transmission_outcome) marks the
/// event as blocked (t_i,k in Phi), which switches the agent to the fixed
/// interval sigma until a transmission is acknowledged again.
///
/// Ablations: disturbance_observer = false keeps dhat = 0 (G, J unused);
/// compensation "none" keeps v = 0 and epshat constant; compensation
/// "oracle" sets v = f(t) from the scenario (a diagnostic: the real signal,
/// which no real agent has). trigger "periodic" transmits in every step.
/// Units: t in s; every gain in the units that make (4.17) consistent.
#pragma once

#include <Eigen/Dense>
#include <map>
#include <optional>
#include <vector>

#include "chapters/ch4/event_resilient_spec.hpp"
#include "plant/linear_exosystem/linear_exosystem_spec.hpp"
#include "resbed/ode_system.hpp"
#include "resbed/sampled_agent.hpp"
#include "resbed/time_expression.hpp"

namespace resbed {

class EventResilientEstimator final : public SampledAgent {
 public:
  /// @param plant  plant model (A, B, S, F with one column, agent i's sensor C_i, D_i)
  /// @param spec   gains and parameters (shapes validated by the scenario loader; checked again here)
  /// @param setup  agent id i, in-neighbours j -> a_ij > 0, sensor channels, sample period h > 0 [s]
  EventResilientEstimator(const LinearExosystemSpec& plant, const EventResilientSpec& spec, const AgentSetup& setup);

  void advance(uint32_t k) override;
  std::optional<Eigen::VectorXd> transmission(uint32_t k) override;

  /// [xhat_i; dhat_i] at the current instant.
  const Eigen::VectorXd& record() const override { return z_; }
  const Eigen::VectorXd& estimate() const { return z_; }
  /// eps_hat, varpi (threshold of mu_sq), mu_sq, event (1 at an event instant), dos_mode, v.
  std::vector<InternalColumn> internal_columns() const override;
  Eigen::VectorXd internals() const override;
  /// epsilon_hat_final, events_in_event_mode, events_in_dos_mode,
  /// min_inter_event_event_mode_s, dos_mode_entries.
  nlohmann::json final_stats() const override;

  double eps_hat() const { return w_(nx_ + nd_); }
  double varpi() const { return w_(nx_ + nd_ + 1); }
  bool dos_mode() const { return dos_mode_; }
  /// s_i = xhat_i + B dhat_i now.
  Eigen::VectorXd signal() const;
  /// mu_i = s_i - sbar_i now.
  Eigen::VectorXd mu() const { return signal() - s_bar_; }
  /// xi*_i with the values held now.
  Eigen::VectorXd xi_star() const;
  /// v_i(t) at the current state and held measurement.
  double compensation(double t) const;
  /// dw/dt of the ODE at (t, w) with the inputs held now (for tests).
  Eigen::VectorXd derivative(double t, const Eigen::VectorXd& w) const;
  /// derivative() with xi*_i given (it is held over a step) and written into
  /// wdot (resized to w.size()); allocation-free once the scratch is sized.
  /// Bit-identical to derivative(): the same Eigen expressions, evaluated
  /// into preallocated vectors instead of temporaries.
  void derivative_into(double t, const Eigen::VectorXd& w, const Eigen::VectorXd& xi, Eigen::VectorXd& wdot) const;
  const Eigen::VectorXd& ode_state() const { return w_; }

 private:
  class Dynamics;  // the OdeSystem adapter with the held inputs

  /// (4.13): an acknowledged transmission is known delivered; a blocked one switches to sigma.
  void on_outcome(const TransmissionOutcome& outcome) override;
  double phi(double t) const { return phi_(t); }
  double v_of(double t, double wd, double eps_hat) const;
  void sync_estimate();

  /// The temporaries of derivative_into(), kept so that CVODE's right-hand
  /// side calls (tens per step) allocate nothing.
  struct Scratch {
    Eigen::VectorXd delta, wd, Axh, Kdelta, Mxi, Bdh, mu, disturbance;
  };

  int nx_ = 0, nd_ = 0, m_ = 0;
  EventResilientSpec spec_;
  Eigen::MatrixXd A_, B_, S_, F_, C_, D_;
  TimeExpression phi_;
  std::optional<TimeExpression> oracle_;
  Eigen::VectorXd w_, z_;
  double t_ = 0.0;
  Eigen::VectorXd xi_held_;  ///< xi*_i over the step being integrated (advance())
  mutable Scratch scratch_;
  // Event-based communication state.
  Eigen::VectorXd s_bar_;                          ///< (4.5)
  std::optional<Eigen::VectorXd> last_delivered_;  ///< own value last known delivered (initially s(t_0))
  std::map<uint32_t, Eigen::VectorXd> outstanding_;  ///< sent step -> value, outcome unknown
  Eigen::VectorXd s_star_own_;                     ///< (4.13), own entry
  bool dos_mode_ = false;
  bool adaptive_ = false;  ///< spec_.compensation == kAdaptive, decided once
  int64_t last_event_index_ = -1;  ///< step index of the instant of the last event
  int64_t sigma_steps_ = 1;
  // Statistics.
  uint64_t events_event_mode_ = 0, events_dos_mode_ = 0, dos_mode_entries_ = 0;
  int64_t min_event_mode_interval_ = -1;
};

}  // namespace resbed
