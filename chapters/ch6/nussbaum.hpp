/// @file nussbaum.hpp
/// The Nussbaum functions of thesis chapter 6 for q actuation channels,
/// j = 1..q (1-based, as in the thesis):
///
///   Lemma 6.2.1   ς_j(β) = 2^{q-j} sin(2^{j-1} β)
///   (6.27)        H_j(β) = 2^{q-j} (2β² + 1) e^{β²} sin(2^{j-1} β)
///                          + 2^{q-1} β e^{β²} cos(2^{j-1} β)
///   (6.28)        ∫_0^β H_j(κ) dκ = ς_j(β) β e^{β²}
///   Lemma 6.2.1   ϱ̄ = π − 2^{-q} π + Σ_j 2^{-j} sign(b_j) π  (≥ 0); for every
///                 h and β in [2hπ + ϱ̄, 2hπ + ϱ̄ + 2^{-q} π]:
///                 sign(b_j) ς_j(β) ≤ 0, and ≤ −1 at the right end.
///
/// β is dimensionless (an adaptive gain state). H_j grows like e^{β²}: in
/// double precision e^{β²} overflows for |β| > 26.6.
///
/// The offset ϱ̄ is printed with b_{i,j} itself, not its sign; resbed reads
/// sign(b_{i,j}) (docs/thesis-notes.md row 202): ϱ̄ is an angle, the
/// lemma holds for "any nonzero constants", and only the sign reading makes
/// it true (tests/test_ch6_nussbaum.cpp checks every sign pattern).
#pragma once

#include <cmath>
#include <vector>

namespace resbed::ch6 {

/// H_j(β) of (6.27) for any scalar type (double or an Eigen AutoDiffScalar).
/// @pre 1 <= j <= q.
template <typename Scalar>
Scalar nussbaum_gain(int q, int j, const Scalar& beta) {
  using std::cos;
  using std::exp;
  using std::sin;
  const double outer = std::ldexp(1.0, q - j);   // 2^{q-j}
  const double inner = std::ldexp(1.0, j - 1);   // 2^{j-1}
  const double cross = std::ldexp(1.0, q - 1);   // 2^{q-1}
  const Scalar e = exp(beta * beta);
  const Scalar angle = inner * beta;
  return outer * (2.0 * beta * beta + 1.0) * e * sin(angle) + cross * beta * e * cos(angle);
}

/// ς_j(β) = 2^{q-j} sin(2^{j-1} β) (Lemma 6.2.1). @pre 1 <= j <= q.
double nussbaum_sine(int q, int j, double beta);

/// ς_j(β) β e^{β²}: the closed form of ∫_0^β H_j (6.28). @pre 1 <= j <= q.
double nussbaum_integral(int q, int j, double beta);

/// ϱ̄ of Lemma 6.2.1 with sign(b_j) in place of b_j (see the file comment).
/// @pre b.size() == q >= 1, every b_j != 0 (throws resbed::Error otherwise).
double lemma621_offset(const std::vector<double>& b);

}  // namespace resbed::ch6
