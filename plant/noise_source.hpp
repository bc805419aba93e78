/// @file noise_source.hpp
/// The process noise w_k (gamma of (4.1)-(4.3)), drawn once per sample
/// interval from a seeded Rng and held on [t_k, t_{k+1}).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>

#include "resbed/rng.hpp"
#include "resbed/plant_descriptor.hpp"

namespace resbed {

/// Draws w in R^n according to a NoiseSpec:
///  - kNone:        w = 0 (the Rng is not advanced);
///  - kUniformBall: w uniform in the closed ball ||w||^2 <= bound_sq:
///                  direction v = g / ||g|| with g ~ N(0, I_n) (n normals),
///                  radius r = R u^(1/n), R = sqrt(bound_sq), u = uniform01().
///                  Each draw consumes exactly 2n + 1 Rng outputs
///                  (g = 0, probability ~0, is redrawn).
/// Deterministic: the sequence depends only on (spec, n, seed).
class NoiseSource {
 public:
  /// @pre n >= 0; bound_sq >= 0 finite.
  ///      Violations throw resbed::Error.
  NoiseSource(const NoiseSpec& spec, int n, uint64_t seed);

  /// The next w (size n).
  Eigen::VectorXd draw();

  int size() const { return n_; }

 private:
  NoiseSpec::Kind kind_ = NoiseSpec::Kind::kNone;
  int n_ = 0;
  double radius_ = 0.0;
  Rng rng_;
};

}  // namespace resbed
