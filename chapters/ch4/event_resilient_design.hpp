/// @file event_resilient_design.hpp
/// LMI design of the gains of the chapter-4 event-triggered resilient
/// estimator (thesis Theorem 4.5.1), for agent i (4.17)-(4.18):
///
///   xhat_i' = A xhat_i + K_i delta_i + M_i xi*_i + B dhat_i + F v_i,
///   dhat_i' = S dhat_i + G_i delta_i + J_i xi*_i,
///   delta_i = y_i - C_i xhat_i - D_i dhat_i,
///   xi_i = sum_j a_ij (s_i - s_j),  s_i = xhat_i + B dhat_i.
///
/// Error chi = [xtilde_1..N; dtilde_1..N] (xtilde_i = x - xhat_i), with
///   Atil = [[I_N (x) A, I_N (x) B], [0, I_N (x) S]],  Ctil = [diag(C_i), diag(D_i)],
///   Ltil = [Lap (x) I_nx, Lap (x) B],  Itil = [0; I_{N nd}],
///   Ktil = [K; G] (K = diag(K_i), G = diag(G_i)),  Mtil = [M; J],
/// and Lap the Laplacian of a_ij (row i: receiver i, Lap_ii = sum_j a_ij).
/// Sign: s_i - s_j = -(xtilde_i - xtilde_j) - B (dtilde_i - dtilde_j), so
/// xi = -Ltil chi (the thesis writes xi = Ltil chi, a sign slip) and with
/// (4.17) as printed the undisturbed error dynamics is
///   chi' = A_cl chi,  A_cl = Atil - Ktil Ctil + Mtil Ltil,
/// whence P A_cl = P Atil - Q Ctil + R Ltil with Q = P Ktil, R = P Mtil,
/// exactly the matrix of the printed (4.23).
///
/// Dimensional fix of (4.23). As printed, (4.23) adds (1/theta1) R^T R
/// (N nx square) and theta3 Itil^T Itil (N nd square) to an N(nx+nd) square
/// matrix. The proof's Young inequalities on -2 chi^T R e and on
/// 2 chi^T P Itil gamma give the consistent reading
///   H{P Atil - Q Ctil + R Ltil} + (1/theta1) R R^T + theta3 P Itil Itil^T P < -Theta I,
/// implemented as the Schur complement (tau3 = 1/theta3), linear in all unknowns:
///   [[H{P Atil - Q Ctil + R Ltil} + Theta I,  R,          P Itil ],
///    [R^T,                                  -theta1 I,    0      ],
///    [Itil^T P,                              0,          -tau3 I ]]  <= -margin I.
/// The same fix is applied to H1 of (4.27):
///   H1 = H{..} + (1/theta1 + 1/theta2) R R^T + theta2 Ltil^T Ltil + theta3 P Itil Itil^T P.
///
/// Structure (distributed gains): P = diag(P1, P2), P1 = diag(P1_i) (nx x nx),
/// P2 = diag(P2_i) (nd x nd); Q = [Q1; Q2], Q1 = diag(Q1_i) (nx x m_i),
/// Q2 = diag(Q2_i) (nd x m_i); R = [R1; R2], R1 = diag(R1_i) (nx x nx),
/// R2 = diag(R2_i) (nd x nx). Gains:
///   K_i = P1_i^-1 Q1_i,  G_i = P2_i^-1 Q2_i,  M_i = P1_i^-1 R1_i,  J_i = P2_i^-1 R2_i.
///
/// (4.24) P1 Fbar = C^T W^T, i.e. P1_i F = C_i^T W_i^T per agent (F n_x x 1,
/// W_i 1 x m_i), is a linear equality, eliminated by null space
/// (problem.hpp). With the W_i fixed it pins the scale of P1 (e.g.
/// F^T P1_i F = F^T C_i^T W_i^T), so it needs F^T C_i^T W_i^T > 0 and is
/// incompatible with too large a lower bound on P1_i; with design_W the
/// W_i are unknowns as well (still linear).
///
/// Unknowns and bounds (the choices of this implementation):
///   Theta          fixed parameter (> 0);
///   theta1         unknown, 0 < theta1 <= theta1_max (the LMI's margin makes it >= margin);
///   tau3 = 1/theta3  unknown, 0 < tau3 <= 1/theta3_min;
///   p_min I <= P1_i, P2_i <= bound I;
///   ||Q1_i||, ||Q2_i||, ||R1_i||, ||R2_i|| <= kappa (spectral norm, as
///   [[kappa I, X], [X^T, kappa I]] >= 0), minimise kappa.
/// Bounding the gains matters in practice: agents run at h = 1 ms with
/// neighbour values held between events, so huge consensus gains are useless.
///
/// Reported, not imposed (they involve quantities outside the LMI):
///   (4.25) rho_i > theta1 ||Lap||^2 - q_i per agent (rho_i, q_i: the
///          dynamic event-trigger's parameters of (4.8));
///   (4.26) varrho_1 = min{Theta/lambda_max(P), a1, sum_i (rho_i + q_i - theta1 ||Lap||^2)},
///          varrho_2 = max{lambda_max(H1)/lambda_min(P), theta1 ||Lap||^2 Lambda, a1, 2 theta1},
///          Lambda = max{4/lambda_min(P), 4 ||B||^2/lambda_min(P)},
///          varrho_0 = varrho0_ratio * varrho_1, and the admissible DoS
///          frequency bound ell_max = (varrho_1 - varrho_0)/((varrho_1 + varrho_2) sigma)  [1/s].
/// ||.|| are spectral norms. Units: Theta, varrho_* [1/s] on the time scale of
/// the model (seconds); sigma [s]; a1 [1/s].
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "resbed/lmi/problem.hpp"

namespace resbed::lmi {

/// The model of Theorem 4.5.1.
struct EventResilientModel {
  Eigen::MatrixXd A;               ///< n_x x n_x
  Eigen::MatrixXd B;               ///< n_x x n_d
  Eigen::MatrixXd S;               ///< n_d x n_d
  Eigen::MatrixXd F;               ///< n_x x 1, deception input matrix
  std::vector<int> ids;            ///< agent ids, in order
  std::vector<Eigen::MatrixXd> C;  ///< C_i, m_i x n_x
  std::vector<Eigen::MatrixXd> D;  ///< D_i, m_i x n_d
  std::vector<Eigen::MatrixXd> W;  ///< W_i, 1 x m_i (ignored, may be empty, with design_W)
  Eigen::MatrixXd adjacency;       ///< a_ij (receiver i from j), N x N, indexed by position in ids
};

struct EventResilientDesignParams {
  double Theta = 0.3;          ///< Theta > 0 of (4.23), fixed [1/s]
  double theta1_max = 0.05;    ///< upper bound on the unknown theta1 (> 0)
  double theta3_min = 0.01;    ///< lower bound on theta3 = 1/tau3 (> 0)
  double theta2 = 0.05;        ///< theta2 of (4.27) (> 0), used for H1 only
  double margin = 1e-3;        ///< strictness margin of the main LMI (> 0)
  double p_min = 0.2;          ///< P_i >= p_min I (> 0)
  double bound = 10.0;         ///< P_i <= bound I (> p_min)
  bool design_W = false;       ///< W_i unknowns too (else the model's W_i)
  std::vector<double> rho{1.1};  ///< rho_i of (4.25), one value or one per agent
  std::vector<double> q{0.2};    ///< q_i of (4.25), one value or one per agent
  double sigma = 0.05;         ///< sigma of (4.26) [s]
  double a1 = 0.03;            ///< abar_1 of (4.22) [1/s]
  double varrho0_ratio = 0.5;  ///< varrho_0 = ratio * varrho_1, ratio in (0, 1)
};

struct EventResilientAgentGains {
  int id = 0;
  Eigen::MatrixXd K;   ///< n_x x m_i
  Eigen::MatrixXd G;   ///< n_d x m_i
  Eigen::MatrixXd M;   ///< n_x x n_x
  Eigen::MatrixXd J;   ///< n_d x n_x
  Eigen::MatrixXd W;   ///< 1 x m_i (the model's, or designed)
  Eigen::MatrixXd P1;  ///< n_x x n_x
  Eigen::MatrixXd P2;  ///< n_d x n_d
  double equality_residual = 0.0;  ///< max |P1_i F - C_i^T W_i^T|
  double condition_425_lhs = 0.0;  ///< rho_i
  double condition_425_rhs = 0.0;  ///< theta1 ||Lap||^2 - q_i
  bool condition_425 = false;      ///< rho_i > theta1 ||Lap||^2 - q_i
  double FtCtWt = 0.0;             ///< F^T C_i^T W_i^T (must be > 0 for P1_i > 0)
};

/// The quantities of (4.26) (see file comment).
struct Theorem451Bounds {
  double lap_norm = 0.0;                        ///< ||Lap||
  double lambda_min_P = 0.0, lambda_max_P = 0.0;
  double lambda_max_H1 = 0.0;
  double Lambda = 0.0;
  double varrho1 = 0.0, varrho2 = 0.0, varrho0 = 0.0;
  double ell_max = 0.0;                         ///< (varrho_1 - varrho_0)/((varrho_1 + varrho_2) sigma) [1/s]
};

struct EventResilientDesign {
  EventResilientDesignParams params;
  std::vector<EventResilientAgentGains> agents;
  Solution solution;
  Verification verification;
  double theta1 = 0.0, theta3 = 0.0, tau3 = 0.0, Theta = 0.0, kappa = 0.0;
  Theorem451Bounds bounds;
  bool conditions_425 = false;       ///< (4.25) for every agent
  Eigen::MatrixXd closed_loop;       ///< A_cl = Atil - Ktil Ctil + Mtil Ltil
  double max_real_eigenvalue = 0.0;  ///< of A_cl
  bool closed_loop_ok = false;       ///< finite and max Re lambda < 0
  std::string failure;               ///< why the problem could not be compiled (empty otherwise)
  int unknowns = 0, reduced = 0, lmis = 0, largest_block = 0, equalities = 0;
  CompiledProblem compiled;
  Problem problem;
  Var P1, P2, Q1, Q2, R1, R2, W;     ///< W only with design_W
  /// Solved or inaccurate, every LMI and equality verified, closed loop Hurwitz.
  /// (4.25)/(4.26) are reported separately (conditions_425, bounds).
  bool ok() const;
  /// One line naming the LMI and the parameters, for error messages.
  std::string describe() const;
};

/// Runs the design. Throws resbed::Error only for malformed inputs (sizes,
/// parameter ranges); never on an infeasible or failed solve: inspect ok().
EventResilientDesign design_event_resilient(const EventResilientModel& model, const EventResilientDesignParams& params);

/// Stacked matrices of the file comment, for a model.
struct EventResilientStacked {
  Eigen::MatrixXd Atil, Ctil, Ltil, Itil, Fbar, Lap;
};
EventResilientStacked event_resilient_stacked(const EventResilientModel& model);

/// A_cl = Atil - Ktil Ctil + Mtil Ltil for per-agent gains (in model order).
Eigen::MatrixXd event_resilient_closed_loop(const EventResilientModel& model,
                                            const std::vector<EventResilientAgentGains>& gains);

}  // namespace resbed::lmi
