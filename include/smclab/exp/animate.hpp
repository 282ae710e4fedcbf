#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "smclab/core/fields.hpp"
#include "smclab/core/progress.hpp"
#include "smclab/core/types.hpp"
#include "smclab/plant/manipulator.hpp"

namespace smclab::exp {

/// `smclab animate`: a run folder (timeseries.csv and metrics.json of `smclab simulate`) drawn
/// as the arm moving (docs/animate.md). Its fields are listed once in AnimateRequestFields().
struct AnimateRequest {
  std::string run;   ///< The run's folder.
  std::string out;   ///< arm.html (a self-contained three.js page), arm.gif or arm.mp4.
  double fps{25.0};  ///< Frames per second of the run's time (1 to 120).
};
const core::FieldList<AnimateRequest>& AnimateRequestFields();

/// The arm as a stick figure at one pose, in the world frame [m]: the base, then for each joint
/// where it turns and where its body's frame is, then the tool frame's origin (2n + 2 points).
/// Joint j is points[1 + 2j], turning about axes[j] (unit, world).
struct ArmSkeleton {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> axes;
  static int JointPoint(int joint) { return 1 + 2 * joint; }
};
/// The skeleton of `arm` at q, from the model's kinematics (a model file's arm: its base pose,
/// each body's `before` · Rot(axis, q) · `after`, its tool frame), or for the paper's planar arm
/// its two links a1, a2 in the world's x–z plane (q measured from the x axis, z up, as its
/// gravity term takes them). Throws InputError for an arm that is neither.
ArmSkeleton Skeleton(const plant::Manipulator& arm, const VecN& q);

/// What Animate wrote.
struct AnimateReport {
  std::string written;  ///< The output file.
  int frames{0};
  double duration{0.0};  ///< The run's time shown [s].
};

/// Reads the run (its config, from metrics.json, rebuilds the arm; timeseries.csv gives q, q_d
/// and τ), samples it at request.fps and writes request.out: the page, with three.js and the
/// frames inside it, or a GIF/MP4 drawn by matplotlib (experiments/animate_arm.py). Every path
/// is checked before any work (core::OutputSet); throws FieldError/InputError/ConfigError for
/// bad input, WriteError when the output cannot be written.
AnimateReport Animate(const AnimateRequest& request, const core::StudyHooks& hooks = {});

}  // namespace smclab::exp
