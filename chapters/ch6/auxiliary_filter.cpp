#include "chapters/ch6/auxiliary_filter.hpp"

#include <string>

#include "resbed/errors.hpp"

namespace resbed::ch6 {

AuxiliaryFilter::AuxiliaryFilter(int q, int rho, double sigma) : q_(q), rho_(rho), sigma_(sigma) {
  if (q < 1 || rho < 1 || !(sigma > 0.0))
    throw Error("AuxiliaryFilter: need q >= 1, rho >= 1, sigma > 0");
}

double AuxiliaryFilter::binomial(int k) const {
  if (k < 0 || k > rho_ - 1) throw Error("AuxiliaryFilter::binomial: k out of range");
  double c = 1.0;  // C(rho-1, k), exact in double for any practical rho
  for (int l = 1; l <= k; ++l) c = c * (rho_ - l) / l;
  return c;
}

}  // namespace resbed::ch6
