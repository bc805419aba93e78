/// @file sparse_attack.hpp
/// The sparse injection a(t) of (5.2) as the in-process harness applies it to
/// the encoder samples (in a DDS run the attacker middlebox does this):
///   a_i(t) = offset + slope t   for i in `sensors` and t >= start,
///   a_i(t) = 0                  otherwise.
/// Section 5.5: sensors {2, 4}, offset 5 rad, slope 0, start 0. The issue's
/// "beyond the thesis" cases: slope 2 (a_i = 5 + 2t, unbounded) and start 10 s
/// (support not constant, outside Assumption 5.2.1).
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace resbed::ch5 {

struct SparseAttack {
  std::vector<int> sensors{2, 4};  ///< 1-based encoder ids
  double offset = 5.0;             ///< [rad]
  double slope = 0.0;              ///< [rad/s]
  double start = 0.0;              ///< [s]

  /// a(t) for l sensors.
  Eigen::VectorXd value(int l, double t) const;
};

}  // namespace resbed::ch5
