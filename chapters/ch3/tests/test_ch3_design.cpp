// LMI designs of chapter 3 (Theorems 3.3.1, 3.4.1, 3.5.1) on the section 3.6 network.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <iostream>
#include <Eigen/Eigenvalues>

#include "resbed/errors.hpp"
#include "chapters/ch3/ch3_design.hpp"

using namespace resbed;
using namespace resbed::lmi;
using Eigen::MatrixXd;

namespace {

MatrixXd row(std::initializer_list<double> v) {
  MatrixXd r(1, static_cast<Eigen::Index>(v.size()));
  Eigen::Index j = 0;
  for (double x : v) r(0, j++) = x;
  return r;
}

/// Section 3.6 (readings: docs/thesis-notes.md rows 22-38).
Ch3NetworkModel section_3_6() {
  Ch3NetworkModel m;
  m.A.resize(2, 2);
  m.A << -0.98, 0.40, 0.15, -0.75;
  m.Bw.resize(2, 1);
  m.Bw << 0.16, 0.18;
  m.G = MatrixXd::Identity(2, 2);
  m.U1 = MatrixXd::Identity(2, 2);
  m.U2 = 0.5 * MatrixXd::Identity(2, 2);
  m.g_gain = 1.0;
  m.h_gain = 0.5;
  m.ids = {1, 2, 3, 4};
  m.C = {row({0.82, 0.62}), row({0.75, 0.60}), row({0.74, 0.75}), row({0.75, 0.65})};
  m.Dv = {row({0.18}), row({0.12}), row({0.16}), row({0.14})};
  m.D1 = {row({0.22, 0.24}), row({0.20, 0.20}), row({0.10, 0.10}), row({0.16, 0.16})};
  m.D2 = {row({0.24}), row({0.20}), row({0.10}), row({0.10})};
  for (int i = 0; i < 4; ++i) m.H.push_back(row({1.0, 1.0}));
  MatrixXd slow(2, 2), fast(2, 2);
  slow << 0, -0.1, 0.1, 0;
  fast << 0, -1, 1, 0;
  m.S = {slow, slow, fast, slow};
  MatrixXd Lap(4, 4);
  Lap << 2, -1, 0, -1, -1, 2, 0, -1, -1, -1, 3, -1, -1, 0, -1, 2;
  m.adjacency = -Lap;
  m.adjacency.diagonal().setZero();
  return m;
}

Ch3HinfParams params(Ch3Uncertainty uncertainty, Ch3Stage stage) {
  Ch3HinfParams p;
  p.gamma = 0.3;
  p.uncertainty = uncertainty;
  p.M_x = row({1.0, 1.0});
  if (stage == Ch3Stage::kAntiDisturbance) p.M_p = row({1.0, 1.0});
  if (stage == Ch3Stage::kAttackResilient) p.M_p = row({1.0});
  return p;
}

void report(const Ch3HinfDesign& d) {
  std::cout << d.describe() << ": gamma_min " << (d.gamma_min_found ? std::to_string(d.gamma_min) : "none") << " ("
            << to_string(d.min_solution.status) << "), design gamma " << d.gamma_design << ", "
            << to_string(d.solution.status) << ", verified " << d.verification.passed << ", max Re "
            << d.max_real_eigenvalue << "\n";
}

}  // namespace

TEST(Ch3Design, ErrorMatrixIsTheDerivativeOfTheErrorOfEquation38) {
  // Hand-built e' of (3.8) for agent 1 with the consensus term, against the
  // global matrix: gains all distinct so that a misplaced block shows.
  const Ch3NetworkModel m = section_3_6();
  std::vector<Ch3AgentGains> g(4);
  for (int i = 0; i < 4; ++i) {
    g[i].id = i + 1;
    g[i].K = MatrixXd::Constant(2, 1, 0.3 + 0.1 * i);
    g[i].Kp = MatrixXd::Constant(2, 1, -0.2 + 0.05 * i);
    g[i].M = -0.5 * (i + 1) * MatrixXd::Identity(2, 2);
  }
  const MatrixXd At = ch3_error_matrix(m, Ch3Stage::kAntiDisturbance, g);
  ASSERT_EQ(At.rows(), 16);
  Eigen::VectorXd e = Eigen::VectorXd::LinSpaced(16, -1.0, 1.3);
  const Eigen::VectorXd de = At * e;
  // agent 1 (offset 0): e_x1 = e(0..1), e_d1 = e(2..3); neighbours 2 (offset 4) and 4 (offset 12).
  const Eigen::Vector2d ex1 = e.segment(0, 2), ed1 = e.segment(2, 2);
  const Eigen::Vector2d cons = (ex1 - e.segment(4, 2)) + (ex1 - e.segment(12, 2));
  const Eigen::Vector2d dx = (m.A - g[0].K * m.C[0]) * ex1 - g[0].K * m.D1[0] * ed1 + g[0].M * cons;
  const Eigen::Vector2d dd = (m.S[0] - g[0].Kp * m.D1[0]) * ed1 - g[0].Kp * m.C[0] * ex1;
  EXPECT_LT((de.segment(0, 2) - dx).norm(), 1e-12);
  EXPECT_LT((de.segment(2, 2) - dd).norm(), 1e-12);
}

TEST(Ch3Design, ThresholdFormula323) {
  // sqrt((lambda + eps) varepsilon + eps beta2) by hand: (2 + 0.5) 0.05 + 0.5 = 0.625.
  EXPECT_NEAR(ch3_threshold(2.0, 0.5, 0.05, 1.0), std::sqrt(0.625), 1e-15);
  // The thesis' pair eps = 0.5681, beta = 0.748 cannot satisfy (3.23) with beta2 = 1
  // for any lambda_max(P) >= 0: beta >= sqrt(eps) = 0.7537.
  EXPECT_GT(ch3_threshold(0.0, 0.5681, 0.05, 1.0), 0.748);
}

TEST(Ch3Design, OmegaAsWrittenIsInfeasibleOnSection36ForEveryGamma) {
  // docs/thesis-notes.md row 30: the Lipschitz S-procedure (and its polytopic
  // sharpening) admits A + Delta, ||Delta|| <= 1, and A + I is unstable.
  const Ch3NetworkModel m = section_3_6();
  for (Ch3Uncertainty u : {Ch3Uncertainty::kLipschitz, Ch3Uncertainty::kPolytopic})
    for (Ch3Stage s : {Ch3Stage::kAntiDisturbance, Ch3Stage::kAttackResilient}) {
      const Ch3HinfDesign d = design_ch3_hinf(m, s, params(u, s));
      report(d);
      EXPECT_FALSE(d.gamma_min_found) << kCh3Uncertainties.name(u) << " " << to_string(s);
      EXPECT_EQ(d.min_solution.status, SolveStatus::kInfeasible);
      EXPECT_FALSE(d.ok());
    }
  // A + I really is unstable (the reason):
  EXPECT_GT((m.A + MatrixXd::Identity(2, 2)).eigenvalues().real().maxCoeff(), 0.0);
}

TEST(Ch3Design, NominalVariantDesignsVerifyAndTheGainsGiveTheGuaranteedDecay) {
  const Ch3NetworkModel m = section_3_6();
  for (Ch3Stage s : {Ch3Stage::kAntiDisturbance, Ch3Stage::kAttackResilient, Ch3Stage::kBaseline}) {
    Ch3HinfParams p = params(Ch3Uncertainty::kNominal, s);
    p.decay = 0.2;
    const Ch3HinfDesign d = design_ch3_hinf(m, s, p);
    report(d);
    ASSERT_TRUE(d.ok()) << d.describe();
    ASSERT_TRUE(d.gamma_min_found);
    EXPECT_EQ(d.requested_feasible, d.gamma_min <= 0.3);
    EXPECT_DOUBLE_EQ(d.gamma_design, d.requested_feasible ? 0.3 : 1.1 * d.gamma_min);
    // Independent check from the per-agent gains alone: spectral abscissa <= -decay.
    const MatrixXd At = ch3_error_matrix(m, s, d.agents);
    EXPECT_LE(At.eigenvalues().real().maxCoeff(), -0.2 + 1e-9);
    for (const auto& g : d.agents) {
      EXPECT_EQ(g.K.rows(), 2);
      EXPECT_EQ(g.M.rows(), 2);
      EXPECT_EQ(g.Kp.rows(), s == Ch3Stage::kAntiDisturbance ? 2 : s == Ch3Stage::kAttackResilient ? 1 : 0);
    }
  }
}

TEST(Ch3Design, DetectorEpsilonIsMinimisedAndBetaFollows323) {
  const Ch3NetworkModel m = section_3_6();
  Ch3DetectorParams p;
  p.bound = 10.0;
  const Ch3DetectorDesign d = design_ch3_detector(m, p);
  ASSERT_TRUE(d.ok());
  EXPECT_GT(d.epsilon, 0.0);
  // Pi22 = D1^T D1 - eps I < 0 needs eps > max ||D1_i||^2 = 0.22^2 + 0.24^2.
  EXPECT_GT(d.epsilon, 0.22 * 0.22 + 0.24 * 0.24);
  EXPECT_NEAR(d.lambda_max_P, 10.0, 1e-3);  // minimising eps pushes P onto its bound
  EXPECT_DOUBLE_EQ(d.beta, ch3_threshold(d.lambda_max_P, d.epsilon, 0.05, 1.0));
  // A larger eps is still feasible, a smaller one is not (the minimum):
  p.bound = 100.0;
  const Ch3DetectorDesign wide = design_ch3_detector(m, p);
  ASSERT_TRUE(wide.ok());
  EXPECT_LE(wide.epsilon, d.epsilon + 1e-6);  // a larger feasible set cannot raise the minimum
}
