#pragma once

#include <memory>

#include "smclab/plant/robot_model.hpp"

namespace smclab::plant {

/// The same arm as an Orocos KDL chain (KDL 1.5, linked dynamically): one segment per body, the
/// joint a rotation about its axis through the joint frame's origin, the tip the body frame,
/// the body's inertia in it, the rotor's reflected inertia G²Jm as the joint's inertia. KDL is
/// the reference the in-house recursions (RobotModel) are tested against and benchmarked
/// beside; it has no friction. Not thread-safe (KDL's solvers keep workspaces): one per thread.
class RobotKdl {
 public:
  explicit RobotKdl(const RobotDescription& description);
  ~RobotKdl();
  RobotKdl(const RobotKdl&) = delete;
  RobotKdl& operator=(const RobotKdl&) = delete;

  int num_joints() const;
  MatN MassMatrix(const VecN& q) const;                ///< ChainDynParam::JntToMass.
  VecN Coriolis(const VecN& q, const VecN& qd) const;  ///< ChainDynParam::JntToCoriolis.
  VecN Gravity(const VecN& q) const;                   ///< ChainDynParam::JntToGravity.
  /// ChainIdSolver_RNE: M q̈ + C q̇ + g.
  VecN InverseDynamics(const VecN& q, const VecN& qd, const VecN& qdd) const;
  /// ChainFdSolver_RNE: M⁻¹(τ − C q̇ − g), no friction.
  VecN ForwardDynamics(const VecN& q, const VecN& qd, const VecN& tau) const;
  /// ChainFkSolverPos_recursive: the tool frame (description().tool after the flange).
  Eigen::Isometry3d ToolPose(const VecN& q) const;
  /// ChainJntToJacSolver: the tool frame's Jacobian, base frame, [v; ω].
  Eigen::MatrixXd Jacobian(const VecN& q) const;
  /// ChainJntToJacDotSolver, hybrid representation (base axes, the tool's origin): J̇ q̇.
  Eigen::Matrix<double, 6, 1> JacobianDotTimesQd(const VecN& q, const VecN& qd) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace smclab::plant
