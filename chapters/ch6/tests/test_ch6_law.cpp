// ContainmentNussbaumLaw: α_{i,1} (6.50)-(6.52) by hand, its AutoDiff
// derivatives against finite differences, the adaptive laws (6.47)-(6.48),
// (6.53), (6.64), the control (6.58)/(6.65), and blow-ups as named errors.
// ContainmentNussbaumFollower and ContainmentLeader as sampled-data agents.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "chapters/ch6/containment_leader.hpp"
#include "chapters/ch6/containment_nussbaum_follower.hpp"
#include "chapters/ch6/containment_nussbaum_law.hpp"
#include "chapters/ch6/nussbaum.hpp"
#include "chapters/ch6/output_regressors.hpp"
#include "resbed/errors.hpp"

namespace resbed::ch6 {
namespace {

std::shared_ptr<const OutputRegressors> pendulum() { return std::make_shared<DoublePendulumRegressors>(); }

ContainmentNussbaumLaw thesis_law(GainMode mode = GainMode::kNussbaum) {
  ContainmentNussbaumParams p = ContainmentNussbaumParams::thesis_section_6_5();
  p.gain_mode = mode;
  return ContainmentNussbaumLaw(1, p, pendulum());
}

// A deterministic, generic controller state: entries spread over [−0.5, 0.5]
// (no symmetry that could hide an indexing error), β = (0.8, −0.6).
Eigen::VectorXd generic_state(const FollowerStateLayout& L) {
  Eigen::VectorXd s(L.size);
  for (int k = 0; k < L.size; ++k) s[k] = 0.5 * std::sin(1.7 * k + 0.3);
  s[L.beta] = 0.8;
  s[L.beta + 1] = -0.6;
  s[L.phi] = 0.9;
  return s;
}

FollowerHeldInputs held_inputs() {
  FollowerHeldInputs h;
  h.y = Eigen::Vector2d(0.3, -0.2);
  h.u = Eigen::Vector2d(0.7, -0.4);
  h.degree = 2.0;
  h.weighted = Eigen::Vector2d(0.1, 0.25);
  return h;
}

TEST(ContainmentLaw, LayoutOfThePendulumFollower) {
  const ContainmentNussbaumLaw law = thesis_law();  // layout() refers into the law: keep it alive
  const FollowerStateLayout& L = law.layout();
  EXPECT_EQ(L.qbar, 6);
  EXPECT_EQ(L.size, 48);
  EXPECT_EQ(L.omega0, 4);
  EXPECT_EQ(L.xi, 16);
  EXPECT_EQ(L.phi, 20);
  EXPECT_EQ(L.theta, 33);
  EXPECT_EQ(L.beta, 34);
  EXPECT_EQ(L.Omega, 36);
  const auto names = L.names();
  ASSERT_EQ(static_cast<int>(names.size()), 48);
  EXPECT_EQ(names[0], "eta1_1");
  EXPECT_EQ(names[20], "phi_hat");
  EXPECT_EQ(names[33], "theta_hat1_1");
  EXPECT_EQ(names[35], "beta2");
  EXPECT_EQ(names[47], "Omega_hat2_6");
}

TEST(ContainmentLaw, Alpha1ByHand) {
  // s = 0 except η_{1} = (0.05, −0.02), η_2 = (0.1, 0), ω_{0,2} = (0.2, 0.3),
  // ω_{2,2} = (0.01, 0), φ̂ = 1, Θ̂_{1,1} = 0.5 (first entry), θ̂_1 = 0.4,
  // β = (0.5, −0.3); y = (0.2, −0.1); γ_1 = 1, c_1 = 5.
  const ContainmentNussbaumLaw law = thesis_law();
  const FollowerStateLayout& L = law.layout();
  Eigen::VectorXd s = Eigen::VectorXd::Zero(L.size);
  s.segment(L.eta, 2) << 0.05, -0.02;
  s.segment(L.eta + 2, 2) << 0.1, 0.0;
  s.segment(L.omega0 + 2, 2) << 0.2, 0.3;
  s.segment(L.omega_offset(2) + 2, 2) << 0.01, 0.0;
  s[L.phi] = 1.0;
  s[L.Theta] = 0.5;
  s[L.theta] = 0.4;
  s[L.beta] = 0.5;
  s[L.beta + 1] = -0.3;
  const Eigen::Vector2d y(0.2, -0.1);
  const Eigen::Vector2d z1(0.15, -0.08);
  const Eigen::Vector2d varpi1 = z1 + Eigen::Vector2d(0.2, 0.3) - Eigen::Vector2d(0.1, 0.0);  // (0.25, 0.22)
  // μ_1 = [ϖ_1; f_{2,1} + ω_{2,2}; f_{1,1} + ω_{1,2}] = [0.25, 0.22, 0.01, 0, 0, 0]
  const double abar2 = -6.0 * z1[1];                          // −(c + φ̂) z_{1,2} − Θ̂_2ᵀμ (Θ̂_2 = 0)
  const double alpha2 = nussbaum_gain(2, 2, -0.3) * abar2;
  const double abar1 = -6.0 * z1[0] - 0.5 * varpi1[0] - 0.4 * alpha2;  // − Θ̂_1ᵀμ − θ̂_1 X_1
  const double alpha1 = nussbaum_gain(2, 1, 0.5) * abar1;
  const Alpha1Evaluation a = law.alpha1(y, s);
  EXPECT_NEAR(a.mu1[0], 0.25, 1e-15);
  EXPECT_NEAR(a.mu1[1], 0.22, 1e-15);
  EXPECT_NEAR(a.mu1[2], 0.01, 1e-15);
  EXPECT_NEAR(a.alpha_bar[1], abar2, 1e-14);
  EXPECT_NEAR(a.alpha_bar[0], abar1, 1e-14);
  EXPECT_NEAR(a.alpha[1], alpha2, 1e-14);
  EXPECT_NEAR(a.alpha[0], alpha1, 1e-14);
  EXPECT_NEAR(law.alpha1_value(y, s)[0], alpha1, 1e-14);
  // fixed-sign ablation: α = ᾱ (s_j = +1)
  const Alpha1Evaluation f = thesis_law(GainMode::kFixedSign).alpha1(y, s);
  EXPECT_NEAR(f.alpha[1], abar2, 1e-14);
  EXPECT_NEAR(f.alpha[0], -6.0 * z1[0] - 0.5 * varpi1[0] - 0.4 * abar2, 1e-14);
}

void expect_ad_matches_fd(const ContainmentNussbaumLaw& law) {
  const FollowerStateLayout& L = law.layout();
  const Eigen::VectorXd s = generic_state(L);
  const FollowerHeldInputs held = held_inputs();
  Eigen::VectorXd s_dot;
  law.derivatives(0.0, s, held, s_dot);
  Eigen::VectorXd random_dir(L.size);
  for (int k = 0; k < L.size; ++k) random_dir[k] = std::cos(0.9 * k * k + 0.1);
  const double h = 1e-6;
  for (const Eigen::VectorXd* dir : {&s_dot, &random_dir}) {
    const Alpha1Evaluation a = law.alpha1(held.y, s, dir);
    for (int i = 0; i < 2; ++i) {
      Eigen::VectorXd yp = held.y, ym = held.y;
      yp[i] += h;
      ym[i] -= h;
      const Eigen::VectorXd fd = (law.alpha1_value(yp, s) - law.alpha1_value(ym, s)) / (2 * h);
      for (int k = 0; k < 2; ++k)
        EXPECT_NEAR(a.d_alpha_dy(k, i), fd[k], 1e-7 * std::max(1.0, std::abs(fd[k]))) << "d alpha_" << k + 1 << "/d y_" << i + 1;
    }
    const Eigen::VectorXd fd_dir =
        (law.alpha1_value(held.y, s + h * *dir) - law.alpha1_value(held.y, s - h * *dir)) / (2 * h);
    for (int k = 0; k < 2; ++k)
      EXPECT_NEAR(a.d_alpha_dir[k], fd_dir[k], 1e-7 * std::max(1.0, std::abs(fd_dir[k]))) << "d alpha/d Psi Psi', k " << k;
    EXPECT_GT(a.d_alpha_dy.cwiseAbs().maxCoeff(), 0.1);  // not trivially zero
    EXPECT_GT(a.d_alpha_dir.cwiseAbs().maxCoeff(), 0.1);
  }
}

TEST(ContainmentLaw, AutoDiffDerivativesMatchFiniteDifferences) { expect_ad_matches_fd(thesis_law()); }
TEST(ContainmentLaw, AutoDiffDerivativesMatchFiniteDifferencesFixedSign) {
  expect_ad_matches_fd(thesis_law(GainMode::kFixedSign));
}

TEST(ContainmentLaw, AdaptiveLawsAndFilters) {
  const ContainmentNussbaumLaw law = thesis_law();
  const FollowerStateLayout& L = law.layout();
  const Eigen::VectorXd s = generic_state(L);
  const FollowerHeldInputs held = held_inputs();
  Eigen::VectorXd sd;
  law.derivatives(0.0, s, held, sd);
  const Alpha1Evaluation a = law.alpha1(held.y, s);
  // (6.11)/(6.15) with ρ = 2: η̇_1 = η_2, η̇_2 = −σ(deg ψ − Σ a ψ_j) − η_2, ψ = η_1 + η_2
  const Eigen::Vector2d eta1 = s.segment(0, 2), eta2 = s.segment(2, 2);
  EXPECT_LT((sd.segment(0, 2) - eta2).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((sd.segment(2, 2) - (-(2.0 * (eta1 + eta2) - held.weighted) - eta2)).cwiseAbs().maxCoeff(), 1e-15);
  // (6.29) ω̇_0 = A_c ω_0 + K_c y; (6.31) ξ̇ = A_c ξ + E_2 ū
  const Eigen::MatrixXd ac = law.k_filters().ac(), kc = law.k_filters().kc();
  EXPECT_LT((sd.segment(L.omega0, 4) - (ac * s.segment(L.omega0, 4) + kc * held.y)).cwiseAbs().maxCoeff(), 1e-15);
  Eigen::Vector4d e2u;
  e2u << 0, 0, held.u;
  EXPECT_LT((sd.segment(L.xi, 4) - (ac * s.segment(L.xi, 4) + e2u)).cwiseAbs().maxCoeff(), 1e-15);
  // (6.30) with f_1 = [0, 0, sin y]
  Eigen::Vector4d f1;
  f1 << 0, 0, std::sin(0.3), std::sin(-0.2);
  EXPECT_LT((sd.segment(L.omega_offset(1), 4) - (ac * s.segment(L.omega_offset(1), 4) + f1)).cwiseAbs().maxCoeff(), 1e-15);
  // (6.47), (6.48), (6.53) with g = 5, Ξ = I, Γ_1 = 2, γ̄ = 1
  EXPECT_NEAR(sd[L.phi], 5.0 * a.z1.squaredNorm(), 1e-15);
  EXPECT_LT((sd.segment(L.Theta, 6) - a.mu1 * a.z1[0]).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((sd.segment(L.Theta + 6, 6) - a.mu1 * a.z1[1]).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(sd[L.theta], 2.0 * a.alpha[1] * a.z1[0], 1e-14);
  EXPECT_NEAR(sd[L.beta], a.z1[0] * a.alpha_bar[0], 1e-15);
  EXPECT_NEAR(sd[L.beta + 1], a.z1[1] * a.alpha_bar[1], 1e-15);
  // (6.64): Ω̂̇_j = Λ μ_2 Σ_k ∂α_{1,k}/∂y_j z_{2,k}, μ_2 = [ω_{2,2}; ω_{1,2}; ξ_2] (f_{p,1} = 0)
  const Eigen::Vector2d z2 = s.segment(L.xi + 2, 2) - a.alpha;
  Eigen::VectorXd mu2(6);
  mu2 << s.segment(L.omega_offset(2) + 2, 2), s.segment(L.omega_offset(1) + 2, 2), s.segment(L.xi + 2, 2);
  for (int j = 0; j < 2; ++j) {
    const double w = a.d_alpha_dy(0, j) * z2[0] + a.d_alpha_dy(1, j) * z2[1];
    EXPECT_LT((sd.segment(L.Omega + 6 * j, 6) - mu2 * w).cwiseAbs().maxCoeff(), 1e-13) << "Omega_hat" << j + 1;
  }
}

TEST(ContainmentLaw, FixedSignAblationFreezesBeta) {
  const ContainmentNussbaumLaw law = thesis_law(GainMode::kFixedSign);
  const FollowerStateLayout& L = law.layout();
  Eigen::VectorXd sd;
  law.derivatives(0.0, generic_state(L), held_inputs(), sd);
  EXPECT_EQ(sd[L.beta], 0.0);
  EXPECT_EQ(sd[L.beta + 1], 0.0);
  EXPECT_NE(sd[L.phi], 0.0);  // the other adaptive laws run
}

TEST(ContainmentLaw, ControlComposedAsInEquation658) {
  // ū = −(c_2 + ¼) z_2 + ϖ_2 − J Ω̂ μ_2 − γ_2 J Jᵀ z_2, ϖ_2 = k̄_2 ξ_1 + J ω_{0,2} + ∂α/∂Ψ Ψ̇,
  // rebuilt with finite-difference derivatives (independent of AutoDiff).
  const ContainmentNussbaumLaw law = thesis_law();
  const FollowerStateLayout& L = law.layout();
  const Eigen::VectorXd s = generic_state(L);
  const FollowerHeldInputs held = held_inputs();
  const ControlEvaluation c = law.control(0.0, s, held);
  Eigen::VectorXd sd;
  law.derivatives(0.0, s, held, sd);
  const double h = 1e-6;
  Eigen::Matrix2d J;
  for (int i = 0; i < 2; ++i) {
    Eigen::VectorXd yp = held.y, ym = held.y;
    yp[i] += h;
    ym[i] -= h;
    J.col(i) = (law.alpha1_value(yp, s) - law.alpha1_value(ym, s)) / (2 * h);
  }
  const Eigen::VectorXd dir = (law.alpha1_value(held.y, s + h * sd) - law.alpha1_value(held.y, s - h * sd)) / (2 * h);
  const Eigen::Vector2d alpha = law.alpha1_value(held.y, s);
  const Eigen::Vector2d xi1 = s.segment(L.xi, 2), xi2 = s.segment(L.xi + 2, 2);
  const Eigen::Vector2d z2 = xi2 - alpha;
  Eigen::VectorXd mu2(6);
  mu2 << s.segment(L.omega_offset(2) + 2, 2), s.segment(L.omega_offset(1) + 2, 2), xi2;
  Eigen::MatrixXd omega_hat(2, 6);
  omega_hat.row(0) = s.segment(L.Omega, 6).transpose();
  omega_hat.row(1) = s.segment(L.Omega + 6, 6).transpose();
  const Eigen::Vector2d varpi2 = 1.0 * xi1 + J * s.segment(L.omega0 + 2, 2) + dir;
  const Eigen::Vector2d u = -(5.0 + 0.25) * z2 + varpi2 - J * omega_hat * mu2 - 1.0 * J * J.transpose() * z2;
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(c.u[k], u[k], 1e-6 * std::max(1.0, std::abs(u[k])));
  EXPECT_LT((c.z2 - z2).cwiseAbs().maxCoeff(), 1e-14);
  // ξ̇ (hence held.u) does not enter: α_{i,1} does not depend on ξ for m_i = 0
  FollowerHeldInputs other = held;
  other.u = Eigen::Vector2d(-3.0, 8.0);
  EXPECT_LT((law.control(0.0, s, other).u - c.u).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ContainmentLaw, BlowUpIsANamedSolverError) {
  const ContainmentNussbaumLaw law = thesis_law();
  const FollowerStateLayout& L = law.layout();
  Eigen::VectorXd s = generic_state(L);
  s[L.beta] = 30.0;  // e^{900} overflows
  Eigen::VectorXd sd;
  try {
    law.derivatives(1.25, s, held_inputs(), sd);
    FAIL() << "expected SolverError";
  } catch (const SolverError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("agent 1 (containment_nussbaum)"), std::string::npos) << what;
    EXPECT_NE(what.find("t = 1.25"), std::string::npos) << what;
    EXPECT_NE(what.find("Omega_hat1_1"), std::string::npos) << what;  // ∂α/∂y is infinite first there
  }
  EXPECT_THROW(law.control(1.25, s, held_inputs()), SolverError);
}

TEST(ContainmentLaw, RejectsUnsupportedShapes) {
  ContainmentNussbaumParams p = ContainmentNussbaumParams::thesis_section_6_5();
  p.Xi.pop_back();
  EXPECT_THROW(ContainmentNussbaumLaw(1, p, pendulum()), Error);
  p = ContainmentNussbaumParams::thesis_section_6_5();
  p.rho = 1;
  EXPECT_THROW(ContainmentNussbaumLaw(1, p, pendulum()), Error);
  EXPECT_THROW(ContainmentNussbaumLaw(1, ContainmentNussbaumParams::thesis_section_6_5(), nullptr), Error);
}

TEST(ContainmentFollower, SampleDecidesEventsAndTransmitsPsi) {
  ContainmentNussbaumFollower f(1, ContainmentNussbaumParams::thesis_section_6_5(), pendulum(), {{2, 1.0}, {4, 1.0}});
  f.sample(0.0, Eigen::Vector2d(0.1, 0.4), {});
  ASSERT_TRUE(f.transmission().has_value());  // t_{i,0} = 0 is an event
  EXPECT_EQ(*f.transmission(), Eigen::Vector2d::Zero());
  EXPECT_TRUE(f.actuation().allFinite());
  EXPECT_EQ(f.record().size(), 11);
  f.advance(1e-3);
  // ψ_4 arrives: ψ̇_1 = −σ (ψ_1 − ψ_4)
  f.sample(1e-3, Eigen::Vector2d(0.1, 0.4), {{4, Eigen::Vector2d(0.3, -0.1)}});
  const Eigen::Vector2d psi = f.diagnostics().psi;
  EXPECT_LT((f.diagnostics().psi_rate - (-(psi - Eigen::Vector2d(0.3, -0.1)))).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_FALSE(f.transmission().has_value());  // ||ψ̄|| tiny after one step
  f.advance(2e-3);
  EXPECT_THROW(f.sample(2e-3, Eigen::Vector2d(0.1, 0.4), {{3, Eigen::Vector2d(0, 0)}}), Error);  // not a neighbour
  EXPECT_THROW(f.sample(5e-3, Eigen::Vector2d(0.1, 0.4), {}), Error);                             // wrong time
}

TEST(ContainmentFollower, BetaAboveLimitNamesAgentAndQuantity) {
  ContainmentNussbaumParams p = ContainmentNussbaumParams::thesis_section_6_5();
  p.beta_limit = 1e-4;
  ContainmentNussbaumFollower f(3, p, pendulum(), {{2, 1.0}});
  f.sample(0.0, Eigen::Vector2d(0.5, -0.5), {});
  try {
    for (int k = 0; k < 100; ++k) {
      f.advance((k + 1) * 1e-3);
      f.sample((k + 1) * 1e-3, Eigen::Vector2d(0.5, -0.5), {});
    }
    FAIL() << "expected SolverError";
  } catch (const SolverError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("agent 3 (containment_nussbaum)"), std::string::npos) << what;
    EXPECT_NE(what.find("exceeds beta_limit"), std::string::npos) << what;
    EXPECT_NE(what.find("beta = ["), std::string::npos) << what;
  }
}

TEST(ContainmentLeader, SteadyStateStartStaysOnTheSinusoid) {
  // ÿ + 2ẏ + y = A sin(ωt + φ): steady state A/(1+ω²) sin(ωt + φ − 2 atan ω).
  ContainmentLeader l(4, thesis_leader_reference(4), 0.05, 1.0, EventTrigger::Mode::kEvent, LeaderStart::kSteadyState);
  for (int k = 0; k < 200; ++k) {
    l.sample(k * 0.05);
    l.advance((k + 1) * 0.05);
  }
  const double t = 10.0, w = 0.3, g = 1.0 / (1.0 + w * w), shift = -2.0 * std::atan(w);
  EXPECT_NEAR(l.output()[0], g * std::sin(w * t + shift), 1e-8);
  EXPECT_NEAR(l.output()[1], g * std::sin(w * t + std::numbers::pi / 2 + shift), 1e-8);
  EXPECT_NEAR(l.output_rate()[0], g * w * std::cos(w * t + shift), 1e-8);
  EXPECT_LT(l.trigger().events(), l.trigger().decisions());
  EXPECT_GT(l.trigger().events(), 1);
}

TEST(ContainmentLeader, ThesisReferences) {
  const double t = 2.0, pi = std::numbers::pi;
  EXPECT_NEAR(thesis_leader_reference(5).value(t)[0], 1.4 * std::sin(0.3 * t + 0.15 * pi), 1e-15);
  EXPECT_NEAR(thesis_leader_reference(5).value(t)[1], std::cos(0.3 * t + 0.15 * pi), 1e-15);
  EXPECT_NEAR(thesis_leader_reference(6).value(t)[1], 1.6 * std::cos(0.3 * t), 1e-15);
  EXPECT_NEAR(thesis_leader_reference(4).value(t)[0], std::sin(0.3 * t), 1e-15);
  EXPECT_THROW(thesis_leader_reference(3), Error);
}

}  // namespace
}  // namespace resbed::ch6
