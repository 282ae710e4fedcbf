#include "smclab/control/surface.hpp"

#include <cmath>
#include <sstream>

#include "smclab/core/error.hpp"

namespace smclab::control {

SurfaceKind ParseSurfaceKind(const std::string& key, const std::string& value) {
  return core::ParseName(kSurfaceKindNames, key, value);
}

const char* ToString(SurfaceKind kind) { return core::NameOf(kSurfaceKindNames, kind); }

namespace {
std::string Pair(const Vec2& v) {
  std::ostringstream os;
  os << v[0] << "," << v[1];
  return os.str();
}
}  // namespace

void SurfaceParams::Validate() const {
  if (!(Lambda.array() > 0.0).all() || !Lambda.allFinite()) {
    throw core::ConfigError("controller.Lambda", Pair(Lambda), "must be finite numbers > 0");
  }
  if (kind == SurfaceKind::kLinear) return;
  if (!(phi.array() > 0.0).all() || !(phi.array() < 1.0).all()) {
    throw core::ConfigError(
        "controller.phi", Pair(phi),
        std::string("must be in (0, 1) for the ") + ToString(kind) + " surface");
  }
  if (kind != SurfaceKind::kTerminal && (!(lambda.array() >= 0.0).all() || !lambda.allFinite())) {
    throw core::ConfigError("controller.lambda", Pair(lambda), "must be finite numbers >= 0");
  }
}

SlidingSurface::SlidingSurface(const SurfaceParams& params) : params_(params) {
  params_.Validate();
}

Vec2 SlidingSurface::Shift(const Vec2& e) const {
  Vec2 out;
  for (int i = 0; i < 2; ++i) {
    const double ae = std::abs(e[i]);
    const double sg = (e[i] > 0.0) - (e[i] < 0.0);
    const double L = params_.Lambda[i], l = params_.lambda[i], p = params_.phi[i];
    switch (params_.kind) {
      case SurfaceKind::kLinear:
        out[i] = L * e[i];
        break;
      case SurfaceKind::kTerminal:
        out[i] = L * std::pow(ae, p) * sg;
        break;  // (16)
      // (27) as printed: no sgn(e) on the fractional term (erratum E2).
      case SurfaceKind::kBacksteppingLiteral:
        out[i] = std::pow(ae, p) / L + (1.0 + l) * e[i];
        break;
      case SurfaceKind::kBacksteppingOdd:
        out[i] = std::pow(ae, p) * sg / L + (1.0 + l) * e[i];
        break;
    }
  }
  return out;
}

Vec2 SlidingSurface::ShiftSlope(const Vec2& e, double delta_e) const {
  Vec2 out;
  for (int i = 0; i < 2; ++i) {
    const double ae = std::max(std::abs(e[i]), delta_e);  // E4 guard
    const double sg = (e[i] > 0.0) - (e[i] < 0.0);
    const double L = params_.Lambda[i], l = params_.lambda[i], p = params_.phi[i];
    const double frac = p * std::pow(ae, p - 1.0);  // d|e|^φ/d|e|
    switch (params_.kind) {
      case SurfaceKind::kLinear:
        out[i] = L;
        break;
      case SurfaceKind::kTerminal:
        out[i] = L * frac;
        break;
      case SurfaceKind::kBacksteppingLiteral:
        out[i] = sg * frac / L + (1.0 + l);
        break;
      case SurfaceKind::kBacksteppingOdd:
        out[i] = frac / L + (1.0 + l);
        break;
    }
  }
  return out;
}

}  // namespace smclab::control
