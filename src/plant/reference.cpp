#include "smclab/plant/reference.hpp"

#include <cmath>
#include <numbers>

namespace smclab::plant {

RefSample PaperReference::Eval(double t) const {
  constexpr double pi = std::numbers::pi;
  const double c = std::cos(0.5 * t), s = std::sin(0.5 * t);
  RefSample r;
  r.q = Vec2(pi / 2.0 - (pi / 4.0) * c, (pi / 3.0) * s);
  r.qd = Vec2((pi / 8.0) * s, (pi / 6.0) * c);
  r.qdd = Vec2((pi / 16.0) * c, -(pi / 12.0) * s);
  return r;
}

RefSample SetpointReference::Eval(double) const { return {q_, Vec2::Zero(), Vec2::Zero()}; }

}  // namespace smclab::plant
