// The tool frame's pose and geometric Jacobian (RobotModel::ToolPose, ::Jacobian) against Orocos
// KDL's solvers and against differences of the pose itself, on every committed arm and a random
// 12-joint chain.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <random>

#include "smclab/plant/robot_file.hpp"
#include "smclab/plant/robot_kdl.hpp"
#include "smclab/plant/robot_model.hpp"

namespace smclab::plant {
namespace {

std::vector<RobotDescription> Arms() {
  std::vector<RobotDescription> arms = {
      ReadRobotFile("data/robots/puma560.ini"), ReadRobotFile("data/robots/panda.ini"),
      ReadRobotFile("data/robots/ur5e.ini"),
      ReadRobotFile("data/robots/gen3.urdf", {"end_effector_link", {}}), SyntheticChain(12, 3)};
  // A tool off the flange, turned: the pose and the Jacobian's reference point move with it.
  RobotDescription tooled = arms[1];
  tooled.tool = Eigen::Translation3d(0.02, -0.01, 0.1) *
                Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized());
  arms.push_back(tooled);
  return arms;
}

VecN RandomQ(int n, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  VecN q(n);
  for (int i = 0; i < n; ++i) q[i] = u(*rng);
  return q;
}

TEST(Kinematics, ToolPoseAndJacobianAreKdls) {
  std::mt19937 rng(3);
  for (const RobotDescription& d : Arms()) {
    const RobotModel m(d);
    const RobotKdl kdl(d);
    for (int k = 0; k < 20; ++k) {
      const VecN q = RandomQ(m.num_joints(), &rng);
      const Eigen::Isometry3d T = m.ToolPose(q), Tk = kdl.ToolPose(q);
      EXPECT_LT((T.matrix() - Tk.matrix()).cwiseAbs().maxCoeff(), 1e-12) << d.source;
      EXPECT_LT((Eigen::MatrixXd(m.Jacobian(q)) - kdl.Jacobian(q)).cwiseAbs().maxCoeff(), 1e-12)
          << d.source;
    }
  }
}

// Column i of J is the tool's twist for q̇ = e_i: the linear rows are ∂p/∂q_i, the angular rows
// the axis of R(q + h e_i) R(q − h e_i)ᵀ over 2h (central differences, h = 1e-6).
TEST(Kinematics, TheJacobianIsTheDerivativeOfThePose) {
  std::mt19937 rng(5);
  for (const RobotDescription& d : Arms()) {
    const RobotModel m(d);
    const int n = m.num_joints();
    for (int k = 0; k < 10; ++k) {
      const VecN q = RandomQ(n, &rng);
      const Jacobian6 J = m.Jacobian(q);
      constexpr double h = 1e-6;
      for (int i = 0; i < n; ++i) {
        VecN up = q, down = q;
        up[i] += h;
        down[i] -= h;
        const Eigen::Isometry3d Tu = m.ToolPose(up), Td = m.ToolPose(down);
        const Eigen::Vector3d v = (Tu.translation() - Td.translation()) / (2 * h);
        const Eigen::AngleAxisd turn(Tu.linear() * Td.linear().transpose());
        const Eigen::Vector3d w = turn.axis() * turn.angle() / (2 * h);
        EXPECT_LT((J.block<3, 1>(0, i) - v).norm(), 1e-8) << d.source << " joint " << i + 1;
        EXPECT_LT((J.block<3, 1>(3, i) - w).norm(), 1e-8) << d.source << " joint " << i + 1;
      }
    }
  }
}

// The PUMA 560 against the Robotics Toolbox's published forward kinematics (mdl_puma560, no
// base offset): p560.fkine(qz) has its origin at (0.4521, -0.1500, 0.4318) m and the base's
// axes (the twists alpha sum to zero); p560.fkine(qr), qr = (0, pi/2, -pi/2, 0, 0, 0), at (0.0203,
// -0.1500, 0.8636) m, the arm straight up. The exact figures are sums of the DH lengths a2 =
// 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318.
TEST(Kinematics, ThePumaAtTheToolboxsPoses) {
  const RobotModel m(ReadRobotFile("data/robots/puma560.ini"));
  VecN q = VecN::Zero(6);
  const Eigen::Isometry3d Tz = m.ToolPose(q);
  EXPECT_LT((Tz.translation() - Eigen::Vector3d(0.4318 + 0.0203, -0.15005, 0.4318)).norm(), 1e-12);
  EXPECT_LT((Tz.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  q[1] = M_PI / 2;
  q[2] = -M_PI / 2;
  const Eigen::Vector3d p = m.ToolPose(q).translation();
  EXPECT_LT((p - Eigen::Vector3d(0.0203, -0.15005, 0.4318 + 0.4318)).norm(), 1e-12);
  // p560.jacob0(qr) as the toolbox prints it (Corke, Robotics, Vision and Control, §8.1), each
  // entry a sum of DH lengths: joints 4 and 6 aligned, so J has rank 5 there.
  Eigen::Matrix<double, 6, 6> J0;
  J0 << 0.15005, -0.8636, -0.4318, 0, 0, 0,  //
      0.0203, 0, 0, 0, 0, 0,                 //
      0, 0.0203, 0.0203, 0, 0, 0,            //
      0, 0, 0, 0, 0, 0,                      //
      0, -1, -1, 0, -1, 0,                   //
      1, 0, 0, 1, 0, 1;
  EXPECT_LT((Eigen::MatrixXd(m.Jacobian(q)) - J0).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(m.Manipulability(q), 1e-12);
}

// J̇q̇ is KDL's (hybrid representation), and J̇ the derivative of J along q̇ (central
// differences).
TEST(Kinematics, JacobianDotTimesQdIsKdlsAndTheDerivativeOfJ) {
  std::mt19937 rng(7);
  for (const RobotDescription& d : Arms()) {
    const RobotModel m(d);
    const RobotKdl kdl(d);
    const int n = m.num_joints();
    for (int k = 0; k < 10; ++k) {
      const VecN q = RandomQ(n, &rng), qd = RandomQ(n, &rng);
      const Eigen::Matrix<double, 6, 1> a = m.JacobianDotTimesQd(q, qd);
      EXPECT_LT((a - kdl.JacobianDotTimesQd(q, qd)).cwiseAbs().maxCoeff(), 1e-12) << d.source;
      constexpr double h = 1e-6;
      const VecN up = q + h * qd, down = q - h * qd;
      const Eigen::Matrix<double, 6, 1> fd =
          (m.Jacobian(up) - m.Jacobian(down)) * Eigen::VectorXd(qd) / (2 * h);
      EXPECT_LT((a - fd).cwiseAbs().maxCoeff(), 1e-7) << d.source;
      const Eigen::MatrixXd Jd = (m.Jacobian(up) - m.Jacobian(down)) / (2 * h);
      EXPECT_LT((Eigen::MatrixXd(m.JacobianDot(q, qd)) - Jd).cwiseAbs().maxCoeff(), 1e-7);
    }
  }
}

// In the tool's axes: the same twist, turned by the tool's rotation (ω and v both read there).
TEST(Kinematics, TheToolAxesJacobianIsTheBaseOneTurned) {
  std::mt19937 rng(11);
  for (const RobotDescription& d : Arms()) {
    const RobotModel m(d);
    const VecN q = RandomQ(m.num_joints(), &rng);
    const Eigen::Matrix3d R = m.ToolPose(q).linear();
    const Jacobian6 Jb = m.Jacobian(q), Jt = m.Jacobian(q, RobotModel::Axes::kTool);
    EXPECT_LT((R * Jt.topRows<3>() - Jb.topRows<3>()).cwiseAbs().maxCoeff(), 1e-13) << d.source;
    EXPECT_LT((R * Jt.bottomRows<3>() - Jb.bottomRows<3>()).cwiseAbs().maxCoeff(), 1e-13);
  }
}

// Manipulability is the product of J's singular values. On the PUMA 560, an arm with a
// spherical wrist, |det J| factors into the wrist's |s5|, the wrist centre's distance from axis
// 1 in the arm's plane, |a2 c2 + a3 c23 − d4 s23|, and the arm-plane determinant of links 2 and
// 3, a2 |d4 c3 + a3 s3| (the signs are this DH table's: q3 = atan2(−d4, a3) stretches the arm
// out); so it is 0 with the wrist straight (q5 = 0) and at the elbow's and shoulder's
// singular poses.
TEST(Kinematics, ManipulabilityIsThePumasClosedForm) {
  const RobotModel m(ReadRobotFile("data/robots/puma560.ini"));
  constexpr double a2 = 0.4318, a3 = 0.0203, d4 = 0.4318;
  std::mt19937 rng(13);
  for (int k = 0; k < 20; ++k) {
    const VecN q = RandomQ(6, &rng);
    const double c2 = std::cos(q[1]), c3 = std::cos(q[2]), s3 = std::sin(q[2]);
    const double c23 = std::cos(q[1] + q[2]), s23 = std::sin(q[1] + q[2]);
    const double closed = a2 * std::abs(d4 * c3 + a3 * s3) *
                          std::abs(a2 * c2 + a3 * c23 - d4 * s23) * std::abs(std::sin(q[4]));
    EXPECT_NEAR(m.Manipulability(q), closed, 1e-12);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(m.Jacobian(q)));
    EXPECT_NEAR(m.Manipulability(q), svd.singularValues().prod(), 1e-12);
  }
  EXPECT_LT(m.Manipulability(VecN::Zero(6)), 1e-12);  // q5 = 0: axes 4 and 6 align
  VecN elbow = VecN::Constant(6, 0.5);
  elbow[2] = std::atan2(-d4, a3);  // the elbow stretched out
  EXPECT_LT(m.Manipulability(elbow), 1e-12);
  // A three-joint arm (the UR5e's first three): fewer joints than twist rows.
  RobotDescription three = ReadRobotFile("data/robots/ur5e.ini");
  three.bodies.resize(3);
  const RobotModel m3(three);
  const VecN q3 = RandomQ(3, &rng);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd3(Eigen::MatrixXd(m3.Jacobian(q3)));
  EXPECT_NEAR(m3.Manipulability(q3), svd3.singularValues().prod(), 1e-12);
  EXPECT_GT(m3.Manipulability(q3), 1e-3);
}

}  // namespace
}  // namespace smclab::plant
