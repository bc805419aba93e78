#include "chapters/ch6/nussbaum.hpp"

#include <numbers>

#include "resbed/errors.hpp"

namespace resbed::ch6 {

double nussbaum_sine(int q, int j, double beta) {
  return std::ldexp(1.0, q - j) * std::sin(std::ldexp(1.0, j - 1) * beta);
}

double nussbaum_integral(int q, int j, double beta) {
  return nussbaum_sine(q, j, beta) * beta * std::exp(beta * beta);
}

double lemma621_offset(const std::vector<double>& b) {
  const int q = static_cast<int>(b.size());
  if (q < 1) throw Error("lemma621_offset: need at least one constant b_j");
  double sum = 0.0;
  for (int j = 1; j <= q; ++j) {
    const double bj = b[static_cast<size_t>(j - 1)];
    if (bj == 0.0) throw Error("lemma621_offset: b_" + std::to_string(j) + " must be nonzero");
    sum += std::ldexp(1.0, -j) * (bj > 0.0 ? 1.0 : -1.0);
  }
  return std::numbers::pi * (1.0 - std::ldexp(1.0, -q) + sum);
}

}  // namespace resbed::ch6
