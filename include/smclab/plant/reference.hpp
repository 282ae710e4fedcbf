#pragma once

#include <memory>
#include <string>
#include <vector>

#include "smclab/core/types.hpp"

namespace smclab::plant {

/// Desired joint trajectory and its analytic derivatives at one instant.
struct RefSample {
  VecN q{ZeroJoints()};    ///< q_d [rad]
  VecN qd{ZeroJoints()};   ///< q̇_d [rad/s]
  VecN qdd{ZeroJoints()};  ///< q̈_d [rad/s²]
};

/// The quintic rest-to-rest time law s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ on τ ∈ [0, 1] and its first two
/// derivatives in τ, which vanish at both ends; held at s = 0 before and s = 1 after.
struct TimeLaw {
  double s, ds, dds;
};
TimeLaw QuinticTimeLaw(double tau);

/// A reference trajectory with analytic derivatives. Immutable.
class Reference {
 public:
  virtual ~Reference() = default;
  virtual RefSample Eval(double t) const = 0;
  virtual std::string name() const = 0;
};

/// The paper's Table 2: q_d1 = π/2 − (π/4)cos(0.5t), q_d2 = (π/3)sin(0.5t).
class PaperReference final : public Reference {
 public:
  RefSample Eval(double t) const override;
  std::string name() const override { return "paper"; }
};

/// A constant set point q_d (q̇_d = q̈_d = 0), for regulation studies and tests.
class SetpointReference final : public Reference {
 public:
  explicit SetpointReference(const VecN& q) : q_(q) {}
  RefSample Eval(double t) const override;
  std::string name() const override { return "setpoint"; }

 private:
  VecN q_;
};

/// Per-joint sinusoids, q_d,i = c_i + a_i sin(ω_i t + φ_i): the paper's kind of reference for an
/// arm of any size (the paper's own is c = (π/2, 0), a = (−π/4, π/3), ω = 0.5, φ = (π/2, 0)).
class SinusoidReference final : public Reference {
 public:
  SinusoidReference(const VecN& centre, const VecN& amplitude, const VecN& omega,
                    const VecN& phase);
  RefSample Eval(double t) const override;
  std::string name() const override { return "sinusoid"; }

 private:
  VecN c_, a_, w_, p_;
};

/// A quintic point-to-point motion from q_a to q_b over [0, T], at rest at both ends (q̇ = q̈ = 0),
/// then held at q_b: the Robotics Toolbox's jtraj.
class QuinticReference final : public Reference {
 public:
  QuinticReference(const VecN& q_a, const VecN& q_b, double duration);
  RefSample Eval(double t) const override;
  std::string name() const override { return "quintic"; }

 private:
  VecN qa_, dq_;
  double T_;
};

/// A table of poses (CSV `t,q1..qn`), interpolated with continuous q, q̇ and q̈: a quintic
/// Hermite segment between rows, matching at each row the velocity and acceleration of the
/// clamped cubic spline through the rows (q̇ = 0 at both ends), with q̈ = 0 at the first and last
/// rows, so that holding the first pose before and the last after leaves q̈_d continuous too (no
/// unlocated jump in the closed loop's right-hand side).
class TableReference final : public Reference {
 public:
  /// Rows: at least 2, strictly increasing t >= 0, one q per joint. Throws core::InputError.
  TableReference(std::vector<double> t, std::vector<VecN> q, std::string source);
  /// Reads a CSV with header t,q1..qn (n = joints). Throws core::InputError naming the file.
  static std::shared_ptr<const TableReference> FromCsv(const std::string& path, int joints);
  /// Rows with their velocities v and accelerations a given: the quintic Hermite interpolant of
  /// (q, v, a) between rows; before the first row and after the last their pose is held at rest
  /// (so a grid should cover the run). `name` is what name() returns.
  TableReference(std::vector<double> t, std::vector<VecN> q, std::vector<VecN> v,
                 std::vector<VecN> a, std::string name);
  RefSample Eval(double t) const override;
  std::string name() const override { return name_; }

 private:
  std::vector<double> t_;
  std::vector<VecN> q_, v_, a_;  ///< Per row: the pose, its velocity and acceleration.
  std::string name_{"table"};
};

}  // namespace smclab::plant
