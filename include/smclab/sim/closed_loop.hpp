#pragma once

#include <array>

#include "smclab/control/controller.hpp"
#include "smclab/plant/scenario.hpp"

namespace smclab::sim {

/// Switches that can be held as a mode, per joint j (0-based): sgn(s_j) of the robust term is
/// channel j, sgn(q̇_j) of Coulomb friction is channel kMaxJoints + j. The layout does not depend
/// on the arm's size n; channels of joints >= n are never held.
using Channel = int;
inline constexpr int kNumChannels = 2 * kMaxJoints;
inline constexpr Channel kRobust1 = 0, kRobust2 = 1;
inline constexpr Channel kCoulomb1 = kMaxJoints, kCoulomb2 = kMaxJoints + 1;
/// The joint a channel switches; the robust and Coulomb channels of a joint.
inline constexpr int JointOf(Channel c) { return c >= kMaxJoints ? c - kMaxJoints : c; }
inline constexpr Channel RobustOf(int joint) { return joint; }
inline constexpr Channel CoulombOf(int joint) { return kMaxJoints + joint; }
inline constexpr bool IsCoulomb(Channel c) { return c >= kMaxJoints; }

/// Discrete state, constant over one integration segment: the disturbance interval, the mass
/// profile piece, the held signs and, in sampled-data mode, the held torque. The right-hand side
/// reads it and never derives it from t, so a jump at a breakpoint can't leak into the segment
/// before it (CVODE evaluates the RHS at the segment's end point too).
struct SegmentState {
  long noise_k{0};
  int mass_piece{0};
  /// Held sgn values: ±1; a Coulomb switch is 0 while its joint sticks (q̇_i ≡ 0), a robust
  /// switch is 0 while the solution slides on s_i = 0 (Filippov, with the equivalent control).
  std::array<double, kNumChannels> mode{Ones()};
  std::array<bool, kNumChannels> locked{};  ///< Within a minimum dwell.
  VecN tau_held{ZeroJoints()};              ///< Sampled-data torque.
  /// τ_d of a held disturbance (noise.kind = held) for interval tau_d_k, which the driver stores
  /// when noise_k changes: it is constant over the interval, and drawing it (a counter-based
  /// generator per joint) was a twentieth of an RHS. tau_d_k != noise_k: not stored.
  VecN tau_d_held{ZeroJoints()};
  long tau_d_k{-1};
  /// plant.joint_limits = enforce: +1 while joint i is held at its upper stop, −1 at its lower
  /// one (q_i at the limit, q̇_i ≡ 0), 0 while it moves.
  std::array<signed char, kMaxJoints> stop{};

 private:
  static constexpr std::array<double, kNumChannels> Ones() {
    std::array<double, kNumChannels> a{};
    for (double& x : a) x = 1.0;
    return a;
  }
};

/// The closed loop solved at one instant for one segment: the torque actually applied, the
/// accelerations, the robust term's switch values (±1, or the equivalent control on a sliding
/// surface) and the Coulomb torques of the stuck joints.
struct LoopSolution {
  control::ControlOutput control;  ///< τ applied (equivalent control included) and s.
  VecN qdd{ZeroJoints()};
  VecN u{VecN::Ones(2)};            ///< Robust switch values; u_eq,i ∈ [−1, 1] while sliding.
  VecN stick_torque{ZeroJoints()};  ///< Coulomb torque holding each stuck joint.
  control::ControlInput input;
};

/// One instant of the closed loop, as recorded on the output grid.
struct LoopSample {
  control::ControlOutput control;
  plant::RefSample ref;
  plant::Masses masses;
  VecN tau_d{ZeroJoints()};
};

/// The closed-loop ODE z = [q, q̇, x] ∈ R^{2n + nx}, x = controller states (vec Ŵ),
/// docs/design.md §3:
///   q̈ = M⁻¹(τ − C q̇ − g − F − τ_d),  ẋ = controller's law,
/// τ from the controller (continuous mode) or held (sampled mode). Immutable; per-segment data
/// comes in a SegmentState. Allocation-free.
class ClosedLoop {
 public:
  /// filippov: an exact robust sign may slide on s_i = 0 (mode 0 of its channel) with Utkin's
  /// equivalent control (switch.mode = filippov); otherwise it is a relay with hysteresis.
  ClosedLoop(const plant::Scenario& scenario, const control::Controller& controller, bool sampled,
             bool filippov = false);

  int num_joints() const { return n_; }
  int num_states() const { return 2 * n_ + controller_->num_states(); }
  const plant::Scenario& scenario() const { return *scenario_; }
  const control::Controller& controller() const { return *controller_; }
  bool sampled() const { return sampled_; }
  bool filippov() const { return filippov_; }

  /// Is switch c an exact sign held as a mode (and so needs a root function)?
  bool IsHeld(Channel c) const { return held_[c]; }

  void SetInitialState(double* z) const;
  /// The controller's view of the state (true masses and friction included for oracles).
  control::ControlInput MakeInput(double t, const double* z, const SegmentState& seg) const;
  /// τ, q̈ and the switch values at (t, z) for the segment, with Ŵ̇ into xdot (may be null).
  ///
  /// Filippov sliding (Filippov 1988; Utkin 1992; as event-driven sliding in Piiroinen &
  /// Kuznetsov, ACM TOMS 34(3), 2008): on a sliding surface S (robust modes 0) the switch takes
  /// the value u_S that keeps it there. τ is affine in u (τ = τ(0) + b ⊙ u) and so, for the
  /// Coulomb active set of the segment, is q̈ = q̈(0) + A u; with ṡ = q̈_r − q̈ the condition
  /// ṡ_S = −κ s_S (κ = kSlidingDriftRate corrects the integration drift off the surface) is the
  /// |S| × |S| solve A_SS u_S = (q̈_r − q̈(0))_S + κ s_S − A_{S,S'} u_{S'}. LoopSolution::u is
  /// the solution itself (|u_eq,i| > 1: the surface can no longer hold; the driver leaves it a
  /// little past 1); the torque applies it clamped to [−1, 1].
  LoopSolution Solve(double t, const double* z, const SegmentState& seg, double* xdot) const;
  /// The drift correction of sliding: ṡ_i = −κ s_i on a sliding surface [1/s].
  static constexpr double kSlidingDriftRate = 100.0;
  /// The floor of the surface's rate gain d in that correction (d vanishes at ė = 0 on the
  /// non-singular terminal surface).
  static constexpr double kMinSurfaceRateGain = 1e-6;
  /// ż. Returns false when ż is not finite.
  bool CalcRhs(double t, const double* z, const SegmentState& seg, double* zdot) const;
  /// The velocity of robust channel c's joint that puts s_i = 0 (the simulator's projection).
  double SurfaceVelocity(Channel c, double t, const double* z) const;
  /// The value whose sign switch c takes: s_i or q̇_i.
  double SwitchValue(Channel c, double t, const double* z) const;
  /// Coulomb torque that holds joint i still, with the joints stuck as seg says (joint i
  /// counted as stuck whatever seg says). The joint sticks while its magnitude is <= F_c.
  double StickTorque(int joint, double t, const double* z, const SegmentState& seg) const;
  /// The Coulomb torque `joint` can give against a holding torque f (it sticks while |f| <= it).
  double CoulombLimit(int joint, double f) const { return scenario_->arm->CoulombLimit(joint, f); }
  /// plant.joint_limits = enforce: the torque the stop (with the joint's Coulomb friction, which
  /// cannot be told apart from it at rest) supplies to hold `joint` where it is, q̈ = 0, with the
  /// other joints as seg says; sign as the torques on the joint (< 0 pushes toward q_min).
  double StopTorque(int joint, double t, const double* z, const SegmentState& seg) const;
  /// The inelastic impact of the joints held at their stops (seg.stop): the impulse that brings
  /// their velocities to 0, M Δq̇ = Σ_H e_i λ_i with (q̇ + Δq̇)_H = 0, changes the other joints'
  /// velocities as M⁻¹ couples them (docs/design.md §3, "Joint stops").
  void ApplyStopImpact(double t, double* z, const SegmentState& seg) const;
  /// seg's stored τ_d for its interval, when the disturbance is held over it (see SegmentState).
  void StoreDisturbance(SegmentState* seg) const;
  /// Controller output and what goes with it, at one instant (recording, sampling).
  LoopSample CalcSample(double t, const double* z, const SegmentState& seg, double* xdot_out) const;

 private:
  /// plant.tau_max: r's torque becomes what the plant receives; a joint commanded past its
  /// limit has its adaptation handled by the controller (continuous mode; in sampled-data mode
  /// that is done at the sample, CalcSample).
  void Saturate(LoopSolution* r, double* xdot, std::size_t nx) const;
  /// MakeInput, written in place (Solve's input is part of its result: no copy).
  void FillInput(double t, const double* z, const SegmentState& seg,
                 control::ControlInput* in) const;
  /// The disturbance τ_d(t) of the segment (stored in it, or drawn).
  VecN DisturbanceAt(double t, const SegmentState& seg) const;
  /// The Coulomb switch values: the held mode of an exact sign, else the smooth stand-in.
  VecN CoulombSwitches(const VecN& qdot, const SegmentState& seg) const;
  /// Continuous mode: the adaptation fades out over the last 2 % of τ_max.
  static constexpr double kSaturationFade = 0.02;
  const plant::Scenario* scenario_;
  const control::Controller* controller_;
  bool sampled_;
  bool filippov_;
  int n_;
  std::array<bool, kNumChannels> held_{};
};

}  // namespace smclab::sim
