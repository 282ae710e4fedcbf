#include "smclab/core/gene.hpp"

#include <algorithm>
#include <cmath>

namespace smclab::core {

double GeneSpec::Decode(double u) const {
  u = std::clamp(u, 0.0, 1.0);
  if (log) return std::exp(std::log(lo) + u * (std::log(hi) - std::log(lo)));
  return lo + u * (hi - lo);
}

double GeneSpec::Encode(double x) const {
  const double u =
      log ? (std::log(x) - std::log(lo)) / (std::log(hi) - std::log(lo)) : (x - lo) / (hi - lo);
  return std::clamp(u, 0.0, 1.0);
}

}  // namespace smclab::core
