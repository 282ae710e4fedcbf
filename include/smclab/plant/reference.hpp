#pragma once

#include <string>

#include "smclab/core/types.hpp"

namespace smclab::plant {

/// Desired joint trajectory and its analytic derivatives at one instant.
struct RefSample {
  Vec2 q;    ///< q_d [rad]
  Vec2 qd;   ///< q̇_d [rad/s]
  Vec2 qdd;  ///< q̈_d [rad/s²]
};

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
  explicit SetpointReference(const Vec2& q) : q_(q) {}
  RefSample Eval(double t) const override;
  std::string name() const override { return "setpoint"; }

 private:
  Vec2 q_;
};

}  // namespace smclab::plant
