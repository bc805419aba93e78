/// @file plant_simulator.hpp
/// Sampled-data simulation of a PlantModel: between sample instants the
/// input u_k and the noise w_k are held, and x' = f(t, x, u_k, w_k) is
/// integrated by CVODE exactly up to the next instant. Pure: no clock, no I/O.
#pragma once

#include <Eigen/Dense>
#include <exception>
#include <memory>
#include <optional>

#include "resbed/plant_model.hpp"
#include "resbed/cvode_integrator.hpp"
#include "resbed/integrator_spec.hpp"
#include "plant/plant_stepper.hpp"

namespace resbed {

/// Owns the plant state (t, x); the model is shared and const.
class PlantSimulator final : public PlantStepper {
 public:
  /// Starts at (t0, model->initial_state()).
  /// @pre model != nullptr (throws resbed::Error).
  PlantSimulator(std::shared_ptr<const PlantModel> model, const IntegratorSpec& integrator,
                 double t0 = 0.0);

  /// Restarts at (t0, x0). @pre x0.size() == state_size.
  void reset(double t0, const Eigen::VectorXd& x0);

  /// Integrates over [time(), t_next] with u and w held constant, so that
  /// afterwards time() == t_next exactly.
  /// If (u, w) differ from the previous interval's, f is discontinuous at
  /// time(): CVODE is then restarted there (CVodeReInit at (time(), state()),
  /// order 1), because a BDF history that spans the jump makes the local
  /// error test fail repeatedly at tight tolerances. With unchanged inputs
  /// the integration continues without re-initialisation.
  /// @pre t_next >= time(), u.size() == input_size(), w.size() == noise_size()
  ///      (throws resbed::Error); integration failures throw SolverError.
  ///
  /// After speculate(): if (t_next, u, w) are the guessed interval bit for
  /// bit, its result is taken without integrating again; otherwise CVODE is
  /// restarted at (time(), state()), which is what the interval would have
  /// done anyway (see speculate()), and integrates as above. Either way the
  /// result is the one advance() without speculate() gives, bit for bit.
  void advance(double t_next, const Eigen::VectorXd& u, const Eigen::VectorXd& w) override;

  /// Integrates the next interval [time(), t_next] ahead of its input, on
  /// the guess that u stays what it was over the last interval, with w the
  /// noise of that interval (known ahead), and keeps the result aside:
  /// time(), state() and measure() do not change. The next advance() takes
  /// the result if the guess was right bit for bit.
  ///
  /// It speculates only where w differs from the last interval's, so that
  /// the guessed interval restarts CVODE at (time(), state()), and returns
  /// false (doing nothing) otherwise, or when no interval has been
  /// integrated since the last reset() (no last u). A restarted integration
  /// depends on (t, x, u, w) only, so a wrong guess on u costs the work and
  /// nothing else: the actual interval restarts at the same point. A
  /// speculative integration that fails is not reported here; the advance()
  /// of the same interval reports it.
  /// @pre t_next > time(), w.size() == noise_size(), no interval speculated
  ///      already (throws resbed::Error); the advance() that follows must
  ///      have this w (else it throws resbed::Error where the interval
  ///      cannot be reproduced).
  bool speculate(double t_next, const Eigen::VectorXd& w) override;
  /// Whether a speculated interval waits for its advance().
  bool speculating() const override { return speculation_.has_value(); }
  /// Whether a speculated interval waits and its integration succeeded.
  bool speculation_ready() const override { return speculation_ && !speculation_->failure; }
  /// y_{sensor,channel} at the end of the speculated interval: exactly what
  /// measure() gives after the advance() that takes the speculation.
  /// @pre speculation_ready() (throws resbed::Error).
  Eigen::VectorXd measure_speculated(int sensor, int channel) const override;

  const Eigen::VectorXd& state() const override { return x_; }
  double time() const override { return t_; }
  /// y_{sensor,channel} at (time(), state()).
  Eigen::VectorXd measure(int sensor, int channel) const override;

  const PlantModel& model() const { return *model_; }

 private:
  std::shared_ptr<const PlantModel> model_;
  CvodeIntegrator integrator_;
  double t_ = 0.0;
  Eigen::VectorXd x_;
  bool fresh_ = true;        ///< no interval integrated since the last (re)start
  Eigen::VectorXd u_, w_;    ///< inputs of the last interval
  /// A speculated interval: u_ held (speculation leaves it as it was), this
  /// w; CVODE has integrated it.
  struct Speculation {
    double t_next;
    Eigen::VectorXd w, x_next;     ///< the guessed noise and the result
    Eigen::VectorXd last_w;        ///< w of the interval before it
    std::exception_ptr failure;    ///< set when the speculative integration failed
  };
  std::optional<Speculation> speculation_;

  /// Integrates [t_, t_next] with (u, w) from (t_, x_) into x_out, restarting
  /// CVODE first where the inputs changed; sets u_, w_, fresh_.
  void integrate(double t_next, const Eigen::VectorXd& u, const Eigen::VectorXd& w, Eigen::VectorXd& x_out);
};

}  // namespace resbed
