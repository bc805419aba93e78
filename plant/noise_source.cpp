/// @file noise_source.cpp
#include "plant/noise_source.hpp"

#include <cmath>

#include "resbed/errors.hpp"

namespace resbed {

NoiseSource::NoiseSource(const NoiseSpec& spec, int n, uint64_t seed) : n_(n), rng_(seed) {
  if (n < 0) throw Error("NoiseSource: size must be >= 0");
  kind_ = spec.kind;
  if (kind_ == NoiseSpec::Kind::kUniformBall) {
    if (!(spec.bound_sq >= 0.0) || !std::isfinite(spec.bound_sq))
      throw Error("NoiseSource: bound_sq must be finite and >= 0");
    radius_ = std::sqrt(spec.bound_sq);
  }
}

Eigen::VectorXd NoiseSource::draw() {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(n_);
  if (kind_ == NoiseSpec::Kind::kNone || n_ == 0) return w;
  double norm = 0.0;
  do {
    for (int i = 0; i < n_; ++i) w[i] = rng_.normal();
    norm = w.norm();
  } while (norm == 0.0);
  const double u = rng_.uniform01();
  const double r = radius_ * std::pow(u, 1.0 / static_cast<double>(n_));
  return w * (r / norm);
}

}  // namespace resbed
