// LMI design of the distributed Luenberger gains on the flagship grid model.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <complex>
#include <fstream>
#include <sstream>

#include "agents/luenberger/luenberger_estimator.hpp"
#include "chapters/ch1/luenberger_design.hpp"
#include "chapters/ch1/network_model.hpp"
#include "resbed/errors.hpp"
#include "resbed/graph.hpp"
#include "resbed/scenario.hpp"
#include "tests/support/agent_test_setup.hpp"

using namespace resbed;
using namespace resbed::lmi;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {
const Scenario& flagship() {
  static const Scenario sc = load_scenario(std::string(RESBED_SOURCE_DIR) + "/scenarios/grid_luenberger.yaml");
  return sc;
}
}  // namespace

TEST(LmiDesign, NetworkModelOfTheFlagship) {
  const NetworkEstimatorModel m = network_model(flagship());
  EXPECT_EQ(m.A.rows(), 8);
  ASSERT_EQ(m.C.size(), 4u);
  EXPECT_EQ(m.C[0].rows(), 2);
  EXPECT_EQ(m.noise_input.cols(), 4);
  EXPECT_EQ(m.L_fixed[0].size(), 2u);  // ring: two neighbours
}

TEST(LmiDesign, ClosedLoopMatrixMatchesTheEstimatorItself) {
  // A_cl must be the error dynamics of (1.3) as LuenbergerEstimator implements it:
  // e_i' = A z - zhat_i' for z' = A z, y_i = C_i z.
  const Scenario& sc = flagship();
  const NetworkEstimatorModel m = network_model(sc);
  const int N = 4, n = 8;
  std::vector<MatrixXd> K;
  for (const auto& a : sc.agents) K.push_back(a.as<LuenbergerSpec>().K);
  const MatrixXd Acl = closed_loop_matrix(m, K, {});
  VectorXd z = VectorXd::LinSpaced(n, -1.0, 2.0);
  std::vector<VectorXd> zh;
  for (int i = 0; i < N; ++i) zh.push_back(VectorXd::Constant(n, 0.1 * (i + 1)) + 0.05 * VectorXd::LinSpaced(n, 0, i));
  VectorXd e(N * n), de(N * n);
  for (int i = 0; i < N; ++i) {
    const AgentSpec& ag = sc.agents[i];
    LuenbergerSpec spec = ag.as<LuenbergerSpec>();
    spec.z0 = zh[i];
    const LinearExosystemSpec& plant = sc.plant.as<LinearExosystemSpec>();
    LuenbergerEstimator est(plant, spec,
                            resbed::test_support::agent_setup(plant, ag.id, graph::in_neighbour_weights(sc.topology.adjacency, ag.id),
                                                         sc.step));
    StepInputs in;
    in.measure(0, m.C[i] * z);
    for (int j : est.neighbour_ids()) in.from(j, zh[j - 1]);
    est.update(in);
    e.segment(i * n, n) = z - zh[i];
    de.segment(i * n, n) = m.A * z - est.derivative();
  }
  EXPECT_LT((Acl * e - de).norm(), 1e-9 * (1 + de.norm()));
}

TEST(LmiDesign, DecayDesignGivesHurwitzErrorDynamicsWithPerAgentGains) {
  const NetworkEstimatorModel m = network_model(flagship());
  LuenbergerDesignParams p;
  p.decay = 0.5;
  const LuenbergerDesign d = design_luenberger(m, p);
  ASSERT_TRUE(d.ok()) << to_string(d.solution.status) << " " << d.solution.solver_message << "\n"
                      << d.verification.summary();
  ASSERT_EQ(d.agents.size(), 4u);
  std::vector<MatrixXd> K;
  for (const auto& g : d.agents) {
    EXPECT_EQ(g.K.rows(), 8);
    EXPECT_EQ(g.K.cols(), 2);
    EXPECT_EQ(g.L.size(), 0);
    K.push_back(g.K);
  }
  // Independent recomputation of the spectrum from the per-agent gains alone.
  const MatrixXd Acl = closed_loop_matrix(m, K, {});
  EXPECT_LE(Acl.eigenvalues().real().maxCoeff(), -0.5 + 1e-9);
  EXPECT_NEAR(d.max_real_eigenvalue, Acl.eigenvalues().real().maxCoeff(), 1e-12);
  // Without the innovation the network error is not stable at that rate.
  const MatrixXd A0 = closed_loop_matrix(m, std::vector<MatrixXd>(4, MatrixXd::Zero(8, 2)), {});
  EXPECT_GT(A0.eigenvalues().real().maxCoeff(), -0.5);
  EXPECT_GT(d.solution.objective, 0.0);
  for (const auto& g : d.agents) EXPECT_LE(g.K.norm(), 2.83 * d.solution.objective);  // ||K_i|| <= ||Q_i||, Frobenius <= sqrt(2) ||.||_2
}

TEST(LmiDesign, DesignedConsensusGainIsPerAgent) {
  const NetworkEstimatorModel m = network_model(flagship());
  LuenbergerDesignParams p;
  p.decay = 1.0;
  p.design_L = true;
  const LuenbergerDesign d = design_luenberger(m, p);
  ASSERT_TRUE(d.ok()) << d.solution.solver_message << "\n" << d.verification.summary();
  std::vector<MatrixXd> K, L;
  for (const auto& g : d.agents) {
    ASSERT_EQ(g.L.rows(), 8);
    K.push_back(g.K);
    L.push_back(g.L);
  }
  EXPECT_LE(closed_loop_matrix(m, K, L).eigenvalues().real().maxCoeff(), -1.0 + 1e-9);
}

TEST(LmiDesign, HinfDesignBoundsTheNoiseToErrorGain) {
  const NetworkEstimatorModel m = network_model(flagship());
  LuenbergerDesignParams p;
  p.objective = LuenbergerObjective::kHinf;
  p.decay = 0.0;
  const LuenbergerDesign d = design_luenberger(m, p);
  ASSERT_TRUE(d.ok()) << d.solution.solver_message << "\n" << d.verification.summary();
  const double gamma = std::sqrt(d.solution.objective);
  MatrixXd Gw(32, 4);
  for (int i = 0; i < 4; ++i) Gw.middleRows(i * 8, 8) = m.noise_input;
  double peak = 0;
  for (int k = 0; k <= 4000; ++k) {
    const double w = 1e-3 * std::pow(10.0, 5.0 * k / 4000.0);
    const Eigen::MatrixXcd G = (std::complex<double>(0, w) * Eigen::MatrixXcd::Identity(32, 32) -
                                d.closed_loop.cast<std::complex<double>>())
                                   .partialPivLu()
                                   .solve(Gw.cast<std::complex<double>>());
    peak = std::max(peak, Eigen::JacobiSVD<Eigen::MatrixXcd>(G).singularValues()(0));
  }
  EXPECT_LE(peak, gamma * (1 + 1e-6));
  EXPECT_GT(peak, 0.3 * gamma);  // the bound is not vacuous
}

TEST(LmiDesign, InfeasibleDesignIsReportedWithItsParameters) {
  const NetworkEstimatorModel m = network_model(flagship());
  LuenbergerDesignParams p;
  p.decay = 50.0;
  p.bound = 2.0;  // I <= P_i <= 2 I cannot certify a decay rate of 50/s with these bounds
  const LuenbergerDesign d = design_luenberger(m, p);
  EXPECT_FALSE(d.ok());
  EXPECT_NE(d.solution.status, SolveStatus::kSolved);
  EXPECT_NE(d.describe().find("alpha = 50"), std::string::npos) << d.describe();
  EXPECT_NE(d.describe().find("mu = 2"), std::string::npos) << d.describe();
}

TEST(LmiDesign, ScenarioDesignSectionLoadsAndRoundTrips) {
  const Scenario& sc = flagship();
  ASSERT_TRUE(sc.design.has_value());
  EXPECT_EQ(sc.design->kind, "luenberger_decay");
  EXPECT_DOUBLE_EQ(sc.design->as<LuenbergerDesignParams>().decay, 0.5);
  const std::string path = std::string(RESBED_SOURCE_DIR) + "/scenarios/grid_luenberger.yaml";
  const std::string resolved =
      resolved_scenario_yaml(path, {"design.kind=luenberger_hinf", "design.design_L=true", "design.bound=50"});
  const std::string tmp = ::testing::TempDir() + "/lmi_design_resolved.yaml";
  { std::ofstream(tmp) << resolved; }
  const Scenario b = load_scenario(tmp);
  ASSERT_TRUE(b.design.has_value());
  EXPECT_EQ(b.design->kind, "luenberger_hinf");
  EXPECT_TRUE(b.design->as<LuenbergerDesignParams>().design_L);
  EXPECT_DOUBLE_EQ(b.design->as<LuenbergerDesignParams>().bound, 50.0);
  EXPECT_DOUBLE_EQ(b.design->as<LuenbergerDesignParams>().margin, 1e-3);
  EXPECT_THROW(load_scenario(path, {"design.decay=-1"}), ScenarioError);
}

namespace {
std::string write_file(const std::string& name, const std::string& text) {
  const std::string p = ::testing::TempDir() + "/" + name;
  std::ofstream(p) << text;
  return p;
}
std::string flagship_with(const std::string& extra) {
  std::ifstream f(std::string(RESBED_SOURCE_DIR) + "/scenarios/grid_luenberger.yaml");
  std::stringstream ss;
  ss << f.rdbuf() << "\n" << extra << "\n";
  return ss.str();
}
std::string gains_text(int bad_id, int k_rows) {
  std::ostringstream os;
  os << "scenario: grid_luenberger\nagents:\n";
  for (int id = 1; id <= 4; ++id) {
    os << "  - id: " << (id == 4 && bad_id ? bad_id : id) << "\n    K:\n";
    for (int r = 0; r < k_rows; ++r) os << "      - [" << 0.5 * id << ", " << r << "]\n";
  }
  return os.str();
}
}  // namespace

TEST(LmiDesign, ScenarioTakesGainsFromAGainsFile) {
  const std::string g = write_file("good.gains.yaml", gains_text(0, 8));
  const Scenario sc = load_scenario(write_file("with_gains.yaml", flagship_with("gains_file: " + g)));
  for (const auto& a : sc.agents) {
    ASSERT_EQ(a.as<LuenbergerSpec>().K.rows(), 8);
    EXPECT_DOUBLE_EQ(a.as<LuenbergerSpec>().K(0, 0), 0.5 * a.id);
    EXPECT_DOUBLE_EQ(a.as<LuenbergerSpec>().K(7, 1), 7.0);
  }
  // The resolved scenario carries the gains explicitly.
  const std::string resolved = resolved_scenario_yaml(::testing::TempDir() + "/with_gains.yaml");
  EXPECT_EQ(resolved.find("gains_file"), std::string::npos);
  const Scenario again = load_scenario(write_file("with_gains_resolved.yaml", resolved));
  EXPECT_EQ(again.agents[2].as<LuenbergerSpec>().K, sc.agents[2].as<LuenbergerSpec>().K);
}

TEST(LmiDesign, GainsFileErrorsPointIntoTheGainsFile) {
  const std::string g1 = write_file("bad_id.gains.yaml", gains_text(7, 8));
  try {
    load_scenario(write_file("bad_id.yaml", flagship_with("gains_file: " + g1)));
    FAIL() << "no exception";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), g1);
    EXPECT_NE(e.reason().find("agent 7 is not an agent"), std::string::npos) << e.what();
  }
  const std::string g2 = write_file("bad_shape.gains.yaml", gains_text(0, 3));
  try {
    load_scenario(write_file("bad_shape.yaml", flagship_with("gains_file: " + g2)));
    FAIL() << "no exception";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), g2) << e.what();
  }
  EXPECT_THROW(load_scenario(write_file("missing.yaml", flagship_with("gains_file: /nonexistent.gains.yaml"))),
               ScenarioError);
}
