/// @file sampled_agent.hpp
/// The shared part of every sampled-data agent algorithm: the held
/// measurement channels (zero-order hold, held-channels.hpp), the neighbour
/// table (a_ij and the last value delivered from each in-neighbour, shape
/// checked), the nominal actuation of the declared channels, and the
/// integration of a nonlinear filter between sample instants with CVODE.
/// A derived algorithm holds only its equations:
///
///   class MyAgent final : public SampledAgent {
///     void on_sample(uint32_t k, double t) override;  // decisions of t_k, u_k
///     void advance(uint32_t k) override;               // t_k -> t_{k+1}
///     std::optional<Eigen::VectorXd> transmission(uint32_t k) override;
///     const Eigen::VectorXd& record() const override;
///   };
///
/// update() files the deliveries in this order: measurements, neighbour
/// values, then on_outcome() for every transmission outcome, then
/// on_sample(k, t_k). Terms whose value was never delivered are absent: a
/// neighbour is active once its first value arrived; the measurement is
/// available once every channel was delivered at least once.
#pragma once

#include <Eigen/Dense>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "resbed/agent_algorithm.hpp"
#include "resbed/agent_setup.hpp"
#include "resbed/cvode_integrator.hpp"
#include "resbed/held_channels.hpp"
#include "resbed/ode_system.hpp"

namespace resbed {

class SampledAgent : public AgentAlgorithm {
 public:
  void update(const StepInputs& inputs) final;
  /// The nominal values of the declared channels the derived class does not drive.
  std::vector<ActuationOutput> actuation() const override;

 protected:
  /// @param message_size  entries of a neighbour value (checked on receipt); -1: any
  /// @param who           name in error messages, e.g. "luenberger estimator of agent 3"
  SampledAgent(const AgentSetup& setup, int message_size, std::string who);

  /// An own transmission's outcome (before on_sample()).
  virtual void on_outcome(const TransmissionOutcome& outcome) { (void)outcome; }
  /// The decisions of t_k, after every delivery of step k is filed.
  virtual void on_sample(uint32_t k, double t) {
    (void)k;
    (void)t;
  }
  /// u_k of the channels this algorithm drives (default: none; the others get
  /// their nominal value). @pre channel among the declared actuation channels.
  virtual std::vector<ActuationOutput> driven_actuation() const { return {}; }

  struct Neighbour {
    double a = 0.0;                       ///< a_ij > 0
    std::optional<Eigen::VectorXd> value; ///< last value delivered, if any
    bool delivered_now = false;           ///< `value` was delivered in the current step
  };
  /// In-neighbours by ascending id.
  const std::map<int, Neighbour>& neighbours() const { return neighbours_; }
  /// Every channel of the own sensor has been delivered at least once.
  bool has_measurement() const { return channels_.complete(); }
  /// The held measurement y_i (stacked channels). @pre has_measurement().
  const Eigen::VectorXd& measurement() const { return channels_.stacked(); }
  const HeldChannels& channels() const { return channels_; }
  /// m_i (0 without a sensor).
  int measurement_size() const { return channels_.total_size(); }

  int id() const { return id_; }
  double h() const { return h_; }  ///< the sample period [s]
  const std::string& who() const { return who_; }
  /// Throws resbed::Error("<who>: <what>") unless `ok`.
  void require(bool ok, const std::string& what) const;

  /// Integrates `ode` from t0 to t1 starting at `state` (CVODE, restarted at
  /// t0 because the held inputs jump at sample instants) and writes the result
  /// into `state`. Throws SolverError naming the agent if the result is not
  /// finite. @pre use_cvode() was called with state.size() entries.
  void integrate(const OdeSystem& ode, double t0, double t1, Eigen::VectorXd& state);
  /// Sets up the CVODE integrator used by integrate().
  void use_cvode(int size, const IntegratorSpec& spec);

 private:
  int id_ = 0;
  double h_ = 0.0;
  int message_size_ = -1;
  std::string who_;
  HeldChannels channels_;
  std::map<int, Neighbour> neighbours_;
  std::vector<ActuationSpec> actuations_;
  std::unique_ptr<CvodeIntegrator> cvode_;
};

}  // namespace resbed
