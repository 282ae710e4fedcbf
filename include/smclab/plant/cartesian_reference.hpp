#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "smclab/core/types.hpp"
#include "smclab/plant/reference.hpp"

namespace smclab::plant {

class RobotModel;

/// The tool frame's desired motion at one instant, in the world frame: its pose, its twist
/// [v; ω] (the origin's velocity, the angular velocity) and the rate of that twist [p̈; ω̇].
struct CartesianSample {
  Eigen::Isometry3d pose{Eigen::Isometry3d::Identity()};
  Eigen::Matrix<double, 6, 1> velocity{Eigen::Matrix<double, 6, 1>::Zero()};
  Eigen::Matrix<double, 6, 1> acceleration{Eigen::Matrix<double, 6, 1>::Zero()};
};

/// A path of the tool frame in time (docs/robots.md, "Cartesian references"). Immutable.
class CartesianPath {
 public:
  virtual ~CartesianPath() = default;
  virtual CartesianSample Eval(double t) const = 0;
  /// Where on the path t is, for messages ("at t = 1.2 s", "between waypoints 2 and 3").
  virtual std::string Where(double t) const;
};

/// A straight line from `start` to the position `to` over [0, duration] with the quintic time
/// law s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ (at rest at both ends), the orientation held; then held at `to`.
class LinePath final : public CartesianPath {
 public:
  LinePath(const Eigen::Isometry3d& start, const Eigen::Vector3d& to, double duration);
  CartesianSample Eval(double t) const override;

 private:
  Eigen::Isometry3d start_;
  Eigen::Vector3d delta_;
  double T_;
};

/// A circle through the start's position about the axis through `centre` along the unit
/// `normal`, at `rate` rad/s (right-handed about the normal) from t = 0, the orientation held.
class CirclePath final : public CartesianPath {
 public:
  CirclePath(const Eigen::Isometry3d& start, const Eigen::Vector3d& centre,
             const Eigen::Vector3d& normal, double rate);
  CartesianSample Eval(double t) const override;

 private:
  Eigen::Isometry3d start_;
  Eigen::Vector3d centre_, normal_;
  double rate_;
};

/// Poses at times: between waypoints k and k + 1 the position moves on the straight line and the
/// orientation turns about one fixed axis (the slerp), both with the quintic time law, at rest
/// at every waypoint; the first pose is held before its time, the last after.
class WaypointPath final : public CartesianPath {
 public:
  /// At least two waypoints with strictly increasing times >= 0 (core::InputError naming
  /// `source` and the row).
  WaypointPath(std::vector<double> t, std::vector<Eigen::Isometry3d> poses, std::string source);
  /// A CSV with the header t,x,y,z (the orientation then is `start`'s) or t,x,y,z,qw,qx,qy,qz.
  static std::shared_ptr<const WaypointPath> FromCsv(const std::string& path,
                                                     const Eigen::Isometry3d& start);
  CartesianSample Eval(double t) const override;
  std::string Where(double t) const override;

 private:
  std::vector<double> t_;
  std::vector<Eigen::Isometry3d> poses_;
};

/// How the path becomes a joint reference (CartesianReference).
struct InverseKinematicsOptions {
  double dt{0.005};           ///< The grid the inverse kinematics is solved on [s].
  double t_final{20.0};       ///< The grid covers [0, t_final] [s].
  bool orientation{true};     ///< Track the orientation too (6 rows); else the position (3).
  double tolerance{1e-10};    ///< Largest residual accepted [m, rad].
  double min_singular{1e-4};  ///< Smallest singular value of J accepted on the path.
};

/// One inverse-kinematics solve: joint angles whose tool pose (world frame, description().base
/// placing the base) is `target` — or whose tool position is, without `orientation` — by
/// Levenberg–Marquardt from q0 within [q_min, q_max]; `residual` is what is left [m, rad].
struct IkSolution {
  VecN q;
  double residual{0.0};
};
IkSolution InverseKinematics(const RobotModel& model, const Eigen::Isometry3d& target,
                             const VecN& q0, const VecN& q_min, const VecN& q_max,
                             bool orientation = true, double tolerance = 1e-12);

/// The joint reference whose forward kinematics is `path`: the inverse kinematics solved by
/// damped least squares (Levenberg–Marquardt) on a grid, each point warm-started from the one
/// before (the first from q0), within the joint limits [q_min, q_max]; q̇_d = J⁺ ẋ_d and q̈_d =
/// J⁺(ẍ_d − J̇ q̇_d) at each grid point, and between them the quintic Hermite interpolant of
/// (q, q̇, q̈), so q_d is C² and a pure function of t. A pose that is not reached to
/// `tolerance` (out of reach, or only past a limit) or a point where J's smallest singular value
/// is below `min_singular` is a core::InputError naming where on the path and the residual.
std::shared_ptr<const Reference> CartesianReference(const RobotModel& model,
                                                    const CartesianPath& path, const VecN& q0,
                                                    const VecN& q_min, const VecN& q_max,
                                                    const InverseKinematicsOptions& options);

}  // namespace smclab::plant
