/// @file backstepping_controller.hpp
/// The estimate-based backstepping tracking law of Experiment 2, thesis
/// section 5.5.2, (5.32)-(5.36), for n = 2:
///   z1 = x1 - x1d,                       omega = -c1 z1 + x1d' - z1 / 4,
///   z2 = xhat2 - omega,
///   sigma = -mu^2 k2 xi1_1 + mu^2 k2 y_eta - mu^2 k2 xi2_1 + varphi_2(y_eta)
///           - mu^2 k2 xi3_1 + (c1 + 1/4)(xhat2 - x1d') - x1d'',
///   u = bbar^-1 [-c2 z2 - sigma - (1/4)(c1 + 1/4)^2 z2 - z1],
/// which gives (5.36): V2' <= -c1 z1^2 - c2 z2^2 + 2 x~2^2
///                        <= -2 min(c1, c2) V2 + 2 x~2^2,  V2 = (z1^2 + z2^2) / 2.
/// sigma is xhat2' - bbar u (from (5.7)-(5.9)) minus the known part of omega'.
///
/// Readings (docs/thesis-notes.md rows 111-112):
///  - z1 = x1 - x1d needs the true angle. Z1Source::kSwitchedMeasurement
///    (default) uses z1 = y_eta - x1d, which equals x1 - x1d in the attack-free
///    mode (y_eta = x1 by (5.6)), so (5.32)-(5.36) hold verbatim there;
///    kEstimate uses z1 = xhat1 - x1d (z1' then carries mu k1 x~1 instead of
///    x~2, and (5.36) holds only approximately).
///  - sigma's gravity term is printed garbled as "+ (BG Omega / J) sin(y_eta)";
///    it is varphi_2(y_eta) = -(m g phi / J) sin(y_eta), the term (5.8) feeds
///    into xhat2' (the sign that makes sigma = xhat2' - bbar u - omega'_known).
/// Units (arm): z1 rad, z2 and omega rad/s, sigma rad/s^2, u N m.
#pragma once

#include <Eigen/Dense>
#include <string>

#include "chapters/ch5/chain_form_system.hpp"
#include "chapters/ch5/kfilter_design.hpp"
#include "chapters/ch5/sinusoid.hpp"
#include "resbed/spec/choices.hpp"

namespace resbed::ch5 {

enum class Z1Source { kSwitchedMeasurement, kEstimate };
inline const spec::Choices<Z1Source> kZ1Sources{
    "z1 source", {{"switched_measurement", Z1Source::kSwitchedMeasurement}, {"estimate", Z1Source::kEstimate}}};

struct BacksteppingGains {
  double c1 = 2.0;  ///< > 0 (Experiment 2: 2)
  double c2 = 2.0;  ///< > 0 (Experiment 2: 2)
  Z1Source z1_source = Z1Source::kSwitchedMeasurement;
};

class BacksteppingController {
 public:
  struct Terms {
    double z1 = 0, omega = 0, z2 = 0, sigma = 0, u = 0;
  };

  /// @pre system.n == design.n() == 2, c1, c2 > 0 (else resbed::Error).
  BacksteppingController(const ChainFormSystem& system, const KFilterDesign& design, const BacksteppingGains& gains,
                         const Sinusoid& desired);

  /// The terms at time t from the filter states (each of size 2) and y_eta.
  Terms evaluate(double t, const Eigen::VectorXd& xi1, const Eigen::VectorXd& xi2, const Eigen::VectorXd& xi3,
                 double y_eta) const;
  const Sinusoid& desired() const { return desired_; }
  const BacksteppingGains& gains() const { return gains_; }

 private:
  ChainFormSystem system_;
  BacksteppingGains gains_;
  Sinusoid desired_;
  double mu2k2_ = 0.0;  ///< mu^2 k2 = K_mu(2)
};

}  // namespace resbed::ch5
