#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "smclab/core/types.hpp"
#include "smclab/plant/arm_params.hpp"

namespace smclab::plant {

class RobotModel;

/// Which joints are stuck (Coulomb stick-slip), per joint.
using JointFlags = std::array<bool, kMaxJoints>;

/// The joints among the first n whose flag is `value`, in order, into *index; returns how many.
inline int FlaggedJoints(const JointFlags& flags, int n, bool value,
                         std::array<int, kMaxJoints>* index) {
  int k = 0;
  for (int i = 0; i < n; ++i) {
    if (flags[static_cast<std::size_t>(i)] == value) (*index)[static_cast<std::size_t>(k++)] = i;
  }
  return k;
}

/// A model's joints as its file states them: names (the paper's arm: "joint1", "joint2"),
/// position, velocity and torque limits.
struct JointRatings {
  std::vector<std::string> names;
  VecN q_min, q_max;  ///< [rad]; ∓inf where none.
  VecN qd_max;        ///< |q̇| [rad/s]; +inf where none.
  VecN tau_max;       ///< |τ| [N m]; +inf where none.
};

/// The plant seam (docs/design.md §9): a serial arm M(q)q̈ + C(q, q̇)q̇ + g(q) + F(q̇) + τ_d = τ
/// with n joints, on per-joint vectors of fixed maximum size so that no call allocates. The
/// closed loop, the controllers' nominal models and the metrics see an arm only through this.
/// `m` carries the time-varying masses of the paper's arm (m1(t), m2(t)); an arm read from a
/// model file has its masses in the file and ignores it. Immutable; many runs share one.
class Manipulator {
 public:
  virtual ~Manipulator() = default;
  virtual int num_joints() const = 0;
  /// "paper" for the paper's arm, else the model's name.
  virtual std::string name() const = 0;

  /// M(q), symmetric positive definite.
  virtual MatN MassMatrix(const VecN& q, const Masses& m) const = 0;
  /// The vector C(q, q̇)q̇ (Coriolis and centrifugal torques).
  virtual VecN Coriolis(const VecN& q, const VecN& qdot, const Masses& m) const = 0;
  /// g(q): the torque that holds the arm still against gravity.
  virtual VecN Gravity(const VecN& q, const Masses& m) const = 0;
  /// F(q̇) with the Coulomb switching value c_i per joint (sgn(q̇_i) held as a mode by the
  /// simulator, 0 while the joint sticks, or a smooth stand-in).
  virtual VecN Friction(const VecN& qdot, const VecN& coulomb_switch) const = 0;
  /// The Coulomb torque joint i can give against a holding torque f (its breakaway level):
  /// the joint sticks while |f| is at most this.
  virtual double CoulombLimit(int joint, double f) const = 0;
  /// Do the masses m (m1(t), m2(t)) change the dynamics? True for the paper's arm only.
  virtual bool uses_masses() const { return false; }
  /// Does any joint have Coulomb friction (so that sgn(q̇) needs events)?
  virtual bool has_coulomb() const = 0;
  /// What the model states of its joints (a model file's limits, ±inf where it states none;
  /// the paper's arm states none): plant.tau_max = model applies tau_max, plant.joint_limits
  /// the position limits.
  virtual JointRatings Ratings() const;

  /// M(q) and the bias C(q, q̇)q̇ + g(q) together (by default the three calls above; a model
  /// whose recursions share their placements computes both in one pass).
  virtual void MassAndBias(const VecN& q, const VecN& qdot, const Masses& m, MatN* M,
                           VecN* bias) const;
  /// M(q)q̈ + C(q, q̇)q̇ + g(q), friction excluded (a nominal model's torque).
  virtual VecN InverseDynamics(const VecN& q, const VecN& qdot, const VecN& qdd,
                               const Masses& m) const;
  /// q̈ = M⁻¹(τ − C q̇ − g − F − τ_d) with F already evaluated (`friction`).
  virtual VecN CalcAcceleration(const VecN& q, const VecN& qdot, const Masses& m, const VecN& tau,
                                const VecN& friction, const VecN& tau_d) const;
  /// q̈ with Coulomb friction in stick-slip form (the Filippov solution of sgn(q̇_i) at q̇_i = 0):
  /// a stuck joint has q̈_i = 0 and its Coulomb torque is whatever holds it there, returned in
  /// stick_torque[i] (zero for a sliding joint). With no joint stuck this is CalcAcceleration.
  virtual VecN CalcAccelerationStickSlip(const VecN& q, const VecN& qdot, const Masses& m,
                                         const VecN& tau, const VecN& coulomb_switch,
                                         const JointFlags& stuck, const VecN& tau_d,
                                         VecN* stick_torque) const;

  /// ½ q̇ᵀM q̇ and the potential energy whose gradient is g(q) [J].
  virtual double KineticEnergy(const VecN& q, const VecN& qdot, const Masses& m) const;
  virtual double PotentialEnergy(const VecN& q, const Masses& m) const = 0;
  /// The model file's arm behind this one, for its kinematics (the tool's pose, the Jacobian);
  /// null for the paper's arm, which has none.
  virtual const RobotModel* model() const { return nullptr; }
};

/// A model read from a file (plant::ReadRobotFile) as a Manipulator: its fast dynamics
/// (RobotModel), friction from the drives' viscous and Coulomb terms.
std::shared_ptr<const Manipulator> MakeChainArm(std::shared_ptr<const RobotModel> model);

}  // namespace smclab::plant
