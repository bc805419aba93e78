// The auxiliary filter (6.11)/(6.15) and the K-filters (6.29)-(6.34).
#include <gtest/gtest.h>

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "chapters/ch6/auxiliary_filter.hpp"
#include "chapters/ch6/double_pendulum_model.hpp"
#include "chapters/ch6/k_filters.hpp"
#include "chapters/ch6/output_regressors.hpp"
#include "resbed/cvode_integrator.hpp"
#include "resbed/errors.hpp"
#include "resbed/ode_system.hpp"

namespace resbed::ch6 {
namespace {

TEST(AuxiliaryFilter, BinomialsAndPsi) {
  const AuxiliaryFilter f3(2, 3, 1.5);
  EXPECT_EQ(f3.binomial(0), 1.0);
  EXPECT_EQ(f3.binomial(1), 2.0);
  EXPECT_EQ(f3.binomial(2), 1.0);
  Eigen::VectorXd eta(6);
  eta << 1, 2, 3, 4, 5, 6;
  EXPECT_EQ(f3.psi(eta), Eigen::Vector2d(1 + 6 + 5, 2 + 8 + 6));
  const AuxiliaryFilter f2(2, 2, 1.0);
  EXPECT_EQ(f2.psi(eta.head(4)), Eigen::Vector2d(4, 6));  // η_1 + η_2
}

TEST(AuxiliaryFilter, PsiRateIsMinusSigmaTimesDisagreement) {
  // With (6.15), ψ̇_i = Σ ϱ_k η̇_{k+1} = −σ Σ_j a_ij (ψ_i − ψ_j(t_{j,p})).
  for (int rho : {2, 3, 4}) {
    const AuxiliaryFilter f(2, rho, 1.7);
    Eigen::VectorXd eta = Eigen::VectorXd::LinSpaced(2 * rho, -0.9, 1.3);
    const Eigen::Vector2d weighted(0.4, -1.1);
    const double degree = 3.0;
    Eigen::VectorXd eta_dot;
    f.derivatives(eta, degree, weighted, eta_dot);
    EXPECT_TRUE(eta_dot.head(2 * (rho - 1)).isApprox(eta.tail(2 * (rho - 1))));  // η̇_k = η_{k+1}
    Eigen::Vector2d psi_dot = Eigen::Vector2d::Zero();
    for (int k = 0; k < rho; ++k) psi_dot += f.binomial(k) * eta_dot.segment(2 * k, 2);
    const Eigen::Vector2d expected = -1.7 * (degree * f.psi(eta) - weighted);
    EXPECT_LT((psi_dot - expected).cwiseAbs().maxCoeff(), 1e-14) << "rho " << rho;
    EXPECT_LT((f.psi_rate(eta, degree, weighted) - expected).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(KFilters, HurwitzForThesisGains) {
  const KFilters kf(2, Eigen::Vector2d(2.0, 1.0), 2);
  const Eigen::MatrixXd ac = kf.ac();
  Eigen::MatrixXd expected(4, 4);
  expected << -2, 0, 1, 0, 0, -2, 0, 1, -1, 0, 0, 0, 0, -1, 0, 0;
  EXPECT_EQ(ac, expected);
  const Eigen::VectorXcd ev = ac.eigenvalues();
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(ev[k].real(), -1.0, 1e-6);  // s² + 2s + 1, double root
  const Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(4, -1, 2);
  EXPECT_LT((kf.apply_ac(v) - ac * v).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(kf.state_size(), 16);
}

// Plant (6.77) with actuation δ ū and the K-filters driven by ū, integrated
// together in continuous time.
class PlantAndFilters final : public OdeSystem {
 public:
  PlantAndFilters(const DoublePendulumModel& m, const KFilters& kf, Eigen::Vector2d delta)
      : m_(m), kf_(kf), delta_(std::move(delta)) {}
  static Eigen::VectorXd ubar(double t) { return Eigen::Vector2d(std::sin(2 * t), 0.5 * std::cos(t)); }
  int size() const override { return 4 + kf_.state_size(); }
  void rhs(double t, const Eigen::VectorXd& z, Eigen::VectorXd& zdot) const override {
    Eigen::VectorXd xdot, wdot;
    const Eigen::VectorXd u = ubar(t);
    m_.derivatives(t, z.head(4), delta_.cwiseProduct(u), Eigen::VectorXd(), xdot);
    std::vector<Eigen::VectorXd> f;
    reg_.values(z.head(2), f);
    kf_.derivatives(z.tail(kf_.state_size()), z.head(2), f, u, wdot);
    zdot << xdot, wdot;
  }

 private:
  const DoublePendulumModel& m_;
  const KFilters& kf_;
  Eigen::Vector2d delta_;
  DoublePendulumRegressors reg_;
};

Eigen::VectorXd estimation_error(const KFilters& kf, const Eigen::VectorXd& z, const DoublePendulumParams& p,
                                 const Eigen::Vector2d& delta) {
  const Eigen::MatrixXd a1 = p.m1 * Eigen::MatrixXd::Identity(2, 2), a2 = p.m3 * Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd b0_delta = -p.m2 * Eigen::MatrixXd(delta.asDiagonal());
  return z.head(4) - kf.state_estimate(z.tail(kf.state_size()), {a1, a2}, {b0_delta});
}

TEST(KFilters, EstimationErrorObeysAcBetweenFaults) {
  // (6.34): ε = x − x̂ with x̂ of (6.33) satisfies ε̇ = A_c ε while δ is
  // constant, whatever ū and the filters' initial state. δ = diag(−1, 0.7)
  // on [0, 1.5) and diag(−1, 0.5) from 1.5 s; ε jumps at the fault instant
  // (x̂ contains δ) and then obeys A_c again from the new value.
  const DoublePendulumParams p = thesis_follower(1);
  const DoublePendulumModel m(p);
  const KFilters kf(2, Eigen::Vector2d(2.0, 1.0), 2);
  const Eigen::MatrixXd ac = kf.ac();
  Eigen::VectorXd z(20);
  z << 0.1, 0.4, 0.2, -0.1, Eigen::VectorXd::LinSpaced(16, -0.3, 0.45);
  const Eigen::Vector2d delta_a(-1.0, 0.7), delta_b(-1.0, 0.5);
  CvodeIntegrator cvode(20, IntegratorSpec{1e-12, 1e-13, 0.0, 100000});
  cvode.reset(0.0, z);
  const Eigen::VectorXd eps0 = estimation_error(kf, z, p, delta_a);
  const PlantAndFilters before(m, kf, delta_a);
  for (double t : {0.5, 1.0, 1.5}) {
    cvode.advance_to(before, t, z);
    const Eigen::VectorXd expected = (ac * t).exp() * eps0;
    EXPECT_LT((estimation_error(kf, z, p, delta_a) - expected).cwiseAbs().maxCoeff(), 1e-8) << "t = " << t;
  }
  const Eigen::VectorXd eps_minus = estimation_error(kf, z, p, delta_a);
  const Eigen::VectorXd eps_plus = estimation_error(kf, z, p, delta_b);
  // The jump is −(I ⊗ B_0 (δ⁺ − δ⁻)) ξ: only the second actuator's entries move.
  const Eigen::VectorXd xi = z.tail(4);
  EXPECT_NEAR(eps_plus[1] - eps_minus[1], -(-1.0) * (0.5 - 0.7) * xi[1], 1e-12);
  EXPECT_NEAR(eps_plus[0] - eps_minus[0], 0.0, 1e-15);
  const PlantAndFilters after(m, kf, delta_b);
  cvode.reset(1.5, z);
  for (double t : {2.0, 3.0}) {
    cvode.advance_to(after, t, z);
    const Eigen::VectorXd expected = (ac * (t - 1.5)).exp() * eps_plus;
    EXPECT_LT((estimation_error(kf, z, p, delta_b) - expected).cwiseAbs().maxCoeff(), 1e-8) << "t = " << t;
    // and it no longer obeys A_c from the pre-fault value
    EXPECT_GT((estimation_error(kf, z, p, delta_b) - (ac * t).exp() * eps0).cwiseAbs().maxCoeff(), 1e-4);
  }
}

}  // namespace
}  // namespace resbed::ch6
