/// @file robot_arm_model.hpp
/// The single-link manipulator of thesis chapter 5, (5.4):
///   J x1'' + m g phi sin(x1) + gamma(t) = u,
/// with x = [x1, x2] = [link angle (rad), link angular velocity (rad/s)], the
/// control torque u (N m) and the bounded disturbance gamma (N m). In the
/// chain form (5.1), x' = A x + varphi(x1) + b (u + d), with
///   A = [[0, 1], [0, 0]],  varphi(x1) = [0, -(m g phi / J) sin x1],
///   b = [0, bbar],  bbar = 1 / J,  d = -gamma.
/// The four (encoder_count) encoders are y_i = C_i x = x1 (5.2)-(5.3), one
/// measurement channel of size 1 each, all owned by the sensor of agent
/// `sensor_agent`; the sparse attack a(t) of (5.2) is not added here (the
/// attacker middlebox injects it on the measurement links).
///
/// The disturbance is the held noise input w (size 1, |w| <= disturbance_bound
/// drawn by the plant's noise source). Section 5.5 prints "gamma(t) is set as
/// a white noise upper bounded by 0.1", which is read two ways
/// (docs/thesis-notes.md row 101):
///   DisturbanceScale::kTorque:          gamma = w          [N m],
///   DisturbanceScale::kPerUnitInertia:  gamma = J w, i.e. gamma / J = w [rad/s^2].
/// So x2' = -(m g phi / J) sin x1 + (u - gamma) / J.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "resbed/plant_model.hpp"
#include "resbed/spec/choices.hpp"

namespace resbed::ch5 {

/// How the printed disturbance bound 0.1 enters (5.4).
enum class DisturbanceScale {
  kTorque,          ///< gamma itself is bounded: |gamma| <= 0.1 N m (gamma/J up to 1176 rad/s^2)
  kPerUnitInertia,  ///< gamma / J is bounded: |gamma / J| <= 0.1 rad/s^2
};
inline const spec::Choices<DisturbanceScale> kDisturbanceScales{
    "disturbance scale",
    {{"per_unit_inertia", DisturbanceScale::kPerUnitInertia}, {"torque", DisturbanceScale::kTorque}}};

/// Physical constants and set-up of the arm (section 5.5 defaults).
struct RobotArmParameters {
  double J = 8.5e-5;    ///< rotational inertia [kg m^2] (> 0)
  double m = 0.08;      ///< link mass [kg] (> 0)
  double phi = 0.055;   ///< joint axis to centre of mass [m] (>= 0)
  double g = 9.8;       ///< gravitational acceleration [m/s^2] (>= 0)
  DisturbanceScale disturbance_scale = DisturbanceScale::kPerUnitInertia;
  double disturbance_bound = 0.1;  ///< |w| <= this (>= 0), in the unit of the scale
  Eigen::Vector2d x0{0.6, 0.0};    ///< [x1(0) rad, x2(0) rad/s]
  int encoder_count = 4;           ///< l of (5.2) (>= 1)
  int sensor_agent = 1;            ///< agent id owning the encoders
  /// Diagnostic only (MonitoringQuantity::kTrueStateDiagnostic): one more
  /// channel after the encoders carrying the true angle x1, never attacked,
  /// read by the labelled diagnostic monitoring and nothing else.
  bool true_angle_channel = false;

  /// m g phi / J [1/s^2]: the gravity coefficient of varphi.
  double gravity_coefficient() const { return m * g * phi / J; }
  /// bbar = 1 / J [1/(kg m^2)].
  double input_gain() const { return 1.0 / J; }
  /// bbar * dbar [rad/s^2]: the bound on |b d| = |gamma| / J.
  double disturbance_acceleration_bound() const;
  /// Throws resbed::Error naming the first violated precondition.
  void validate() const;
};

/// (5.4) as a const PlantModel: state [x1, x2], input [u], noise [w].
class RobotArmModel final : public PlantModel {
 public:
  /// @pre params.validate() passes (else resbed::Error).
  explicit RobotArmModel(const RobotArmParameters& params);

  int state_size() const override { return 2; }
  int input_size() const override { return 1; }
  int noise_size() const override { return 1; }
  std::vector<std::string> state_names() const override { return {"x1", "x2"}; }
  Eigen::VectorXd initial_state() const override { return params_.x0; }

  /// xdot = [x2, -(m g phi / J) sin x1 + (u - gamma(w)) / J].
  void derivatives(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, const Eigen::VectorXd& w,
                   Eigen::VectorXd& xdot) const override;

  /// {sensor_agent}.
  std::vector<int> sensor_ids() const override { return {params_.sensor_agent}; }
  /// encoder_count channels of size 1 (+ 1 with true_angle_channel).
  std::vector<int> channel_sizes(int sensor) const override;
  /// Encoder `channel` (0-based; thesis sensor channel + 1): y = x1 [rad];
  /// channel encoder_count (true_angle_channel only): x1.
  Eigen::VectorXd measure(double t, const Eigen::VectorXd& x, int sensor, int channel) const override;

  /// gamma [N m] for the held noise value w.
  double disturbance_torque(double w) const;
  const RobotArmParameters& parameters() const { return params_; }

 private:
  RobotArmParameters params_;
};

}  // namespace resbed::ch5

#include "chapters/ch5/chain_form_system.hpp"

namespace resbed::ch5 {

/// The arm in the form (5.1) with n = 2, as the estimator knows it:
///   bbar = 1 / J, dbar = the bound of |gamma| in N m (disturbance_bound for
///   kTorque, J * disturbance_bound for kPerUnitInertia, so that
///   bbar * dbar = disturbance_acceleration_bound()),
///   varphi(x1) = [0, -(m g phi / J) sin x1], Lipschitz constants [0, m g phi / J].
ChainFormSystem robot_arm_chain_form(const RobotArmParameters& params);

}  // namespace resbed::ch5
