/// @file continuous_law.hpp
/// An agent's continuous-time law, for the sample-free reference run
/// (`resbed reference`, reference_loop.hpp): the equations the agent's
/// sampled-data algorithm (agent_algorithm.hpp) implements, without the
/// hold. An agent kind opts in by registering a factory for one
/// (AgentKind::continuous in registry.hpp). Pure: no clock, no I/O.
///
/// The law owns continuous state s (integrated by the reference, as part of
/// one ODE with the plant and every other agent) and discrete state (modes,
/// the value it last transmitted) that changes only at events:
///
///   ṡ = F(t, s, y, m),   u = G(t, s, y, m)
///
/// y: the own sensor's channels stacked (after any sensor attack), m: the
/// in-neighbours' values as the agent holds them (what they transmitted at
/// their last event, or their live message under continuous communication),
/// u: the actuation of the channels it drives. Events are the zero
/// crossings of its root functions g(t, s, y, m), located by the
/// integrator; on_event() then makes the decisions of that instant (the
/// event-triggered transmission rule, a switch of mode). What the agent
/// sees is what a real agent could: never the plant state, the faults or
/// the attack schedule.
///
/// Per run the reference calls: initial_state(); on_event(initial = true) at
/// t = 0; then, between events, evaluate() (and jacobian()) at any trial
/// point, roots() to locate events, on_event() at each located event,
/// observe() after every internal step, sample() at every recorded sample
/// instant t_k = k h (so the traces have the rows `resbed run` writes);
/// final_stats() at the end.
#pragma once

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "resbed/agent_algorithm.hpp"  // ActuationOutput, InternalColumn

namespace resbed {

/// One in-neighbour's value as the agent holds it.
struct HeldNeighbour {
  int from = 0;
  Eigen::VectorXd value;  ///< empty: nothing received yet
};

/// What a law sees at time t.
struct LawInputs {
  double t = 0.0;
  const Eigen::VectorXd* y = nullptr;                  ///< own sensor, stacked (nullptr: no sensor)
  const std::vector<HeldNeighbour>* neighbours = nullptr;  ///< in-neighbours, ascending ids
};

/// ṡ and u at one point.
struct LawRates {
  Eigen::VectorXd state_rate;               ///< ṡ, state_size() entries
  std::vector<ActuationOutput> actuation;   ///< u of the driven channels, ascending channel
};

/// The exact derivatives of LawRates at one point. The columns are the
/// inputs stacked as [y; s; m_1; ...; m_k] (k = the in-neighbours that hold
/// a value, in the order of LawInputs::neighbours; a neighbour without a
/// value has no columns).
struct LawJacobian {
  Eigen::MatrixXd state_rate;  ///< ∂ṡ/∂(y, s, m)
  Eigen::MatrixXd actuation;   ///< ∂u/∂(y, s, m), rows: the driven channels' entries stacked in order
};

/// How the agent's value reaches its out-neighbours.
enum class LawCommunication {
  kNone,        ///< it transmits nothing
  kEvents,      ///< at the events its on_event() decides (and at t = 0 if it says so)
  kContinuous,  ///< always: the out-neighbours read message(t, s) live
};

/// What the reference tells sample() about the interval since the last sample.
struct SampleContext {
  long k = 0;                    ///< the sample index (t = k h)
  int transmissions_since_last = 0;  ///< own transmissions in (t_{k−1}, t_k] (at k = 0: at t = 0)
};

class ContinuousLaw {
 public:
  virtual ~ContinuousLaw() = default;

  /// Dimension of s (>= 0) and names of its entries (for messages).
  virtual int state_size() const = 0;
  virtual std::vector<std::string> state_names() const = 0;
  virtual Eigen::VectorXd initial_state() const = 0;

  /// ṡ and u. May throw NonFiniteError (a recoverable failure at a trial point).
  virtual void evaluate(const LawInputs& in, const Eigen::VectorXd& s, LawRates& out) const = 0;
  /// Whether jacobian() is implemented (else the reference uses difference quotients).
  virtual bool has_jacobian() const { return false; }
  virtual void jacobian(const LawInputs& in, const Eigen::VectorXd& s, LawJacobian& out) const {
    (void)in;
    (void)s;
    (void)out;
  }

  virtual LawCommunication communication() const { return LawCommunication::kNone; }
  /// The value it transmits, as a function of its state (size message_size()).
  virtual int message_size() const { return 0; }
  virtual Eigen::VectorXd message(double t, const Eigen::VectorXd& s) const {
    (void)t;
    (void)s;
    return {};
  }
  /// ∂message/∂s (message_size() x state_size()), for kContinuous.
  virtual Eigen::MatrixXd message_jacobian(double t, const Eigen::VectorXd& s) const {
    (void)t;
    return Eigen::MatrixXd::Zero(message_size(), s.size());
  }

  /// Root functions whose zero crossings are this law's events (0: none).
  virtual int root_count() const { return 0; }
  virtual void roots(const LawInputs& in, const Eigen::VectorXd& s, Eigen::Ref<Eigen::VectorXd> g) const {
    (void)in;
    (void)s;
    (void)g;
  }
  /// The decisions of an event instant: at t = 0 (initial = true, fired
  /// empty), and whenever some of its root functions crossed zero (fired:
  /// their directions, +1 rising, −1 falling, 0 not this one). May change
  /// the discrete state and s. Returns whether it transmits message(t, s) now.
  virtual bool on_event(const LawInputs& in, Eigen::VectorXd& s, const std::vector<int>& fired, bool initial) = 0;

  /// After every internal step of the integrator (extremes over the run).
  virtual void observe(const LawInputs& in, const Eigen::VectorXd& s) {
    (void)in;
    (void)s;
  }
  /// At a recorded sample instant: computes record() and internals().
  virtual void sample(const LawInputs& in, const Eigen::VectorXd& s, const SampleContext& context) = 0;
  /// The recorded vector: the same entries as the kind's sampled algorithm
  /// records (traces/estimate_agent_<i>.csv).
  virtual const Eigen::VectorXd& record() const = 0;
  virtual std::vector<InternalColumn> internal_columns() const { return {}; }
  virtual Eigen::VectorXd internals() const { return {}; }

  /// Final figures merged into stats/agent-<i>.json (the same keys as the
  /// sampled algorithm's final_stats() where they mean the same thing).
  virtual nlohmann::json final_stats() const { return nlohmann::json::object(); }
};

}  // namespace resbed
