#include "chapters/ch6/auxiliary_filter.hpp"

#include <string>

#include "resbed/errors.hpp"

namespace resbed::ch6 {

AuxiliaryFilter::AuxiliaryFilter(int q, int rho, double sigma) : q_(q), rho_(rho), sigma_(sigma) {
  if (q < 1 || rho < 1 || !(sigma > 0.0))
    throw Error("AuxiliaryFilter: need q >= 1, rho >= 1, sigma > 0");
}

double AuxiliaryFilter::binomial(int k) const {
  if (k < 0 || k > rho_ - 1) throw Error("AuxiliaryFilter::binomial: k out of range");
  double c = 1.0;  // C(rho-1, k), exact in double for any practical rho
  for (int l = 1; l <= k; ++l) c = c * (rho_ - l) / l;
  return c;
}

Eigen::VectorXd AuxiliaryFilter::psi(const Eigen::VectorXd& eta) const {
  if (eta.size() != state_size()) throw Error("AuxiliaryFilter::psi: eta has the wrong size");
  Eigen::VectorXd p = Eigen::VectorXd::Zero(q_);
  for (int k = 0; k < rho_; ++k) p += binomial(k) * eta.segment(k * q_, q_);
  return p;
}

Eigen::VectorXd AuxiliaryFilter::psi_rate(const Eigen::VectorXd& eta, double degree,
                                          const Eigen::VectorXd& weighted) const {
  if (weighted.size() != q_) throw Error("AuxiliaryFilter: weighted has the wrong size");
  return -sigma_ * (degree * psi(eta) - weighted);
}

Eigen::VectorXd AuxiliaryFilter::input(const Eigen::VectorXd& eta, double degree,
                                       const Eigen::VectorXd& weighted) const {
  Eigen::VectorXd v = psi_rate(eta, degree, weighted);
  for (int k = 0; k <= rho_ - 2; ++k) v -= binomial(k) * eta.segment((k + 1) * q_, q_);
  return v;
}

void AuxiliaryFilter::derivatives(const Eigen::VectorXd& eta, double degree, const Eigen::VectorXd& weighted,
                                  Eigen::VectorXd& eta_dot) const {
  eta_dot.resize(state_size());
  for (int k = 0; k + 1 < rho_; ++k) eta_dot.segment(k * q_, q_) = eta.segment((k + 1) * q_, q_);
  eta_dot.segment((rho_ - 1) * q_, q_) = input(eta, degree, weighted);
}

}  // namespace resbed::ch6
