/// @file integrator_spec.hpp
/// CVODE settings, shared by the plant and by agents that integrate stiff
/// or nonlinear filters between sample instants (cvode_integrator.hpp).
#pragma once

namespace resbed {

/// CVODE tolerances and limits (scenario key `integrator:`).
struct IntegratorSpec {
  double rtol = 1e-8;              ///< scalar relative tolerance
  double atol = 1e-10;             ///< scalar absolute tolerance
  double max_internal_step = 0.0;  ///< [s]; 0: CVODE default (unbounded)
  int max_num_steps = 100000;      ///< internal steps per sample interval
};

}  // namespace resbed
