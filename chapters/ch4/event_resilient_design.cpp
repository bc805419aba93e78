// LMI design of Theorem 4.5.1 (chapter-4 event-triggered resilient estimator).
// See chapters/ch4/event_resilient_design.hpp.
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "resbed/errors.hpp"
#include "resbed/dense_solvers.hpp"
#include "resbed/lmi/csdp_solver.hpp"
#include "chapters/ch4/event_resilient_design.hpp"
#include "resbed/lmi/block_matrix.hpp"

namespace resbed::lmi {

namespace {

double spectral_norm(const Eigen::MatrixXd& m) {
  if (m.size() == 0) return 0.0;
  return Eigen::JacobiSVD<Eigen::MatrixXd>(m).singularValues()(0);
}

double per_agent(const std::vector<double>& v, size_t i) { return v.size() == 1 ? v[0] : v.at(i); }

void check_model(const EventResilientModel& m, bool design_W) {
  const Eigen::Index nx = m.A.rows(), nd = m.S.rows();
  const size_t N = m.ids.size();
  if (N == 0) throw Error("event_resilient design: no agents");
  if (nx == 0 || m.A.cols() != nx) throw Error("event_resilient design: A must be square n_x x n_x, n_x >= 1");
  if (nd == 0 || m.S.cols() != nd) throw Error("event_resilient design: S must be square n_d x n_d, n_d >= 1");
  if (m.B.rows() != nx || m.B.cols() != nd) throw Error("event_resilient design: B must be n_x x n_d");
  if (m.F.rows() != nx || m.F.cols() != 1)
    throw Error("event_resilient design: F must be n_x x 1 (the deception input matrix), got " +
                std::to_string(m.F.rows()) + "x" + std::to_string(m.F.cols()));
  if (m.C.size() != N || m.D.size() != N) throw Error("event_resilient design: need one C_i and one D_i per agent");
  if (!design_W && m.W.size() != N) throw Error("event_resilient design: need one W_i per agent (or design_W)");
  if (m.adjacency.rows() != static_cast<Eigen::Index>(N) || m.adjacency.cols() != static_cast<Eigen::Index>(N))
    throw Error("event_resilient design: adjacency must be N x N");
  for (size_t i = 0; i < N; ++i) {
    const Eigen::Index mi = m.C[i].rows();
    if (mi == 0 || m.C[i].cols() != nx || m.D[i].rows() != mi || m.D[i].cols() != nd)
      throw Error("event_resilient design: agent " + std::to_string(m.ids[i]) + ": C_i must be m_i x n_x, D_i m_i x n_d");
    if (!design_W && (m.W[i].rows() != 1 || m.W[i].cols() != mi))
      throw Error("event_resilient design: agent " + std::to_string(m.ids[i]) + ": W_i must be 1 x m_i = 1x" +
                  std::to_string(mi));
  }
}

void check_params(const EventResilientDesignParams& p, size_t N) {
  auto pos = [](double v, const char* what) {
    if (!(v > 0) || !std::isfinite(v)) throw Error(std::string("event_resilient design: ") + what + " must be > 0");
  };
  pos(p.Theta, "Theta");
  pos(p.theta1_max, "theta1_max");
  pos(p.theta3_min, "theta3_min");
  pos(p.theta2, "theta2");
  pos(p.margin, "margin");
  pos(p.p_min, "p_min");
  pos(p.sigma, "sigma");
  pos(p.a1, "a1");
  if (!(p.bound > p.p_min)) throw Error("event_resilient design: need bound > p_min");
  if (!(p.varrho0_ratio > 0 && p.varrho0_ratio < 1)) throw Error("event_resilient design: varrho0_ratio must be in (0, 1)");
  for (const auto* v : {&p.rho, &p.q})
    if (v->size() != 1 && v->size() != N) throw Error("event_resilient design: rho and q need 1 or N values");
}

}  // namespace

EventResilientStacked event_resilient_stacked(const EventResilientModel& m) {
  const int N = static_cast<int>(m.ids.size());
  const Eigen::Index nx = m.A.rows(), nd = m.S.rows();
  EventResilientStacked s;
  const Eigen::MatrixXd IN = Eigen::MatrixXd::Identity(N, N);
  s.Atil = Eigen::MatrixXd::Zero(N * (nx + nd), N * (nx + nd));
  s.Atil.topLeftCorner(N * nx, N * nx) = kronecker(IN, m.A);
  s.Atil.topRightCorner(N * nx, N * nd) = kronecker(IN, m.B);
  s.Atil.bottomRightCorner(N * nd, N * nd) = kronecker(IN, m.S);
  const Eigen::MatrixXd Cb = block_diagonal(m.C), Db = block_diagonal(m.D);
  s.Ctil.resize(Cb.rows(), N * (nx + nd));
  s.Ctil << Cb, Db;
  s.Lap = Eigen::MatrixXd::Zero(N, N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j)
      if (i != j && m.adjacency(i, j) > 0) {
        s.Lap(i, j) -= m.adjacency(i, j);
        s.Lap(i, i) += m.adjacency(i, j);
      }
  s.Ltil.resize(N * nx, N * (nx + nd));
  s.Ltil << kronecker(s.Lap, Eigen::MatrixXd::Identity(nx, nx)), kronecker(s.Lap, m.B);
  s.Itil = Eigen::MatrixXd::Zero(N * (nx + nd), N * nd);
  s.Itil.bottomRows(N * nd).setIdentity();
  s.Fbar = kronecker(IN, m.F);
  return s;
}

Eigen::MatrixXd event_resilient_closed_loop(const EventResilientModel& m,
                                            const std::vector<EventResilientAgentGains>& g) {
  const EventResilientStacked s = event_resilient_stacked(m);
  std::vector<Eigen::MatrixXd> K, G, M, J;
  for (const auto& a : g) {
    K.push_back(a.K);
    G.push_back(a.G);
    M.push_back(a.M);
    J.push_back(a.J);
  }
  Eigen::MatrixXd Kt(s.Atil.rows(), s.Ctil.rows()), Mt(s.Atil.rows(), s.Ltil.rows());
  Kt << block_diagonal(K), block_diagonal(G);
  Mt << block_diagonal(M), block_diagonal(J);
  return s.Atil - Kt * s.Ctil + Mt * s.Ltil;
}

bool EventResilientDesign::ok() const {
  return failure.empty() &&
         (solution.status == SolveStatus::kSolved || solution.status == SolveStatus::kInaccurate) &&
         verification.passed && closed_loop_ok;
}

std::string EventResilientDesign::describe() const {
  std::ostringstream os;
  os << "Theorem 4.5.1 LMI (4.23) [[H{P Atil - Q Ctil + R Ltil} + Theta I, R, P Itil], [R^T, -theta1 I, 0], "
        "[Itil^T P, 0, -tau3 I]] < -margin I with (4.24) P1_i F = C_i^T W_i^T, p_min I <= P_i <= bound I, "
        "||Q_i||, ||R_i|| <= kappa, minimise kappa (Theta = "
     << params.Theta << ", theta1 <= " << params.theta1_max << ", theta3 >= " << params.theta3_min
     << ", margin = " << params.margin << ", p_min = " << params.p_min << ", bound = " << params.bound << ", W "
     << (params.design_W ? "designed" : "fixed") << ")";
  return os.str();
}

EventResilientDesign design_event_resilient(const EventResilientModel& m, const EventResilientDesignParams& params) {
  check_model(m, params.design_W);
  const int N = static_cast<int>(m.ids.size());
  check_params(params, static_cast<size_t>(N));
  const int nx = static_cast<int>(m.A.rows()), nd = static_cast<int>(m.S.rows());
  const EventResilientStacked st = event_resilient_stacked(m);
  std::vector<int> nxb(N, nx), ndb(N, nd), mb(N), one(N, 1);
  int mt = 0;
  for (int i = 0; i < N; ++i) mt += mb[i] = static_cast<int>(m.C[i].rows());

  EventResilientDesign d;
  d.params = params;
  d.Theta = params.Theta;
  Problem& pb = d.problem;
  d.P1 = pb.symmetric("P1", nxb);
  d.P2 = pb.symmetric("P2", ndb);
  d.Q1 = pb.full("Q1", nxb, mb);
  d.Q2 = pb.full("Q2", ndb, mb);
  d.R1 = pb.full("R1", nxb, nxb);
  d.R2 = pb.full("R2", ndb, nxb);
  const Var theta1 = pb.scalar("theta1");
  const Var tau3 = pb.scalar("tau3");
  const Var kappa = pb.scalar("kappa");
  if (params.design_W) d.W = pb.full("W", one, mb);

  const int nX = N * nx, nD = N * nd, n = nX + nD;
  const Expr P = blocks({{pb.x(d.P1), Expr::zero(nX, nD)}, {std::nullopt, pb.x(d.P2)}});
  // Stack [X1; X2] by selection matrices (blocks() is for square grids).
  Eigen::MatrixXd Ex = Eigen::MatrixXd::Zero(n, nX), Ed = Eigen::MatrixXd::Zero(n, nD);
  Ex.topRows(nX).setIdentity();
  Ed.bottomRows(nD).setIdentity();
  const Expr Qs = Ex * pb.x(d.Q1) + Ed * pb.x(d.Q2);
  const Expr Rs = Ex * pb.x(d.R1) + Ed * pb.x(d.R2);
  const Expr core = P * st.Atil - Qs * st.Ctil + Rs * st.Ltil;
  const Expr main = blocks({{sym(core) + Expr::identity(n, params.Theta), Rs, P * st.Itil},
                            {std::nullopt, -pb.scaled(theta1, Eigen::MatrixXd::Identity(nX, nX)), Expr::zero(nX, nD)},
                            {std::nullopt, std::nullopt, -pb.scaled(tau3, Eigen::MatrixXd::Identity(nD, nD))}});
  pb.add_lmi("(4.23) Schur form", main, Sense::kNegative, params.margin);
  pb.add_lmi("theta1 <= theta1_max", Expr(Eigen::MatrixXd::Constant(1, 1, params.theta1_max)) - pb.x(theta1),
             Sense::kPositive, 0.0);
  pb.add_lmi("tau3 <= 1/theta3_min", Expr(Eigen::MatrixXd::Constant(1, 1, 1.0 / params.theta3_min)) - pb.x(tau3),
             Sense::kPositive, 0.0);
  pb.add_eigen_bounds("P1_i in [p_min I, bound I]", d.P1, params.p_min, params.bound);
  pb.add_eigen_bounds("P2_i in [p_min I, bound I]", d.P2, params.p_min, params.bound);
  pb.add_norm_bound("||Q1_i|| <= kappa", d.Q1, kappa);
  pb.add_norm_bound("||Q2_i|| <= kappa", d.Q2, kappa);
  pb.add_norm_bound("||R1_i|| <= kappa", d.R1, kappa);
  pb.add_norm_bound("||R2_i|| <= kappa", d.R2, kappa);
  const Eigen::MatrixXd CxT = block_diagonal(m.C).transpose();  // N nx x sum m_i
  if (params.design_W)
    pb.add_equality("(4.24) P1_i F = C_i^T W_i^T", pb.x(d.P1) * st.Fbar - CxT * pb.x(d.W).transpose());
  else
    pb.add_equality("(4.24) P1_i F = C_i^T W_i^T", pb.x(d.P1) * st.Fbar - Expr(CxT * block_diagonal(m.W).transpose()));
  pb.minimize(pb.x(kappa));
  d.equalities = N * nx;

  for (int i = 0; i < N; ++i) {
    EventResilientAgentGains g;
    g.id = m.ids[i];
    if (!params.design_W) {
      g.W = m.W[i];
      g.FtCtWt = (m.F.transpose() * m.C[i].transpose() * m.W[i].transpose())(0, 0);
    }
    d.agents.push_back(std::move(g));
  }

  try {
    d.compiled = pb.compile();
  } catch (const Error& e) {
    d.failure = e.what();
    d.solution.status = SolveStatus::kInfeasible;
    d.solution.solver_message = "not solved: " + d.failure;
    return d;
  }
  d.unknowns = d.compiled.unknowns();
  d.reduced = d.compiled.reduced();
  d.lmis = static_cast<int>(d.compiled.blocks.size());
  for (const auto& b : d.compiled.blocks) d.largest_block = std::max(d.largest_block, b.size);
  d.solution = solve_csdp(d.compiled);
  if (std::isfinite(d.solution.objective)) d.solution.objective = pb.objective_value(d.solution.y);
  d.verification = pb.verify(d.solution.y);
  if (d.solution.status == SolveStatus::kInfeasible || d.solution.status == SolveStatus::kUnbounded) return d;

  const Eigen::VectorXd& y = d.solution.y;
  const Eigen::MatrixXd P1 = pb.value(d.P1, y), P2 = pb.value(d.P2, y), Q1 = pb.value(d.Q1, y),
                        Q2 = pb.value(d.Q2, y), R1 = pb.value(d.R1, y), R2 = pb.value(d.R2, y);
  const Eigen::MatrixXd Wv = params.design_W ? pb.value(d.W, y) : block_diagonal(m.W);
  d.theta1 = pb.value(theta1, y)(0, 0);
  d.tau3 = pb.value(tau3, y)(0, 0);
  d.theta3 = 1.0 / d.tau3;
  d.kappa = pb.value(kappa, y)(0, 0);
  const double lap2 = std::pow(spectral_norm(st.Lap), 2);
  int qc = 0;
  d.conditions_425 = true;
  for (int i = 0; i < N; ++i) {
    auto& g = d.agents[i];
    g.P1 = P1.block(i * nx, i * nx, nx, nx);
    g.P2 = P2.block(i * nd, i * nd, nd, nd);
    const auto l1 = g.P1.ldlt();
    const auto l2 = g.P2.ldlt();
    g.K = l1.solve(Q1.block(i * nx, qc, nx, mb[i]));
    g.G = l2.solve(Q2.block(i * nd, qc, nd, mb[i]));
    g.M = l1.solve(R1.block(i * nx, i * nx, nx, nx));
    g.J = l2.solve(R2.block(i * nd, i * nx, nd, nx));
    if (params.design_W) {
      g.W = Wv.block(i, qc, 1, mb[i]);
      g.FtCtWt = (m.F.transpose() * m.C[i].transpose() * g.W.transpose())(0, 0);
    }
    g.equality_residual = (g.P1 * m.F - m.C[i].transpose() * g.W.transpose()).cwiseAbs().maxCoeff();
    g.condition_425_lhs = per_agent(params.rho, i);
    g.condition_425_rhs = d.theta1 * lap2 - per_agent(params.q, i);
    g.condition_425 = g.condition_425_lhs > g.condition_425_rhs;
    d.conditions_425 = d.conditions_425 && g.condition_425;
    qc += mb[i];
  }

  // (4.26) quantities, at the solution.
  Eigen::MatrixXd Pv = Eigen::MatrixXd::Zero(n, n);
  Pv.topLeftCorner(nX, nX) = P1;
  Pv.bottomRightCorner(nD, nD) = P2;
  Eigen::MatrixXd Qv(n, mt), Rv(n, nX);
  Qv << Q1, Q2;
  Rv << R1, R2;
  const Eigen::MatrixXd Hc = Pv * st.Atil - Qv * st.Ctil + Rv * st.Ltil;
  const Eigen::MatrixXd PI = Pv * st.Itil;
  const Eigen::MatrixXd H1 = Hc + Hc.transpose() + (1.0 / d.theta1 + 1.0 / params.theta2) * Rv * Rv.transpose() +
                             params.theta2 * st.Ltil.transpose() * st.Ltil + d.theta3 * PI * PI.transpose();
  Theorem451Bounds& b = d.bounds;
  b.lap_norm = std::sqrt(lap2);
  const Eigen::VectorXd ev = dense::self_adjoint_eigenvalues(0.5 * (Pv + Pv.transpose()), Eigen::ComputeEigenvectors);
  b.lambda_min_P = ev.minCoeff();
  b.lambda_max_P = ev.maxCoeff();
  b.lambda_max_H1 = dense::self_adjoint_eigenvalues(0.5 * (H1 + H1.transpose()), Eigen::ComputeEigenvectors).maxCoeff();
  const double nB = spectral_norm(m.B);
  b.Lambda = std::max(4.0 / b.lambda_min_P, 4.0 * nB * nB / b.lambda_min_P);
  double sum = 0.0;
  for (int i = 0; i < N; ++i) sum += per_agent(params.rho, i) + per_agent(params.q, i) - d.theta1 * lap2;
  b.varrho1 = std::min({params.Theta / b.lambda_max_P, params.a1, sum});
  b.varrho2 = std::max({b.lambda_max_H1 / b.lambda_min_P, d.theta1 * lap2 * b.Lambda, params.a1, 2.0 * d.theta1});
  b.varrho0 = params.varrho0_ratio * b.varrho1;
  b.ell_max = (b.varrho1 - b.varrho0) / ((b.varrho1 + b.varrho2) * params.sigma);

  d.closed_loop = event_resilient_closed_loop(m, d.agents);
  d.max_real_eigenvalue = dense::eigenvalues(d.closed_loop).real().maxCoeff();
  d.closed_loop_ok = d.closed_loop.allFinite() && d.max_real_eigenvalue < 0.0;
  return d;
}

}  // namespace resbed::lmi
