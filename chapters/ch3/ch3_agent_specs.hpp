/// @file ch3_agent_specs.hpp
/// The specs of chapter 3's agent kinds `three_stage` and `hinf_baseline`
/// (sections agents[k].three_stage, agents[k].hinf_baseline).
#pragma once

#include <Eigen/Dense>

namespace resbed {

/// The three-stage estimator of chapter 3 (three_stage_estimator.hpp):
/// stage 1 anti-disturbance estimator (3.6)-(3.7) with K, M, L; the switch to
/// stages 2-3 on an observable criterion; stage 2 detector rho > threshold;
/// stage 3 attack-resilient estimator (3.25)-(3.26) with Kn, Mn, J.
struct ThreeStageSpec {
  Eigen::MatrixXd K, M, L;     ///< n_x x m, n_x x n_x, p_i x m  (Theorem 3.3.1)
  Eigen::MatrixXd Kn, Mn, J;   ///< n_x x m, n_x x n_x, n_f x m  (Theorem 3.5.1)
  double threshold = 0.0;      ///< beta of (3.23) (Theorem 3.4.1); 0: not designed yet
  double epsilon = 0.0;        ///< epsilon of Theorem 3.4.1 (recorded, not used)
  double M2 = 1.0;             ///< residue rho_i = |M2 delta_i|
  double switch_window = 2.0;  ///< [s] window of the switch criterion
  double switch_level = 0.2;   ///< switch when RMS of delta_i over the window <= this
  double switch_min_time = 0.0;  ///< [s] no switch before
  double alarm_hold = 0.0;     ///< [s] alarm stays up this long after rho <= beta (0: as written)
  int substeps = 4;            ///< RK4 substeps per step
  Eigen::VectorXd x0, d0;      ///< initial xhat_i, dhat_i (zeros if not given)
};

/// The generic distributed H-infinity estimator (baseline of Figures 3.2, 3.5):
///   xhat_i' = A xhat_i + K_i delta_i + M_i sum_j a_ij (xhat_i - xhat_j) + G g(xhat_i, t),
///   delta_i = y_i - C_i xhat_i - H_i h(xhat_i, t).
struct HinfBaselineSpec {
  Eigen::MatrixXd K, M;  ///< n_x x m, n_x x n_x
  int substeps = 4;
  Eigen::VectorXd x0;
};


}  // namespace resbed
