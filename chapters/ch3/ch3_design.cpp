// LMI designs of thesis chapter 3. See chapters/ch3/ch3_design.hpp.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "resbed/errors.hpp"
#include "resbed/dense_solvers.hpp"
#include "resbed/lmi/block_matrix.hpp"
#include "chapters/ch3/ch3_design.hpp"
#include "resbed/lmi/csdp_solver.hpp"

namespace resbed::lmi {

namespace {

using Eigen::MatrixXd;

MatrixXd kron_eye(int N, const MatrixXd& X) { return block_diagonal(std::vector<MatrixXd>(N, X)); }

/// Sizes and constant matrices of the augmented error model of one stage.
struct Layout {
  int N = 0, n = 0, dim = 0, nw = 0, nv = 0, ng = 0, nh = 0, msum = 0, psum = 0;
  std::vector<int> p, m, off;  // per agent: augmented size, measurement rows, offset of e_i
  MatrixXd Ex, Ep;             // dim x N n, dim x psum: placement of the x and p parts
  MatrixXd Abar, Cbar;         // dim x dim, msum x dim
  MatrixXd B, D;               // dim x (N nw + N nv), msum x (N nw + N nv)
  MatrixXd Gt, Hbar, U1b, U2b; // dim x N ng, msum x N nh, N ng' x dim, N nh' x dim
  MatrixXd Lk;                 // N n x N n
  MatrixXd Gx, Hx;             // polytopic: dim x dim and msum x dim (a = 1)
};

Layout layout(const Ch3NetworkModel& md, Ch3Stage stage) {
  Layout L;
  L.N = static_cast<int>(md.ids.size());
  L.n = static_cast<int>(md.A.rows());
  if (L.N == 0 || L.n == 0 || md.A.cols() != L.n) throw Error("ch3 design: empty network or non-square A");
  L.nw = static_cast<int>(md.Bw.cols());
  L.ng = static_cast<int>(md.G.cols());
  L.nh = static_cast<int>(md.U2.rows());
  if (md.C.size() != md.ids.size() || md.H.size() != md.ids.size() || md.Dv.size() != md.ids.size())
    throw Error("ch3 design: C, H, Dv need one matrix per agent");
  L.nv = static_cast<int>(md.Dv.front().cols());
  std::vector<MatrixXd> Sp, Dp;
  for (int i = 0; i < L.N; ++i) {
    const int mi = static_cast<int>(md.C[i].rows());
    MatrixXd S, Dpi;
    if (stage == Ch3Stage::kAntiDisturbance) {
      S = md.S.at(i);
      Dpi = md.D1.at(i);
    } else if (stage == Ch3Stage::kAttackResilient) {
      Dpi = md.D2.at(i);
      S = MatrixXd::Zero(Dpi.cols(), Dpi.cols());
    } else {
      S = MatrixXd::Zero(0, 0);
      Dpi = MatrixXd::Zero(mi, 0);
    }
    if (Dpi.rows() != mi || S.rows() != Dpi.cols() || S.cols() != S.rows())
      throw Error("ch3 design: agent " + std::to_string(md.ids[i]) + ": augmented part does not fit (" +
                  std::to_string(Dpi.rows()) + "x" + std::to_string(Dpi.cols()) + " vs m_i = " + std::to_string(mi) + ")");
    if (md.C[i].cols() != L.n || md.H[i].rows() != mi || md.H[i].cols() != L.nh || md.Dv[i].rows() != mi ||
        md.Dv[i].cols() != L.nv)
      throw Error("ch3 design: agent " + std::to_string(md.ids[i]) + ": C, H or Dv has the wrong shape");
    L.p.push_back(static_cast<int>(S.rows()));
    L.m.push_back(mi);
    L.off.push_back(L.dim);
    L.dim += L.n + L.p.back();
    L.msum += mi;
    L.psum += L.p.back();
    Sp.push_back(S);
    Dp.push_back(Dpi);
  }
  L.Ex = MatrixXd::Zero(L.dim, L.N * L.n);
  L.Ep = MatrixXd::Zero(L.dim, L.psum);
  L.Abar = MatrixXd::Zero(L.dim, L.dim);
  L.Cbar = MatrixXd::Zero(L.msum, L.dim);
  L.B = MatrixXd::Zero(L.dim, L.N * L.nw + L.N * L.nv);
  L.D = MatrixXd::Zero(L.msum, L.N * L.nw + L.N * L.nv);
  L.Hbar = MatrixXd::Zero(L.msum, L.N * L.nh);
  int pc = 0, mr = 0;
  for (int i = 0; i < L.N; ++i) {
    const int o = L.off[i], n = L.n, p = L.p[i];
    L.Ex.block(o, i * n, n, n).setIdentity();
    if (p > 0) L.Ep.block(o + n, pc, p, p).setIdentity();
    L.Abar.block(o, o, n, n) = md.A;
    if (p > 0) L.Abar.block(o + n, o + n, p, p) = Sp[i];
    L.Cbar.block(mr, o, L.m[i], n) = md.C[i];
    if (p > 0) L.Cbar.block(mr, o + n, L.m[i], p) = Dp[i];
    L.B.block(o, i * L.nw, n, L.nw) = md.Bw;
    L.D.block(mr, L.N * L.nw + i * L.nv, L.m[i], L.nv) = md.Dv[i];
    L.Hbar.block(mr, i * L.nh, L.m[i], L.nh) = md.H[i];
    pc += p;
    mr += L.m[i];
  }
  L.Gt = L.Ex * kron_eye(L.N, md.G);
  L.U1b = kron_eye(L.N, md.U1) * L.Ex.transpose();
  L.U2b = kron_eye(L.N, md.U2) * L.Ex.transpose();
  L.Lk = laplacian_kron(md.adjacency, md.ids, L.n);
  if (md.G.rows() == L.n && md.G.cols() == L.n && L.nh == L.n) {
    L.Gx = md.g_gain * L.Ex * kron_eye(L.N, md.G) * L.Ex.transpose();
    L.Hx = md.h_gain * L.Hbar * L.Ex.transpose();
  }
  return L;
}

MatrixXd reference_output(const Layout& L, const Ch3HinfParams& p) {
  if (p.M_x.cols() != L.n) throw Error("ch3 design: M_x (thesis M_inf) must have n = " + std::to_string(L.n) + " columns");
  std::vector<MatrixXd> bs;
  for (int i = 0; i < L.N; ++i) {
    bs.push_back(p.M_x);
    if (L.p[i] > 0 && p.M_p.size() > 0) {
      if (p.M_p.cols() != L.p[i]) throw Error("ch3 design: M_p must have p_i = " + std::to_string(L.p[i]) + " columns");
      bs.push_back(p.M_p);
    } else if (L.p[i] > 0) {
      bs.push_back(MatrixXd::Zero(0, L.p[i]));
    }
  }
  return block_diagonal(bs);
}

std::vector<int> p_blocks(const Layout& L) {
  std::vector<int> b;
  for (int i = 0; i < L.N; ++i) {
    b.push_back(L.n);
    if (L.p[i] > 0) b.push_back(L.p[i]);
  }
  return b;
}

struct Built {
  Problem pb;
  Var P, Qx, Qp, R, g;
  bool has_p = false;
};

/// The H-infinity problem; gamma2 < 0: gamma^2 is an unknown that is minimised.
Built build_hinf(const Layout& L, const MatrixXd& Mref, const Ch3HinfParams& prm, double gamma2) {
  Built b;
  Problem& pb = b.pb;
  b.has_p = L.psum > 0;
  b.P = pb.symmetric("P", p_blocks(L));
  b.Qx = pb.full("Qx", std::vector<int>(L.N, L.n), L.m);
  if (b.has_p) b.Qp = pb.full("Qp", L.p, L.m);
  b.R = pb.full("R", std::vector<int>(L.N, L.n), std::vector<int>(L.N, L.n));
  const Expr P = pb.x(b.P);
  Expr Q = L.Ex * pb.x(b.Qx);
  if (b.has_p) Q += L.Ep * pb.x(b.Qp);
  const Expr cons = L.Ex * pb.x(b.R) * MatrixXd(L.Lk * L.Ex.transpose());
  const Eigen::Index nd = L.B.cols();
  Expr gI;
  if (gamma2 < 0) {
    b.g = pb.scalar("gamma^2");
    gI = pb.scaled(b.g, MatrixXd::Identity(nd, nd));
    pb.minimize(pb.x(b.g));
  } else {
    gI = Expr(gamma2 * MatrixXd::Identity(nd, nd));
  }
  pb.add_eigen_bounds("p_min I <= P blocks <= mu I", b.P, prm.p_min, prm.bound);
  pb.add_norm_bound("||Qx_i|| <= mu", b.Qx, prm.bound);
  if (b.has_p) pb.add_norm_bound("||Qp_i|| <= mu", b.Qp, prm.bound);
  pb.add_norm_bound("||R_i|| <= mu", b.R, prm.bound);
  const Expr Phi2 = P * L.B - Q * L.D;
  const Eigen::Index r = Mref.rows();
  if (prm.uncertainty == Ch3Uncertainty::kLipschitz) {
    const Var t1 = pb.scalar("tau1"), t2 = pb.scalar("tau2");
    const Eigen::Index ng = L.Gt.cols(), nh = L.Hbar.cols(), nu1 = L.U1b.rows(), nu2 = L.U2b.rows();
    const Expr Phi1 = sym(P * L.Abar - Q * L.Cbar + cons) + 2.0 * prm.decay * P;
    auto Z = [](Eigen::Index a, Eigen::Index c) { return Expr::zero(a, c); };
    auto tI = [&](Var t, Eigen::Index k) { return pb.scaled(t, MatrixXd::Identity(k, k)); };
    const Expr omega = blocks({
        {Phi1, Phi2, P * L.Gt, -(Q * L.Hbar), pb.scaled(t1, L.U1b.transpose()), pb.scaled(t2, L.U2b.transpose()),
         Expr(MatrixXd(Mref.transpose()))},
        {std::nullopt, -gI, Z(nd, ng), Z(nd, nh), Z(nd, nu1), Z(nd, nu2), Z(nd, r)},
        {std::nullopt, std::nullopt, -tI(t1, ng), Z(ng, nh), Z(ng, nu1), Z(ng, nu2), Z(ng, r)},
        {std::nullopt, std::nullopt, std::nullopt, -tI(t2, nh), Z(nh, nu1), Z(nh, nu2), Z(nh, r)},
        {std::nullopt, std::nullopt, std::nullopt, std::nullopt, -tI(t1, nu1), Z(nu1, nu2), Z(nu1, r)},
        {std::nullopt, std::nullopt, std::nullopt, std::nullopt, std::nullopt, -tI(t2, nu2), Z(nu2, r)},
        {std::nullopt, std::nullopt, std::nullopt, std::nullopt, std::nullopt, std::nullopt,
         Expr(MatrixXd(-MatrixXd::Identity(r, r)))},
    });
    pb.add_lmi("Omega < 0", omega, Sense::kNegative, prm.margin);
    pb.add_lmi("tau1 > 0", pb.x(t1), Sense::kPositive, prm.margin);
    pb.add_lmi("tau2 > 0", pb.x(t2), Sense::kPositive, prm.margin);
    pb.add_lmi("tau1 <= mu", Expr(MatrixXd::Constant(1, 1, prm.bound)) - pb.x(t1), Sense::kPositive, 0.0);
    pb.add_lmi("tau2 <= mu", Expr(MatrixXd::Constant(1, 1, prm.bound)) - pb.x(t2), Sense::kPositive, 0.0);
  } else {  // kPolytopic, kNominal
    if (L.Gx.size() == 0) throw Error("ch3 design: polytopic needs G n x n and h of size n");
    const std::vector<double> vertices = prm.uncertainty == Ch3Uncertainty::kNominal ? std::vector<double>{0.0} : std::vector<double>{-1.0, 1.0};
    for (double a : vertices) {
      const Expr Phi1 = sym(P * MatrixXd(L.Abar + a * L.Gx) - Q * MatrixXd(L.Cbar + a * L.Hx) + cons) +
                        2.0 * prm.decay * P + Expr(MatrixXd(Mref.transpose() * Mref));
      pb.add_lmi("bounded real lemma at a = " + std::to_string(a), blocks({{Phi1, Phi2}, {std::nullopt, -gI}}),
                 Sense::kNegative, prm.margin);
    }
  }
  return b;
}

bool usable(const Solution& s) { return s.status == SolveStatus::kSolved || s.status == SolveStatus::kInaccurate; }

}  // namespace

const char* to_string(Ch3Stage s) {
  switch (s) {
    case Ch3Stage::kAntiDisturbance: return "anti_disturbance";
    case Ch3Stage::kAttackResilient: return "attack_resilient";
    case Ch3Stage::kBaseline: return "hinf_baseline";
  }
  return "?";
}

bool Ch3HinfDesign::ok() const { return usable(solution) && verification.passed && closed_loop_ok; }

std::string Ch3HinfDesign::describe() const {
  std::ostringstream os;
  os << lmi_name << " (stage " << to_string(stage) << ", uncertainty " << kCh3Uncertainties.name(params.uncertainty) << ", decay " << params.decay << ", gamma requested "
     << params.gamma << ", margin " << params.margin << ", p_min " << params.p_min << ", mu " << params.bound << ")";
  return os.str();
}

MatrixXd ch3_error_matrix(const Ch3NetworkModel& model, Ch3Stage stage, const std::vector<Ch3AgentGains>& gains, double a) {
  const Layout L = layout(model, stage);
  if (static_cast<int>(gains.size()) != L.N) throw Error("ch3_error_matrix: one gain set per agent needed");
  std::vector<MatrixXd> Ks, Ms;
  for (int i = 0; i < L.N; ++i) {
    MatrixXd K(L.n + L.p[i], L.m[i]);
    K.topRows(L.n) = gains[i].K;
    if (L.p[i] > 0) K.bottomRows(L.p[i]) = gains[i].Kp;
    Ks.push_back(K);
    Ms.push_back(gains[i].M);
  }
  MatrixXd At = L.Abar - block_diagonal(Ks) * L.Cbar + L.Ex * block_diagonal(Ms) * L.Lk * L.Ex.transpose();
  if (a != 0.0) {
    if (L.Gx.size() == 0) throw Error("ch3_error_matrix: a != 0 needs the polytopic form");
    At += a * L.Gx - a * block_diagonal(Ks) * L.Hx;
  }
  return At;
}

Ch3HinfDesign design_ch3_hinf(const Ch3NetworkModel& model, Ch3Stage stage, const Ch3HinfParams& params) {
  if (!(params.gamma > 0) || !(params.gamma_factor >= 1) || !(params.margin > 0) || !(params.p_min > 0) ||
      !(params.bound > params.p_min))
    throw Error("ch3 design: need gamma > 0, gamma_factor >= 1, margin > 0, 0 < p_min < bound");
  const Layout L = layout(model, stage);
  const MatrixXd Mref = reference_output(L, params);
  Ch3HinfDesign d;
  d.stage = stage;
  d.params = params;
  d.lmi_name = stage == Ch3Stage::kAntiDisturbance   ? "Omega (3.14), Theorem 3.3.1"
               : stage == Ch3Stage::kAttackResilient ? "Omega_2 (3.31), Theorem 3.5.1"
                                                     : "distributed H-infinity LMI (Omega without augmented part)";
  // 1. Smallest feasible gamma under the bounds.
  {
    Built b = build_hinf(L, Mref, params, -1.0);
    d.min_compiled = b.pb.compile();
    d.min_solution = solve_csdp(b.pb);
    if (usable(d.min_solution) && b.pb.verify(d.min_solution.y).passed) {
      d.gamma_min_found = true;
      d.gamma_min = std::sqrt(std::max(0.0, b.pb.value(b.g, d.min_solution.y)(0, 0)));
    }
  }
  if (!d.gamma_min_found) return d;
  d.requested_feasible = d.gamma_min <= params.gamma;
  d.gamma_design = d.requested_feasible ? params.gamma : params.gamma_factor * d.gamma_min;
  // 2. Feasibility at gamma_design: the gains.
  Built b = build_hinf(L, Mref, params, d.gamma_design * d.gamma_design);
  const CompiledProblem cp = b.pb.compile();
  d.unknowns = cp.unknowns();
  d.lmis = static_cast<int>(cp.blocks.size());
  for (const auto& blk : cp.blocks) d.largest_block = std::max(d.largest_block, blk.size);
  d.solution = solve_csdp(cp);
  d.verification = b.pb.verify(d.solution.y);
  if (!usable(d.solution)) return d;
  const MatrixXd P = b.pb.value(b.P, d.solution.y), Qx = b.pb.value(b.Qx, d.solution.y),
                 R = b.pb.value(b.R, d.solution.y);
  const MatrixXd Qp = b.has_p ? b.pb.value(b.Qp, d.solution.y) : MatrixXd();
  int mc = 0, pc = 0;
  for (int i = 0; i < L.N; ++i) {
    const int o = L.off[i], n = L.n, p = L.p[i];
    Ch3AgentGains g;
    g.id = model.ids[i];
    const auto Px = P.block(o, o, n, n).llt();
    g.K = Px.solve(Qx.block(i * n, mc, n, L.m[i]));
    g.M = Px.solve(R.block(i * n, i * n, n, n));
    if (p > 0) g.Kp = P.block(o + n, o + n, p, p).llt().solve(Qp.block(pc, mc, p, L.m[i]));
    mc += L.m[i];
    pc += p;
    d.agents.push_back(std::move(g));
  }
  d.closed_loop = ch3_error_matrix(model, stage, d.agents);
  d.max_real_eigenvalue = dense::eigenvalues(d.closed_loop).real().maxCoeff();
  if (params.uncertainty == Ch3Uncertainty::kPolytopic)
    for (double a : {-1.0, 1.0})
      d.max_real_eigenvalue =
          std::max(d.max_real_eigenvalue, dense::eigenvalues(ch3_error_matrix(model, stage, d.agents, a)).real().maxCoeff());
  d.closed_loop_ok = d.closed_loop.allFinite() && d.max_real_eigenvalue < 0.0 && d.max_real_eigenvalue <= -params.decay + 1e-9;
  return d;
}

bool Ch3DetectorDesign::ok() const { return usable(solution) && verification.passed && beta > 0; }

double ch3_threshold(double lambda_max_P, double eps, double varepsilon, double beta2) {
  if (lambda_max_P < 0 || eps < 0 || varepsilon < 0 || beta2 < 0) throw Error("ch3_threshold: arguments must be >= 0");
  return std::sqrt((lambda_max_P + eps) * varepsilon + eps * beta2);
}

Ch3DetectorDesign design_ch3_detector(const Ch3NetworkModel& md, const Ch3DetectorParams& prm) {
  const Layout L = layout(md, Ch3Stage::kAntiDisturbance);  // sizes: n, m_i, p_i = dim d_i
  const int N = L.N, n = L.n;
  if (L.nw != L.nv)
    throw Error("ch3 detector: Omega_1 as written drives Bbar and Dbar with the same vbar, so n_w (" +
                std::to_string(L.nw) + ") must equal n_v (" + std::to_string(L.nv) + ")");
  const MatrixXd Abar = kron_eye(N, md.A), Bbar = kron_eye(N, md.Bw), Lt = laplacian_kron(md.adjacency, md.ids, n);
  const MatrixXd Cbar = block_diagonal(md.C), D1 = block_diagonal(md.D1), Dv = block_diagonal(md.Dv), Hb = block_diagonal(md.H);
  const MatrixXd Ch = Cbar + Hb * kron_eye(N, md.U2);
  const MatrixXd W = prm.M2 * prm.M2 * MatrixXd::Identity(L.msum, L.msum);
  const Eigen::Index nd = D1.cols(), nv = Dv.cols();
  Problem pb;
  const Var P = pb.symmetric("P", std::vector<int>(N, n));
  const Var Q = pb.full("Q", std::vector<int>(N, n), L.m);
  const Var R = pb.full("R", std::vector<int>(N, n), std::vector<int>(N, n));
  const Var eps = pb.scalar("epsilon");
  const Expr Pi11 = sym(pb.x(P) * Abar - pb.x(Q) * Cbar + pb.x(R) * Lt) + Expr(MatrixXd(Ch.transpose() * W * Ch));
  const Expr Pi12(MatrixXd(Ch.transpose() * W * D1));
  const Expr Pi13 = pb.x(P) * Bbar + Expr(MatrixXd(Ch.transpose() * W * Dv));
  const Expr Pi22 = Expr(MatrixXd(D1.transpose() * W * D1)) - pb.scaled(eps, MatrixXd::Identity(nd, nd));
  const Expr Pi23(MatrixXd(D1.transpose() * W * Dv));
  const Expr Pi33 = Expr(MatrixXd(Dv.transpose() * W * Dv)) - pb.scaled(eps, MatrixXd::Identity(nv, nv));
  pb.add_lmi("Omega_1 < 0", blocks({{Pi11, Pi12, Pi13}, {std::nullopt, Pi22, Pi23}, {std::nullopt, std::nullopt, Pi33}}),
             Sense::kNegative, prm.margin);
  pb.add_eigen_bounds("p_min I <= P_i <= mu I", P, prm.p_min, prm.bound);
  pb.add_norm_bound("||Q_i|| <= mu", Q, prm.bound);
  pb.add_norm_bound("||R_i|| <= mu", R, prm.bound);
  pb.minimize(pb.x(eps));
  Ch3DetectorDesign d;
  d.params = prm;
  d.compiled = pb.compile();
  const CompiledProblem& cp = d.compiled;
  d.unknowns = cp.unknowns();
  d.lmis = static_cast<int>(cp.blocks.size());
  for (const auto& blk : cp.blocks) d.largest_block = std::max(d.largest_block, blk.size);
  d.solution = solve_csdp(cp);
  d.verification = pb.verify(d.solution.y);
  if (!usable(d.solution)) return d;
  d.epsilon = pb.value(eps, d.solution.y)(0, 0);
  const MatrixXd Pv = pb.value(P, d.solution.y);
  d.lambda_max_P = dense::self_adjoint_eigenvalues(Pv, Eigen::ComputeEigenvectors).maxCoeff();
  d.beta = ch3_threshold(d.lambda_max_P, std::max(0.0, d.epsilon), prm.varepsilon, prm.beta2);
  return d;
}

}  // namespace resbed::lmi
