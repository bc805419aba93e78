// LMI layer + CSDP backend: textbook LMIs with known answers.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "resbed/errors.hpp"
#include "resbed/lmi/csdp_solver.hpp"
#include "resbed/lmi/problem.hpp"

using namespace resbed::lmi;
using Eigen::MatrixXd;

namespace {

MatrixXd lyapunov_solution(const MatrixXd& A, const MatrixXd& Qm) {
  // A^T P + P A + Q = 0 via Kronecker products (small n only).
  const int n = static_cast<int>(A.rows());
  const MatrixXd I = MatrixXd::Identity(n, n);
  MatrixXd M = MatrixXd::Zero(n * n, n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      M.block(i * n, j * n, n, n) += A(j, i) * I;  // (I kron A^T) + (A^T kron I) for vec(P)
      M.block(i * n, j * n, n, n) += (i == j ? 1.0 : 0.0) * A.transpose();
    }
  Eigen::VectorXd q = -Eigen::Map<const Eigen::VectorXd>(Qm.data(), n * n);
  Eigen::VectorXd p = M.fullPivLu().solve(q);
  return Eigen::Map<MatrixXd>(p.data(), n, n);
}

Expr trace(const Problem& pb, Var v, int n) {
  Expr t = Expr::zero(1, 1);
  for (int i = 0; i < n; ++i) {
    MatrixXd e = MatrixXd::Zero(n, 1);
    e(i) = 1;
    t += e.transpose() * pb.x(v) * e;
  }
  return t;
}

double max_real_eig(const MatrixXd& A) { return A.eigenvalues().real().maxCoeff(); }

}  // namespace

TEST(Lmi, LyapunovFeasibleForHurwitzMatrix) {
  MatrixXd A(3, 3);
  A << -1, 2, 0, 0, -3, 1, 0.5, 0, -2;
  ASSERT_LT(max_real_eig(A), 0);
  Problem pb;
  const Var P = pb.symmetric("P", 3);
  pb.add_lmi("P > I", pb.x(P) - Expr::identity(3), Sense::kPositive, 0.0);
  pb.add_lmi("A^T P + P A < 0", sym(pb.x(P) * A), Sense::kNegative, 1e-2);
  const Solution s = solve_csdp(pb);
  ASSERT_EQ(s.status, SolveStatus::kSolved) << s.solver_message;
  EXPECT_EQ(s.solver_code, 0);
  EXPECT_TRUE(pb.verify(s.y).passed) << pb.verify(s.y).summary();
  const MatrixXd Pv = pb.value(P, s.y);
  Eigen::SelfAdjointEigenSolver<MatrixXd> ep(Pv);
  EXPECT_GE(ep.eigenvalues().minCoeff(), 1.0 - 1e-6);
  Eigen::SelfAdjointEigenSolver<MatrixXd> el(A.transpose() * Pv + Pv * A);
  EXPECT_LE(el.eigenvalues().maxCoeff(), -0.5e-2);
}

TEST(Lmi, MinimalTraceLyapunovMatchesLyapunovEquation) {
  // min tr P s.t. A^T P + P A + I <= 0: the optimum is the Loewner-minimal
  // solution, i.e. the solution of A^T P + P A + I = 0.
  MatrixXd A(2, 2);
  A << 0, 1, -2, -3;
  Problem pb;
  const Var P = pb.symmetric("P", 2);
  pb.add_lmi("A^T P + P A + I <= 0", sym(pb.x(P) * A) + Expr::identity(2), Sense::kNegative, 0.0);
  pb.minimize(trace(pb, P, 2));
  const Solution s = solve_csdp(pb);
  ASSERT_TRUE(s.status == SolveStatus::kSolved || s.status == SolveStatus::kInaccurate) << s.solver_message;
  const MatrixXd Pl = lyapunov_solution(A, MatrixXd::Identity(2, 2));
  EXPECT_NEAR(s.objective, Pl.trace(), 1e-6 * Pl.trace());
  EXPECT_LT((pb.value(P, s.y) - Pl).norm(), 1e-4);
}

TEST(Lmi, LyapunovInfeasibleForUnstableMatrix) {
  MatrixXd A(2, 2);
  A << 0.5, 1, 0, -1;  // eigenvalue +0.5
  Problem pb;
  const Var P = pb.symmetric("P", 2);
  pb.add_lmi("P > I", pb.x(P) - Expr::identity(2), Sense::kPositive, 0.0);
  pb.add_lmi("A^T P + P A < 0", sym(pb.x(P) * A), Sense::kNegative, 1e-3);
  const Solution s = solve_csdp(pb);
  EXPECT_EQ(s.status, SolveStatus::kInfeasible) << s.solver_code << " " << s.solver_message;
  EXPECT_EQ(s.solver_code, 2);
  EXPECT_FALSE(pb.verify(s.y).passed);
}

TEST(Lmi, HinfNormByBoundedRealLemmaMatchesFrequencySweep) {
  MatrixXd A(3, 3), B(3, 1), C(2, 3), D(2, 1);
  A << 0, 1, 0, -4, -0.4, 1, 0, 0, -2;
  B << 0, 1, 1;
  C << 1, 0, 0, 0, 0.5, 1;
  D << 0, 0.1;
  // Frequency sweep of sigma_max(G(jw)), G = C (jw I - A)^-1 B + D, refined around the peak.
  auto sigma = [&](double w) {
    const Eigen::MatrixXcd G =
        C.cast<std::complex<double>>() *
            (std::complex<double>(0, w) * Eigen::MatrixXcd::Identity(3, 3) - A.cast<std::complex<double>>())
                .inverse() *
            B.cast<std::complex<double>>() +
        D.cast<std::complex<double>>();
    return Eigen::JacobiSVD<Eigen::MatrixXcd>(G).singularValues()(0);
  };
  double best = sigma(0), wbest = 0;
  for (int i = 0; i <= 200000; ++i) {
    const double w = 1e-3 * std::pow(10.0, 6.0 * i / 200000.0);
    if (sigma(w) > best) best = sigma(w), wbest = w;
  }
  for (double h = wbest * 1e-3; h > 1e-12; h *= 0.5)
    for (double w : {wbest - h, wbest + h})
      if (w > 0 && sigma(w) > best) best = sigma(w), wbest = w;

  Problem pb;
  const Var P = pb.symmetric("P", 3);
  const Var g = pb.scalar("gamma^2");
  pb.add_lmi("P >= 0", pb.x(P), Sense::kPositive, 0.0);
  const Expr brl = blocks({{sym(pb.x(P) * A), pb.x(P) * B, Expr(C.transpose())},
                           {std::nullopt, -pb.scaled(g, MatrixXd::Identity(1, 1)), Expr(D.transpose())},
                           {std::nullopt, std::nullopt, Expr::identity(2, -1.0)}});
  pb.add_lmi("bounded real lemma", brl, Sense::kNegative, 0.0);
  pb.minimize(pb.x(g));
  const Solution s = solve_csdp(pb);
  ASSERT_TRUE(s.status == SolveStatus::kSolved || s.status == SolveStatus::kInaccurate) << s.solver_message;
  EXPECT_NEAR(std::sqrt(s.objective), best, 1e-5 * best) << "sweep peak at w = " << wbest;
}

TEST(Lmi, EqualityConstraintsAreEliminated) {
  // min t s.t. X <= t I, tr X = 1, X_00 = 0.5  ->  t = 0.5 (X = diag(0.5, 0.25, 0.25)).
  Problem pb;
  const Var X = pb.symmetric("X", 3);
  const Var t = pb.scalar("t");
  pb.add_lmi("X <= t I", pb.x(X) - pb.scaled(t, MatrixXd::Identity(3, 3)), Sense::kNegative, 0.0);
  pb.add_equality("tr X = 1", trace(pb, X, 3) - Expr(MatrixXd::Ones(1, 1)));
  MatrixXd e0 = MatrixXd::Zero(3, 1);
  e0(0) = 1;
  pb.add_equality("X_00 = 0.5", e0.transpose() * pb.x(X) * e0 - Expr(0.5 * MatrixXd::Ones(1, 1)));
  pb.minimize(pb.x(t));
  const CompiledProblem cp = pb.compile();
  EXPECT_EQ(cp.unknowns(), 7);
  EXPECT_EQ(cp.reduced(), 5);  // two independent equalities eliminated, not passed as inequalities
  EXPECT_EQ(cp.blocks.size(), 1u);
  const Solution s = solve_csdp(pb);
  ASSERT_TRUE(s.status == SolveStatus::kSolved || s.status == SolveStatus::kInaccurate) << s.solver_message;
  EXPECT_NEAR(s.objective, 0.5, 1e-6);
  const MatrixXd Xv = pb.value(X, s.y);
  EXPECT_NEAR(Xv.trace(), 1.0, 1e-10);
  EXPECT_NEAR(Xv(0, 0), 0.5, 1e-10);
  EXPECT_TRUE(pb.verify(s.y).passed);
}

TEST(Lmi, InconsistentEqualitiesAreNamed) {
  Problem pb;
  const Var t = pb.scalar("t");
  pb.add_lmi("t > 0", pb.x(t), Sense::kPositive, 0.0);
  pb.add_equality("t = 1", pb.x(t) - Expr(MatrixXd::Ones(1, 1)));
  pb.add_equality("t = 2", pb.x(t) - Expr(2 * MatrixXd::Ones(1, 1)));
  try {
    pb.compile();
    FAIL() << "no exception";
  } catch (const resbed::SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("inconsistent"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'t = "), std::string::npos) << e.what();
  }
}

TEST(Lmi, BlockDiagonalStructureGivesBlockDiagonalGains) {
  // Two agents, coupled plant, agent i measures one coordinate of its own pair.
  MatrixXd A(4, 4);
  A << 0.2, 1, 0.5, 0, -1, 0.1, 0, 0.3, 0.4, 0, 0.1, 1, 0, -0.2, -1, 0.2;
  MatrixXd C = MatrixXd::Zero(2, 4);
  C(0, 0) = 1;
  C(1, 2) = 1;
  Problem pb;
  const Var P = pb.symmetric("P", std::vector<int>{2, 2});
  const Var Q = pb.full("Q", std::vector<int>{2, 2}, std::vector<int>{1, 1});
  EXPECT_EQ(pb.unknowns(), 3 + 3 + 2 + 2);
  pb.add_eigen_bounds("P", P, 1.0, 100.0);
  pb.add_norm_bound("Q", Q, 100.0);
  pb.add_lmi("sym(P A - Q C) < 0", sym(pb.x(P) * A - pb.x(Q) * C), Sense::kNegative, 1e-2);
  const Solution s = solve_csdp(pb);
  ASSERT_EQ(s.status, SolveStatus::kSolved) << s.solver_message;
  const MatrixXd Pv = pb.value(P, s.y), Qv = pb.value(Q, s.y);
  EXPECT_EQ(Pv.block(0, 2, 2, 2).norm(), 0.0);
  const MatrixXd K = Pv.inverse() * Qv;
  EXPECT_LT(K.block(2, 0, 2, 1).norm(), 1e-12);
  EXPECT_LT(K.block(0, 1, 2, 1).norm(), 1e-12);
  EXPECT_GT(K.block(0, 0, 2, 1).norm(), 1e-3);
  EXPECT_GT(K.block(2, 1, 2, 1).norm(), 1e-3);
  EXPECT_LT(max_real_eig(A - K * C), 0.0);
  EXPECT_GT(max_real_eig(A), 0.0);  // the design did something
}

TEST(Lmi, VerificationRejectsCorruptedSolution) {
  MatrixXd A(2, 2);
  A << -1, 3, 0, -2;
  Problem pb;
  const Var P = pb.symmetric("P", 2);
  pb.add_lmi("P > I", pb.x(P) - Expr::identity(2), Sense::kPositive, 0.0);
  pb.add_lmi("Lyapunov", sym(pb.x(P) * A), Sense::kNegative, 1e-2);
  const Solution s = solve_csdp(pb);
  ASSERT_EQ(s.status, SolveStatus::kSolved);
  ASSERT_TRUE(pb.verify(s.y).passed);
  Eigen::VectorXd bad = s.y;
  bad(1) += 50.0;  // P_01: breaks the Lyapunov inequality
  const Verification v = pb.verify(bad);
  EXPECT_FALSE(v.passed);
  EXPECT_NE(v.summary().find("Lyapunov"), std::string::npos) << v.summary();
  Eigen::VectorXd nan = s.y;
  nan(0) = NAN;
  EXPECT_FALSE(pb.verify(nan).passed);
  // A margin that is only half met is rejected too.
  Eigen::VectorXd scaled = s.y * 1e-3;
  EXPECT_FALSE(pb.verify(scaled).passed);
}

TEST(Lmi, IterationLimitIsNotReportedAsSolved) {
  MatrixXd A(2, 2);
  A << 0, 1, -2, -3;
  Problem pb;
  const Var P = pb.symmetric("P", 2);
  pb.add_lmi("Lyapunov", sym(pb.x(P) * A) + Expr::identity(2), Sense::kNegative, 0.0);
  pb.minimize(trace(pb, P, 2));
  CsdpOptions o;
  o.max_iterations = 2;
  const Solution s = solve_csdp(pb, o);
  EXPECT_EQ(s.solver_code, 4);
  EXPECT_NE(s.status, SolveStatus::kSolved);
}

TEST(Lmi, UnboundedObjectiveIsReported) {
  Problem pb;
  const Var t = pb.scalar("t");
  pb.add_lmi("t <= 1", pb.x(t) - Expr(MatrixXd::Ones(1, 1)), Sense::kNegative, 0.0);
  pb.minimize(pb.x(t));
  const Solution s = solve_csdp(pb);
  EXPECT_EQ(s.status, SolveStatus::kUnbounded) << s.solver_code << " " << s.solver_message;
}

TEST(Lmi, CsdpIsQuietAndIgnoresParamFile) {
  const auto old = std::filesystem::current_path();
  const auto dir = std::filesystem::temp_directory_path() / ("resbed_lmi_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::filesystem::current_path(dir);
  { std::ofstream("param.csdp") << "printlevel=3\nmaxiter=1\n"; }
  MatrixXd A(2, 2);
  A << 0, 1, -2, -3;
  Problem pb;
  const Var P = pb.symmetric("P", 2);
  pb.add_lmi("Lyapunov", sym(pb.x(P) * A) + Expr::identity(2), Sense::kNegative, 0.0);
  pb.minimize(trace(pb, P, 2));
  testing::internal::CaptureStdout();
  const Solution s = solve_csdp(pb);
  std::fflush(stdout);
  const std::string out = testing::internal::GetCapturedStdout();
  std::filesystem::current_path(old);
  std::filesystem::remove_all(dir);
  EXPECT_EQ(out, "");
  EXPECT_EQ(s.status, SolveStatus::kSolved);  // maxiter=1 from the file was not read
}

TEST(Lmi, ExpressionShapesAreChecked) {
  Problem pb;
  const Var X = pb.full("X", 2, 3);
  EXPECT_THROW(pb.x(X) + Expr::zero(3, 2), resbed::Error);
  EXPECT_THROW(MatrixXd::Identity(3, 3) * pb.x(X), resbed::Error);
  EXPECT_THROW(sym(pb.x(X)), resbed::Error);
  EXPECT_THROW(pb.add_lmi("nonsquare", pb.x(X), Sense::kNegative, 0.0), resbed::Error);
  pb.add_lmi("not symmetric", blocks({{Expr::zero(2, 2), pb.x(X)}, {Expr::zero(3, 2), Expr::zero(3, 3)}}),
             Sense::kNegative, 0.0);
  EXPECT_THROW(pb.compile(), resbed::SolverError);
}

namespace {
/// The shape of (4.23)-(4.24): He{P A - Q C + R Lt} + R^T R / theta1 + theta3 I < -Theta I
/// (Schur complement for R^T R), P = diag(P1, P2), P1 F = C1^T W^T eliminated as an equality.
/// Two agents, each observing the first coordinate of its own copy of an unstable A1.
struct Thm451 {
  Problem pb;
  Var P, Q, R, W;
  MatrixXd A = MatrixXd::Zero(4, 4), C = MatrixXd::Zero(2, 4), Lt = MatrixXd(4, 4);
  Thm451(const MatrixXd& F, const MatrixXd& C1) {
    MatrixXd A1(2, 2);
    A1 << 0, 1, -1, 0.2;
    A.topLeftCorner(2, 2) = A1;
    A.bottomRightCorner(2, 2) = A1;
    C(0, 0) = 1;
    C(1, 2) = 1;
    Lt << 1, 0, -1, 0, 0, 1, 0, -1, -1, 0, 1, 0, 0, -1, 0, 1;  // Laplacian (x) I_2
    const double theta1 = 1, theta3 = 1, Theta = 0.1;
    P = pb.symmetric("P", std::vector<int>{2, 2});
    Q = pb.full("Q", std::vector<int>{2, 2}, std::vector<int>{1, 1});
    R = pb.full("R", std::vector<int>{2, 2}, std::vector<int>{2, 2});
    W = pb.full("W", 1, 1);
    pb.add_eigen_bounds("P", P, 1.0, 100.0);
    pb.add_norm_bound("Q", Q, 100.0);
    pb.add_norm_bound("R", R, 100.0);
    const Expr H = sym(pb.x(P) * A - pb.x(Q) * C + pb.x(R) * Lt) + Expr::identity(4, theta3 + Theta);
    pb.add_lmi("(4.23)", blocks({{H, pb.x(R).transpose()}, {std::nullopt, Expr::identity(4, -theta1)}}),
               Sense::kNegative, 1e-3);
    MatrixXd E1 = MatrixXd::Zero(2, 4);
    E1.leftCols(2).setIdentity();
    pb.add_equality("(4.24) P1 F = C1^T W^T", E1 * pb.x(P) * E1.transpose() * F - C1.transpose() * pb.x(W).transpose());
  }
};
}  // namespace

TEST(Lmi, Theorem451ShapedProblemWithEquality) {
  MatrixXd F(2, 1), C1(1, 2);
  F << 1, 1;
  C1 << 1, 1;  // (4.24) forces p11 + p12 = p12 + p22 = w, i.e. p11 = p22
  Thm451 t(F, C1);
  const CompiledProblem cp = t.pb.compile();
  EXPECT_EQ(cp.reduced(), cp.unknowns() - 2);
  const Solution s = solve_csdp(t.pb);
  ASSERT_EQ(s.status, SolveStatus::kSolved) << s.solver_message;
  const Verification v = t.pb.verify(s.y);
  ASSERT_TRUE(v.passed) << v.summary();
  const MatrixXd Pv = t.pb.value(t.P, s.y);
  EXPECT_NEAR(Pv(0, 0), Pv(1, 1), 1e-9);
  EXPECT_NEAR(t.pb.value(t.W, s.y)(0, 0), Pv(0, 0) + Pv(0, 1), 1e-9);
  const MatrixXd Pi = Pv.inverse();
  const MatrixXd Acl = t.A - Pi * t.pb.value(t.Q, s.y) * t.C + Pi * t.pb.value(t.R, s.y) * t.Lt;
  EXPECT_LT(max_real_eig(Acl), 0.0);
}

TEST(Lmi, Theorem451ShapedProblemInfeasibleWhenTheEqualityForcesDiagonalP1) {
  // F = C1^T = e1 forces p12 = 0; then entry (2,2) of He{P1 (A1 - K_1 c)} is
  // 0.4 p22 > 0 whatever K_1 (K_1 only changes the first column): infeasible.
  MatrixXd F(2, 1), C1(1, 2);
  F << 1, 0;
  C1 << 1, 0;
  Thm451 t(F, C1);
  const Solution s = solve_csdp(t.pb);
  EXPECT_EQ(s.status, SolveStatus::kInfeasible) << s.solver_code << " " << s.solver_message;
}
