/// @file scenario.hpp
/// The scenario model: everything a run needs, parsed from YAML and fully
/// validated by load_scenario() before any process starts. Every process of
/// a run loads the same resolved scenario file, so they all agree on sizes,
/// links and seeds. Matrices are Eigen; times are seconds.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace resbed {

/// CVODE settings of the plant.
struct IntegratorSpec {
  double rtol = 1e-8;
  double atol = 1e-10;
  double max_internal_step = 0.0;  ///< 0: CVODE default
  int max_num_steps = 100000;      ///< per sample interval
};

/// Bounded process noise gamma of the exosystem, drawn once per step from
/// the plant's seeded generator and held on [t_k, t_{k+1}).
struct NoiseSpec {
  /// "none", or "uniform_ball": gamma uniform in the ball ||gamma||^2 <= bound_sq.
  std::string kind = "none";
  double bound_sq = 0.0;  ///< gamma_m of (4.3)
};

/// One measurement channel of a sensor: y = C x + D d (+ nothing else).
struct ChannelSpec {
  Eigen::MatrixXd C;  ///< m x n_x
  Eigen::MatrixXd D;  ///< m x n_d (n_d may be 0)
};

/// Chapter 3 sensor terms of (3.2) beyond C_i x + D_1^i d_i (model
/// "ch3_multi_disturbance" only; empty otherwise):
///   y_i = C_i x + H_i h(x,t) + Dv_i v_i + D1_i d_i + D2_i f_i,  d_i' = S_i d_i.
/// The plant adds H_i h and Dv_i v_i; D2_i f_i is injected by the attacker (a
/// bias b on the measurement link is D2_i f_i, so f_i = b / D2_i); D2_i is
/// model knowledge of the estimators.
struct Ch3SensorSpec {
  Eigen::MatrixXd H;   ///< m x n_x (h(x,t) has n_x entries)
  Eigen::MatrixXd Dv;  ///< m x n_v (thesis D_i)
  Eigen::MatrixXd D1;  ///< m x p_i (thesis D_1^i)
  Eigen::MatrixXd D2;  ///< m x n_f (thesis D_2^i)
  Eigen::MatrixXd S;   ///< p_i x p_i exosystem of d_i (3.5)
  Eigen::VectorXd d0;  ///< d_i(0), p_i entries
};

/// The sensor of agent `agent` (1..N): one or more channels.
struct SensorSpec {
  int agent = 0;
  std::vector<ChannelSpec> channels;
  Ch3SensorSpec ch3;  ///< model ch3_multi_disturbance only
  /// m_i: total number of rows over all channels.
  int output_size() const {
    int m = 0;
    for (const auto& c : channels) m += static_cast<int>(c.C.rows());
    return m;
  }
};

/// Linear plant with exosystem disturbance (chapters 1, 3, 4):
///   x' = A x + B d + F u,   d' = S d + gamma,   y_i = C_i x + D_i d.
/// The recorded true state is z = [x; d].
struct LinearExosystemSpec {
  Eigen::MatrixXd A, B, S, F;  ///< F: n_x x n_u (n_u may be 0)
  Eigen::VectorXd x0, d0;
  NoiseSpec noise;
  std::vector<SensorSpec> sensors;  ///< one per agent, ordered by agent id
  int state_size() const { return static_cast<int>(A.rows()); }        ///< n_x
  int disturbance_size() const { return static_cast<int>(S.rows()); }  ///< n_d
};

/// Chapter 3 plant terms of (3.1)-(3.2) (model "ch3_multi_disturbance"):
///   x' = A x + G g(x,t) + Bw w,   g(x,t) = g_gain sin(omega t) x,
///   h(x,t) = h_gain sin(omega t) x,
///   w uniform in the ball ||w|| <= w_bound (beta_1), held per step (plant.noise),
///   v_i uniform in [-v_bound, v_bound]^n_v per sample (||v_i|| <= beta_2 for n_v = 1).
/// The linear part (A, x0, the stacked d = [d_1; ...; d_N] with
/// S = diag(S_i), B = 0, channel D = D1_i in d_i's columns) is kept in
/// PlantSpec::linear, so everything that reads the linear model works.
struct Ch3PlantSpec {
  Eigen::MatrixXd Bw;       ///< n_x x n_w (thesis B)
  Eigen::MatrixXd G;        ///< n_x x n_x
  Eigen::MatrixXd U1, U2;   ///< Lipschitz matrices of g and h (Assumption 3.2.2), n_x x n_x
  double g_gain = 1.0, h_gain = 0.5;
  double omega = 31.41592653589793;  ///< [rad/s], 10 pi
  double w_bound = 1.0;     ///< beta_1
  double v_bound = 1.0;     ///< beta_2
};

/// The plant process' configuration.
struct PlantSpec {
  std::string model;  ///< "linear_exosystem" | "ch3_multi_disturbance"
  IntegratorSpec integrator;
  LinearExosystemSpec linear;  ///< the linear part (both models)
  Ch3PlantSpec ch3;            ///< valid when model == "ch3_multi_disturbance"
  int input_size() const { return static_cast<int>(linear.F.cols()); }
};

/// Network graph: a_ij > 0 means agent i receives from agent j.
struct TopologySpec {
  Eigen::MatrixXd adjacency;  ///< N x N, zero diagonal, a_ij >= 0
};

/// Estimator (1.3) of one agent:
///   xhat_i' = A xhat_i + K_i (y_i - C_i xhat_i) + sum_j a_ij L_ij (xhat_i - xhat_j)
/// on the estimator model (A, C_i). With `augmented` the estimator model is
/// z = [x; d], A_z = [[A, B], [0, S]], C_z,i = [C_i D_i].
struct LuenbergerSpec {
  bool augmented = true;
  Eigen::MatrixXd K;                   ///< n x m_i (m_i: total channel rows)
  Eigen::MatrixXd L;                   ///< n x n, L_ij = L for every neighbour j
  std::map<int, Eigen::MatrixXd> L_per_neighbour;  ///< optional overrides L_ij
  Eigen::VectorXd z0;                  ///< initial estimate (size n)
};

/// Actuation an agent drives (foundation: a constant nominal input).
struct ActuationSpec {
  int channel = -1;             ///< plant input channel
  Eigen::VectorXd nominal;      ///< value sent each step
};

/// The three-stage estimator of chapter 3 (agents/three_stage_estimator.hpp):
/// stage 1 anti-disturbance estimator (3.6)-(3.7) with K, M, L; the switch to
/// stages 2-3 on an observable criterion; stage 2 detector rho > threshold;
/// stage 3 attack-resilient estimator (3.25)-(3.26) with Kn, Mn, J.
struct ThreeStageSpec {
  Eigen::MatrixXd K, M, L;     ///< n_x x m, n_x x n_x, p_i x m  (Theorem 3.3.1)
  Eigen::MatrixXd Kn, Mn, J;   ///< n_x x m, n_x x n_x, n_f x m  (Theorem 3.5.1)
  double threshold = 0.0;      ///< beta of (3.23) (Theorem 3.4.1); 0: not designed yet
  double epsilon = 0.0;        ///< epsilon of Theorem 3.4.1 (recorded, not used)
  double M2 = 1.0;             ///< residue rho_i = |M2 delta_i|
  double switch_window = 2.0;  ///< [s] window of the switch criterion
  double switch_level = 0.2;   ///< switch when RMS of delta_i over the window <= this
  double switch_min_time = 0.0;  ///< [s] no switch before
  double alarm_hold = 0.0;     ///< [s] alarm stays up this long after rho <= beta (0: as written)
  int substeps = 4;            ///< RK4 substeps per step
  Eigen::VectorXd x0, d0;      ///< initial xhat_i, dhat_i (zeros if not given)
};

/// The generic distributed H-infinity estimator (baseline of Figures 3.2, 3.5):
///   xhat_i' = A xhat_i + K_i delta_i + M_i sum_j a_ij (xhat_i - xhat_j) + G g(xhat_i, t),
///   delta_i = y_i - C_i xhat_i - H_i h(xhat_i, t).
struct HinfBaselineSpec {
  Eigen::MatrixXd K, M;  ///< n_x x m, n_x x n_x
  int substeps = 4;
  Eigen::VectorXd x0;
};

/// Chapter 4 estimator of one agent i, (4.17)-(4.22), with the event-based
/// communication (4.4)-(4.8), (4.13) (agents/event_resilient_estimator.hpp
/// states the equations):
///   xhat_i' = A xhat_i + K_i delta_i + M_i xi*_i + B dhat_i + F v_i,
///   dhat_i' = S dhat_i + G_i delta_i + J_i xi*_i,   delta_i = y_i - C_i xhat_i - D_i dhat_i,
///   v_i = c (epshat_i^2 phi^2 / sqrt(|W_i delta_i|^2 epshat_i^2 phi^2 + eps_i)) W_i delta_i,
///   epshat_i' = -a1 epshat_i + 2 a2 phi |W_i delta_i|,
/// with c = compensation_sign (-1 as printed in (4.21)).
struct EventResilientSpec {
  Eigen::MatrixXd K;  ///< n_x x m_i
  Eigen::MatrixXd G;  ///< n_d x m_i
  Eigen::MatrixXd M;  ///< n_x x n_x
  Eigen::MatrixXd J;  ///< n_d x n_x
  Eigen::MatrixXd W;  ///< 1 x m_i
  Eigen::VectorXd x0, d0;  ///< initial estimates (default zero)
  double eps_hat0 = 0.0;   ///< epshat_i(t_0)
  // Adaptive deception compensation (4.21)-(4.22).
  /// "adaptive" (4.21)-(4.22) | "none" (v = 0, ablation of Figure 4.5) |
  /// "oracle" (v = the true attack signal `oracle_signal` from `oracle_from`:
  /// a diagnostic that reads what no real agent could).
  std::string compensation = "adaptive";
  double compensation_sign = -1.0;  ///< c in v_i: -1 as printed in (4.21), +1 as the proof of Thm 4.5.1 needs
  double a1 = 0.03, a2 = 0.25;      ///< abar_1, abar_2 of (4.22)
  double epsilon = 0.005;           ///< eps_i of (4.21)
  std::string phi = "tanh(0.2*t)";  ///< phi(t) of Assumption 4.2.1 (muparser, t [s])
  std::string oracle_signal;        ///< compensation "oracle": f(t) (muparser)
  double oracle_from = 0.0;         ///< compensation "oracle": f = 0 before this time [s]
  /// false: no disturbance observer (dhat = 0, G, J unused; ablation of Figure 4.4).
  bool disturbance_observer = true;
  // Event-based communication (4.4)-(4.8), (4.13).
  std::string trigger = "event";  ///< "event" (4.7) | "periodic" (transmit every step)
  double rho = 1.1, q = 0.2, varsigma = 0.005;  ///< rho_i, q_i, varsigma_i of (4.8)
  double varpi0 = 0.01;  ///< varpi_i(t_0) > varsigma_i / rho_i
  double sigma = 0.05;   ///< fixed interval under DoS [s] (4.7)
  IntegratorSpec integrator;  ///< CVODE settings of the agent's integration between steps
};

struct AgentSpec {
  int id = 0;                   ///< 1..N
  std::string estimator = "luenberger";  ///< "luenberger" | "event_resilient" | "three_stage" | "hinf_baseline"
  LuenbergerSpec luenberger;             ///< estimator "luenberger"
  EventResilientSpec event_resilient;    ///< estimator "event_resilient"
  ThreeStageSpec three_stage;            ///< estimator "three_stage" (chapter 3)
  HinfBaselineSpec hinf_baseline;        ///< estimator "hinf_baseline" (chapter 3)
  std::vector<ActuationSpec> actuations;
};

/// Kinds of link (one per direction and pair).
enum class LinkKind { kMeasurement, kEstimate, kActuation };

/// A directed link through the attacker middlebox. Node ids as in
/// messages.hpp (plant = 0, agents 1..N). For measurement links
/// from = plant, to = agent; for actuation links from = agent, to = plant,
/// channel = input channel; for estimate links channel = -1.
struct LinkId {
  LinkKind kind = LinkKind::kEstimate;
  int from = 0;
  int to = 0;
  int channel = -1;  ///< actuation links: plant input channel; else -1
  auto operator<=>(const LinkId&) const = default;
};

/// Canonical selector text of one link: "measurement:plant->3",
/// "estimate:1->2", "actuation:2->plant#0" (accepted back by the loader).
std::string to_string(const LinkId& link);

/// A DoS attack: during each [start, end) interval no sample crosses the
/// selected links, in either direction (acknowledgements included).
/// `intervals` holds the explicit windows (activation mode kIntervals).
struct DosAttackSpec {
  std::vector<std::pair<double, double>> intervals;
};

/// When an attack is active (docs/attacks.md). Windows are half-open [start, end).
struct ActivationSpec {
  enum class Mode {
    kAlways,     ///< the whole run (no activation key given)
    kIntervals,  ///< `intervals: [[s, e], ...]` (kept in AttackSpec::dos.intervals)
    kFrom,       ///< `from: T`: [T, end of run)
    kRandom,     ///< `random: {...}`: aperiodic windows drawn from the attack's own generator
    kPeriodic,   ///< `periodic: {...}`: jamming, on for `on` s every `period` s
  };
  Mode mode = Mode::kAlways;
  double from = 0.0;
  /// kRandom: window durations uniform in [min_duration, max_duration], the
  /// gaps between windows (and before the first, from `start`) uniform in
  /// [min_gap, max_gap]; windows are generated until `end` (0: end of run).
  double min_duration = 0.0, max_duration = 0.0, min_gap = 0.0, max_gap = 0.0;
  /// kPeriodic: windows [start + phase + j period, ... + on) while < end (0: end of run).
  double period = 0.0, on = 0.0, phase = 0.0;
  double start = 0.0, end = 0.0;  ///< kRandom / kPeriodic horizon
};

/// The attack kinds (AttackSpec::kind), as written in the scenario.
inline const std::vector<std::string>& attack_kinds() {
  static const std::vector<std::string> kinds{"dos", "fdi", "sparse", "replay", "actuator_fault", "delay"};
  return kinds;
}

struct AttackSpec {
  std::string name;
  std::string kind;             ///< dos | fdi | sparse | replay | actuator_fault | delay
  std::vector<LinkId> links;    ///< resolved selectors
  /// Sensor channels attacked on the measurement links (empty: all channels).
  std::vector<int> channels;
  ActivationSpec activation;
  DosAttackSpec dos;            ///< explicit windows (activation kIntervals), any kind
  /// dos: drop each sample inside the active windows with this probability
  /// (1 = every sample; < 1: Bernoulli, drawn per sample from the attack's generator).
  double drop_probability = 1.0;
  /// fdi: exactly one of these modes. sparse: "signal".
  std::string fdi_mode;         ///< "bias" | "signal" | "scale" | "value"
  double fdi_value = 0.0;       ///< bias b (y + b), scale s (s * y) or replacement value v
  std::string signal;           ///< muparser expression of t [s] (pi defined), added to y
  /// replay: record [record.first, record.second), play back from play_at.
  std::pair<double, double> record{0.0, 0.0};
  double play_at = 0.0;
  double delta = 1.0;           ///< actuator_fault: u -> delta * u from activation.from
  int delay_steps = 0;          ///< delay: delivery moves this many steps later
};

struct RecordingSpec {
  int every = 1;  ///< record every n-th step
};

struct LockstepSpec {
  double step_timeout_s = 10.0;       ///< wall time a step may take before the run fails
  double discovery_timeout_s = 30.0;  ///< wall time for discovery and the ready barrier
};

struct MetricWindow {
  std::string name;
  double start = 0.0, end = 0.0;
};

/// Optional LMI design request (`design:`, docs/lmi.md), run by `resbed design`
/// (resbed/lmi/luenberger_design.hpp states the LMIs).
/// Chapter 3 design parameters (kinds ch3_three_stage, ch3_hinf_baseline;
/// resbed/lmi/ch3_design.hpp states the LMIs).
struct Ch3DesignSpec {
  double gamma = 0.3;            ///< gamma of Omega (3.14)
  double gamma_n = 0.3;          ///< gamma_n of Omega_2 (3.31) (thesis: not given)
  double gamma_factor = 1.1;     ///< infeasible gamma: design at factor * gamma_min
  std::string uncertainty = "lipschitz";  ///< lipschitz (as written) | polytopic | nominal (variants)
  double decay = 0.0;            ///< alpha: + 2 alpha P (variant; thesis: 0)
  Eigen::MatrixXd M_inf;         ///< 1 x n_x, thesis M_inf = [1 1]
  double p_min = 1e-2;
  double varepsilon = 0.05;      ///< (3.23)
  double detector_bound = 0.0;   ///< P_i <= this in Omega_1 (0: the design's bound); lambda_max(P) ends on it
  double M2 = 1.0;               ///< M_2 = M2 I
};

/// Kind "event_resilient": Theorem 4.5.1 (resbed/lmi/event_resilient_design.hpp states
/// the LMI); its keys are rejected for the luenberger kinds and vice versa.
struct DesignSpec {
  std::string kind;        ///< "luenberger_decay" | "luenberger_hinf" | "event_resilient" | "ch3_three_stage" | "ch3_hinf_baseline"
  Ch3DesignSpec ch3;       ///< ch3_* kinds (Ch3DesignSpec); the fields below do not apply to them except margin, bound
  double decay = 0.5;      ///< alpha >= 0 [1/s]: guaranteed decay rate of the error
  double margin = 1e-3;    ///< delta > 0: strictness margin of the main LMI
  double bound = 100.0;    ///< mu > 1: I <= P_i <= mu I (and gain bounds of the hinf kind);
                           ///< event_resilient: P_i <= bound I, bound > p_min (default 10)
  bool design_L = false;   ///< also design the consensus gains L_i (else the scenario's L_ij)
  // event_resilient only:
  double Theta = 0.3;         ///< Theta > 0 of (4.23) [1/s]
  double theta1_max = 0.05;   ///< theta1 in (0, theta1_max]
  double theta3_min = 0.01;   ///< theta3 >= theta3_min
  double theta2 = 0.05;       ///< theta2 of (4.27) (H1 only)
  double p_min = 0.2;         ///< P_i >= p_min I
  bool design_W = false;      ///< W_i designed too (then W must be absent)
  double rho = 1.1, q = 0.2;  ///< rho_i, q_i of (4.25) (same for every agent)
  double sigma = 0.05;        ///< sigma of (4.26) [s]
  double a1 = 0.03;           ///< abar_1 of (4.22) [1/s]
  double varrho0_ratio = 0.5; ///< varrho_0 = ratio * varrho_1, in (0, 1)
  std::vector<Eigen::MatrixXd> W;  ///< `W: [[...], ...]`: W_i (1 x m_i), one row per agent (by id)
};

struct Scenario {
  std::string name;
  std::string description;  ///< free text (optional)
  std::string source_file;  ///< path it was loaded from
  double duration = 0.0;    ///< [s]
  double step = 0.0;        ///< [s]
  uint64_t seed = 0;        ///< root seed
  PlantSpec plant;
  TopologySpec topology;
  std::vector<AgentSpec> agents;  ///< ordered by id 1..N
  std::vector<AttackSpec> attacks;
  RecordingSpec recording;
  LockstepSpec lockstep;
  std::vector<MetricWindow> metric_windows;
  std::optional<DesignSpec> design;  ///< `design:` (optional)

  int agent_count() const { return static_cast<int>(agents.size()); }
  /// Number of lockstep steps: round(duration / step) + 1 samples t_0..t_K.
  uint32_t steps() const;
  /// Every link of the scenario, in canonical (sorted) order.
  std::vector<LinkId> links() const;
  /// Size n of agent `id`'s recorded estimate: luenberger: n_x + n_d if
  /// augmented, else n_x; event_resilient: n_x + n_d ([xhat; dhat]).
  int estimator_size(int id) const;
};

/// Parses and validates a scenario file. `overrides` are "key.path=value"
/// strings (e.g. "duration=600", "agents[0].luenberger.K=[[1],[2]]";
/// list indices are 0-based positions, "agents.0" is accepted too), applied to
/// the YAML tree before validation, so they get the same checks.
/// Throws ScenarioError("file:line: key: reason") on any problem.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// The gains file the scenario names (`gains_file:`, resolved against the
/// file that names it), when it does not exist yet; nullopt otherwise.
/// Throws ScenarioError for an unreadable scenario.
std::optional<std::string> missing_gains_file(const std::string& path, const std::vector<std::string>& overrides = {});

/// Loads a scenario for an LMI design: `gains_file:` is ignored and the
/// designed gains that are absent (luenberger K; event_resilient K, G, M, J)
/// are zero. Everything else is validated as by load_scenario().
Scenario load_scenario_for_design(const std::string& path, const std::vector<std::string>& overrides = {});

/// Writes the resolved scenario (overrides applied) as YAML.
/// The output is the canonical form of scenario_to_yaml() (every default
/// explicit, agent_defaults merged in, topology as adjacency, link selectors
/// expanded) preceded by a comment naming the source and the overrides.
/// Loading it again gives the same Scenario.
std::string resolved_scenario_yaml(const std::string& path, const std::vector<std::string>& overrides = {});

/// Canonical YAML of a validated scenario (see resolved_scenario_yaml).
/// Doubles are written in shortest round-trip form, so reloading is exact.
std::string scenario_to_yaml(const Scenario& scenario);

}  // namespace resbed
