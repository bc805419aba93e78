// Exact ZOH discretisation against closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "resbed/errors.hpp"
#include "resbed/zoh.hpp"

namespace resbed {
namespace {

TEST(Zoh, ScalarClosedForm) {
  for (double m : {-3.0, -0.2, 0.7, 5.0}) {
    for (double h : {1e-3, 0.1, 1.0}) {
      const double n = 1.7;
      const ZohDiscretisation z = zoh_discretise(Eigen::MatrixXd::Constant(1, 1, m), Eigen::MatrixXd::Constant(1, 1, n), h);
      // Phi = e^{m h}, Gamma = (e^{m h} - 1) / m * n.
      const double phi = std::exp(m * h), gam = std::expm1(m * h) / m * n;
      EXPECT_NEAR(z.Phi(0, 0), phi, 1e-14 * phi) << m << " " << h;
      EXPECT_NEAR(z.Gamma(0, 0), gam, 1e-13 * std::abs(gam)) << m << " " << h;
    }
  }
}

TEST(Zoh, SingularMatrix) {
  // m = 0: Phi = 1, Gamma = h n.
  const ZohDiscretisation z = zoh_discretise(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Constant(1, 1, 2.0), 0.25);
  EXPECT_DOUBLE_EQ(z.Phi(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(z.Gamma(0, 0), 0.5);
  // Double integrator: Phi = [[1, h], [0, 1]], Gamma = [h^2/2; h].
  Eigen::MatrixXd M(2, 2), N(2, 1);
  M << 0, 1, 0, 0;
  N << 0, 1;
  const double h = 0.1;
  const ZohDiscretisation d = zoh_discretise(M, N, h);
  Eigen::MatrixXd Phi(2, 2), Gam(2, 1);
  Phi << 1, h, 0, 1;
  Gam << h * h / 2, h;
  EXPECT_LT((d.Phi - Phi).norm(), 1e-15);
  EXPECT_LT((d.Gamma - Gam).norm(), 1e-15);
}

TEST(Zoh, RotationAndNoInputs) {
  // M = [[0, w], [-w, 0]]: Phi is the rotation by w h.
  const double w = 2.0, h = 0.3;
  Eigen::MatrixXd M(2, 2);
  M << 0, w, -w, 0;
  const ZohDiscretisation d = zoh_discretise(M, Eigen::MatrixXd::Zero(2, 0), h);
  EXPECT_NEAR(d.Phi(0, 0), std::cos(w * h), 1e-14);
  EXPECT_NEAR(d.Phi(0, 1), std::sin(w * h), 1e-14);
  EXPECT_NEAR(d.Phi(1, 0), -std::sin(w * h), 1e-14);
  EXPECT_EQ(d.Gamma.rows(), 2);
  EXPECT_EQ(d.Gamma.cols(), 0);
}

TEST(Zoh, Preconditions) {
  EXPECT_THROW(zoh_discretise(Eigen::MatrixXd::Zero(2, 3), Eigen::MatrixXd::Zero(2, 1), 0.1), Error);
  EXPECT_THROW(zoh_discretise(Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(3, 1), 0.1), Error);
  EXPECT_THROW(zoh_discretise(Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(2, 1), 0.0), Error);
  EXPECT_THROW(zoh_discretise(Eigen::MatrixXd::Constant(1, 1, 1e6), Eigen::MatrixXd::Zero(1, 1), 1.0), SolverError);
}

}  // namespace
}  // namespace resbed
