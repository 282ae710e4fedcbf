#include "smclab/core/gene.hpp"

#include <algorithm>
#include <cmath>

namespace smclab::core {

double GeneSpec::Decode(double u) const {
  // exp(log(lo) + 1·(log(hi) − log(lo))) is hi only up to rounding (10.00000000000001 for
  // [0.001, 10]); a gene at its bound must be the bound, where the key's own range may end.
  if (!(u > 0.0)) return lo;
  if (!(u < 1.0)) return hi;
  const double x =
      log ? std::exp(std::log(lo) + u * (std::log(hi) - std::log(lo))) : lo + u * (hi - lo);
  return std::clamp(x, lo, hi);
}

double GeneSpec::Encode(double x) const {
  const double u =
      log ? (std::log(x) - std::log(lo)) / (std::log(hi) - std::log(lo)) : (x - lo) / (hi - lo);
  return std::clamp(u, 0.0, 1.0);
}

}  // namespace smclab::core
