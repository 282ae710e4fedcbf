#include "smclab/control/baselines.hpp"

#include <sstream>

#include "smclab/core/error.hpp"

namespace smclab::control {

void PdParams::Validate() const {
  auto pair = [](const Vec2& v) {
    std::ostringstream os;
    os << v[0] << "," << v[1];
    return os.str();
  };
  if (!(Kp.array() > 0.0).all() || !Kp.allFinite()) {
    throw core::ConfigError("controller.Kp", pair(Kp), "must be finite numbers > 0");
  }
  if (!(Kd.array() > 0.0).all() || !Kd.allFinite()) {
    throw core::ConfigError("controller.Kd", pair(Kd), "must be finite numbers > 0");
  }
}

namespace {
Vec2 PdSurface(const PdParams& p, const ControlInput& in) {
  const Vec2 e = in.ref.q - in.q;
  return (in.ref.qd - in.qdot) + p.Kp.cwiseQuotient(p.Kd).cwiseProduct(e);
}
}  // namespace

PdGravityController::PdGravityController(const PdParams& params, const plant::TwoLinkArm& arm)
    : Controller("pd-gravity", 0, core::SwitchKind::kNone), params_(params), arm_(arm) {
  params_.Validate();
}

void PdGravityController::DoCalc(const ControlInput& in, std::span<const double>, std::span<double>,
                                 ControlOutput* out) const {
  const Vec2 e = in.ref.q - in.q;
  const Vec2 edot = in.ref.qd - in.qdot;
  out->tau =
      params_.Kp.cwiseProduct(e) + params_.Kd.cwiseProduct(edot) + arm_.Gravity(in.q, in.masses);
  out->s = PdSurface(params_, in);
}

Vec2 PdGravityController::DoCalcSurface(const ControlInput& in) const {
  return PdSurface(params_, in);
}

ComputedTorqueController::ComputedTorqueController(const PdParams& params,
                                                   const plant::TwoLinkArm& arm)
    : Controller("computed-torque", 0, core::SwitchKind::kNone), params_(params), arm_(arm) {
  params_.Validate();
}

void ComputedTorqueController::DoCalc(const ControlInput& in, std::span<const double>,
                                      std::span<double>, ControlOutput* out) const {
  const Vec2 e = in.ref.q - in.q;
  const Vec2 edot = in.ref.qd - in.qdot;
  const Vec2 a = in.ref.qdd + params_.Kd.cwiseProduct(edot) + params_.Kp.cwiseProduct(e);
  out->tau = arm_.MassMatrix(in.q, in.masses) * a +
             arm_.CoriolisMatrix(in.q, in.qdot, in.masses) * in.qdot +
             arm_.Gravity(in.q, in.masses) + in.friction;
  out->s = PdSurface(params_, in);
}

Vec2 ComputedTorqueController::DoCalcSurface(const ControlInput& in) const {
  return PdSurface(params_, in);
}

}  // namespace smclab::control
