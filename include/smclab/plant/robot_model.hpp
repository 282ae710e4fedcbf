#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <string>
#include <vector>

#include "smclab/core/types.hpp"

namespace smclab::plant {

/// A 6 × n Jacobian of at most kMaxJoints columns (fixed maximum size: no allocation).
using Jacobian6 = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxJoints>;
/// A task's rows of it (6 for the pose, 3 for the position) and a task vector.
using TaskJacobian = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, kMaxJoints>;
using TaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;

/// The pose error target − current, [p_t − p; log(R_t Rᵀ)] (the rotation vector), in the axes
/// both poses are given in: what the inverse kinematics drives to zero and the task-space law's
/// surface is built on.
Eigen::Matrix<double, 6, 1> PoseError(const Eigen::Isometry3d& target,
                                      const Eigen::Isometry3d& current);
/// J⁺ y = Jᵀ (J Jᵀ)⁻¹ y for a task Jacobian of full row rank: the minimum-norm q̇ with J q̇ = y.
VecN MinimumNormSolve(const TaskJacobian& J, const TaskVector& y);

// VecN, MatN and kMaxJoints (smclab/core/types.hpp): per-joint values of fixed maximum size, so
// that the dynamics allocate nothing (docs/design.md §9).

/// One revolute joint and the rigid body it moves. The body's frame, relative to the previous
/// body's (the base's for the first joint), is `before` · Rot(axis, q) · `after`: a standard DH
/// row is before = I, axis = z, after = Rz(θ₀) Tz(d) Tx(a) Rx(α); a modified (Craig) row is
/// before = Rx(α) Tx(a), axis = z, after = Rz(θ₀) Tz(d); a URDF joint is before = its origin,
/// axis = its axis, after = I.
struct RobotBody {
  std::string name;
  Eigen::Isometry3d before{Eigen::Isometry3d::Identity()};
  Eigen::Vector3d axis{Eigen::Vector3d::UnitZ()};  ///< Unit, in the frame after `before`.
  Eigen::Isometry3d after{Eigen::Isometry3d::Identity()};
  double mass{0.0};                                  ///< [kg]
  Eigen::Vector3d com{Eigen::Vector3d::Zero()};      ///< Centre of mass, body frame [m].
  Eigen::Matrix3d inertia{Eigen::Matrix3d::Zero()};  ///< About the COM, body axes [kg m²].
  /// The drive, on the motor side as the Robotics Toolbox gives it: rotor inertia Jm, gear ratio
  /// G (link angle = motor angle / G), viscous B and Coulomb friction Tc+ / Tc−. Reflected to the
  /// joint: G²Jm on M's diagonal, G²B q̇ and |G|·Tc± as friction.
  double Jm{0.0}, G{1.0}, B{0.0}, Tc_pos{0.0}, Tc_neg{0.0};
  /// Inertia added to M's diagonal as it is, beside G²Jm (plant.armature, a URDF's
  /// <dynamics>-less drives) [kg m²].
  double armature{0.0};
  /// This body's frame relative to its parent's at joint angle q: before · Rot(axis, q) · after.
  Eigen::Isometry3d Pose(double q) const { return before * Eigen::AngleAxisd(q, axis) * after; }
  double q_min{-std::numeric_limits<double>::infinity()};
  double q_max{std::numeric_limits<double>::infinity()};
  double tau_max{std::numeric_limits<double>::infinity()};  ///< |τ| the actuator can give [N m].
  double qd_max{std::numeric_limits<double>::infinity()};   ///< |q̇| the drive allows [rad/s].
};

/// A serial arm: its revolute joints in order from the base, gravity in the base frame.
struct RobotDescription {
  std::string name;
  std::string source;  ///< The file it was read from (for messages).
  std::vector<RobotBody> bodies;
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};  ///< [m/s²], base frame.
  /// Where a payload sits: a point mass at this position in the last body's (the flange's)
  /// frame [m]. Its mass is an argument of the dynamics (`payload`), since it may vary in time.
  Eigen::Vector3d payload_com{Eigen::Vector3d::Zero()};
  /// The base's pose in the world (plant.base); gravity above is already in the base frame.
  Eigen::Isometry3d base{Eigen::Isometry3d::Identity()};
  /// The tool frame in the flange's (last body's) frame (plant.tool).
  Eigen::Isometry3d tool{Eigen::Isometry3d::Identity()};
  /// The links the chain starts and ends at (a URDF's; a DH table's are empty).
  std::string root_link, tip_link;
  /// What reading the file decided that the user should know (placeholder limits read as no
  /// limit, joints beyond the chain merged at their zero): warnings for the run.
  std::vector<std::string> notes;
};

/// A serial manipulator's rigid-body dynamics, M(q)q̈ + C(q, q̇)q̇ + g(q) + F(q̇) = τ, computed by
/// the recursive Newton–Euler algorithm and the composite-rigid-body algorithm in spatial
/// vectors (Featherstone, Rigid Body Dynamics Algorithms, 2008, ch. 5–6), on fixed-maximum-size
/// Eigen types: no function allocates. Immutable after construction, so many runs share one.
/// Tested equal to Orocos KDL's solvers over the same chain (RobotKdl) and against the Robotics
/// Toolbox's PUMA 560 figures.
class RobotModel {
 public:
  /// Validates the description: 1 to kMaxJoints joints, unit axes, masses >= 0, inertias
  /// symmetric positive semi-definite, G != 0, q_min < q_max, tau_max > 0, finite numbers
  /// (core::InputError naming the joint).
  explicit RobotModel(RobotDescription description);

  const RobotDescription& description() const { return d_; }
  int num_joints() const { return static_cast<int>(d_.bodies.size()); }

  /// M(q), with the rotors' reflected inertia G²Jm on the diagonal. Symmetric positive definite.
  /// Every function takes the payload's mass [kg] at the flange (description().payload_com), 0
  /// by default.
  MatN MassMatrix(const VecN& q, double payload = 0.0) const;
  /// The vector C(q, q̇)q̇ (Coriolis and centrifugal torques).
  VecN Coriolis(const VecN& q, const VecN& qd, double payload = 0.0) const;
  /// g(q): the torque that holds the arm still against gravity (the toolbox's gravload).
  VecN Gravity(const VecN& q, double payload = 0.0) const;
  /// F(q̇) = G²B q̇ + |G| Tc±·sgn(q̇) (Tc+ for q̇ > 0, Tc− for q̇ < 0, 0 at rest).
  VecN Friction(const VecN& qd) const;
  /// The same with a switching value c_i per joint in place of sgn(q̇_i) (the simulator's held
  /// sign, 0 while the joint sticks, or a smooth stand-in): G²B q̇ + |G|·Tc±·c, Tc+ for c >= 0.
  VecN Friction(const VecN& qd, const VecN& c) const;
  /// Inverse dynamics of the rigid chain and the rotors: M q̈ + C q̇ + g (no friction).
  VecN InverseDynamics(const VecN& q, const VecN& qd, const VecN& qdd, double payload = 0.0) const;
  /// q̈ = M⁻¹(τ − C q̇ − g − F(q̇)) (Cholesky of M).
  VecN ForwardDynamics(const VecN& q, const VecN& qd, const VecN& tau, double payload = 0.0) const;
  /// M(q) and the bias C(q, q̇)q̇ + g(q) at once, over one set of joint placements: what a
  /// forward-dynamics step needs (the same numbers as MassMatrix and InverseDynamics at q̈ = 0).
  void MassAndBias(const VecN& q, const VecN& qd, MatN* M, VecN* bias, double payload = 0.0) const;

  /// ½ q̇ᵀ M q̇ [J] and the potential energy −Σ m_i gᵀ c_i [J], whose gradient is g(q).
  double KineticEnergy(const VecN& q, const VecN& qd, double payload = 0.0) const;
  double PotentialEnergy(const VecN& q, double payload = 0.0) const;
  // Kinematics (src/plant/robot_kinematics.cpp), all in the base frame (description().base
  // places the base in the world) and allocation-free but for BodyPoses.

  /// Each body's frame in the base frame at q (forward kinematics); the last is the flange.
  std::vector<Eigen::Isometry3d> BodyPoses(const VecN& q) const;
  /// Body `link`'s frame (0-based; num_joints() − 1 is the flange) in the base frame at q.
  Eigen::Isometry3d LinkPose(const VecN& q, int link) const;
  /// The tool frame (the flange's · plant.tool) in the base frame at q.
  Eigen::Isometry3d ToolPose(const VecN& q) const;
  /// Where a Jacobian's rows are expressed: the base's axes or the tool frame's. Either way the
  /// velocity is the tool frame origin's and the angular velocity the tool's.
  enum class Axes { kBase, kTool };
  /// The tool frame's geometric Jacobian at q: rows 0–2 the linear velocity of the tool frame's
  /// origin, rows 3–5 the angular velocity (KDL's ChainJntToJacSolver convention); in the base's
  /// axes column i is [z_i × (p_tool − p_i); z_i] for revolute joint i with axis z_i through p_i.
  Jacobian6 Jacobian(const VecN& q, Axes axes = Axes::kBase) const;
  /// J̇(q, q̇) q̇ in the base's axes: the tool origin's acceleration and the tool's angular
  /// acceleration at q̈ = 0, so that [p̈; ω̇] = J q̈ + J̇ q̇ (KDL's ChainJntToJacDotSolver, hybrid).
  Eigen::Matrix<double, 6, 1> JacobianDotTimesQd(const VecN& q, const VecN& qd) const;
  /// J̇(q, q̇) itself, in the base's axes (JacobianDotTimesQd is J̇ q̇).
  Jacobian6 JacobianDot(const VecN& q, const VecN& qd) const;
  /// Yoshikawa's manipulability √det(J Jᵀ) of the base-axes Jacobian (√det(Jᵀ J) for fewer than
  /// six joints): the product of J's singular values, 0 at a singular pose. Mixed units (m and
  /// rad), as the Robotics Toolbox's maniplty gives it.
  double Manipulability(const VecN& q) const;

 private:
  /// Every joint's twist and body's inertia in one frame at q (defined in the source file).
  /// `still`: for an arm at rest (q̇ = q̈ = 0), whose RNEA needs no rotational inertia, which
  /// is left zero.
  struct Frames;
  void Place(const VecN& q, double payload, Frames* frames, bool still = false) const;
  /// τ = RNEA(q, q̇, q̈) with gravity scaled by `gravity` (0 or 1), rotor terms excluded.
  VecN Rnea(const VecN& q, const VecN& qd, const VecN& qdd, double gravity, double payload) const;
  VecN Rnea(const Frames& frames, const VecN& qd, const VecN& qdd, double gravity) const;
  /// M by the CRBA over the frames, rotors included.
  MatN Crba(const Frames& frames) const;

  RobotDescription d_;
  /// Per body, what does not depend on q, in the joint's frame J_i (the frame the joint turns,
  /// its axis taken to z; robot_model.cpp): J_i relative to J_{i−1} is (A, p) · Rz(q_i), and
  /// the body's inertia at J_i's origin (mass, first moment m c, rotational inertia about the
  /// origin).
  struct BodyConstants {
    Eigen::Matrix3d A;
    Eigen::Vector3d p;
    double m;
    Eigen::Vector3d h;
    Eigen::Matrix3d Io;
    /// The drive reflected to the joint: G²Jm, G²B, |G|·Tc+ and |G|·(−Tc−) (both >= 0).
    double armature, viscous, coulomb_pos, coulomb_neg;
  };
  std::vector<BodyConstants> k_;
  /// The payload per kilogram, added to the last body: first moment c and inertia about the
  /// joint frame's origin (c·c) I − c cᵀ (a point mass at description().payload_com, which is c
  /// in that frame).
  Eigen::Vector3d payload_h_{Eigen::Vector3d::Zero()};
  Eigen::Matrix3d payload_Io_{Eigen::Matrix3d::Zero()};
};

/// x = A⁻¹ b for a symmetric positive definite A of at most kMaxJoints rows, by an unblocked
/// Cholesky factorisation of A's lower triangle (NaN when A is not positive definite). Eigen's
/// LLT on a fixed-maximum-size matrix spent more in its blocking logic than in the arithmetic at
/// these sizes: a fifth of a Panda forward-dynamics call (docs/robots.md).
VecN SolveSpd(const MatN& A, VecN b);

}  // namespace smclab::plant
