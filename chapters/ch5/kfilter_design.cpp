/// @file kfilter_design.cpp
#include "chapters/ch5/kfilter_design.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <unsupported/Eigen/KroneckerProduct>

#include "resbed/errors.hpp"
#include "resbed/dense_solvers.hpp"

namespace resbed::ch5 {

namespace {

double spectral_abscissa(const Eigen::MatrixXd& M) {
  const Eigen::VectorXcd ev = dense::eigenvalues(M);
  double a = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < ev.size(); ++i) a = std::max(a, ev(i).real());
  return a;
}

}  // namespace

Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q) {
  const Eigen::Index n = A.rows();
  if (n < 1 || A.cols() != n || Q.rows() != n || Q.cols() != n)
    throw Error("solve_lyapunov: A and Q must be square of the same size");
  if (!(spectral_abscissa(A) < 0.0)) throw Error("solve_lyapunov: A is not Hurwitz");
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd L = Eigen::kroneckerProduct(I, A.transpose()).eval() +
                            Eigen::kroneckerProduct(A.transpose(), I).eval();
  const Eigen::VectorXd rhs = -Eigen::Map<const Eigen::VectorXd>(Q.data(), n * n);
  const Eigen::VectorXd p = L.fullPivLu().solve(rhs);
  Eigen::MatrixXd P = Eigen::Map<const Eigen::MatrixXd>(p.data(), n, n);
  return 0.5 * (P + P.transpose());
}

double impulse_response_l1(const Eigen::MatrixXd& M, const Eigen::VectorXd& c, const Eigen::VectorXd& v) {
  const double a = spectral_abscissa(M);
  if (!(a < 0.0)) throw Error("impulse_response_l1: M is not Hurwitz");
  constexpr int kSteps = 400000;
  const double horizon = 60.0 / -a;
  const double dt = horizon / kSteps;
  const Eigen::MatrixXd step = dense::exponential(M * dt);
  // z <- step z by a plain loop into a second buffer: no allocation per step
  // (the loop ran 400 000 heap-allocating Eigen products per call, most of
  // the time of loading a chapter 5 scenario), with the same sums in the
  // same order as Eigen's column-major product for these sizes, so G is
  // unchanged to the bit (the committed chapter 5 digests).
  const Eigen::Index n = v.size();
  const double* S = step.data();
  Eigen::VectorXd z = v, next(n);
  double g_prev = c.dot(z), sum = 0.0;
  for (int k = 0; k < kSteps; ++k) {
    const double* zk = z.data();
    double* out = next.data();
    for (Eigen::Index i = 0; i < n; ++i) {
      double s = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) s += S[i + j * n] * zk[j];
      out[i] = s;
    }
    z.swap(next);
    const double g = c.dot(z);
    if ((g_prev > 0.0 && g < 0.0) || (g_prev < 0.0 && g > 0.0)) {
      // |.| of the linear interpolant across a sign change.
      sum += dt * (g_prev * g_prev + g * g) / (2.0 * (std::abs(g_prev) + std::abs(g)));
    } else {
      sum += dt * 0.5 * (std::abs(g_prev) + std::abs(g));
    }
    g_prev = g;
  }
  return sum;
}

KFilterDesign::KFilterDesign(const ChainFormSystem& system, const Eigen::VectorXd& K0, double mu) {
  system.validate();
  n_ = system.n;
  if (K0.size() != n_) throw Error("KFilterDesign: K0 must have n = " + std::to_string(n_) + " entries");
  if (!std::isfinite(mu) || mu < 1.0) throw Error("KFilterDesign: mu must be >= 1 (section 5.3)");
  mu_ = mu;
  bbar_ = system.bbar;
  dbar_ = system.dbar;
  A_ = system.A();
  b_ = system.b();
  E_ = system.E();
  K0_ = K0;
  A0_ = A_ - K0_ * E_.transpose();
  if (!(spectral_abscissa(A0_) < 0.0)) throw Error("KFilterDesign: A0 = A - K0 E^T is not Hurwitz");
  Kmu_.resize(n_);
  W_ = Eigen::MatrixXd::Zero(n_, n_);
  for (int i = 0; i < n_; ++i) {
    Kmu_(i) = std::pow(mu_, i + 1) * K0_(i);
    W_(i, i) = std::pow(mu_, -i);
  }
  Amu_ = A_ - Kmu_ * E_.transpose();
  P0_ = solve_lyapunov(A0_, 2.0 * Eigen::MatrixXd::Identity(n_, n_));
  const Eigen::VectorXd eigenvalues_P0 = dense::self_adjoint_eigenvalues(P0_, Eigen::ComputeEigenvectors);
  lmin_ = eigenvalues_P0.minCoeff();
  lmax_ = eigenvalues_P0.maxCoeff();
  if (!(lmin_ > 0.0)) throw SolverError("KFilterDesign: P0 is not positive definite");
  P0_norm_ = lmax_;
  f_ = P0_norm_ * P0_norm_ * bbar_ * bbar_ * dbar_ * dbar_;
  G_.resize(n_);
  for (int j = 0; j < n_; ++j) G_(j) = impulse_response_l1(Amu_, E_, Eigen::VectorXd::Unit(n_, j));
  G_K_ = impulse_response_l1(Amu_, E_, Kmu_);
}

double KFilterDesign::asymptotic_error_bound() const {
  return std::sqrt(lmax_ * f_ / ((2.0 * mu_ - 1.0) * lmin_));
}

bool KFilterDesign::satisfies_mu_condition(double beta) const {
  return lmax_ * f_ / ((2.0 * mu_ - 1.0) * lmin_) <= beta * beta;
}

double KFilterDesign::minimal_mu(double beta) const {
  if (!(beta > 0.0) || !std::isfinite(beta)) throw Error("KFilterDesign::minimal_mu: beta must be > 0");
  return std::max(1.0, 0.5 * (lmax_ * f_ / (lmin_ * beta * beta) + 1.0));
}

double KFilterDesign::V0(const Eigen::VectorXd& x_tilde) const {
  if (x_tilde.size() != n_) throw Error("KFilterDesign::V0: x_tilde must have n entries");
  const Eigen::VectorXd eps = W_ * x_tilde;
  return eps.dot(P0_ * eps);
}

double KFilterDesign::lemma_bound_sq(double dt, double V0_at_start) const {
  if (dt < 0.0) throw Error("KFilterDesign::lemma_bound_sq: dt must be >= 0");
  return (std::pow(mu_, 2 * n_ - 2) * std::exp(-decay_rate() * dt) * V0_at_start + printed_floor()) / lmin_;
}

}  // namespace resbed::ch5
