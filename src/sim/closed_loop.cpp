#include "smclab/sim/closed_loop.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "smclab/control/rbf_network.hpp"
#include "smclab/plant/robot_model.hpp"

namespace smclab::sim {

namespace {

/// u_S of A_SS u_S = rhs_S on the sliding set S (the joints flagged in `slide`), zero off S;
/// every entry of S infinite when A_SS is singular (A_ii = 0: a stuck joint's surface cannot be
/// held by its torque; the driver lets it go). One or two surfaces in closed form (Cramer's
/// rule), more by a pivoted LU.
VecN SolveOnSurfaces(const MatN& A, const VecN& rhs, const plant::JointFlags& slide) {
  const auto n = static_cast<int>(rhs.size());
  VecN u = VecN::Zero(n);
  std::array<int, kMaxJoints> S{};
  const int count = plant::FlaggedJoints(slide, n, true, &S);
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (count == 1) {
    const int i = S[0];
    u[i] = A(i, i) != 0.0 ? rhs[i] / A(i, i) : inf;
    return u;
  }
  if (count == 2) {
    const int i = S[0], j = S[1];
    const double det = A(i, i) * A(j, j) - A(i, j) * A(j, i);
    if (det != 0.0) {
      u[i] = (A(j, j) * rhs[i] - A(i, j) * rhs[j]) / det;
      u[j] = (A(i, i) * rhs[j] - A(j, i) * rhs[i]) / det;
    } else {
      u[i] = u[j] = inf;
    }
    return u;
  }
  MatN Ass(count, count);
  VecN bs(count);
  for (int a = 0; a < count; ++a) {
    bs[a] = rhs[S[static_cast<std::size_t>(a)]];
    for (int c = 0; c < count; ++c) {
      Ass(a, c) = A(S[static_cast<std::size_t>(a)], S[static_cast<std::size_t>(c)]);
    }
  }
  const Eigen::FullPivLU<MatN> lu(Ass);
  const VecN us = lu.isInvertible() ? VecN(lu.solve(bs)) : VecN::Constant(count, inf);
  for (int a = 0; a < count; ++a) u[S[static_cast<std::size_t>(a)]] = us[a];
  return u;
}

}  // namespace

ClosedLoop::ClosedLoop(const plant::Scenario& scenario, const control::Controller& controller,
                       bool sampled, bool filippov)
    : scenario_(&scenario),
      controller_(&controller),
      sampled_(sampled),
      filippov_(filippov),
      n_(scenario.num_joints()) {
  if (controller.num_joints() != n_) {
    throw std::invalid_argument("controller " + controller.name() + " is for " +
                                std::to_string(controller.num_joints()) + " joints, the arm has " +
                                std::to_string(n_));
  }
  // In sampled-data mode the robust sign is sampled with the controller, never held.
  const bool robust = !sampled && controller.robust_switch() == core::SwitchKind::kSign;
  const bool coulomb = scenario.coulomb == core::SwitchKind::kSign && scenario.arm->has_coulomb();
  for (int j = 0; j < n_; ++j) {
    held_[RobustOf(j)] = robust;
    held_[CoulombOf(j)] = coulomb;
  }
}

void ClosedLoop::SetInitialState(double* z) const {
  for (int j = 0; j < n_; ++j) {
    z[j] = scenario_->q0[j];
    z[n_ + j] = scenario_->qd0[j];
  }
  controller_->SetInitialStates({z + 2 * n_, static_cast<std::size_t>(controller_->num_states())});
}

control::ControlInput ClosedLoop::MakeInput(double t, const double* z,
                                            const SegmentState& seg) const {
  control::ControlInput in;
  FillInput(t, z, seg, &in);
  return in;
}

VecN ClosedLoop::DisturbanceAt(double t, const SegmentState& seg) const {
  if (seg.tau_d_k == seg.noise_k) return seg.tau_d_held;
  return scenario_->disturbance.At(t, seg.noise_k);
}

void ClosedLoop::StoreDisturbance(SegmentState* seg) const {
  const plant::Disturbance& d = scenario_->disturbance;
  if (d.params().kind != plant::DisturbanceKind::kHeld) {
    seg->tau_d_k = -1;
    return;
  }
  seg->tau_d_held = d.At(0.0, seg->noise_k);  // t does not enter a held sample
  seg->tau_d_k = seg->noise_k;
}

void ClosedLoop::FillInput(double t, const double* z, const SegmentState& seg,
                           control::ControlInput* out) const {
  control::ControlInput& in = *out;
  in.t = t;
  in.q = Eigen::Map<const VecN>(z, n_);
  in.qdot = Eigen::Map<const VecN>(z + n_, n_);
  in.ref = scenario_->reference->Eval(t);
  in.masses = scenario_->masses->At(t, seg.mass_piece);
  in.robust_sign.resize(n_);
  for (int i = 0; i < n_; ++i) in.robust_sign[i] = seg.mode[RobustOf(i)];
  in.friction = scenario_->arm->Friction(in.qdot, CoulombSwitches(in.qdot, seg));
}

VecN ClosedLoop::CoulombSwitches(const VecN& qdot, const SegmentState& seg) const {
  VecN c(n_);
  for (int i = 0; i < n_; ++i) {
    c[i] = held_[CoulombOf(i)] ? seg.mode[CoulombOf(i)]
                               : core::Switch(scenario_->coulomb, qdot[i], scenario_->coulomb_eps);
  }
  return c;
}

LoopSolution ClosedLoop::Solve(double t, const double* z, const SegmentState& seg,
                               double* xdot) const {
  LoopSolution r;
  control::ControlInput& in = r.input;
  FillInput(t, z, seg, &in);
  const auto nx = static_cast<std::size_t>(controller_->num_states());
  // Not value-initialised: the controller (or the sampled branch) writes all nx entries, and the
  // RHS passes its own ż, so zeroing up to 6 KiB per evaluation would be work on the hot path.
  std::array<double, kMaxJoints * control::kMaxNeurons> scratch;
  double* xd = xdot != nullptr ? xdot : scratch.data();
  plant::JointFlags slide{};
  plant::JointFlags stuck{};
  int sliding = 0;
  // A joint held at a stop is solved as a stuck one (q̈_i = 0, its holding torque returned).
  bool stick_slip = held_[kCoulomb1];
  for (int i = 0; i < n_; ++i) stick_slip = stick_slip || seg.stop[i] != 0;
  for (int i = 0; i < n_; ++i) {
    slide[i] = filippov_ && held_[RobustOf(i)] && seg.mode[RobustOf(i)] == 0.0;
    stuck[i] = (held_[CoulombOf(i)] && seg.mode[CoulombOf(i)] == 0.0) || seg.stop[i] != 0;
    if (slide[i]) in.robust_sign[i] = 0.0;
    sliding += slide[i] ? 1 : 0;
  }
  if (sampled_) {
    r.control.tau = seg.tau_held;  // s is not needed: nothing slides in sampled-data mode
    for (std::size_t i = 0; i < nx; ++i) xd[i] = 0.0;  // updated at the samples only
  } else {
    controller_->Calc(in, {z + 2 * n_, nx}, {xd, nx}, &r.control);
  }
  const VecN tau_d = DisturbanceAt(t, seg);
  const VecN c = stick_slip ? CoulombSwitches(in.qdot, seg) : VecN();
  // q̈(τ) for this segment's active set (affine in τ), and the stuck joints' Coulomb torques.
  const plant::Scenario& sc = *scenario_;
  const bool saturates = sc.saturates();
  auto accel = [&](const VecN& tau_commanded, VecN* f) {
    const VecN tau = saturates ? sc.Saturate(tau_commanded) : tau_commanded;
    if (stick_slip) {
      return sc.arm->CalcAccelerationStickSlip(in.q, in.qdot, in.masses, tau, c, stuck, tau_d, f);
    }
    f->setZero(n_);
    return sc.arm->CalcAcceleration(in.q, in.qdot, in.masses, tau, in.friction, tau_d);
  };
  r.qdd = accel(r.control.tau, &r.stick_torque);
  r.u = in.robust_sign;
  if (sliding == 0) {
    if (saturates) Saturate(&r, xd, nx);
    return r;
  }

  // Equivalent control on the sliding surfaces (see the header).
  const VecN b = controller_->robust_gain();
  MatN A = MatN::Zero(n_, n_);  // ∂q̈/∂u
  MatN F = MatN::Zero(n_, n_);  // ∂(stick torque)/∂u
  for (int j = 0; j < n_; ++j) {
    if (!slide[j]) continue;
    VecN tau_j = r.control.tau;
    tau_j[j] += b[j];
    VecN f_j;
    A.col(j) = accel(tau_j, &f_j) - r.qdd;
    F.col(j) = f_j - r.stick_torque;
  }
  // ṡ = d ⊙ (r_ref − q̈) = −κ s on the sliding surfaces: A u = r_ref − q̈(0) + κ s ⊘ d. With d = 1
  // (a surface in velocity form) this is q̈_r − q̈(0) + κ s; d is floored where it vanishes (the
  // non-singular terminal surface at ė = 0), where s is only the drift the projection removes.
  const VecN d = controller_->CalcSurfaceRateGain(in).cwiseMax(kMinSurfaceRateGain);
  const VecN rhs = controller_->CalcReferenceAcceleration(in) - r.qdd +
                   kSlidingDriftRate * r.control.s.cwiseQuotient(d);
  const VecN u = SolveOnSurfaces(A, rhs, slide);
  // The switch value applied is u_eq clamped to [−1, 1]: between |u_eq| = 1 and the driver's
  // exit threshold slightly above it the robust term is saturated, as the physical sign is.
  VecN applied = VecN::Zero(n_);
  for (int i = 0; i < n_; ++i) {
    if (!slide[i]) continue;
    r.u[i] = u[i];
    applied[i] = std::clamp(u[i], -1.0, 1.0);
  }
  r.control.tau += b.cwiseProduct(applied);
  if (saturates) {
    // clamp() makes q̈(τ) piecewise affine: evaluate it at the torque applied, not by A.
    r.qdd = accel(r.control.tau, &r.stick_torque);
    Saturate(&r, xd, nx);
    return r;
  }
  r.qdd += A * applied;
  r.stick_torque += F * applied;
  return r;
}

void ClosedLoop::Saturate(LoopSolution* r, double* xdot, std::size_t nx) const {
  const VecN& limit = scenario_->tau_max;
  for (int j = 0; j < n_ && !sampled_; ++j) {
    if (!(limit[j] > 0.0)) continue;
    // Gate 1 up to (1 − kSaturationFade)·τ_max, 0 from τ_max on, linear between: a freeze that
    // switched at τ_max alone would make ż jump there (an unlocated discontinuity).
    const double fade = kSaturationFade * limit[j];
    const double gate = std::clamp((limit[j] - std::abs(r->control.tau[j])) / fade, 0.0, 1.0);
    if (gate < 1.0) controller_->AdaptWhileSaturated(j, gate, {xdot, nx});
  }
  r->control.tau = scenario_->Saturate(r->control.tau);  // what the plant receives
}

bool ClosedLoop::CalcRhs(double t, const double* z, const SegmentState& seg, double* zdot) const {
  const LoopSolution r = Solve(t, z, seg, zdot + 2 * n_);
  for (int j = 0; j < n_; ++j) {
    zdot[j] = z[n_ + j];
    zdot[n_ + j] = r.qdd[j];
  }
  const auto n = static_cast<std::size_t>(num_states());
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(zdot[i])) return false;
  }
  return true;
}

double ClosedLoop::StickTorque(int joint, double t, const double* z,
                               const SegmentState& seg) const {
  SegmentState trial = seg;
  trial.mode[CoulombOf(joint)] = 0.0;
  std::array<double, kMaxJoints*(2 + control::kMaxNeurons)> zz;
  const int n = num_states();
  std::copy(z, z + n, zz.begin());
  zz[static_cast<std::size_t>(n_ + joint)] = 0.0;
  return Solve(t, zz.data(), trial, nullptr).stick_torque[joint];
}

double ClosedLoop::StopTorque(int joint, double t, const double* z, const SegmentState& seg) const {
  SegmentState trial = seg;
  if (trial.stop[static_cast<std::size_t>(joint)] == 0) {
    trial.stop[static_cast<std::size_t>(joint)] = 1;  // held; which stop does not matter here
  }
  return Solve(t, z, trial, nullptr).stick_torque[joint];
}

void ClosedLoop::ApplyStopImpact(double t, double* z, const SegmentState& seg) const {
  std::array<int, kMaxJoints> H{};
  int count = 0;
  for (int i = 0; i < n_; ++i) {
    if (seg.stop[static_cast<std::size_t>(i)] != 0) H[static_cast<std::size_t>(count++)] = i;
  }
  if (count == 0) return;
  const Eigen::Map<const VecN> q(z, n_);
  const MatN M = scenario_->arm->MassMatrix(q, scenario_->masses->At(t, seg.mass_piece));
  MatN Minv_H(n_, count);  // the columns of M⁻¹ of the held joints
  for (int a = 0; a < count; ++a) {
    Minv_H.col(a) = plant::SolveSpd(M, VecN::Unit(n_, H[static_cast<std::size_t>(a)]));
  }
  MatN G(count, count);  // (M⁻¹)_HH
  VecN v(count);
  for (int a = 0; a < count; ++a) {
    v[a] = -z[n_ + H[static_cast<std::size_t>(a)]];
    for (int b = 0; b < count; ++b) G(a, b) = Minv_H(H[static_cast<std::size_t>(a)], b);
  }
  const VecN lambda = plant::SolveSpd(G, v);
  Eigen::Map<VecN> qdot(z + n_, n_);
  qdot += Minv_H * lambda;
  for (int a = 0; a < count; ++a) qdot[H[static_cast<std::size_t>(a)]] = 0.0;  // exact
}

double ClosedLoop::SurfaceVelocity(Channel c, double t, const double* z) const {
  control::ControlInput in;
  in.t = t;
  in.q = Eigen::Map<const VecN>(z, n_);
  in.qdot = Eigen::Map<const VecN>(z + n_, n_);
  in.ref = scenario_->reference->Eval(t);
  return controller_->CalcSurfaceVelocity(in)[JointOf(c)];
}

double ClosedLoop::SwitchValue(Channel c, double t, const double* z) const {
  if (IsCoulomb(c)) return z[n_ + JointOf(c)];
  control::ControlInput in;
  in.t = t;
  in.q = Eigen::Map<const VecN>(z, n_);
  in.qdot = Eigen::Map<const VecN>(z + n_, n_);
  in.ref = scenario_->reference->Eval(t);
  return controller_->CalcSurface(in)[JointOf(c)];
}

LoopSample ClosedLoop::CalcSample(double t, const double* z, const SegmentState& seg,
                                  double* xdot_out) const {
  LoopSample out;
  if (sampled_) {
    control::ControlInput in = MakeInput(t, z, seg);
    if (controller_->robust_switch() == core::SwitchKind::kSign) {
      const VecN s = controller_->CalcSurface(in);
      for (int i = 0; i < n_; ++i) in.robust_sign[i] = (s[i] > 0.0) - (s[i] < 0.0);
    }
    const auto nx = static_cast<std::size_t>(controller_->num_states());
    std::array<double, kMaxJoints * control::kMaxNeurons> scratch{};
    double* xdot = xdot_out != nullptr ? xdot_out : scratch.data();
    controller_->Calc(in, {z + 2 * n_, nx}, {xdot, nx}, &out.control);
    // The commanded torque is held; the plant receives it saturated (Solve), and the weights
    // updated at this sample freeze for a joint whose command exceeds its limit.
    for (int j = 0; j < n_; ++j) {
      const double limit = scenario_->tau_max[j];
      if (limit > 0.0 && std::abs(out.control.tau[j]) > limit) {
        controller_->AdaptWhileSaturated(j, 0.0, {xdot, nx});
      }
    }
    out.ref = in.ref;
    out.masses = in.masses;
    out.tau_d = DisturbanceAt(t, seg);
    return out;
  }
  const LoopSolution r = Solve(t, z, seg, xdot_out);
  out.control = r.control;
  out.ref = r.input.ref;
  out.masses = r.input.masses;
  out.tau_d = DisturbanceAt(t, seg);
  return out;
}

}  // namespace smclab::sim
