// A serial arm's kinematics: the poses of its bodies and of the tool frame, the tool frame's
// geometric Jacobian, J̇q̇ and the manipulability (docs/design.md §9, docs/robots.md), on the
// fixed-maximum-size types like the dynamics. Tested against Orocos KDL's solvers and against
// differences of the pose (tests/plant/kinematics_test.cpp).
#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <array>
#include <cmath>
#include <string>

#include "smclab/core/error.hpp"
#include "smclab/plant/robot_model.hpp"

namespace smclab::plant {

namespace {

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;

/// Every joint's axis z_i and a point p_i on it, in the base frame at q, and the tool's origin.
struct JointLines {
  std::array<Vec3, kMaxJoints> z, p;
  Eigen::Isometry3d tool;
};

JointLines JointAxes(const RobotDescription& d, const VecN& q) {
  JointLines a;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < d.bodies.size(); ++i) {
    const RobotBody& b = d.bodies[i];
    const Eigen::Isometry3d at = T * b.before;  // the frame the joint turns in
    a.z[i] = at.linear() * b.axis;
    a.p[i] = at.translation();
    T = T * b.Pose(q[static_cast<Eigen::Index>(i)]);
  }
  a.tool = T * d.tool;
  return a;
}

}  // namespace

Vec6 PoseError(const Eigen::Isometry3d& target, const Eigen::Isometry3d& current) {
  const Eigen::AngleAxisd turn(target.linear() * current.linear().transpose());
  Vec6 e;
  e << target.translation() - current.translation(), turn.axis() * turn.angle();
  return e;
}

VecN MinimumNormSolve(const TaskJacobian& J, const TaskVector& y) {
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6> JJt = J * J.transpose();
  return J.transpose() * JJt.ldlt().solve(y);
}

std::vector<Eigen::Isometry3d> RobotModel::BodyPoses(const VecN& q) const {
  std::vector<Eigen::Isometry3d> out;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < num_joints(); ++i) {
    T = T * d_.bodies[static_cast<std::size_t>(i)].Pose(q[i]);
    out.push_back(T);
  }
  return out;
}

Eigen::Isometry3d RobotModel::LinkPose(const VecN& q, int link) const {
  if (link < 0 || link >= num_joints()) {
    throw core::InputError("link " + std::to_string(link) +
                           " is not one of the arm's bodies 0 to " +
                           std::to_string(num_joints() - 1));
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i <= link; ++i) T = T * d_.bodies[static_cast<std::size_t>(i)].Pose(q[i]);
  return T;
}

Eigen::Isometry3d RobotModel::ToolPose(const VecN& q) const {
  return LinkPose(q, num_joints() - 1) * d_.tool;
}

Jacobian6 RobotModel::Jacobian(const VecN& q, Axes axes) const {
  const int n = num_joints();
  const JointLines a = JointAxes(d_, q);
  const Vec3 tip = a.tool.translation();
  Jacobian6 J(6, n);
  for (int i = 0; i < n; ++i) {
    const Vec3& zi = a.z[static_cast<std::size_t>(i)];
    J.block<3, 1>(0, i) = zi.cross(tip - a.p[static_cast<std::size_t>(i)]);
    J.block<3, 1>(3, i) = zi;
  }
  if (axes == Axes::kTool) {
    const Eigen::Matrix3d Rt = a.tool.linear().transpose();
    J.topRows<3>() = Rt * J.topRows<3>();
    J.bottomRows<3>() = Rt * J.bottomRows<3>();
  }
  return J;
}

// d/dt of column i, [z_i × (p_t − p_i); z_i], with the axis turning at the angular velocity of
// the bodies before it, ż_i = ω_{<i} × z_i, and the points moving as ṗ = ω × p − Σ q̇_j z_j × p_j
// (the velocity of a point fixed in body i − 1, or in the tool for p_t).
Jacobian6 RobotModel::JacobianDot(const VecN& q, const VecN& qd) const {
  const int n = num_joints();
  const JointLines a = JointAxes(d_, q);
  std::array<Vec3, kMaxJoints> zdot, pdot;
  Vec3 w = Vec3::Zero(), m = Vec3::Zero();  // Σ q̇_j z_j and Σ q̇_j z_j × p_j over j < i
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    zdot[k] = w.cross(a.z[k]);
    pdot[k] = w.cross(a.p[k]) - m;
    w += qd[i] * a.z[k];
    m += qd[i] * a.z[k].cross(a.p[k]);
  }
  const Vec3 tip = a.tool.translation();
  const Vec3 tipdot = w.cross(tip) - m;
  Jacobian6 Jd(6, n);
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    Jd.block<3, 1>(0, i) = zdot[k].cross(tip - a.p[k]) + a.z[k].cross(tipdot - pdot[k]);
    Jd.block<3, 1>(3, i) = zdot[k];
  }
  return Jd;
}

Vec6 RobotModel::JacobianDotTimesQd(const VecN& q, const VecN& qd) const {
  return JacobianDot(q, qd) * qd;
}

// As the product of J's singular values rather than √det(J Jᵀ): the same number, but accurate
// near a singular pose (the determinant's round-off would leave √1e-18 = 1e-9 there).
double RobotModel::Manipulability(const VecN& q) const {
  const Eigen::JacobiSVD<Jacobian6> svd(Jacobian(q));
  return svd.singularValues().prod();
}

}  // namespace smclab::plant
