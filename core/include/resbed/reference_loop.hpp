/// @file reference_loop.hpp
/// The sample-free reference of a scenario: the plant, every agent's
/// continuous-time law (continuous_law.hpp) and the attacks' continuous forms
/// (continuous_attack.hpp) as ONE hybrid ODE in one process, with no network
/// and no hold, integrated by a SteppingIntegrator (stepping_integrator.hpp:
/// CVODE's BDF at A-stable orders or an L-stable ARKODE DIRK; exact Jacobian,
/// events located by root finding; a step size that collapses below a few ulps
/// of t for 50 steps, as near a finite-time escape, is a SolverError naming the
/// largest entry of z):
///
///   z = [x; s_1; …; s_N]
///   y_i   = A_y,i(t) ⊙ h_i(t, x) + b_y,i(t)         (sensor attacks, per channel)
///   m_j   = what agent j last transmitted (events), or A ⊙ message_j(t, s_j) + b (continuous)
///   ṡ_i, u_i = law_i(t, s_i, y_i, m_{in-neighbours of i})
///   u     = per input channel: the driving agent's u (its nominal if it drives none),
///           then A_u,c(t) ⊙ u_c + b_u,c(t)          (actuator faults, injections)
///   ẋ    = f(t, x, u, w_k)                          (w_k: the plant's noise, held on [t_k, t_{k+1}))
///
/// Discontinuities are integrated up to and restarted from: attack window
/// boundaries, the noise instants t_k (only if the plant has noise), and
/// events. Which attacks are active, and w, are fixed per interval between
/// two such instants (the value at the interval's start: windows are
/// half-open [start, end)), so that no stage of a step sees the next
/// interval's right-hand side. Events: at t = 0 every law's on_event(initial)
/// runs; then the zero crossings of the laws' root functions are located and
/// the laws decide (on_event) with the inputs just before the instant;
/// transmissions are delivered at once (through the estimate links' attacks).
///
/// Recording: at t_k = k h (k = 0..K, K h = duration) the state is the
/// integrator's dense-output interpolant; the laws' sample() and the
/// observer's on_sample() run there. observe() runs after every internal
/// step (extremes between samples). Pure: no clock, no I/O; the observer
/// writes files.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "resbed/stepping_integrator.hpp"
#include "resbed/continuous_attack.hpp"
#include "resbed/continuous_law.hpp"
#include "resbed/plant_model.hpp"
#include "resbed/scenario.hpp"  // ActuationSpec

namespace resbed {

/// One agent of the reference.
struct ReferenceAgent {
  int id = 0;
  std::unique_ptr<ContinuousLaw> law;
  std::vector<int> in_neighbours;      ///< ascending
  std::vector<int> out_neighbours;     ///< ascending
  std::vector<ActuationSpec> actuations;
};

/// What the observer sees of one agent at a sample instant.
struct ReferenceAgentSample {
  int id = 0;
  Eigen::VectorXd y;  ///< own sensor (stacked channels, after attacks); empty without one
  const ContinuousLaw* law = nullptr;  ///< record() / internals() of this sample
};

/// One transmission over one estimate link.
struct ReferenceTransmission {
  double t = 0.0;
  int from = 0, to = 0;
  bool delivered = true;
  std::string attack;     ///< the attack that dropped or altered it ("" if none)
  bool altered = false;
  Eigen::VectorXd sent, received;
};

class ReferenceObserver {
 public:
  virtual ~ReferenceObserver() = default;
  /// At t_k: the plant state, and every agent (ascending ids).
  virtual void on_sample(long k, double t, const Eigen::VectorXd& x, const std::vector<ReferenceAgentSample>& agents) = 0;
  virtual void on_transmission(const ReferenceTransmission& transmission) { (void)transmission; }
  /// After every internal step of the integrator (progress inside a
  /// transient): the time reached, the step just taken, the counters so far,
  /// the whole state z = [x; s_1; ...; s_N].
  virtual void on_step(double t, double h, const IntegratorStatistics& statistics, const Eigen::VectorXd& z) {
    (void)t, (void)h, (void)statistics, (void)z;
  }
  /// When the active set of an attack changes (at a window boundary).
  virtual void on_attack_switch(double t, const ContinuousAttack& attack, bool active) {
    (void)t, (void)attack, (void)active;
  }
};

struct ReferenceSetup {
  std::shared_ptr<const PlantModel> plant;
  std::vector<int> input_channel_sizes;       ///< the plant's actuation channels (PlantDescriptor), in order
  /// w_k held on [t_k, t_{k+1}); nullptr or empty for a plant without noise.
  std::function<Eigen::VectorXd(long k)> noise;
  std::vector<ReferenceAgent> agents;         ///< ascending ids 1..N
  std::vector<std::unique_ptr<ContinuousAttack>> attacks;  ///< in declaration order
  double step = 1e-3;      ///< h: the sample instants that are recorded
  long steps = 0;          ///< K: samples k = 0..K (t_K = duration)
  int record_every = 1;    ///< record every n-th sample (and the last)
  SteppingIntegratorSpec integrator;
};

struct ReferenceOutcome {
  bool completed = false;
  std::string failure;        ///< empty if completed
  long samples_recorded = 0;  ///< sample instants reached (0..k_last: k_last + 1)
  double t_end = 0.0;         ///< the time the integration reached
  IntegratorStatistics integrator;
  long events = 0;            ///< located events (root returns) handled
};

/// Runs the reference. Failures of the integration (SolverError, NonFiniteError,
/// a law's Error) end it early: completed = false, failure names the agent
/// where the law's message does, t and what failed; the samples up to the
/// last instant reached have been observed.
/// @pre agents' ids 1..N ascending; every law non-null; input channels
///      driven by at most one agent (throws resbed::Error otherwise).
/// The setup's laws keep their state afterwards (final_stats()).
ReferenceOutcome run_reference(ReferenceSetup& setup, ReferenceObserver& observer);

}  // namespace resbed
