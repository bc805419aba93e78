/// @file plant_simulator.hpp
/// Sampled-data simulation of a PlantModel: between sample instants the
/// input u_k and the noise w_k are held, and x' = f(t, x, u_k, w_k) is
/// integrated by CVODE exactly up to the next instant. Pure: no clock, no I/O.
#pragma once

#include <Eigen/Dense>
#include <memory>

#include "resbed/plant_model.hpp"
#include "resbed/cvode_integrator.hpp"
#include "resbed/integrator_spec.hpp"

namespace resbed {

/// Owns the plant state (t, x); the model is shared and const.
class PlantSimulator {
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
  void advance(double t_next, const Eigen::VectorXd& u, const Eigen::VectorXd& w);

  const Eigen::VectorXd& state() const { return x_; }
  double time() const { return t_; }
  /// y_{sensor,channel} at (time(), state()).
  Eigen::VectorXd measure(int sensor, int channel) const;

  const PlantModel& model() const { return *model_; }

 private:
  std::shared_ptr<const PlantModel> model_;
  CvodeIntegrator integrator_;
  double t_ = 0.0;
  Eigen::VectorXd x_;
  bool fresh_ = true;        ///< no interval integrated since the last (re)start
  Eigen::VectorXd u_, w_;    ///< inputs of the last interval
};

}  // namespace resbed
