// End to end on the pure classes: the four-DEG grid of section 4.6 simulated
// by PlantSimulator (CVODE), estimated by four LuenbergerEstimator instances on
// the ring with the gains printed by tools/design_flagship_gains.py.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "agents/luenberger/luenberger_estimator.hpp"
#include "tests/support/agent_test_setup.hpp"
#include "plant/linear_exosystem/linear_exosystem_model.hpp"
#include "plant/plant_simulator.hpp"
#include "resbed/graph.hpp"

namespace resbed {
namespace {

LinearExosystemSpec grid() {
  LinearExosystemSpec p;
  p.A.resize(4, 4);
  p.A << -0.837, 0.5427, 0, 0,  //
      -0.5427, -0.837, 0, 0,    //
      0, 0, -0.9851, 0,         //
      0, 0, 0, -0.9556;
  p.B = Eigen::MatrixXd::Identity(4, 4);
  p.S.resize(4, 4);
  p.S << 1.5, 0, -3, 0,  //
      0, -1.5, 0, 3,     //
      3, 0, -1.5, 0,     //
      -3, 0, 1.5, 0;
  p.x0 = Eigen::VectorXd::Constant(4, 5.0);
  p.d0 = Eigen::VectorXd::Constant(4, 0.3);
  Eigen::MatrixXd D(2, 4);  // transpose of the printed 4x2 D_i
  D << 0.24, 0.42, 0.16, 0.18,  //
      0.22, 0.40, 0.16, 0.16;
  for (int i = 1; i <= 4; ++i) {
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2, 4);
    C(0, i - 1) = 1.0;
    C(1, i % 4) = 1.0;
    p.sensors.push_back(SensorSpec{i, {ChannelSpec{C, D}}});
  }
  return p;
}

// Printed by tools/design_flagship_gains.py (alpha = 1, Q = I, c = 6, h = 1 ms).
std::vector<Eigen::MatrixXd> gains() {
  std::vector<Eigen::MatrixXd> K(4, Eigen::MatrixXd(8, 2));
  K[0] << 3.38948, -3.08578,  //
      0.0194677, 4.71064,  //
      -0.915123, -2.3648,  //
      -0.175634, 1.85915,  //
      4.30156, -4.50415,  //
      1.14491, 11.0217,  //
      1.1189, -7.42041,  //
      -1.72126, 11.4017;
  K[1] << -3.30562, -1.38006,  //
      4.80025, 0.0568289,  //
      -2.49387, 2.9898,  //
      2.03044, 0.898746,  //
      -4.94126, -4.48921,  //
      11.7875, 4.3936,  //
      -8.00409, -1.6845,  //
      12.3519, 7.08045;
  K[2] << -1.5999, -3.80847,  //
      0.146442, 1.41324,  //
      2.86072, -1.9688,  //
      1.07003, 6.25166,  //
      -4.92633, -8.53902,  //
      5.15935, 13.1826,  //
      -2.26819, -10.4453,  //
      8.03063, 17.3594;
  K[3] << -4.02831, 3.60932,  //
      1.50285, -0.0701458,  //
      -2.09787, -0.786047,  //
      6.42294, -0.346921,  //
      -8.97613, 4.73868,  //
      13.9483, 0.379161,  //
      -11.029, 1.70258,  //
      18.3095, -2.67144;
  return K;
}

TEST(FlagshipEstimation, GridRingConvergesWithDesignedGains) {
  const LinearExosystemSpec spec = grid();
  const double h = 1e-3;
  const Eigen::MatrixXd adj = graph::ring(4);
  const std::vector<Eigen::MatrixXd> K = gains();
  std::vector<std::unique_ptr<LuenbergerEstimator>> est;
  for (int i = 1; i <= 4; ++i) {
    LuenbergerSpec g;
    g.augmented = true;
    g.K = K[i - 1];
    g.L = -6.0 * Eigen::MatrixXd::Identity(8, 8);
    est.push_back(std::make_unique<LuenbergerEstimator>(
        spec, g, test_support::agent_setup(spec, i, graph::in_neighbour_weights(adj, i), h)));
  }
  const auto model = std::make_shared<const LinearExosystemModel>(spec);
  PlantSimulator plant(model, IntegratorSpec{});
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(0), w = Eigen::VectorXd::Zero(4);

  auto rms_error = [&] {
    double s = 0.0;
    for (const auto& e : est) s += (e->estimate() - plant.state()).squaredNorm();
    return std::sqrt(s / 4.0);
  };
  const double e0 = rms_error();
  double e5 = 0.0;
  for (int k = 0; k < 10000; ++k) {
    std::vector<Eigen::VectorXd> z;
    for (const auto& e : est) z.push_back(e->estimate());
    for (int i = 1; i <= 4; ++i) {
      StepInputs in;
      in.measure(0, plant.measure(i, 0));
      for (int j : graph::in_neighbours(adj, i)) in.from(j, z[j - 1]);
      est[i - 1]->update(in);
      est[i - 1]->step();
    }
    plant.advance((k + 1) * h, u, w);
    if (k + 1 == 5000) e5 = rms_error();
  }
  // The design script's noise-free run gives 10.02 at 0 s, 1.0e-2 at 5 s and
  // 9.3e-3 at 10 s; what remains is the O(h) bias of held samples.
  std::printf("rms error: %.4e (0 s), %.4e (5 s), %.4e (10 s)\n", e0, e5, rms_error());
  EXPECT_NEAR(e0, 10.02, 0.01);
  // Same discretisation as the script, so the numbers agree to ~1e-4 relative.
  EXPECT_NEAR(e5, 1.007e-2, 1e-4);
  EXPECT_NEAR(rms_error(), 9.291e-3, 1e-4);
}

}  // namespace
}  // namespace resbed
