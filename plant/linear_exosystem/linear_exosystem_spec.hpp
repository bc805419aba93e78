/// @file linear_exosystem_spec.hpp
/// The spec of plant kind `linear_exosystem` (chapters 1 and 4, the flagship):
///   x' = A x + B d + F u,   d' = S d + gamma,   y_i = C_i x + D_i d,
/// the recorded true state is z = [x; d].
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "resbed/plant_descriptor.hpp"

namespace resbed {

/// One measurement channel of a sensor: y = C x + D d.
struct ChannelSpec {
  Eigen::MatrixXd C;  ///< m x n_x
  Eigen::MatrixXd D;  ///< m x n_d (n_d may be 0)
};

/// The sensor of agent `agent` (1..N): one or more channels.
struct SensorSpec {
  int agent = 0;
  std::vector<ChannelSpec> channels;
  /// m_i: total number of rows over all channels.
  int output_size() const {
    int m = 0;
    for (const auto& c : channels) m += static_cast<int>(c.C.rows());
    return m;
  }
  /// [C_i; ...] and [D_i; ...] of every channel stacked in channel order.
  Eigen::MatrixXd stacked_C() const;
  Eigen::MatrixXd stacked_D() const;
};

struct LinearExosystemSpec {
  Eigen::MatrixXd A, B, S, F;  ///< F: n_x x n_u (n_u may be 0)
  Eigen::VectorXd x0, d0;
  NoiseSpec noise;                  ///< gamma, drawn by the plant node (bounded: gamma_m of (4.3))
  std::vector<SensorSpec> sensors;  ///< one per agent, ordered by agent id
  int state_size() const { return static_cast<int>(A.rows()); }        ///< n_x
  int disturbance_size() const { return static_cast<int>(S.rows()); }  ///< n_d
  int input_size() const { return static_cast<int>(F.cols()); }       ///< n_u
  /// The sensor of agent `agent`. @throws resbed::Error if it has none.
  const SensorSpec& sensor(int agent) const;
};

}  // namespace resbed
