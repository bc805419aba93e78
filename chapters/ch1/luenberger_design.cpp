// LMI design of the distributed Luenberger estimator gains. See luenberger_design.hpp.

#include <algorithm>
#include <cmath>
#include <sstream>

#include "resbed/errors.hpp"
#include "resbed/dense_solvers.hpp"
#include "resbed/lmi/csdp_solver.hpp"
#include "chapters/ch1/luenberger_design.hpp"
#include "resbed/lmi/block_matrix.hpp"

namespace resbed::lmi {

namespace {

Eigen::MatrixXd fixed_consensus(const NetworkEstimatorModel& m, int n) {
  const int N = static_cast<int>(m.ids.size());
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(N * n, N * n);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      const double a = m.adjacency(m.ids[i] - 1, m.ids[j] - 1);
      if (i == j || a <= 0) continue;
      const Eigen::MatrixXd& L = m.L_fixed[i].at(m.ids[j]);
      T.block(i * n, i * n, n, n) += a * L;
      T.block(i * n, j * n, n, n) -= a * L;
    }
  return T;
}

}  // namespace

Eigen::MatrixXd closed_loop_matrix(const NetworkEstimatorModel& m, const std::vector<Eigen::MatrixXd>& K,
                                   const std::vector<Eigen::MatrixXd>& L) {
  const int N = static_cast<int>(m.ids.size()), n = static_cast<int>(m.A.rows());
  Eigen::MatrixXd Acl = Eigen::MatrixXd::Zero(N * n, N * n);
  for (int i = 0; i < N; ++i) Acl.block(i * n, i * n, n, n) = m.A - K[i] * m.C[i];
  const bool designed = !L.empty() && L.front().size() > 0;
  if (designed)
    Acl += block_diagonal(L) * laplacian_kron(m.adjacency, m.ids, n);
  else
    Acl += fixed_consensus(m, n);
  return Acl;
}

bool LuenbergerDesign::ok() const {
  return (solution.status == SolveStatus::kSolved || solution.status == SolveStatus::kInaccurate) &&
         verification.passed && closed_loop_ok;
}

std::string LuenbergerDesign::describe() const {
  std::ostringstream os;
  os << (params.objective == LuenbergerObjective::kHinf ? "LMI [[He{P A_cl} + 2 alpha P + I, P G_w], [G_w^T P, -gamma^2 I]] < -delta I"
                                          : "LMI He{P A_cl} + 2 alpha P < -delta I")
     << " with I <= P_i <= mu I (kind " << kLuenbergerObjectives.name(params.objective) << ", alpha = " << params.decay << ", delta = " << params.margin
     << ", mu = " << params.bound << ", L " << (params.design_L ? "designed" : "fixed") << ")";
  return os.str();
}

LuenbergerDesign design_luenberger(const NetworkEstimatorModel& m, const LuenbergerDesignParams& params) {
  if (!(params.decay >= 0) || !(params.margin > 0) || !(params.bound > 1))
    throw Error("design: need decay >= 0, margin > 0, bound > 1");
  const bool hinf = params.objective == LuenbergerObjective::kHinf;
  if (hinf && m.noise_input.cols() == 0)
    throw Error("design: luenberger_hinf needs the augmented model (the noise enters the exosystem)");
  const int N = static_cast<int>(m.ids.size()), n = static_cast<int>(m.A.rows());
  std::vector<int> nb(N, n), mb(N);
  for (int i = 0; i < N; ++i) mb[i] = static_cast<int>(m.C[i].rows());

  Problem pb;
  const Var P = pb.symmetric("P", nb);
  const Var Q = pb.full("Q", nb, mb);
  Var R;
  if (params.design_L) R = pb.full("R", nb, nb);
  const Var kappa = pb.scalar("kappa");

  const Eigen::MatrixXd Abar = block_diagonal(std::vector<Eigen::MatrixXd>(N, m.A));
  const Eigen::MatrixXd Cbar = block_diagonal(m.C);
  Expr PAcl = pb.x(P) * Abar - pb.x(Q) * Cbar;
  if (params.design_L)
    PAcl += pb.x(R) * laplacian_kron(m.adjacency, m.ids, n);
  else
    PAcl += pb.x(P) * fixed_consensus(m, n);
  const Expr lyap = sym(PAcl) + 2.0 * params.decay * pb.x(P);

  pb.add_eigen_bounds("P_i in [I, mu I]", P, 1.0, params.bound);
  if (hinf) {
    pb.add_norm_bound("||Q_i|| <= mu", Q, params.bound);
    if (params.design_L) pb.add_norm_bound("||R_i|| <= mu", R, params.bound);
    const Var g = pb.scalar("gamma^2");
    Eigen::MatrixXd Gw(N * n, m.noise_input.cols());
    for (int i = 0; i < N; ++i) Gw.middleRows(i * n, n) = m.noise_input;
    const Eigen::Index nw = Gw.cols();
    pb.add_lmi("bounded real lemma of the error system",
               blocks({{lyap + Expr::identity(N * n), pb.x(P) * Gw},
                       {std::nullopt, -pb.scaled(g, Eigen::MatrixXd::Identity(nw, nw))}}),
               Sense::kNegative, params.margin);
    // kappa is not used by this kind; pin it so that it is not a free direction.
    pb.add_lmi("kappa >= 0", pb.x(kappa), Sense::kPositive, 0.0);
    pb.add_lmi("kappa <= mu", Expr(Eigen::MatrixXd::Constant(1, 1, params.bound)) - pb.x(kappa), Sense::kPositive, 0.0);
    pb.minimize(pb.x(g));
  } else {
    pb.add_norm_bound("||Q_i|| <= kappa", Q, kappa);
    if (params.design_L) pb.add_norm_bound("||R_i|| <= kappa", R, kappa);
    pb.add_lmi("decay LMI He{P A_cl} + 2 alpha P < 0", lyap, Sense::kNegative, params.margin);
    pb.minimize(pb.x(kappa));
  }

  LuenbergerDesign d;
  d.params = params;
  d.objective_name = hinf ? "gamma^2" : "kappa";
  d.compiled = pb.compile();
  d.problem = pb;
  d.P = P;
  d.Q = Q;
  d.R = R;
  d.unknowns = d.compiled.unknowns();
  d.reduced = d.compiled.reduced();
  d.lmis = static_cast<int>(d.compiled.blocks.size());
  for (const auto& b : d.compiled.blocks) d.largest_block = std::max(d.largest_block, b.size);
  d.solution = solve_csdp(d.compiled);
  if (pb.has_objective() && std::isfinite(d.solution.objective)) d.solution.objective = pb.objective_value(d.solution.y);
  d.verification = pb.verify(d.solution.y);
  if (d.solution.status == SolveStatus::kInfeasible || d.solution.status == SolveStatus::kUnbounded) return d;

  const Eigen::MatrixXd Pv = pb.value(P, d.solution.y), Qv = pb.value(Q, d.solution.y);
  const Eigen::MatrixXd Rv = params.design_L ? pb.value(R, d.solution.y) : Eigen::MatrixXd();
  std::vector<Eigen::MatrixXd> Ks, Ls;
  int qc = 0;
  for (int i = 0; i < N; ++i) {
    AgentGains g;
    g.id = m.ids[i];
    g.P = Pv.block(i * n, i * n, n, n);
    const auto llt = g.P.llt();
    g.K = llt.solve(Qv.block(i * n, qc, n, mb[i]));
    if (params.design_L) g.L = llt.solve(Rv.block(i * n, i * n, n, n));
    qc += mb[i];
    Ks.push_back(g.K);
    if (params.design_L) Ls.push_back(g.L);
    d.agents.push_back(std::move(g));
  }
  d.closed_loop = closed_loop_matrix(m, Ks, Ls);
  d.max_real_eigenvalue = dense::eigenvalues(d.closed_loop).real().maxCoeff();
  d.closed_loop_ok =
      d.closed_loop.allFinite() && d.max_real_eigenvalue < 0.0 && d.max_real_eigenvalue <= -params.decay + 1e-9;
  return d;
}

}  // namespace resbed::lmi
