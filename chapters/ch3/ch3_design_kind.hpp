/// @file ch3_design_kind.hpp
/// The spec of chapter 3's design kinds (ch3_three_stage, ch3_hinf_baseline)
/// and their model of a scenario.
#pragma once

#include <Eigen/Dense>
#include <string>

#include "chapters/ch3/ch3_design.hpp"
#include "chapters/ch3/ch3_plant_spec.hpp"
#include "resbed/scenario.hpp"

namespace resbed {

/// `design:` of kinds ch3_three_stage and ch3_hinf_baseline (ch3_design.hpp states the LMIs).
struct Ch3DesignSpec {
  double gamma = 0.3;            ///< gamma of Omega (3.14)
  double gamma_n = 0.3;          ///< gamma_n of Omega_2 (3.31) (thesis: not given)
  double gamma_factor = 1.1;     ///< infeasible gamma: design at factor * gamma_min
  lmi::Ch3Uncertainty uncertainty = lmi::Ch3Uncertainty::kLipschitz;
  double decay = 0.0;            ///< alpha: + 2 alpha P (variant; thesis: 0)
  Eigen::MatrixXd M_inf;         ///< 1 x n_x, thesis M_inf = [1 1]
  double margin = 1e-3;          ///< strictness margin of the main LMIs
  double bound = 100.0;          ///< mu: P blocks <= mu I, gain-variable norms <= mu
  double p_min = 1e-2;
  double varepsilon = 0.05;      ///< (3.23)
  double detector_bound = 0.0;   ///< P_i <= this in Omega_1 (default: bound); lambda_max(P) ends on it
  double M2 = 1.0;               ///< M_2 = M2 I
};

namespace lmi {

/// The Ch3NetworkModel of a validated scenario with plant.model
/// ch3_multi_disturbance (throws resbed::Error otherwise).
Ch3NetworkModel ch3_network_model(const Scenario& sc);

}  // namespace lmi
}  // namespace resbed
