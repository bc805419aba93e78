// The high-gain K-filters (5.7)-(5.10) against the error dynamics (5.11)-(5.13)
// and Lemma 5.3.1, with the plant and the filters integrated together by CVODE
// in continuous time (y_eta = x1(t) exactly, the lemma's setting).
#include <gtest/gtest.h>

#include <cmath>

#include "chapters/ch5/high_gain_kfilters.hpp"
#include "chapters/ch5/kfilter_design.hpp"
#include "chapters/ch5/robot_arm_model.hpp"
#include "resbed/cvode_integrator.hpp"
#include "resbed/errors.hpp"
#include "resbed/rng.hpp"
#include "resbed/zoh.hpp"

namespace resbed::ch5 {
namespace {

/// [x; xi] with y_eta = x1 + bias, u = 0.004 sin t and the per-unit-inertia
/// noise w held by the caller.
class PlantAndFilters final : public OdeSystem {
 public:
  PlantAndFilters(const RobotArmModel& m, const HighGainKFilters& f) : model_(m), filters_(f) {}
  double w = 0.0, bias = 0.0;
  int size() const override { return 8; }
  void rhs(double t, const Eigen::VectorXd& z, Eigen::VectorXd& dz) const override {
    const double u = 0.004 * std::sin(t);
    Eigen::VectorXd xd;
    model_.derivatives(t, z.head(2), Eigen::VectorXd::Constant(1, u), Eigen::VectorXd::Constant(1, w), xd);
    dz.head(2) = xd;
    dz.tail(6) = filters_.derivative(z.tail(6), z(0) + bias, u);
  }

 private:
  const RobotArmModel& model_;
  const HighGainKFilters& filters_;
};

Eigen::Vector2d error_of(const Eigen::VectorXd& z) {
  return z.head(2) - (z.segment(2, 2) + z.segment(4, 2) + z.segment(6, 2));
}

struct ArmFixture {
  RobotArmParameters p;
  ChainFormSystem sys = robot_arm_chain_form(p);
  KFilterDesign design{sys, Eigen::Vector2d(2, 1), 50};
  RobotArmModel model{p};
  HighGainKFilters filters{sys, design, 1e-3};
};

TEST(KFilters, ErrorDynamicsIdentity511) {
  // x~' = A_mu x~ + K_mu (x1 - y_eta) + varphi(x1) - varphi(y_eta) + b d at arbitrary points.
  ArmFixture s;
  Rng rng(11);
  for (int i = 0; i < 50; ++i) {
    Eigen::VectorXd x(2), xi(6);
    x << rng.uniform(-3, 3), rng.uniform(-20, 20);
    for (int j = 0; j < 6; ++j) xi(j) = rng.uniform(-5, 5);
    const double y = rng.uniform(-6, 6), u = rng.uniform(-0.01, 0.01), w = rng.uniform(-0.1, 0.1);
    Eigen::VectorXd xd;
    s.model.derivatives(0.0, x, Eigen::VectorXd::Constant(1, u), Eigen::VectorXd::Constant(1, w), xd);
    const Eigen::VectorXd dxi = s.filters.derivative(xi, y, u);
    const Eigen::Vector2d lhs = xd - (dxi.segment(0, 2) + dxi.segment(2, 2) + dxi.segment(4, 2));
    const Eigen::Vector2d xt = x - (xi.segment(0, 2) + xi.segment(2, 2) + xi.segment(4, 2));
    const double d = -s.p.J * w;  // d = -gamma, gamma = J w
    const Eigen::Vector2d rhs =
        s.design.Amu() * xt + s.design.Kmu() * (x(0) - y) + s.sys.varphi(x(0)) - s.sys.varphi(y) + s.design.b() * d;
    EXPECT_LT((lhs - rhs).norm(), 1e-9 * (1 + rhs.norm())) << i;
  }
}

TEST(KFilters, HeldStepIsExactZoh) {
  // advance_held() against CVODE on (5.7)-(5.9) with y_eta and u held.
  ArmFixture s;
  struct Held final : OdeSystem {
    const HighGainKFilters& f;
    double y, u;
    Held(const HighGainKFilters& f_, double y_, double u_) : f(f_), y(y_), u(u_) {}
    int size() const override { return 6; }
    void rhs(double, const Eigen::VectorXd& xi, Eigen::VectorXd& d) const override { d = f.derivative(xi, y, u); }
  };
  Eigen::VectorXd xi0(6);
  xi0 << 0.3, -2, 1.1, 4, -0.2, 0.7;
  s.filters.set_stacked(xi0);
  const double y = 0.8, u = 0.003;
  s.filters.advance_held(y, u);
  CvodeIntegrator cv(6, IntegratorSpec{1e-12, 1e-14, 0.0, 100000});
  cv.reset(0.0, xi0);
  Eigen::VectorXd out;
  cv.advance_to(Held(s.filters, y, u), 1e-3, out);
  EXPECT_LT((s.filters.stacked() - out).norm(), 1e-9 * out.norm());
}

TEST(KFilters, ClosedFormErrorDynamics512And513) {
  // Attack-free (y_eta = x1): x~_{k+1} = e^{A_mu h} x~_k + Gamma b d_k exactly (5.12),
  // eps = W x~ follows e^{mu A0 h} (5.13).
  ArmFixture s;
  const double h = 1e-3;
  const ZohDiscretisation zx = zoh_discretise(s.design.Amu(), s.design.b(), h);
  const ZohDiscretisation ze = zoh_discretise(s.design.mu() * s.design.A0(), s.design.W() * s.design.b(), h);
  PlantAndFilters ode(s.model, s.filters);
  CvodeIntegrator cv(8, IntegratorSpec{1e-11, 1e-13, 0.0, 100000});
  Eigen::VectorXd z = Eigen::VectorXd::Zero(8);
  z.head(2) = s.p.x0;  // x(0) = [0.6, 0], filters at 0
  Eigen::Vector2d xt = error_of(z), eps = s.design.W() * xt;
  Rng rng(7);
  double max_dev = 0.0, max_dev_eps = 0.0;
  for (int k = 0; k < 500; ++k) {
    ode.w = rng.uniform(-0.1, 0.1);
    const double d = -s.p.J * ode.w;
    cv.reset(k * h, z);
    cv.advance_to(ode, (k + 1) * h, z);
    xt = zx.Phi * xt + zx.Gamma * d;
    eps = ze.Phi * eps + ze.Gamma * d;
    max_dev = std::max(max_dev, (error_of(z) - xt).norm());
    max_dev_eps = std::max(max_dev_eps, (s.design.W() * error_of(z) - eps).norm());
  }
  EXPECT_LT(max_dev, 1e-7);
  EXPECT_LT(max_dev_eps, 1e-8);
  // The closed form itself is not trivial: the error decayed from 0.6.
  EXPECT_LT(xt.norm(), 1e-2);
}

TEST(KFilters, BiasedMeasurementBreaks512) {
  // With y_eta = x1 + 2.5 (a wrong mode) the error is not the closed form of (5.12).
  ArmFixture s;
  PlantAndFilters ode(s.model, s.filters);
  ode.bias = 2.5;
  CvodeIntegrator cv(8, IntegratorSpec{1e-10, 1e-12, 0.0, 100000});
  Eigen::VectorXd z = Eigen::VectorXd::Zero(8);
  z.head(2) = s.p.x0;
  cv.reset(0.0, z);
  cv.advance_to(ode, 0.5, z);
  EXPECT_GT(std::abs(error_of(z)(0)), 2.0);  // x^1 follows the biased y_eta
}

TEST(KFilters, Lemma531Bound) {
  // ||x~(t)||^2 <= (5.14) for all t >= t* = 0, under |d| = dbar with alternating
  // sign, and the limit (5.19); constant d gives x~ -> -A_mu^{-1} b d exactly.
  ArmFixture s;
  PlantAndFilters ode(s.model, s.filters);
  CvodeIntegrator cv(8, IntegratorSpec{1e-11, 1e-13, 0.0, 100000});
  Eigen::VectorXd z = Eigen::VectorXd::Zero(8);
  z.head(2) = s.p.x0;
  const double V00 = s.design.V0(error_of(z));
  const double h = 1e-3;
  double worst_ratio = 0.0;
  for (int k = 0; k < 2000; ++k) {
    ode.w = ((k / 25) % 2 == 0) ? 0.1 : -0.1;
    cv.reset(k * h, z);
    cv.advance_to(ode, (k + 1) * h, z);
    const double e2 = error_of(z).squaredNorm();
    const double bound = s.design.lemma_bound_sq((k + 1) * h, V00);
    ASSERT_LE(e2, bound) << "t = " << (k + 1) * h;
    worst_ratio = std::max(worst_ratio, e2 / bound);
  }
  EXPECT_LE(error_of(z).squaredNorm(), s.design.printed_floor() / s.design.lambda_min());  // (5.19)
  EXPECT_GT(worst_ratio, 1e-6);  // the comparison is not vacuous at every instant
  ode.w = 0.1;  // d = -J w constant: x~1 -> -w / (mu^2 k2), x~2 -> -w k1 / (mu k2)
  cv.reset(2.0, z);
  cv.advance_to(ode, 3.0, z);
  EXPECT_NEAR(error_of(z)(0), -0.1 / 2500.0, 1e-9);
  EXPECT_NEAR(error_of(z)(1), -0.1 * 2.0 / 50.0, 1e-8);
}

}  // namespace
}  // namespace resbed::ch5
