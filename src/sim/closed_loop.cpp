#include "smclab/sim/closed_loop.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "smclab/control/rbf_network.hpp"

namespace smclab::sim {

ClosedLoop::ClosedLoop(const plant::Scenario& scenario, const control::Controller& controller,
                       bool sampled)
    : scenario_(&scenario), controller_(&controller), sampled_(sampled) {
  // In sampled-data mode the robust sign is sampled with the controller, never held.
  const bool robust = !sampled && controller.robust_switch() == core::SwitchKind::kSign;
  const bool coulomb = scenario.coulomb == core::SwitchKind::kSign && scenario.arm.params().Fc > 0;
  held_ = {robust, robust, coulomb, coulomb};
}

void ClosedLoop::SetInitialState(double* z) const {
  z[0] = scenario_->q0[0];
  z[1] = scenario_->q0[1];
  z[2] = scenario_->qd0[0];
  z[3] = scenario_->qd0[1];
  controller_->SetInitialStates({z + 4, static_cast<std::size_t>(controller_->num_states())});
}

control::ControlInput ClosedLoop::MakeInput(double t, const double* z,
                                            const SegmentState& seg) const {
  control::ControlInput in;
  in.t = t;
  in.q = Vec2(z[0], z[1]);
  in.qdot = Vec2(z[2], z[3]);
  in.ref = scenario_->reference->Eval(t);
  in.masses = scenario_->masses->At(t, seg.mass_piece);
  Vec2 coulomb;
  for (int i = 0; i < 2; ++i) {
    coulomb[i] = held_[kCoulomb1 + i]
                     ? seg.mode[kCoulomb1 + i]
                     : core::Switch(scenario_->coulomb, in.qdot[i], scenario_->coulomb_eps);
  }
  in.friction = scenario_->arm.Friction(in.qdot, coulomb);
  in.robust_sign = Vec2(seg.mode[kRobust1], seg.mode[kRobust2]);
  return in;
}

bool ClosedLoop::CalcRhs(double t, const double* z, const SegmentState& seg, double* zdot) const {
  const control::ControlInput in = MakeInput(t, z, seg);
  const auto nx = static_cast<std::size_t>(controller_->num_states());
  Vec2 tau;
  if (sampled_) {
    tau = seg.tau_held;
    for (std::size_t i = 0; i < nx; ++i) zdot[4 + i] = 0.0;  // updated at the samples only
  } else {
    control::ControlOutput out;
    controller_->Calc(in, {z + 4, nx}, {zdot + 4, nx}, &out);
    tau = out.tau;
  }
  const Vec2 tau_d = scenario_->disturbance.At(t, seg.noise_k);
  Vec2 qdd;
  if (held_[kCoulomb1]) {
    // Stick-slip: a joint whose Coulomb mode is 0 is held (Filippov solution of sgn at q̇ = 0).
    const std::array<bool, 2> stuck{seg.mode[kCoulomb1] == 0.0, seg.mode[kCoulomb2] == 0.0};
    const Vec2 c(seg.mode[kCoulomb1], seg.mode[kCoulomb2]);
    qdd = scenario_->arm.CalcAccelerationStickSlip(in.q, in.qdot, in.masses, tau, c, stuck, tau_d,
                                                   nullptr);
  } else {
    qdd = scenario_->arm.CalcAcceleration(in.q, in.qdot, in.masses, tau, in.friction, tau_d);
  }
  zdot[0] = z[2];
  zdot[1] = z[3];
  zdot[2] = qdd[0];
  zdot[3] = qdd[1];
  const std::size_t n = 4 + nx;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(zdot[i])) return false;
  }
  return true;
}

double ClosedLoop::StickTorque(int joint, double t, const double* z,
                               const SegmentState& seg) const {
  SegmentState trial = seg;
  trial.mode[kCoulomb1 + joint] = 0.0;
  std::array<double, 4 + 2 * control::kMaxNeurons> zz{};
  const int n = num_states();
  std::copy(z, z + n, zz.begin());
  zz[2 + joint] = 0.0;
  const control::ControlInput in = MakeInput(t, zz.data(), trial);
  Vec2 tau;
  if (sampled_) {
    tau = seg.tau_held;
  } else {
    std::array<double, 2 * control::kMaxNeurons> xdot{};
    const auto nx = static_cast<std::size_t>(controller_->num_states());
    control::ControlOutput out;
    controller_->Calc(in, {zz.data() + 4, nx}, {xdot.data(), nx}, &out);
    tau = out.tau;
  }
  const std::array<bool, 2> stuck{trial.mode[kCoulomb1] == 0.0, trial.mode[kCoulomb2] == 0.0};
  Vec2 f;
  scenario_->arm.CalcAccelerationStickSlip(in.q, in.qdot, in.masses, tau,
                                           Vec2(trial.mode[kCoulomb1], trial.mode[kCoulomb2]),
                                           stuck, scenario_->disturbance.At(t, seg.noise_k), &f);
  return f[joint];
}

double ClosedLoop::SwitchValue(int c, double t, const double* z) const {
  if (c >= kCoulomb1) return z[2 + (c - kCoulomb1)];
  control::ControlInput in;
  in.t = t;
  in.q = Vec2(z[0], z[1]);
  in.qdot = Vec2(z[2], z[3]);
  in.ref = scenario_->reference->Eval(t);
  return controller_->CalcSurface(in)[c - kRobust1];
}

LoopSample ClosedLoop::CalcSample(double t, const double* z, const SegmentState& seg,
                                  double* xdot_out) const {
  LoopSample out;
  control::ControlInput in = MakeInput(t, z, seg);
  if (sampled_ && controller_->robust_switch() == core::SwitchKind::kSign) {
    const Vec2 s = controller_->CalcSurface(in);
    for (int i = 0; i < 2; ++i) in.robust_sign[i] = (s[i] > 0.0) - (s[i] < 0.0);
  }
  const auto nx = static_cast<std::size_t>(controller_->num_states());
  std::array<double, 2 * control::kMaxNeurons> scratch{};
  double* xdot = xdot_out != nullptr ? xdot_out : scratch.data();
  controller_->Calc(in, {z + 4, nx}, {xdot, nx}, &out.control);
  out.ref = in.ref;
  out.masses = in.masses;
  out.tau_d = scenario_->disturbance.At(t, seg.noise_k);
  return out;
}

}  // namespace smclab::sim
