/// @file high_gain_kfilters.cpp
#include "chapters/ch5/high_gain_kfilters.hpp"

#include <cmath>

#include "resbed/errors.hpp"
#include "resbed/zoh.hpp"

namespace resbed::ch5 {

HighGainKFilters::HighGainKFilters(const ChainFormSystem& system, const KFilterDesign& design, double step)
    : n_(system.n), h_(step), system_(system) {
  system_.validate();
  if (design.n() != n_) throw Error("HighGainKFilters: system and design disagree on n");
  if (!(step > 0.0) || !std::isfinite(step)) throw Error("HighGainKFilters: step must be > 0");
  Amu_ = design.Amu();
  Kmu_ = design.Kmu();
  b_ = design.b();
  const ZohDiscretisation z = zoh_discretise(Amu_, Eigen::MatrixXd::Identity(n_, n_), h_);
  Phi_ = z.Phi;
  Gamma_ = z.Gamma;
  xi1_ = xi2_ = xi3_ = Eigen::VectorXd::Zero(n_);
}

Eigen::VectorXd HighGainKFilters::stacked() const {
  Eigen::VectorXd xi(3 * n_);
  xi << xi1_, xi2_, xi3_;
  return xi;
}

void HighGainKFilters::set_stacked(const Eigen::VectorXd& xi) {
  if (xi.size() != 3 * n_ || !xi.allFinite()) throw Error("HighGainKFilters::set_stacked: need 3n finite entries");
  xi1_ = xi.segment(0, n_);
  xi2_ = xi.segment(n_, n_);
  xi3_ = xi.segment(2 * n_, n_);
}

Eigen::VectorXd HighGainKFilters::derivative(const Eigen::VectorXd& xi, double y_eta, double u) const {
  if (xi.size() != 3 * n_) throw Error("HighGainKFilters::derivative: xi must have 3n entries");
  Eigen::VectorXd d(3 * n_);
  d.segment(0, n_) = Amu_ * xi.segment(0, n_) + Kmu_ * y_eta;
  d.segment(n_, n_) = Amu_ * xi.segment(n_, n_) + system_.varphi(y_eta);
  d.segment(2 * n_, n_) = Amu_ * xi.segment(2 * n_, n_) + b_ * u;
  return d;
}

void HighGainKFilters::advance_held(double y_eta, double u) {
  if (!std::isfinite(y_eta) || !std::isfinite(u)) throw Error("HighGainKFilters::advance_held: non-finite input");
  const Eigen::VectorXd v1 = Kmu_ * y_eta;
  const Eigen::VectorXd v2 = system_.varphi(y_eta);
  const Eigen::VectorXd v3 = b_ * u;
  xi1_ = Phi_ * xi1_ + Gamma_ * v1;
  xi2_ = Phi_ * xi2_ + Gamma_ * v2;
  xi3_ = Phi_ * xi3_ + Gamma_ * v3;
}

}  // namespace resbed::ch5
