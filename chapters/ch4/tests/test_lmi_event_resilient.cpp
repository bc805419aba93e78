// LMI design of Theorem 4.5.1 (chapter-4 resilient estimator gains).
#include <gtest/gtest.h>

#include "resbed/lmi/block_matrix.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdlib>

#include "resbed/errors.hpp"
#include "chapters/ch4/event_resilient_design.hpp"
#include "chapters/ch4/event_resilient_design_kind.hpp"
#include "plant/linear_exosystem/linear_exosystem_spec.hpp"
#include "resbed/scenario.hpp"

using namespace resbed;
using namespace resbed::lmi;
using Eigen::MatrixXd;

namespace {
/// The thesis' section 4.6 data (docs/lmi.md: D_i is the transpose of the printed
/// matrix, C_i measures coordinates i and i+1 mod 4, F = 1_4).
EventResilientModel section46() {
  EventResilientModel m;
  m.A.resize(4, 4);
  m.A << -0.837, 0.5427, 0, 0, -0.5427, -0.837, 0, 0, 0, 0, -0.9851, 0, 0, 0, 0, -0.9556;
  m.B = MatrixXd::Identity(4, 4);
  m.S.resize(4, 4);
  m.S << 1.5, 0, -3, 0, 0, -1.5, 0, 3, 3, 0, -1.5, 0, -3, 0, 1.5, 0;
  m.F = MatrixXd::Ones(4, 1);
  MatrixXd D(2, 4);
  D << 0.24, 0.42, 0.16, 0.18, 0.22, 0.4, 0.16, 0.16;
  const double W[4][2] = {{3.7, 1.4}, {3.09, 1.56}, {1.5, 1.29}, {2.78, 1.42}};
  for (int i = 0; i < 4; ++i) {
    MatrixXd C = MatrixXd::Zero(2, 4);
    C(0, i) = 1;
    C(1, (i + 1) % 4) = 1;
    m.ids.push_back(i + 1);
    m.C.push_back(C);
    m.D.push_back(D);
    MatrixXd Wi(1, 2);
    Wi << W[i][0], W[i][1];
    m.W.push_back(Wi);
  }
  m.adjacency.resize(4, 4);
  m.adjacency << 0, 1, 0, 1, 1, 0, 1, 0, 0, 1, 0, 1, 1, 0, 1, 0;
  return m;
}


double lambda_max_sym(const MatrixXd& m) {
  return Eigen::SelfAdjointEigenSolver<MatrixXd>(0.5 * (m + m.transpose())).eigenvalues().maxCoeff();
}

const EventResilientDesign& thesis_design() {
  static const EventResilientDesign d = design_event_resilient(section46(), EventResilientDesignParams{});
  return d;
}
}  // namespace

TEST(EventResilient, StackedMatricesOfSection46) {
  const auto st = event_resilient_stacked(section46());
  EXPECT_EQ(st.Atil.rows(), 32);
  EXPECT_EQ(st.Ctil.rows(), 8);
  EXPECT_EQ(st.Ctil.cols(), 32);
  EXPECT_EQ(st.Ltil.rows(), 16);
  EXPECT_EQ(st.Ltil.cols(), 32);
  MatrixXd lap(4, 4);
  lap << 2, -1, 0, -1, -1, 2, -1, 0, 0, -1, 2, -1, -1, 0, -1, 2;
  EXPECT_EQ(st.Lap, lap);
  // Atil block (1, 5) is B = I: xtilde_1 is driven by dtilde_1.
  EXPECT_EQ(st.Atil.block(0, 16, 4, 4), MatrixXd::Identity(4, 4));
  EXPECT_EQ(st.Ltil.block(0, 20, 4, 4), -MatrixXd::Identity(4, 4));  // Lap_12 B
}

TEST(EventResilient, ThesisWIsFeasibleAndVerified) {
  const auto& d = thesis_design();
  ASSERT_TRUE(d.ok()) << d.describe() << ": " << to_string(d.solution.status) << " " << d.verification.summary();
  EXPECT_EQ(d.solution.status, SolveStatus::kSolved);
  EXPECT_TRUE(d.verification.passed);
  EXPECT_EQ(d.equalities, 16);  // (4.24): 4 agents x n_x rows
  EXPECT_LT(d.reduced, d.unknowns);
  // theta1 and theta3 within their bounds, kappa = the objective.
  EXPECT_GT(d.theta1, 0.0);
  EXPECT_LE(d.theta1, 0.05 + 1e-7);
  EXPECT_GE(d.theta3, 0.01 - 1e-9);
  EXPECT_NEAR(d.kappa, d.solution.objective, 1e-9);
}

TEST(EventResilient, EqualityHoldsAndNeedsPositiveFtCtWt) {
  const auto m = section46();
  const auto& d = thesis_design();
  ASSERT_TRUE(d.ok());
  // F^T C_i^T W_i^T = sum of the entries of W_i (C_i selects two coordinates, F = 1_4).
  const double sums[4] = {5.1, 4.65, 2.79, 4.2};
  for (int i = 0; i < 4; ++i) {
    const auto& g = d.agents[i];
    EXPECT_NEAR(g.FtCtWt, sums[i], 1e-12);
    EXPECT_LT((g.P1 * m.F - m.C[i].transpose() * m.W[i].transpose()).cwiseAbs().maxCoeff(), 1e-7);
    EXPECT_LT(g.equality_residual, 1e-7);
    // Consequence: F^T P1_i F = sum(W_i) = 1^T P1_i 1 >= 4 lambda_min(P1_i).
    EXPECT_NEAR((m.F.transpose() * g.P1 * m.F)(0, 0), sums[i], 1e-6);
  }
}

TEST(EventResilient, GainsHavePerAgentShapes) {
  const auto& d = thesis_design();
  ASSERT_TRUE(d.ok());
  ASSERT_EQ(d.agents.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    const auto& g = d.agents[i];
    EXPECT_EQ(g.id, i + 1);
    EXPECT_EQ(g.K.rows(), 4);
    EXPECT_EQ(g.K.cols(), 2);
    EXPECT_EQ(g.G.rows(), 4);
    EXPECT_EQ(g.G.cols(), 2);
    EXPECT_EQ(g.M.rows(), 4);
    EXPECT_EQ(g.M.cols(), 4);
    EXPECT_EQ(g.J.rows(), 4);
    EXPECT_EQ(g.J.cols(), 4);
    EXPECT_EQ(g.W.rows(), 1);
    EXPECT_EQ(g.W.cols(), 2);
    EXPECT_TRUE(g.K.allFinite() && g.G.allFinite() && g.M.allFinite() && g.J.allFinite());
    // ||K_i|| = ||P1_i^-1 Q1_i|| <= ||Q1_i|| / lambda_min(P1_i) <= kappa / p_min.
    const double bound = d.kappa / 0.2 + 1e-6;
    for (const MatrixXd* X : {&g.K, &g.G, &g.M, &g.J})
      EXPECT_LE(Eigen::JacobiSVD<MatrixXd>(*X).singularValues()(0), bound);
  }
}

TEST(EventResilient, ClosedLoopIsHurwitzAndTheUnSchuredLmiHolds) {
  // Rebuild everything from the recovered per-agent gains, independently of the design's own matrices.
  const auto m = section46();
  const auto& d = thesis_design();
  ASSERT_TRUE(d.ok());
  std::vector<MatrixXd> K, G, M, J, P1, P2, Ab, Bb, Sb;
  for (const auto& g : d.agents) {
    K.push_back(g.K), G.push_back(g.G), M.push_back(g.M), J.push_back(g.J), P1.push_back(g.P1), P2.push_back(g.P2);
    Ab.push_back(m.A), Bb.push_back(m.B), Sb.push_back(m.S);
  }
  MatrixXd lap(4, 4);
  lap << 2, -1, 0, -1, -1, 2, -1, 0, 0, -1, 2, -1, -1, 0, -1, 2;
  MatrixXd Lx = MatrixXd::Zero(16, 16), Ld = MatrixXd::Zero(16, 16);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      Lx.block(4 * i, 4 * j, 4, 4) = lap(i, j) * MatrixXd::Identity(4, 4);
      Ld.block(4 * i, 4 * j, 4, 4) = lap(i, j) * m.B;
    }
  MatrixXd Atil = MatrixXd::Zero(32, 32), Ctil(8, 32), Ltil(16, 32), Kt(32, 8), Mt(32, 16);
  Atil << resbed::lmi::block_diagonal(Ab), resbed::lmi::block_diagonal(Bb), MatrixXd::Zero(16, 16), resbed::lmi::block_diagonal(Sb);
  Ctil << resbed::lmi::block_diagonal(m.C), resbed::lmi::block_diagonal(m.D);
  Ltil << Lx, Ld;
  Kt << resbed::lmi::block_diagonal(K), resbed::lmi::block_diagonal(G);
  Mt << resbed::lmi::block_diagonal(M), resbed::lmi::block_diagonal(J);
  const MatrixXd Acl = Atil - Kt * Ctil + Mt * Ltil;
  EXPECT_LT((Acl - d.closed_loop).cwiseAbs().maxCoeff(), 1e-9);
  const double abscissa = Acl.eigenvalues().real().maxCoeff();
  EXPECT_LT(abscissa, 0.0);
  EXPECT_NEAR(abscissa, d.max_real_eigenvalue, 1e-9);
  // Lyapunov: H{P A_cl} + (1/theta1) R R^T + theta3 P Itil Itil^T P + Theta I < 0 with R = P Mtil
  // (the dimensionally fixed (4.23)), which also gives the decay V' <= -Theta |chi|^2 without attacks.
  MatrixXd P = MatrixXd::Zero(32, 32);
  P.topLeftCorner(16, 16) = resbed::lmi::block_diagonal(P1);
  P.bottomRightCorner(16, 16) = resbed::lmi::block_diagonal(P2);
  const MatrixXd R = P * Mt;
  MatrixXd Itil = MatrixXd::Zero(32, 16);
  Itil.bottomRows(16).setIdentity();
  const MatrixXd PAcl = P * Acl;
  const MatrixXd lmi = PAcl + PAcl.transpose() + R * R.transpose() / d.theta1 +
                       d.theta3 * P * Itil * Itil.transpose() * P + d.Theta * MatrixXd::Identity(32, 32);
  EXPECT_LT(lambda_max_sym(lmi), 0.0);
}

TEST(EventResilient, Conditions425And426) {
  const auto& d = thesis_design();
  ASSERT_TRUE(d.ok());
  // Ring of 4: Laplacian eigenvalues 0, 2, 2, 4, so ||Lap|| = 4.
  EXPECT_NEAR(d.bounds.lap_norm, 4.0, 1e-12);
  for (const auto& g : d.agents) {
    EXPECT_DOUBLE_EQ(g.condition_425_lhs, 1.1);
    EXPECT_NEAR(g.condition_425_rhs, 16.0 * d.theta1 - 0.2, 1e-12);
    EXPECT_TRUE(g.condition_425);  // theta1 <= 0.05: rhs <= 0.6 < 1.1
  }
  EXPECT_TRUE(d.conditions_425);
  // (4.26) from the per-agent P blocks (||B|| = 1, a1 = 0.03, sigma = 0.05, varrho_0 = varrho_1 / 2).
  double lmin = INFINITY, lmax = -INFINITY;
  for (const auto& g : d.agents)
    for (const MatrixXd* X : {&g.P1, &g.P2}) {
      const auto ev = Eigen::SelfAdjointEigenSolver<MatrixXd>(*X).eigenvalues();
      lmin = std::min(lmin, ev.minCoeff());
      lmax = std::max(lmax, ev.maxCoeff());
    }
  EXPECT_NEAR(d.bounds.lambda_min_P, lmin, 1e-9);
  EXPECT_NEAR(d.bounds.lambda_max_P, lmax, 1e-9);
  EXPECT_GE(lmin, 0.2 - 1e-7);
  EXPECT_LE(lmax, 10.0 + 1e-7);
  EXPECT_NEAR(d.bounds.Lambda, 4.0 / lmin, 1e-9);
  const double v1 = std::min({0.3 / lmax, 0.03, 4 * (1.1 + 0.2 - 16 * d.theta1)});
  EXPECT_NEAR(d.bounds.varrho1, v1, 1e-12);
  const double v2 = std::max({d.bounds.lambda_max_H1 / lmin, 16 * d.theta1 * 4.0 / lmin, 0.03, 2 * d.theta1});
  EXPECT_NEAR(d.bounds.varrho2, v2, 1e-9);
  EXPECT_NEAR(d.bounds.ell_max, (v1 - v1 / 2) / ((v1 + v2) * 0.05), 1e-12);
  EXPECT_GT(d.bounds.ell_max, 0.0);
}

TEST(EventResilient, DesigningWCanOnlyLowerTheOptimum) {
  EventResilientDesignParams p;
  p.design_W = true;
  const auto d = design_event_resilient(section46(), p);
  ASSERT_TRUE(d.ok()) << to_string(d.solution.status) << " " << d.verification.summary();
  const auto m = section46();
  for (int i = 0; i < 4; ++i) {
    const auto& g = d.agents[i];
    ASSERT_EQ(g.W.cols(), 2);
    EXPECT_LT((g.P1 * m.F - m.C[i].transpose() * g.W.transpose()).cwiseAbs().maxCoeff(), 1e-7);
    EXPECT_GT(g.FtCtWt, 0.0);  // forced by P1_i > 0: F^T P1_i F > 0
  }
  // The thesis' W_i are one admissible choice of the designed W_i.
  EXPECT_LE(d.kappa, thesis_design().kappa + 1e-6);
  EXPECT_LT(d.max_real_eigenvalue, 0.0);
}

TEST(EventResilient, NegativeFtCtWtIsInfeasible) {
  // F^T C_3^T W_3^T = -2.79 < 0, but (4.24) gives F^T P1_3 F = F^T C_3^T W_3^T, impossible with P1_3 > 0.
  auto m = section46();
  m.W[2] = -m.W[2];
  const auto d = design_event_resilient(m, EventResilientDesignParams{});
  EXPECT_FALSE(d.ok());
  EXPECT_EQ(d.solution.status, SolveStatus::kInfeasible);
  EXPECT_NEAR(d.agents[2].FtCtWt, -2.79, 1e-12);
  EXPECT_NE(d.describe().find("(4.23)"), std::string::npos);
}

TEST(EventResilient, TooLargeLowerBoundOnPIsInfeasible) {
  // 1^T P1_3 1 = sum(W_3) = 2.79 < 4 p_min for p_min = 0.75: (4.24) and P1_3 >= p_min I contradict.
  EventResilientDesignParams p;
  p.p_min = 0.75;
  const auto d = design_event_resilient(section46(), p);
  EXPECT_FALSE(d.ok());
  EXPECT_EQ(d.solution.status, SolveStatus::kInfeasible);
}

TEST(EventResilient, ScalarHandCase) {
  // N = 1, n_x = n_d = 1: x' = -x + d, d' = -d, y = x + d, F = 1, W = 0.5, no neighbours.
  // (4.24): P1 * 1 = 1 * 0.5, so P1 = 0.5 exactly. Atil = [[-1, 1], [0, -1]] is Hurwitz and
  // P = diag(0.5, 1) satisfies the LMI with Q = R = 0:
  //   H{P Atil} + Theta I + theta3 P Itil Itil^T P = [[-1 + 0.3, 0.5], [0.5, -2 + 0.3 + 0.01]]
  //   = [[-0.7, 0.5], [0.5, -1.69]] < 0 (trace < 0, det = 0.933 > 0),
  // so the minimal gain bound is kappa = 0.
  EventResilientModel m;
  m.A = MatrixXd::Constant(1, 1, -1);
  m.B = MatrixXd::Constant(1, 1, 1);
  m.S = MatrixXd::Constant(1, 1, -1);
  m.F = MatrixXd::Constant(1, 1, 1);
  m.ids = {1};
  m.C = {MatrixXd::Constant(1, 1, 1)};
  m.D = {MatrixXd::Constant(1, 1, 1)};
  m.W = {MatrixXd::Constant(1, 1, 0.5)};
  m.adjacency = MatrixXd::Zero(1, 1);
  const auto d = design_event_resilient(m, EventResilientDesignParams{});
  ASSERT_TRUE(d.ok()) << to_string(d.solution.status) << " " << d.verification.summary();
  EXPECT_NEAR(d.agents[0].P1(0, 0), 0.5, 1e-7);
  EXPECT_NEAR(d.kappa, 0.0, 1e-5);
  EXPECT_NEAR(d.bounds.lap_norm, 0.0, 1e-12);
  EXPECT_NEAR(d.agents[0].condition_425_rhs, -0.2, 1e-12);  // theta1 ||Lap||^2 - q with ||Lap|| = 0
  // Gains ~ 0: A_cl ~ Atil, eigenvalue -1 (double; a gain of size eps moves it by ~sqrt(eps)).
  EXPECT_NEAR(d.max_real_eigenvalue, -1.0, 1e-2);
}

TEST(EventResilient, TwoAgentLaplacianNorm) {
  // N = 2 scalar plants, a_12 = a_21 = 1: Lap = [[1, -1], [-1, 1]], ||Lap|| = 2, so
  // (4.25) reads rho > 4 theta1 - q.
  EventResilientModel m;
  m.A = MatrixXd::Constant(1, 1, -1);
  m.B = MatrixXd::Constant(1, 1, 1);
  m.S = MatrixXd::Constant(1, 1, -1);
  m.F = MatrixXd::Constant(1, 1, 1);
  m.ids = {1, 2};
  m.C = {MatrixXd::Constant(1, 1, 1), MatrixXd::Constant(1, 1, 1)};
  m.D = {MatrixXd::Constant(1, 1, 1), MatrixXd::Constant(1, 1, 0)};
  m.W = {MatrixXd::Constant(1, 1, 0.5), MatrixXd::Constant(1, 1, 1.0)};
  m.adjacency.resize(2, 2);
  m.adjacency << 0, 1, 1, 0;
  EventResilientDesignParams p;
  p.rho = {1.1, 0.1};
  p.q = {0.2, 0.0};
  p.theta1_max = 0.04;
  const auto d = design_event_resilient(m, p);
  ASSERT_TRUE(d.ok()) << to_string(d.solution.status) << " " << d.verification.summary();
  EXPECT_NEAR(d.bounds.lap_norm, 2.0, 1e-12);
  EXPECT_NEAR(d.agents[0].P1(0, 0), 0.5, 1e-7);
  EXPECT_NEAR(d.agents[1].P1(0, 0), 1.0, 1e-7);
  EXPECT_NEAR(d.agents[1].condition_425_rhs, 4 * d.theta1, 1e-12);
  EXPECT_EQ(d.agents[1].condition_425, 0.1 > 4 * d.theta1);
}

TEST(EventResilient, BadInputsThrow) {
  auto m = section46();
  m.F = MatrixXd::Ones(4, 2);
  EXPECT_THROW(design_event_resilient(m, {}), Error);
  EventResilientDesignParams p;
  p.varrho0_ratio = 1.0;
  EXPECT_THROW(design_event_resilient(section46(), p), Error);
}

TEST(EventResilient, ModelFromTheScenarioFixture) {
  const Scenario sc = load_scenario(std::string(RESBED_SOURCE_DIR) + "/chapters/ch4/tests/fixtures/good/ch4_grid_design.yaml");
  ASSERT_TRUE(sc.design.has_value());
  EXPECT_EQ(sc.design->kind, "event_resilient");
  const EventResilientDesignParams& p = sc.design->as<EventResilientDesignSpec>().params;
  EXPECT_DOUBLE_EQ(p.Theta, 0.3);
  EXPECT_DOUBLE_EQ(p.bound, 10.0);
  EXPECT_DOUBLE_EQ(p.sigma, 0.05);
  const auto got = event_resilient_model(sc);
  const auto want = section46();
  EXPECT_EQ(got.A, want.A);
  EXPECT_EQ(got.B, want.B);
  EXPECT_EQ(got.S, want.S);
  EXPECT_EQ(got.F, want.F);
  EXPECT_EQ(got.adjacency, want.adjacency);
  ASSERT_EQ(got.C.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(got.C[i], want.C[i]);
    EXPECT_EQ(got.D[i], want.D[i]);
    EXPECT_EQ(got.W[i], want.W[i]);
  }
}

TEST(EventResilient, ScenarioWithoutColumnFIsRejectedByTheBuilder) {
  Scenario sc = load_scenario(std::string(RESBED_SOURCE_DIR) + "/chapters/ch4/tests/fixtures/good/ch4_grid_design.yaml");
  sc.plant.as_mut<LinearExosystemSpec>().F = MatrixXd(4, 0);
  EXPECT_THROW(event_resilient_model(sc), Error);
}

TEST(EventResilient, ClosedLoopIsTheErrorDynamicsOfTheEstimatorAsPrinted) {
  // The sign claim of the header: with (4.17)-(4.18) as printed (xi_i = sum_j a_ij (s_i - s_j),
  // s_i = xhat_i + B dhat_i), chi' = (Atil - Ktil Ctil + Mtil Ltil) chi. Checked on the estimator
  // equations themselves, for arbitrary gains and states (no noise, no attack, v = 0, xi* = xi).
  auto m = section46();
  m.B(0, 1) = 0.3;  // a non-identity B, so that the Lap (x) B block matters
  std::srand(7);
  std::vector<EventResilientAgentGains> g(4);
  for (auto& a : g) {
    a.K = MatrixXd::Random(4, 2);
    a.G = MatrixXd::Random(4, 2);
    a.M = MatrixXd::Random(4, 4);
    a.J = MatrixXd::Random(4, 4);
  }
  const MatrixXd Acl = event_resilient_closed_loop(m, g);
  const Eigen::VectorXd x = Eigen::VectorXd::Random(4), dd = Eigen::VectorXd::Random(4);
  std::vector<Eigen::VectorXd> xh(4), dh(4), s(4);
  for (int i = 0; i < 4; ++i) {
    xh[i] = Eigen::VectorXd::Random(4);
    dh[i] = Eigen::VectorXd::Random(4);
    s[i] = xh[i] + m.B * dh[i];
  }
  Eigen::VectorXd chi(32), dchi(32);
  for (int i = 0; i < 4; ++i) {
    const Eigen::VectorXd delta = m.C[i] * x + m.D[i] * dd - m.C[i] * xh[i] - m.D[i] * dh[i];
    Eigen::VectorXd xi = Eigen::VectorXd::Zero(4);
    for (int j = 0; j < 4; ++j) xi += m.adjacency(i, j) * (s[i] - s[j]);
    const Eigen::VectorXd dxh = m.A * xh[i] + g[i].K * delta + g[i].M * xi + m.B * dh[i];
    const Eigen::VectorXd ddh = m.S * dh[i] + g[i].G * delta + g[i].J * xi;
    chi.segment(4 * i, 4) = x - xh[i];
    chi.segment(16 + 4 * i, 4) = dd - dh[i];
    dchi.segment(4 * i, 4) = (m.A * x + m.B * dd) - dxh;
    dchi.segment(16 + 4 * i, 4) = m.S * dd - ddh;
  }
  EXPECT_LT((Acl * chi - dchi).norm(), 1e-12 * (1 + dchi.norm()));
}
