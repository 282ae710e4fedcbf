// A control law added the way a researcher adds one (docs/laws.md): one file, one registration.
// The super-twisting algorithm (Levant 1993) on the linear surface s = ė + Λ e, per joint,
//   τ = K_v s + k1 |s|^(1/2) sw(s) + v,   v̇ = k2 sw(s),
// with sw the tanh(s/ε) of the smooth robust terms: the exact sign in v̇ would need the
// simulator to hold its mode, and this test law keeps to the plain right-hand side. Its states
// are the integrals v (one per joint). It is registered in the test binary only, so the
// contract tests over every preset (controller_contract_test.cpp) and the registry's tests
// (law_registry_test.cpp) run it beside the built-in laws.
#include <cmath>

#include "smclab/control/law.hpp"

namespace smclab::control {
namespace {

class SuperTwisting final : public Controller {
 public:
  SuperTwisting(const std::string& name, const LawValues& v, int joints)
      : Controller(name, joints, joints, core::SwitchKind::kNone),
        Lambda_(v.Get("Lambda")),
        Kv_(v.Get("Kv")),
        k1_(v.Get("k1")),
        k2_(v.Get("k2")),
        eps_(v.Scalar("eps")) {}

 private:
  void DoCalc(const ControlInput& in, std::span<const double> x, std::span<double> xdot,
              ControlOutput* out) const override {
    out->s = DoCalcSurface(in);
    out->tau.resize(num_joints());
    for (int j = 0; j < num_joints(); ++j) {
      const double s = out->s[j];
      const double sw = std::tanh(s / eps_);
      out->tau[j] = Kv_[j] * s + k1_[j] * std::sqrt(std::abs(s)) * sw + x[j];
      xdot[j] = k2_[j] * sw;
    }
  }
  VecN DoCalcSurface(const ControlInput& in) const override {
    const VecN e = in.ref.q - in.q;
    const VecN ed = in.ref.qd - in.qdot;
    return ed + Lambda_.cwiseProduct(e);
  }
  VecN DoCalcStateNorm(std::span<const double> x) const override {
    VecN n(num_joints());
    for (int j = 0; j < num_joints(); ++j) n[j] = std::abs(x[j]);
    return n;
  }
  VecN DoCalcReferenceAcceleration(const ControlInput& in) const override {
    return in.ref.qdd + Lambda_.cwiseProduct(in.ref.qd - in.qdot);
  }

  VecN Lambda_, Kv_, k1_, k2_;
  double eps_;
};

LawDefinition SuperTwistingLaw() {
  LawDefinition law;
  law.kind = "super-twisting";
  law.summary = "super-twisting on a linear surface, tanh-smoothed (a test law)";
  const GeneBounds lambda{0.5, 20.0, true}, kv{1.0, 500.0, true}, k1{0.0, 50.0, false},
      k2{0.0, 200.0, false};
  law.params = {
      {"Lambda", "5", "1/s", "slope of s = e' + Lambda e", true, core::Range::Positive(), lambda},
      {"Kv", "50", "N*m*s/rad", "linear gain on s", true, core::Range::Positive(), kv},
      {"k1", "5", "N*m*s^0.5/rad^0.5", "gain of |s|^(1/2) sw(s)", true, core::Range::NonNegative(),
       k1},
      {"k2", "20", "N*m", "gain of v' = k2 sw(s)", true, core::Range::NonNegative(), k2},
      {"eps", "0.05", "rad/s", "width of sw(s) = tanh(s/eps)", false, core::Range::Positive(), {}},
  };
  law.presets = {{"super-twisting", "super-twisting on s = e' + Lambda e (test law)", {}}};
  law.make = [](const std::string& name, const LawValues& v, const plant::Scenario& sc) {
    return std::unique_ptr<Controller>(std::make_unique<SuperTwisting>(name, v, sc.num_joints()));
  };
  return law;
}

const LawRegistrar kRegistrar{SuperTwistingLaw()};

}  // namespace
}  // namespace smclab::control
