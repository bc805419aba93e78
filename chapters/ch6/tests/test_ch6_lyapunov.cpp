// The whole follower design against its own stability argument: with the
// true parameters of a pendulum follower (6.77) the Lyapunov function V_{i,2}
// of (6.43)/(6.56) must satisfy (6.66) at every state between fault instants,
//   V̇ + c_1 |z_1|² + c_2 |z_2|² <= Σ_j (β̇_j / γ̄_j) (d_j δ_j H_j(β_j) − 1),
// along the continuous-time closed loop (plant (6.77) + controller, ū = (6.65)
// on y(t)). This pins every sign and index of the implementation at once.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <type_traits>

#include "chapters/ch6/containment_nussbaum_law.hpp"
#include "chapters/ch6/double_pendulum_model.hpp"
#include "chapters/ch6/nussbaum.hpp"
#include "chapters/ch6/output_regressors.hpp"

namespace resbed::ch6 {
namespace {

struct Loop {
  DoublePendulumParams plant = thesis_follower(2);  // M3 = 0.5
  Eigen::Vector2d delta;                            // δ_i on the interval
  ContainmentNussbaumLaw law{2, ContainmentNussbaumParams::thesis_section_6_5(), std::make_shared<DoublePendulumRegressors>()};
  FollowerHeldInputs held;
  Eigen::MatrixXd P;  // A_cᵀ P + P A_c = −I (S_i = I)

  explicit Loop(Eigen::Vector2d d) : delta(std::move(d)) {
    held.degree = 2.0;
    held.weighted = Eigen::Vector2d(0.3, -0.4);
    held.u = Eigen::Vector2d::Zero();
    const Eigen::MatrixXd ac = law.k_filters().ac();
    const int n = static_cast<int>(ac.rows());
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n * n, n * n);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) {  // vec(A_cᵀP + P A_c) = (I ⊗ A_cᵀ + A_cᵀ ⊗ I) vec(P)
        K.block(a * n, b * n, n, n) = ac(b, a) * I;
        if (a == b) K.block(a * n, b * n, n, n) += ac.transpose();
      }
    const Eigen::VectorXd p = K.fullPivLu().solve(-Eigen::Map<const Eigen::VectorXd>(I.data(), n * n));
    P = Eigen::Map<const Eigen::MatrixXd>(p.data(), n, n);
  }

  // z = [x (4); s (48)]
  Eigen::VectorXd field(const Eigen::VectorXd& z) const {
    FollowerHeldInputs h = held;
    h.y = z.head(2);
    const Eigen::VectorXd s = z.tail(law.layout().size);
    h.u = law.control(0.0, s, h).u;
    Eigen::VectorXd sdot, xdot;
    law.derivatives(0.0, s, h, sdot);
    DoublePendulumModel(plant).derivatives(0.0, z.head(4), delta.cwiseProduct(h.u), Eigen::VectorXd(), xdot);
    Eigen::VectorXd out(z.size());
    out << xdot, sdot;
    return out;
  }

  double V(const Eigen::VectorXd& z) const {
    const FollowerStateLayout& L = law.layout();
    const Eigen::VectorXd x = z.head(4), s = z.tail(L.size), y = x.head(2);
    const Eigen::VectorXd alpha = law.alpha1_value(y, s);
    const Eigen::VectorXd z1 = y - s.segment(L.eta, 2), z2 = s.segment(L.xi + 2, 2) - alpha;
    const double phi = delta.cwiseAbs2().maxCoeff();  // ||D U δ||² with D = −I, U = I
    Eigen::MatrixXd theta(2, 6), omega(2, 6);          // Θ = [I, A_2, A_1], Ω = [−A_2, −A_1, −B_0 δ]
    theta << Eigen::Matrix2d::Identity(), plant.m3 * Eigen::Matrix2d::Identity(), plant.m1 * Eigen::Matrix2d::Identity();
    omega << -plant.m3 * Eigen::Matrix2d::Identity(), -plant.m1 * Eigen::Matrix2d::Identity(),
        plant.m2 * Eigen::Matrix2d(delta.asDiagonal());
    double v = 0.5 * z1.squaredNorm() + 0.5 * z2.squaredNorm() + (s[L.phi] - phi) * (s[L.phi] - phi) / (2 * 5.0);
    for (int j = 0; j < 2; ++j) {
      v += 0.5 * (s.segment(L.Theta + 6 * j, 6) - theta.row(j).transpose()).squaredNorm();
      v += 0.5 * (s.segment(L.Omega + 6 * j, 6) - omega.row(j).transpose()).squaredNorm();
    }
    v += 0.5 * s[L.theta] * s[L.theta] / 2.0;  // θ_1 = d_1 δ_1 W_12 = 0 (U = I), Γ_1 = 2
    const Eigen::VectorXd xhat = law.k_filters().state_estimate(
        s.segment(L.omega0, law.k_filters().state_size()),
        {plant.m1 * Eigen::MatrixXd::Identity(2, 2), plant.m3 * Eigen::MatrixXd::Identity(2, 2)},
        {-plant.m2 * Eigen::MatrixXd(delta.asDiagonal())});
    const Eigen::VectorXd eps = x - xhat;
    v += (1.0 / 4.0 + 1.0 / 4.0) * eps.dot(P * eps);  // γ_1 = γ_2 = 1
    return v;
  }

  // Right-hand side of (6.66) with the c-terms moved to it.
  double bound(const Eigen::VectorXd& z, const Eigen::VectorXd& f) const {
    const FollowerStateLayout& L = law.layout();
    const Eigen::VectorXd s = z.tail(L.size), y = z.head(2);
    const Eigen::VectorXd z1 = y - s.segment(L.eta, 2), z2 = s.segment(L.xi + 2, 2) - law.alpha1_value(y, s);
    double b = -5.0 * z1.squaredNorm() - 5.0 * z2.squaredNorm();
    for (int j = 1; j <= 2; ++j) {
      const double beta = s[L.beta + j - 1], beta_dot = f[4 + L.beta + j - 1];
      b += beta_dot * (-1.0 * delta[j - 1] * nussbaum_gain(2, j, beta) - 1.0);  // d_j = −1
    }
    return b;
  }

  Eigen::VectorXd z2(const Eigen::VectorXd& z) const {
    const FollowerStateLayout& L = law.layout();
    const Eigen::VectorXd s = z.tail(L.size);
    return s.segment(L.xi + 2, 2) - law.alpha1_value(z.head(2), s);
  }
  Eigen::MatrixXd omega_true() const {
    Eigen::MatrixXd omega(2, 6);
    omega << -plant.m3 * Eigen::Matrix2d::Identity(), -plant.m1 * Eigen::Matrix2d::Identity(),
        plant.m2 * Eigen::Matrix2d(delta.asDiagonal());
    return omega;
  }
  Eigen::VectorXd xhat(const Eigen::VectorXd& s) const {
    const FollowerStateLayout& L = law.layout();
    return law.k_filters().state_estimate(
        s.segment(L.omega0, law.k_filters().state_size()),
        {plant.m1 * Eigen::MatrixXd::Identity(2, 2), plant.m3 * Eigen::MatrixXd::Identity(2, 2)},
        {-plant.m2 * Eigen::MatrixXd(delta.asDiagonal())});
  }
};

// d/dt g(z(t)) along ż = f: five-point central difference (error O(h⁴); the
// field reaches |f| ~ 1e4 at the larger β, where two points are not enough).
template <typename G>
auto along(const G& g, const Eigen::VectorXd& z, const Eigen::VectorXd& f) {
  using R = std::decay_t<decltype(g(z))>;  // double or VectorXd, never an Eigen expression
  const double h = 1e-6;
  const R out = ((g(z - 2 * h * f) - g(z + 2 * h * f)) + 8.0 * (g(z + h * f) - g(z - h * f))) / (12 * h);
  return out;
}

Eigen::VectorXd generic(int size, int trial) {
  Eigen::VectorXd z(size);
  for (int k = 0; k < size; ++k) z[k] = 0.6 * std::sin(2.3 * k + 1.7 * trial + 0.4);
  return z;
}

// With z_2 = 0 and ε = 0 no Young inequality of Step 1 is needed, and (6.44)
// with (6.47)-(6.53) gives exactly
//   V̇ = −(γ_1 + φ + c_1) |z_1|² + Σ_j z_{1,j} ᾱ_{1,j} (d_j δ_j H_j(β_j) − 1).
void check_step1_identity(const Eigen::Vector2d& delta) {
  Loop loop(delta);
  const FollowerStateLayout& L = loop.law.layout();
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd s = generic(L.size, trial);
    s[L.beta] = 0.7 - 0.2 * trial;
    s[L.beta + 1] = -0.5 + 0.15 * trial;
    s[L.phi] = std::abs(s[L.phi]);
    // y = first block of x̂ (does not involve ξ_2), ξ_2 := α_1(y, s) (α_1 does not involve ξ), x := x̂
    const Eigen::VectorXd y = loop.xhat(s).head(2);
    s.segment(L.xi + 2, 2) = loop.law.alpha1_value(y, s);
    Eigen::VectorXd z(4 + L.size);
    z << loop.xhat(s), s;
    ASSERT_LT(loop.z2(z).norm(), 1e-14);
    ASSERT_LT((z.head(2) - y).norm(), 1e-14);
    const Eigen::VectorXd f = loop.field(z);
    const double vdot = along([&](const Eigen::VectorXd& p) { return loop.V(p); }, z, f);
    const Alpha1Evaluation a = loop.law.alpha1(y, s);
    const double phi = delta.cwiseAbs2().maxCoeff();
    double expected = -(1.0 + phi + 5.0) * a.z1.squaredNorm();
    for (int j = 0; j < 2; ++j)
      expected += a.z1[j] * a.alpha_bar[j] * (-delta[j] * nussbaum_gain(2, j + 1, s[L.beta + j]) - 1.0);
    EXPECT_NEAR(vdot, expected, 1e-6 * (1.0 + std::abs(expected))) << "trial " << trial;
  }
}

// Step 2 closed loop ((6.55) with (6.58), (6.65)): at any state
//   ż_2 = −(c_2 + ¼) z_2 − γ_2 J Jᵀ z_2 − J (Ω̂ − Ω) μ_2 − J ε_2,   J = ∂α_1/∂y.
void check_step2_identity(const Eigen::Vector2d& delta) {
  Loop loop(delta);
  const FollowerStateLayout& L = loop.law.layout();
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd z = generic(4 + L.size, trial);
    z[4 + L.beta] = 0.9 - 0.25 * trial;
    z[4 + L.beta + 1] = -0.4 + 0.1 * trial;
    const Eigen::VectorXd s = z.tail(L.size), y = z.head(2);
    const Eigen::VectorXd f = loop.field(z);
    const Eigen::VectorXd z2dot = along([&](const Eigen::VectorXd& p) -> Eigen::VectorXd { return loop.z2(p); }, z, f);
    const Alpha1Evaluation a = loop.law.alpha1(y, s);
    const Eigen::MatrixXd& J = a.d_alpha_dy;
    const Eigen::VectorXd z2 = loop.z2(z);
    Eigen::MatrixXd omega_hat(2, 6);
    omega_hat.row(0) = s.segment(L.Omega, 6).transpose();
    omega_hat.row(1) = s.segment(L.Omega + 6, 6).transpose();
    Eigen::VectorXd mu2(6);
    mu2 << s.segment(L.omega_offset(2) + 2, 2), s.segment(L.omega_offset(1) + 2, 2), s.segment(L.xi + 2, 2);
    const Eigen::VectorXd eps2 = (z.head(4) - loop.xhat(s)).tail(2);
    const Eigen::VectorXd expected =
        -(5.0 + 0.25) * z2 - J * (J.transpose() * z2) - J * ((omega_hat - loop.omega_true()) * mu2) - J * eps2;
    for (int k = 0; k < 2; ++k)
      EXPECT_NEAR(z2dot[k], expected[k], 1e-6 * (1.0 + std::abs(expected[k]))) << "trial " << trial << " k " << k;
  }
}

TEST(Lyapunov, Step1IdentityWithoutFaults) { check_step1_identity(Eigen::Vector2d(1.0, 1.0)); }
TEST(Lyapunov, Step1IdentityAfterFaults) { check_step1_identity(Eigen::Vector2d(-1.0, 0.7)); }
TEST(Lyapunov, Step2ClosedLoopWithoutFaults) { check_step2_identity(Eigen::Vector2d(1.0, 1.0)); }
TEST(Lyapunov, Step2ClosedLoopAfterFaults) { check_step2_identity(Eigen::Vector2d(0.3, -1.0)); }

void check_inequality(const Eigen::Vector2d& delta, double beta1, double beta2) {
  Loop loop(delta);
  const FollowerStateLayout& L = loop.law.layout();
  int checked = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd z(4 + L.size);
    z = generic(4 + L.size, trial);
    z[4 + L.beta] = beta1 + 0.05 * trial;
    z[4 + L.beta + 1] = beta2 - 0.03 * trial;
    z[4 + L.phi] = std::abs(z[4 + L.phi]);
    const Eigen::VectorXd f = loop.field(z);
    const double vdot = along([&](const Eigen::VectorXd& p) { return loop.V(p); }, z, f);
    const double b = loop.bound(z, f);
    EXPECT_LE(vdot, b + 1e-6 * (1.0 + std::abs(b) + std::abs(vdot)))
        << "trial " << trial << ": Vdot = " << vdot << ", bound = " << b;
    ++checked;
  }
  EXPECT_EQ(checked, 20);
}

TEST(Lyapunov, Inequality666HoldsWithoutFaults) { check_inequality(Eigen::Vector2d(1.0, 1.0), -0.4, 0.3); }
TEST(Lyapunov, Inequality666HoldsAfterAReverseFault) { check_inequality(Eigen::Vector2d(-1.0, 0.7), 0.9, -1.2); }
TEST(Lyapunov, Inequality666HoldsWithPartialLoss) { check_inequality(Eigen::Vector2d(0.3, 0.5), 1.6, 0.2); }

}  // namespace
}  // namespace resbed::ch6
