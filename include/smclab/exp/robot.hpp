#pragma once

#include <string>
#include <vector>

#include "smclab/core/fields.hpp"
#include "smclab/core/types.hpp"
#include "smclab/plant/robot_model.hpp"

namespace smclab::exp {

/// What a robot model file describes, at a pose (docs/robots.md): `smclab robot`'s options,
/// its fields listed once in RobotRequestFields().
struct RobotRequest {
  std::string model;      ///< A DH table (.ini) or a URDF (.urdf).
  std::vector<double> q;  ///< Joint angles [rad]; empty = all 0.
  /// key=value for the model's keys (plant.tip, plant.lock, plant.gravity, plant.base,
  /// plant.tool, plant.armature, payload.com), as a run reads them.
  std::vector<std::string> set;
};
const core::FieldList<RobotRequest>& RobotRequestFields();

/// The model's description (joints, limits, masses) and M(q), g(q), the tool pose and Jacobian
/// at the pose.
struct RobotReport {
  plant::RobotDescription description;
  int joints{0};
  VecN q;
  MatN mass_matrix;
  VecN gravity;                 ///< The torque that holds the arm still [N m].
  Eigen::Isometry3d tool_pose;  ///< The tool frame in the base frame.
  plant::Jacobian6 jacobian;    ///< The tool frame's, base axes, [v; ω].
  double manipulability{0.0};   ///< √det(J Jᵀ).
};

/// A model file read with the model's keys (`set`: key=value of plant.tip, plant.lock,
/// plant.gravity, plant.base, plant.tool, plant.armature, payload.com; another key is a
/// core::FieldError of "set"), as a run reads them: what `smclab robot` and smclab.robot() read.
plant::RobotDescription ModelDescription(const std::string& model,
                                         const std::vector<std::string>& set);

/// Reads the model (ConfigError/InputError naming the key) and evaluates it at request.q
/// (core::FieldError when it has not one angle per joint).
RobotReport DescribeRobot(const RobotRequest& request);

}  // namespace smclab::exp
