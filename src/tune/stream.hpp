#pragma once

// Private to tune/: the GA's and NSGA-II's random draws and the unit-cube wall.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "smclab/core/random.hpp"

namespace smclab::tune::detail {

/// Sequential draws from the counter-based generator, keyed by (seed, generation, purpose): the
/// same seed gives the same draws whatever the thread count, and a resumed run continues them.
class Stream {
 public:
  Stream(std::uint64_t seed, int generation, std::uint64_t purpose)
      : seed_(seed), stream_(core::Mix64(static_cast<std::uint64_t>(generation) * 16 + purpose)) {}
  double Uniform() { return core::UniformAt(seed_, stream_, counter_++); }
  int Index(int n) { return std::min(n - 1, static_cast<int>(Uniform() * n)); }
  double Normal() {  // Box–Muller
    const double u1 = std::max(Uniform(), 1e-300), u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::uint64_t seed_, stream_, counter_{0};
};

/// The purposes of the draws (Stream's third key), one list so that no two share a key: a
/// generation's draws for each purpose are independent of the others' (< 16: Stream's stride).
namespace purpose {
inline constexpr std::uint64_t kGaInit = 1, kGaSelect = 2, kGaCross = 3, kGaMutate = 4;
inline constexpr std::uint64_t kNsgaInit = 5, kNsgaSelect = 6, kNsgaCross = 7, kNsgaMutate = 8;
}  // namespace purpose

/// Keeps a coordinate in [0, 1] by reflection at the walls (then clamping for far jumps).
inline double Reflect(double u) {
  if (u < 0.0) u = -u;
  if (u > 1.0) u = 2.0 - u;
  return std::clamp(u, 0.0, 1.0);
}

}  // namespace smclab::tune::detail
