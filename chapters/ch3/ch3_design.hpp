/// @file ch3_design.hpp
/// LMI designs of thesis chapter 3 (docs/thesis-notes.md rows 22-38 give the
/// readings of the garbled text):
///
///  * Theorem 3.3.1, LMI Omega (3.14): gains K_i, M_i, L_i of the
///    anti-disturbance estimator (3.6)-(3.7);
///  * Theorem 3.4.1, LMI Omega_1: the detector's epsilon (minimised) and P,
///    and the threshold beta of (3.23);
///  * Theorem 3.5.1, LMI Omega_2 (3.31): gains K_i^n, M_i^n, J_i of the
///    attack-resilient estimator (3.25)-(3.26);
///  * the same H-infinity LMI without an augmented part: the generic
///    distributed H-infinity estimator used as the baseline (Figures 3.2, 3.5).
///
/// Plant (3.1)-(3.2) per agent i (n = n_x states, m_i measurement rows):
///   x' = A x + G g(x,t) + Bw w,   y_i = C_i x + H_i h(x,t) + Dv_i v_i + D1_i d_i + D2_i f_i,
///   ||g(x1)-g(x2)|| <= ||U1 (x1-x2)||,  ||h(x1)-h(x2)|| <= ||U2 (x1-x2)||.
///
/// One error model covers the three estimators. Agent i's error is
/// e_i = [e_xi; e_pi], e_pi the error of its augmented part p_i: the
/// disturbance d_i (stage 1: S_p = S_i, D_p = D1_i), the attack f_i (stage 3:
/// S_p = 0, D_p = D2_i, f' = 0), or nothing (baseline: p_i = 0). With gains
/// Kx_i (n x m_i), Kp_i (p_i x m_i) and consensus gain M_i (n x n),
///   e_xi' = (A - Kx_i C_i) e_xi - Kx_i D_p,i e_pi + M_i sum_j a_ij (e_xi - e_xj)
///           + G g~_i + Bw w - Kx_i Dv_i v_i - Kx_i H_i h~_i,
///   e_pi' = (S_p,i - Kp_i D_p,i) e_pi - Kp_i C_i e_xi - Kp_i Dv_i v_i - Kp_i H_i h~_i,
/// i.e. (3.8)/(3.9) and (3.27)/(3.28). Globally (agent-major order)
///   e' = (Abar - Q-part) e + ...,  Atilde = Abar - K C + Ex Mbar (Lap (x) I_n) Ex^T.
///
/// Structure (so that the gains are per agent): P = diag(P_x1, P_p1, ..., P_xN, P_pN),
/// Q = P K with Q_i = [P_xi Kx_i; P_pi Kp_i] (two block-diagonal unknowns Qx, Qp),
/// R = diag(R_i), R_i = P_xi M_i. Then Kx_i = P_xi^-1 Qx_i, Kp_i = P_pi^-1 Qp_i,
/// M_i = P_xi^-1 R_i.
///
/// H-infinity LMI (uncertainty "lipschitz", Omega of (3.14) with the
/// multipliers tau_k = lambda_k^2 of (3.17) as unknowns, which makes Omega
/// linear for free lambda_k):
///   [[Phi1, P B - Q D, P Gt, -Q Hbar, tau1 U1b^T, tau2 U2b^T, Mref^T],
///    [ *,  -g I,       0,    0,       0,          0,          0     ],
///    [ *,   *,        -tau1 I, 0,     0,          0,          0     ],
///    [ *,   *,         *,   -tau2 I,  0,          0,          0     ],
///    [ *,   *,         *,    *,      -tau1 I,     0,          0     ],
///    [ *,   *,         *,    *,       *,         -tau2 I,     0     ],
///    [ *,   *,         *,    *,       *,          *,         -I     ]]  <= -margin I,
///   Phi1 = He{P Abar - Q C + Ex R (Lap (x) I_n) Ex^T},  g = gamma^2,
/// with d = [w_1..w_N; v_1..v_N] (w repeated per agent as in (3.9)),
/// Gt = Ex (I_N (x) G), Hbar = diag(H_i), U1b = (I_N (x) U1) Ex^T, U2b likewise,
/// Mref = diag(M_x, M_p) per agent (reference output Z = Mref e, (3.13)).
/// Uncertainty "polytopic" (a labelled variant, not the thesis' LMI): uses
/// the known form g(x,t) = a(t) g_gain x, h(x,t) = a(t) h_gain x with
/// |a(t)| <= 1 (a = sin(10 pi t) in section 3.6), so the error system is
/// linear in a; the bounded real lemma is imposed at the vertices a = -1, +1
/// ([[He{P Atilde(a)} , P Btilde], [*, -g I]] with Mref^T Mref by Schur).
///
/// Uncertainty "nominal" (a labelled variant): the nonlinear terms are left
/// out of the LMI (a = 0 only; a(t) = sin(10 pi t) has zero mean over 0.2 s,
/// much faster than the error dynamics); the runs show whether that holds.
/// decay alpha > 0 (variant) adds 2 alpha P to the (1,1) block: every error
/// mode of the nominal error system decays at least like exp(-alpha t).
///
/// Bounds (needed, see /work/shared/notes/lmi.md): p_min I <= P blocks <= mu I,
/// ||Qx_i||, ||Qp_i||, ||R_i|| <= mu.
/// Every solution is verified with Eigen (problem.hpp) and the recovered
/// gains are checked: Atilde Hurwitz (nominal, and at both vertices for
/// "polytopic").
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "resbed/lmi/problem.hpp"
#include "resbed/spec/choices.hpp"

namespace resbed::lmi {

/// The chapter-3 network (see file comment), independent of the scenario format.
struct Ch3NetworkModel {
  Eigen::MatrixXd A;    ///< n x n
  Eigen::MatrixXd Bw;   ///< n x n_w: process noise input (thesis B)
  Eigen::MatrixXd G;    ///< n x n_g (thesis G)
  Eigen::MatrixXd U1;   ///< n_g x n Lipschitz matrix of g
  Eigen::MatrixXd U2;   ///< n_h x n Lipschitz matrix of h
  double g_gain = 1.0;  ///< g(x,t) = a(t) g_gain x (polytopic variant only)
  double h_gain = 0.5;  ///< h(x,t) = a(t) h_gain x (polytopic variant only)
  std::vector<int> ids;                 ///< agent ids in order
  std::vector<Eigen::MatrixXd> C;       ///< m_i x n
  std::vector<Eigen::MatrixXd> H;       ///< m_i x n_h
  std::vector<Eigen::MatrixXd> Dv;      ///< m_i x n_v (thesis D_i)
  std::vector<Eigen::MatrixXd> D1;      ///< m_i x p_i (thesis D_1^i)
  std::vector<Eigen::MatrixXd> S;       ///< p_i x p_i exosystem of d_i
  std::vector<Eigen::MatrixXd> D2;      ///< m_i x n_f (thesis D_2^i)
  Eigen::MatrixXd adjacency;            ///< a_ij, N x N (ids - 1 index it)
};

/// Which estimator the H-infinity LMI designs.
enum class Ch3Stage {
  kAntiDisturbance,  ///< Theorem 3.3.1, Omega (3.14): augmented part d_i
  kAttackResilient,  ///< Theorem 3.5.1, Omega_2 (3.31): augmented part f_i
  kBaseline,         ///< generic distributed H-infinity estimator: no augmented part
};
const char* to_string(Ch3Stage s);

/// How the H-infinity LMI bounds the nonlinearities g and h.
enum class Ch3Uncertainty {
  kLipschitz,  ///< the S-procedure of (3.14)-(3.17), as written
  kPolytopic,  ///< g, h on the vertices a = -1, 1 (variant)
  kNominal,    ///< g = h = 0 (variant)
};
inline const spec::Choices<Ch3Uncertainty> kCh3Uncertainties{
    "uncertainty",
    {{"lipschitz", Ch3Uncertainty::kLipschitz}, {"polytopic", Ch3Uncertainty::kPolytopic}, {"nominal", Ch3Uncertainty::kNominal}}};

struct Ch3HinfParams {
  double gamma = 0.3;           ///< requested attenuation level
  double gamma_factor = 1.1;    ///< if gamma is infeasible: design at gamma_factor * gamma_min
  double margin = 1e-3;         ///< strictness margin of the main LMI
  double p_min = 1e-2;          ///< P blocks >= p_min I
  double bound = 100.0;         ///< P blocks <= mu I, gain-variable norms <= mu
  Ch3Uncertainty uncertainty = Ch3Uncertainty::kLipschitz;
  double decay = 0.0;           ///< alpha >= 0: + 2 alpha P in the (1,1) block (variant; thesis: 0)
  Eigen::MatrixXd M_x;          ///< reference output on e_xi (r x n), thesis M_inf
  Eigen::MatrixXd M_p;          ///< reference output on e_pi (r_p x p_i); empty: none
};

struct Ch3AgentGains {
  int id = 0;
  Eigen::MatrixXd K;   ///< Kx_i, n x m_i (K_i or K_i^n)
  Eigen::MatrixXd Kp;  ///< Kp_i, p_i x m_i (L_i or J_i); empty for the baseline
  Eigen::MatrixXd M;   ///< M_i, n x n
};

struct Ch3HinfDesign {
  Ch3Stage stage = Ch3Stage::kAntiDisturbance;
  Ch3HinfParams params;
  bool gamma_min_found = false;
  double gamma_min = 0.0;            ///< smallest feasible gamma under the bounds
  Solution min_solution;             ///< the gamma-minimising solve
  CompiledProblem min_compiled;      ///< its SDP (benchmarks, cross-checks)
  bool requested_feasible = false;   ///< gamma_min <= params.gamma
  double gamma_design = 0.0;         ///< gamma the gains are designed at
  Solution solution;                 ///< the feasibility solve at gamma_design
  Verification verification;
  std::vector<Ch3AgentGains> agents;
  Eigen::MatrixXd closed_loop;       ///< Atilde (nominal) with the recovered gains
  double max_real_eigenvalue = 0.0;  ///< of Atilde (max over the vertices for polytopic)
  bool closed_loop_ok = false;
  int unknowns = 0, lmis = 0, largest_block = 0;
  std::string lmi_name;              ///< e.g. "Omega (3.14), Theorem 3.3.1"
  bool ok() const;
  std::string describe() const;
};

/// Runs the gamma minimisation, then the design at gamma_design. Never
/// throws on infeasibility (inspect ok()); throws resbed::Error on bad input.
Ch3HinfDesign design_ch3_hinf(const Ch3NetworkModel& model, Ch3Stage stage, const Ch3HinfParams& params);

/// Atilde for given per-agent gains (Kp empty for the baseline), with the
/// nonlinearity at a(t) = a (polytopic reading; a = 0: nominal).
Eigen::MatrixXd ch3_error_matrix(const Ch3NetworkModel& model, Ch3Stage stage, const std::vector<Ch3AgentGains>& gains,
                                 double a = 0.0);

struct Ch3DetectorParams {
  double M2 = 1.0;           ///< M_2 = M2 * I (the thesis does not give M_2)
  double varepsilon = 0.05;  ///< bound of the converged error, ||e|| <= varepsilon
  double beta2 = 1.0;        ///< bound of ||v_i||
  double margin = 1e-3;
  double p_min = 1e-2;
  double bound = 100.0;
};

/// Theorem 3.4.1 as written: Omega_1 = [[Pi11, Pi12, Pi13], [*, Pi22, Pi23], [*, *, Pi33]] < 0,
///   Pi11 = He{P Abar - Q Cbar + R Lt} + Ch^T M2^T M2 Ch,  Ch = Cbar + Hbar U2bar,
///   Pi12 = Ch^T M2^T M2 D1bar,  Pi13 = P Bbar + Ch^T M2^T M2 Dbar,
///   Pi22 = D1bar^T M2^T M2 D1bar - eps I,  Pi23 = D1bar^T M2^T M2 Dbar,
///   Pi33 = Dbar^T M2^T M2 Dbar - eps I,
/// on e_x (N n), e_d (sum p_i) and vbar (N n_v), minimising eps; P = diag(P_i),
/// Q = diag(Q_i), R = diag(R_i). As written, Bbar (= I_N (x) Bw) and Dbar act on
/// the same vbar, so n_w must equal n_v. Then (3.23):
///   beta = sqrt((lambda_max(P) + eps) varepsilon + eps beta2).
struct Ch3DetectorDesign {
  Ch3DetectorParams params;
  Solution solution;
  CompiledProblem compiled;  ///< the SDP solved (benchmarks, cross-checks)
  Verification verification;
  double epsilon = 0.0;
  double lambda_max_P = 0.0;
  double beta = 0.0;
  int unknowns = 0, lmis = 0, largest_block = 0;
  bool ok() const;
};

Ch3DetectorDesign design_ch3_detector(const Ch3NetworkModel& model, const Ch3DetectorParams& params);

/// (3.23): sqrt((lambda_max_P + eps) varepsilon + eps beta2). @pre all >= 0.
double ch3_threshold(double lambda_max_P, double eps, double varepsilon, double beta2);

}  // namespace resbed::lmi

