/// @file luenberger_design.hpp
/// LMI design of the gains of the distributed Luenberger estimator (1.3),
///
///   zhat_i' = A zhat_i + K_i (y_i - C_i zhat_i) + sum_j a_ij L_ij (zhat_i - zhat_j),
///
/// on the estimator model (A, C_i) of the scenario (augmented or not;
/// network_model.hpp builds it from a scenario).
/// With e_i = z - zhat_i and e = [e_1; ...; e_N] the global error obeys
///
///   e' = A_cl e + G_w w,   A_cl = I_N (x) A - K C + L_net,
///   K = diag(K_i),  C = diag(C_i),
///   L_net: block (i,i) = sum_j a_ij L_ij, block (i,j) = -a_ij L_ij,
///   G_w = 1_N (x) [0; I_nd]  (the exosystem noise gamma; augmented model only).
///
/// Structure: P = diag(P_i), Q = diag(Q_i) (n x m_i), and if the consensus
/// gain is designed, L_ij = L_i for every neighbour and R = diag(R_i), so
///   K_i = P_i^-1 Q_i,  L_i = P_i^-1 R_i  are per agent,
/// and P A_cl = P (I (x) A) - Q C + [P L_net  |  R (Lap (x) I_n)] is linear.
///
/// LMIs (alpha = decay, delta = margin, mu = bound):
///   bounds:  I <= P_i <= mu I,   ||Q_i|| <= kappa,  ||R_i|| <= kappa;
///   kind "luenberger_decay":  He{P A_cl} + 2 alpha P <= -delta I,  minimise kappa
///       (=> every error mode decays at least like exp(-alpha t));
///   kind "luenberger_hinf":   [[He{P A_cl} + 2 alpha P + I, P G_w], [G_w^T P, -g I]] <= -delta I,
///       kappa = mu fixed, minimise g = gamma^2
///       (=> ||e||_L2 <= gamma ||w||_L2 from zero initial error, the bounded
///       real lemma with performance output e).
/// The result is verified twice: every LMI at the returned point (problem.hpp),
/// and max Re lambda(A_cl) <= -alpha with the gains actually recovered.
#pragma once

#include <Eigen/Dense>
#include <map>
#include <string>
#include <vector>

#include "resbed/lmi/problem.hpp"
#include "resbed/spec/choices.hpp"

namespace resbed::lmi {

/// The network estimation model the design works on (see file comment).
struct NetworkEstimatorModel {
  Eigen::MatrixXd A;                         ///< n x n estimator model
  std::vector<int> ids;                      ///< agent ids, in order
  std::vector<Eigen::MatrixXd> C;            ///< C_i, m_i x n
  Eigen::MatrixXd adjacency;                 ///< a_ij, N x N
  std::vector<std::map<int, Eigen::MatrixXd>> L_fixed;  ///< per agent: neighbour id -> L_ij (fixed-L designs)
  Eigen::MatrixXd noise_input;               ///< n x n_w per agent (may have 0 columns)
};

/// What the LMI bounds; the names are the design kinds.
enum class LuenbergerObjective {
  kDecay,  ///< the decay rate alpha (luenberger_decay)
  kHinf,   ///< the H-infinity gain from the exosystem noise (luenberger_hinf)
};
inline const spec::Choices<LuenbergerObjective> kLuenbergerObjectives{
    "design kind", {{"luenberger_decay", LuenbergerObjective::kDecay}, {"luenberger_hinf", LuenbergerObjective::kHinf}}};

struct LuenbergerDesignParams {
  LuenbergerObjective objective = LuenbergerObjective::kDecay;
  double decay = 0.5;                     ///< alpha >= 0 [1/s]
  double margin = 1e-3;                   ///< delta > 0
  double bound = 100.0;                   ///< mu > 1
  bool design_L = false;                  ///< design L_i too (else the model's L_ij)
};

struct AgentGains {
  int id = 0;
  Eigen::MatrixXd K;  ///< n x m_i
  Eigen::MatrixXd L;  ///< n x n, only when designed (else empty)
  Eigen::MatrixXd P;  ///< n x n Lyapunov block
};

struct LuenbergerDesign {
  LuenbergerDesignParams params;
  std::vector<AgentGains> agents;
  Solution solution;
  Verification verification;
  std::string objective_name;           ///< "kappa" or "gamma^2"
  Eigen::MatrixXd closed_loop;          ///< A_cl with the recovered gains
  double max_real_eigenvalue = 0.0;     ///< of A_cl
  bool closed_loop_ok = false;          ///< Hurwitz and max Re lambda <= -alpha (+ 1e-9 slack)
  int unknowns = 0, reduced = 0, lmis = 0, largest_block = 0;
  CompiledProblem compiled;             ///< the SDP that was solved (for cross-checks)
  Problem problem;                      ///< the LMI problem (for cross-checks)
  Var P, Q, R;                          ///< R only when params.design_L
  /// solution usable: status solved or inaccurate, verification passed, closed loop ok.
  bool ok() const;
  /// One line naming the LMI and the parameters, for error messages.
  std::string describe() const;
};

/// Runs the design. Never throws on an infeasible or failed solve: inspect ok().
LuenbergerDesign design_luenberger(const NetworkEstimatorModel& model, const LuenbergerDesignParams& params);

/// The closed-loop matrix A_cl for given per-agent gains (L_i empty: use the model's L_ij).
Eigen::MatrixXd closed_loop_matrix(const NetworkEstimatorModel& model, const std::vector<Eigen::MatrixXd>& K,
                                   const std::vector<Eigen::MatrixXd>& L);

}  // namespace resbed::lmi
