// The Nussbaum functions (6.27), the identity (6.28) and Lemma 6.2.1.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "chapters/ch6/autodiff.hpp"
#include "chapters/ch6/nussbaum.hpp"
#include "resbed/errors.hpp"

namespace resbed::ch6 {
namespace {

constexpr double kPi = std::numbers::pi;

// Composite Gauss-Legendre (5 points) of H_j over [0, beta].
double quadrature(int q, int j, double beta, int intervals) {
  static const double x[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                              0.9061798459386640};
  static const double w[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                              0.2369268850561891};
  const double h = beta / intervals;
  double sum = 0.0;
  for (int k = 0; k < intervals; ++k) {
    const double mid = (k + 0.5) * h;
    for (int p = 0; p < 5; ++p) sum += w[p] * 0.5 * h * nussbaum_gain(q, j, mid + 0.5 * h * x[p]);
  }
  return sum;
}

TEST(Nussbaum, GainMatchesHandFormulaForQ2) {
  // (6.27) with q = 2 written out: H_1 = 2(2b²+1)e^{b²} sin b + 2 b e^{b²} cos b,
  // H_2 = (2b²+1)e^{b²} sin 2b + 2 b e^{b²} cos 2b.
  for (double b : {-1.3, -0.2, 0.0, 0.7, 1.9}) {
    const double e = std::exp(b * b);
    EXPECT_NEAR(nussbaum_gain(2, 1, b), 2 * (2 * b * b + 1) * e * std::sin(b) + 2 * b * e * std::cos(b), 1e-12 * (1 + e));
    EXPECT_NEAR(nussbaum_gain(2, 2, b), (2 * b * b + 1) * e * std::sin(2 * b) + 2 * b * e * std::cos(2 * b),
                1e-12 * (1 + e));
  }
  EXPECT_NEAR(nussbaum_gain(2, 1, 1.0), 16.661519602904825, 1e-13);  // 6e sin 1 + 2e cos 1 (python math)
}

TEST(Nussbaum, IdentityByQuadrature) {
  // (6.28): ∫_0^β H_j(κ) dκ = ς_j(β) β e^{β²}, for q = 1, 2, 3 and both signs of β.
  for (int q = 1; q <= 3; ++q)
    for (int j = 1; j <= q; ++j)
      for (double beta : {0.3, -0.8, 1.5, 2.5, -3.1}) {
        const double exact = nussbaum_integral(q, j, beta);
        const double numeric = quadrature(q, j, beta, 4000);
        EXPECT_NEAR(numeric, exact, 1e-9 * std::max(1.0, std::abs(exact)))
            << "q = " << q << ", j = " << j << ", beta = " << beta;
      }
}

TEST(Nussbaum, IntegralIsEvenAsTheProofUses) {
  // Proof of Theorem 6.4.1: ∫_0^β H_j = ∫_0^{|β|} H_j (H_j is odd).
  for (int j = 1; j <= 2; ++j)
    for (double beta : {0.4, 1.1, 2.2}) {
      EXPECT_NEAR(nussbaum_gain(2, j, -beta), -nussbaum_gain(2, j, beta), 1e-12 * std::abs(nussbaum_gain(2, j, beta)));
      EXPECT_NEAR(nussbaum_integral(2, j, -beta), nussbaum_integral(2, j, beta), 1e-12);
    }
}

TEST(Nussbaum, AutoDiffDerivativeMatchesFiniteDifference) {
  for (double beta : {-1.7, 0.4, 2.1}) {
    const AdScalar b(beta, AdDerivatives::Unit(1, 0));
    const AdScalar h = nussbaum_gain(2, 1, b);
    const double eps = 1e-6;
    const double fd = (nussbaum_gain(2, 1, beta + eps) - nussbaum_gain(2, 1, beta - eps)) / (2 * eps);
    EXPECT_NEAR(h.value(), nussbaum_gain(2, 1, beta), 1e-12 * std::abs(h.value()));
    EXPECT_NEAR(h.derivatives()[0], fd, 1e-6 * std::max(1.0, std::abs(fd)));
  }
}

// Lemma 6.2.1 with ϱ̄ read with sign(b_j): for every sign pattern and any
// magnitudes, sign(b_j) ς_j(β) <= 0 on [2hπ + ϱ̄, 2hπ + ϱ̄ + 2^{-q}π] and <= −1
// at the right end.
TEST(Lemma621, SignPropertyForEverySignPattern) {
  for (int q = 1; q <= 3; ++q) {
    for (int pattern = 0; pattern < (1 << q); ++pattern) {
      std::vector<double> b;
      for (int j = 0; j < q; ++j) b.push_back(((pattern >> j) & 1 ? -1.0 : 1.0) * (0.3 + 1.7 * j));
      const double offset = lemma621_offset(b);
      EXPECT_GE(offset, 0.0);
      for (int h = 1; h <= 3; ++h) {
        const double start = 2 * h * kPi + offset, width = std::ldexp(kPi, -q);
        for (int s = 0; s <= 200; ++s) {
          const double beta = start + width * s / 200.0;
          for (int j = 1; j <= q; ++j) {
            const double v = (b[static_cast<size_t>(j - 1)] > 0 ? 1.0 : -1.0) * nussbaum_sine(q, j, beta);
            EXPECT_LE(v, 1e-12) << "q " << q << " pattern " << pattern << " j " << j << " beta " << beta;
            if (s == 200) {
              EXPECT_LE(v, -1.0 + 1e-12) << "right end, q " << q << " pattern " << pattern << " j " << j;
            }
          }
        }
      }
    }
  }
}

TEST(Lemma621, PrintedMagnitudeReadingFails) {
  // With b_j itself in ϱ̄ (as printed) the lemma is false, e.g. q = 2,
  // b = (2, 2): the printed offset π − π/4 + (1 + 1/2)π puts β where
  // ς_1 = 2 sin β > 0 with sign(b_1) = +1.
  const double printed = kPi - kPi / 4 + (0.5 * 2.0 + 0.25 * 2.0) * kPi;
  bool violated = false;
  for (int s = 0; s <= 100; ++s) {
    const double beta = 2 * kPi + printed + (kPi / 4) * s / 100.0;
    if (nussbaum_sine(2, 1, beta) > 1e-9 || nussbaum_sine(2, 2, beta) > 1e-9) violated = true;
  }
  EXPECT_TRUE(violated);
}

TEST(Lemma621, RejectsZeroConstant) { EXPECT_THROW(lemma621_offset({1.0, 0.0}), Error); }

}  // namespace
}  // namespace resbed::ch6
