/// @file backstepping_controller.cpp
#include "chapters/ch5/backstepping_controller.hpp"

#include "resbed/errors.hpp"

namespace resbed::ch5 {

BacksteppingController::BacksteppingController(const ChainFormSystem& system, const KFilterDesign& design,
                                               const BacksteppingGains& gains, const Sinusoid& desired)
    : system_(system), gains_(gains), desired_(desired) {
  system_.validate();
  if (system_.n != 2 || design.n() != 2) throw Error("BacksteppingController: (5.32)-(5.36) are for n = 2");
  if (!(gains.c1 > 0.0) || !(gains.c2 > 0.0)) throw Error("BacksteppingController: c1 and c2 must be > 0");
  mu2k2_ = design.Kmu()(1);
}

BacksteppingController::Terms BacksteppingController::evaluate(double t, const Eigen::VectorXd& xi1,
                                                               const Eigen::VectorXd& xi2, const Eigen::VectorXd& xi3,
                                                               double y_eta) const {
  if (xi1.size() != 2 || xi2.size() != 2 || xi3.size() != 2)
    throw Error("BacksteppingController::evaluate: filter states must have 2 entries");
  const double c1 = gains_.c1, c2 = gains_.c2, c1q = c1 + 0.25;
  const double x1d = desired_.value(t), dx1d = desired_.derivative(t), ddx1d = desired_.second_derivative(t);
  const double xhat1 = xi1(0) + xi2(0) + xi3(0);
  const double xhat2 = xi1(1) + xi2(1) + xi3(1);
  Terms r;
  r.z1 = (gains_.z1_source == Z1Source::kSwitchedMeasurement ? y_eta : xhat1) - x1d;
  r.omega = -c1 * r.z1 + dx1d - 0.25 * r.z1;
  r.z2 = xhat2 - r.omega;
  r.sigma = -mu2k2_ * xi1(0) + mu2k2_ * y_eta - mu2k2_ * xi2(0) + system_.varphi(y_eta)(1) - mu2k2_ * xi3(0) +
            c1q * (xhat2 - dx1d) - ddx1d;
  r.u = (-c2 * r.z2 - r.sigma - 0.25 * c1q * c1q * r.z2 - r.z1) / system_.bbar;
  return r;
}

}  // namespace resbed::ch5
