// n-joint arms: the committed models against the Robotics Toolbox's published figures, the
// in-house recursions against Orocos KDL, the properties every model must have, and the files.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "smclab/core/error.hpp"
#include "smclab/plant/robot_file.hpp"
#include "smclab/plant/robot_kdl.hpp"
#include "smclab/plant/robot_model.hpp"
#include "test_files.hpp"

namespace smclab::plant {
namespace {

namespace fs = std::filesystem;

VecN Vec(std::initializer_list<double> v) {
  VecN out(static_cast<Eigen::Index>(v.size()));
  int i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

VecN Random(int n, std::mt19937* rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  VecN v(n);
  for (int i = 0; i < n; ++i) v[i] = u(*rng);
  return v;
}

RobotModel Puma() { return RobotModel(ReadRobotFile("data/robots/puma560.ini")); }
RobotModel Panda() { return RobotModel(ReadRobotFile("data/robots/panda.ini")); }

RobotDescription Synthetic(int n, unsigned seed) { return SyntheticChain(n, seed); }

// A chain as a URDF can give it: every joint placed by a general `before` and turning about a
// tilted axis (one about −z, where the rotation to z is a half turn), a payload off the axis.
RobotDescription Tilted(int n, unsigned seed) {
  RobotDescription d = SyntheticChain(n, seed);
  std::mt19937 rng(seed + 100);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < d.bodies.size(); ++i) {
    RobotBody& b = d.bodies[i];
    b.before = Eigen::Translation3d(0.1 * u(rng), 0.1 * u(rng), 0.2 * u(rng)) *
               Eigen::AngleAxisd(2.0 * u(rng), Eigen::Vector3d(u(rng), u(rng), 1.0).normalized());
    b.axis = i == 1 ? Eigen::Vector3d(0.0, 0.0, -1.0)
                    : Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
  }
  d.source = "tilted(" + std::to_string(n) + ")";
  d.payload_com = Eigen::Vector3d(0.05, -0.02, 0.1);
  return d;
}

// Robotics Toolbox (mdl_puma560): p560.gravload(qz) = [0 37.4837 0.2489 0 0 0] and
// p560.gravload(qn) = [0 31.6399 6.0351 0 0.0283 0] N·m, printed to four decimals.
TEST(Robot, PumaGravityIsTheToolboxs) {
  const RobotModel puma = Puma();
  ASSERT_EQ(puma.num_joints(), 6);
  const VecN gz = puma.Gravity(VecN::Zero(6));
  const VecN gn = puma.Gravity(Vec({0, M_PI / 4, M_PI, 0, M_PI / 4, 0}));
  const VecN want_z = Vec({0, 37.4837, 0.2489, 0, 0, 0});
  const VecN want_n = Vec({0, 31.6399, 6.0351, 0, 0.0283, 0});
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(gz[i], want_z[i], 5e-5) << "qz, joint " << i + 1;
    EXPECT_NEAR(gn[i], want_n[i], 5e-5) << "qn, joint " << i + 1;
  }
}

// p560.inertia(qz), to four decimals: the rigid links and the rotors' G²Jm on the diagonal.
TEST(Robot, PumaInertiaIsTheToolboxs) {
  Eigen::Matrix<double, 6, 6> want;
  want << 3.9611, -0.1627, -0.1389, 0.0016, -0.0004, 0.0, -0.1627, 4.4566, 0.3727, 0.0, 0.0019, 0.0,
      -0.1389, 0.3727, 0.9387, 0.0, 0.0019, 0.0, 0.0016, 0.0, 0.0, 0.1924, 0.0, 0.0, -0.0004,
      0.0019, 0.0019, 0.0, 0.1713, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.1941;
  const MatN M = Puma().MassMatrix(VecN::Zero(6));
  EXPECT_LT((M - want).cwiseAbs().maxCoeff(), 5e-5) << M;
}

// The in-house RNEA/CRBA equal KDL's solvers over the same chain (rotor inertia as KDL's joint
// inertia; no friction, which KDL does not model), for the committed arms and a 12-joint chain,
// at random states.
TEST(Robot, TheRecursionsEqualKdl) {
  std::vector<RobotDescription> arms = {ReadRobotFile("data/robots/puma560.ini"),
                                        ReadRobotFile("data/robots/panda.ini"),
                                        ReadRobotFile("data/robots/ur5e.ini"),
                                        ReadRobotFile("data/robots/gen3.urdf"),
                                        Synthetic(12, 3),
                                        Tilted(7, 4)};
  std::mt19937 rng(11);
  for (RobotDescription& d : arms) {
    for (RobotBody& b : d.bodies) b.B = b.Tc_pos = b.Tc_neg = 0.0;
    const RobotModel model(d);
    const RobotKdl kdl(d);
    const int n = model.num_joints();
    ASSERT_EQ(kdl.num_joints(), n);
    for (int k = 0; k < 20; ++k) {
      const VecN q = Random(n, &rng, M_PI), qd = Random(n, &rng, 2.0), qdd = Random(n, &rng, 5.0),
                 tau = Random(n, &rng, 20.0);
      const MatN M = model.MassMatrix(q);
      const double scale = M.cwiseAbs().maxCoeff();
      EXPECT_LT((M - kdl.MassMatrix(q)).cwiseAbs().maxCoeff(), 1e-12 * scale) << d.source;
      EXPECT_LT((model.Coriolis(q, qd) - kdl.Coriolis(q, qd)).cwiseAbs().maxCoeff(), 1e-11)
          << d.source;
      EXPECT_LT((model.Gravity(q) - kdl.Gravity(q)).cwiseAbs().maxCoeff(), 1e-11) << d.source;
      EXPECT_LT((model.InverseDynamics(q, qd, qdd) - kdl.InverseDynamics(q, qd, qdd))
                    .cwiseAbs()
                    .maxCoeff(),
                1e-10)
          << d.source;
      const VecN a = model.ForwardDynamics(q, qd, tau), b = kdl.ForwardDynamics(q, qd, tau);
      EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-9 * std::max(1.0, b.cwiseAbs().maxCoeff()))
          << d.source;
      // Forward then inverse dynamics is the identity.
      EXPECT_LT((model.InverseDynamics(q, qd, a) + model.Friction(qd) - tau).cwiseAbs().maxCoeff(),
                1e-9)
          << d.source;
    }
  }
}

// SolveSpd, one instantiation per size: every size 1 to kMaxJoints against Eigen's LLT on a
// random SPD matrix, and a matrix that is not positive definite gives NaN, not a number.
TEST(Robot, SolveSpdSolvesEverySize) {
  std::mt19937 rng(5);
  for (int n = 1; n <= kMaxJoints; ++n) {
    MatN B(n, n);
    for (int i = 0; i < n; ++i) B.col(i) = Random(n, &rng, 1.0);
    const MatN A = B * B.transpose() + 0.1 * MatN::Identity(n, n);
    const VecN b = Random(n, &rng, 3.0);
    const VecN x = SolveSpd(A, b), ref = Eigen::LLT<MatN>(A).solve(b);
    EXPECT_LT((x - ref).cwiseAbs().maxCoeff(), 1e-10 * std::max(1.0, ref.cwiseAbs().maxCoeff()))
        << "n = " << n;
    MatN bad = A;
    bad(n - 1, n - 1) = -1.0;
    EXPECT_TRUE(SolveSpd(bad, b).hasNaN()) << "n = " << n;
  }
}

// Properties of any model: M symmetric positive definite; q̇ᵀ(Ṁ − 2C)q̇ = 0 (Ṁ − 2C skew);
// g the gradient of the potential energy.
TEST(Robot, PropertiesEveryModelHas) {
  std::mt19937 rng(5);
  for (const RobotModel& m :
       {Puma(), Panda(), RobotModel(Synthetic(12, 8)), RobotModel(Tilted(7, 5))}) {
    const int n = m.num_joints();
    for (int k = 0; k < 10; ++k) {
      const VecN q = Random(n, &rng, M_PI), qd = Random(n, &rng, 1.5);
      const MatN M = m.MassMatrix(q);
      EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-14 * M.cwiseAbs().maxCoeff());
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatN>(M).eigenvalues().minCoeff(), 0.0);
      const double h = 1e-6;
      const MatN Mdot = (m.MassMatrix(q + h * qd) - m.MassMatrix(q - h * qd)) / (2 * h);
      const double skew = qd.dot(Mdot * qd) - 2.0 * qd.dot(m.Coriolis(q, qd));
      EXPECT_LT(std::abs(skew), 1e-6 * std::max(1.0, qd.dot(Mdot * qd))) << "Mdot - 2C";
      for (int i = 0; i < n; ++i) {
        VecN e = VecN::Zero(n);
        e[i] = h;
        const double dU = (m.PotentialEnergy(q + e) - m.PotentialEnergy(q - e)) / (2 * h);
        EXPECT_NEAR(m.Gravity(q)[i], dU, 1e-6 * std::max(1.0, std::abs(dU)));
      }
    }
  }
}

// A payload m_p at c in the flange's frame is the same arm as one whose last body carries the
// point mass in its own inertia (the composite body: mass m + m_p, centre of mass the weighted
// one, inertia about it by the parallel-axis theorem); its potential's gradient is still g.
TEST(Robot, APayloadIsAPointMassAtTheFlange) {
  std::mt19937 rng(11);
  for (RobotDescription d :
       {ReadRobotFile("data/robots/puma560.ini"), Synthetic(7, 3), Tilted(6, 9)}) {
    const double mp = 2.5;
    const Eigen::Vector3d c(0.01, -0.02, 0.05);
    d.payload_com = c;
    const RobotModel with(d);
    RobotBody& last = d.bodies.back();
    const double m = last.mass + mp;
    const Eigen::Vector3d com = (last.mass * last.com + mp * c) / m;
    const auto point = [](double mass, const Eigen::Vector3d& r) -> Eigen::Matrix3d {
      return mass * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
    };
    last.inertia = last.inertia + point(last.mass, last.com - com) + point(mp, c - com);
    last.mass = m;
    last.com = com;
    d.payload_com.setZero();
    const RobotModel merged(d);
    const int n = with.num_joints();
    for (int k = 0; k < 5; ++k) {
      const VecN q = Random(n, &rng, M_PI), qd = Random(n, &rng, 1.5);
      const double scale = merged.MassMatrix(q).cwiseAbs().maxCoeff();
      EXPECT_LT((with.MassMatrix(q, mp) - merged.MassMatrix(q)).cwiseAbs().maxCoeff(),
                1e-12 * scale);
      EXPECT_LT((with.Gravity(q, mp) - merged.Gravity(q)).cwiseAbs().maxCoeff(), 1e-10);
      EXPECT_LT((with.Coriolis(q, qd, mp) - merged.Coriolis(q, qd)).cwiseAbs().maxCoeff(), 1e-10);
      EXPECT_GT((with.Gravity(q, mp) - with.Gravity(q)).norm(), 1e-3);  // it weighs something
      for (int i = 0; i < n; ++i) {
        VecN e = VecN::Zero(n);
        e[i] = 1e-6;
        const double dU =
            (with.PotentialEnergy(q + e, mp) - with.PotentialEnergy(q - e, mp)) / 2e-6;
        EXPECT_NEAR(with.Gravity(q, mp)[i], dU, 1e-6 * std::max(1.0, std::abs(dU)));
      }
    }
  }
}

// The unforced, frictionless arm keeps its energy: RK4 at 0.1 ms for 0.5 s from a moving pose.
TEST(Robot, TheUnforcedArmKeepsItsEnergy) {
  for (const char* file :
       {"data/robots/puma560.ini", "data/robots/panda.ini", "data/robots/gen3.urdf"}) {
    RobotDescription d = ReadRobotFile(file);
    for (RobotBody& b : d.bodies) b.B = b.Tc_pos = b.Tc_neg = 0.0;
    const RobotModel m(d);
    const int n = m.num_joints();
    VecN q = VecN::Constant(n, 0.3), qd = VecN::Constant(n, 0.5);
    const VecN zero = VecN::Zero(n);
    auto energy = [&] { return m.KineticEnergy(q, qd) + m.PotentialEnergy(q); };
    const double e0 = energy();
    const double dt = 1e-4;
    for (int k = 0; k < 5000; ++k) {
      const VecN k1q = qd, k1v = m.ForwardDynamics(q, qd, zero);
      const VecN k2q = qd + 0.5 * dt * k1v,
                 k2v = m.ForwardDynamics(q + 0.5 * dt * k1q, qd + 0.5 * dt * k1v, zero);
      const VecN k3q = qd + 0.5 * dt * k2v,
                 k3v = m.ForwardDynamics(q + 0.5 * dt * k2q, qd + 0.5 * dt * k2v, zero);
      const VecN k4q = qd + dt * k3v, k4v = m.ForwardDynamics(q + dt * k3q, qd + dt * k3v, zero);
      q += dt / 6.0 * (k1q + 2 * k2q + 2 * k3q + k4q);
      qd += dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
    EXPECT_GT((q - VecN::Constant(n, 0.3)).norm(), 0.05) << file << ": the arm moved";
    EXPECT_NEAR(energy(), e0, 1e-7 * std::max(1.0, std::abs(e0))) << file;
  }
}

/// The Panda's modified-DH rows as a URDF: joint origin Rx(α)·Trans(a, 0, d), axis z; optionally
/// a tool of mass m_t at (0, 0, 0.107) past joint 7, fixed, or on a continuous joint of its own.
std::string PandaUrdf(const RobotDescription& d, const std::string& tool_joint) {
  std::ostringstream u;
  u.precision(17);
  u << "<robot name=\"panda_test\">\n<link name=\"base\"/>\n";
  std::string parent = "base";
  for (std::size_t i = 0; i < d.bodies.size(); ++i) {
    const RobotBody& b = d.bodies[i];
    const Eigen::Isometry3d T = b.before * b.after;  // at q = 0
    const Eigen::Vector3d rpy = T.linear().eulerAngles(2, 1, 0).reverse();
    const std::string link = "link" + std::to_string(i + 1);
    const Eigen::Matrix3d& I = b.inertia;
    u << "<joint name=\"j" << i + 1 << "\" type=\"revolute\"><parent link=\"" << parent
      << "\"/><child link=\"" << link << "\"/><origin xyz=\"" << T.translation().x() << " "
      << T.translation().y() << " " << T.translation().z() << "\" rpy=\"" << rpy.x() << " "
      << rpy.y() << " " << rpy.z() << "\"/><axis xyz=\"0 0 1\"/><limit lower=\"" << b.q_min
      << "\" upper=\"" << b.q_max << "\" effort=\"" << b.tau_max << "\" velocity=\"2\"/></joint>\n"
      << "<link name=\"" << link << "\"><inertial><origin xyz=\"" << b.com.x() << " " << b.com.y()
      << " " << b.com.z() << "\"/><mass value=\"" << b.mass << "\"/><inertia ixx=\"" << I(0, 0)
      << "\" ixy=\"" << I(0, 1) << "\" ixz=\"" << I(0, 2) << "\" iyy=\"" << I(1, 1) << "\" iyz=\""
      << I(1, 2) << "\" izz=\"" << I(2, 2) << "\"/></inertial></link>\n";
    parent = link;
  }
  if (!tool_joint.empty()) {
    u << "<joint name=\"tool\" type=\"" << tool_joint << "\"><parent link=\"" << parent
      << "\"/><child link=\"tool\"/><origin xyz=\"0 0 0.107\" rpy=\"0 0 0.5\"/>"
      << "<axis xyz=\"0 0 1\"/></joint>\n<link name=\"tool\"><inertial><origin xyz=\"0.01 0 "
         "0.05\"/><mass value=\"0.73\"/><inertia ixx=\"0.002\" ixy=\"0\" ixz=\"0\" iyy=\"0.003\" "
         "iyz=\"0\" izz=\"0.004\"/></inertial></link>\n";
  }
  u << "</robot>\n";
  return u.str();
}

using smclab::testing::WriteTemp;

// A URDF of the same arm is the same model; a tool on a fixed joint is the same as the tool on a
// joint of its own held at 0 (the leading block of M, the leading entries of g).
TEST(Robot, AUrdfOfTheSameArmIsTheSameModel) {
  const RobotDescription dh = ReadRobotFile("data/robots/panda.ini");
  const RobotModel a(dh), b(ReadRobotFile(WriteTemp("smclab_panda.urdf", PandaUrdf(dh, ""))));
  ASSERT_EQ(b.num_joints(), 7);
  EXPECT_EQ(b.description().bodies[3].tau_max, 87.0);
  EXPECT_DOUBLE_EQ(b.description().bodies[5].q_max, 3.7525);
  std::mt19937 rng(2);
  const RobotModel fixed(ReadRobotFile(WriteTemp("smclab_fixed.urdf", PandaUrdf(dh, "fixed"))));
  const RobotModel moving(
      ReadRobotFile(WriteTemp("smclab_moving.urdf", PandaUrdf(dh, "continuous"))));
  ASSERT_EQ(fixed.num_joints(), 7);
  ASSERT_EQ(moving.num_joints(), 8);
  for (int k = 0; k < 5; ++k) {
    const VecN q = Random(7, &rng, 2.5), qd = Random(7, &rng, 1.0);
    EXPECT_LT((a.MassMatrix(q) - b.MassMatrix(q)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((a.Gravity(q) - b.Gravity(q)).cwiseAbs().maxCoeff(), 1e-11);
    EXPECT_LT((a.Coriolis(q, qd) - b.Coriolis(q, qd)).cwiseAbs().maxCoeff(), 1e-11);
    VecN q8 = VecN::Zero(8), qd8 = VecN::Zero(8);
    q8.head(7) = q;
    qd8.head(7) = qd;
    EXPECT_LT(
        (fixed.MassMatrix(q) - moving.MassMatrix(q8).topLeftCorner(7, 7)).cwiseAbs().maxCoeff(),
        1e-12);
    EXPECT_LT((fixed.Gravity(q) - moving.Gravity(q8).head(7)).cwiseAbs().maxCoeff(), 1e-11);
    EXPECT_LT((fixed.Coriolis(q, qd) - moving.Coriolis(q8, qd8).head(7)).cwiseAbs().maxCoeff(),
              1e-11);
    EXPECT_GT((fixed.Gravity(q) - a.Gravity(q)).cwiseAbs().maxCoeff(), 0.1) << "the tool weighs";
  }
}

std::string Refusal(const std::string& name, const std::string& text) {
  try {
    RobotModel m(ReadRobotFile(WriteTemp(name, text)));
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(Robot, BadModelFilesAreRefusedNamingTheKey) {
  const std::string head = "[robot]\nconvention = standard\n";
  const std::string row = "a = 0.3\nalpha = 0\nd = 0\nmass = 1\ninertia = 0.1, 0.1, 0.1, 0, 0, 0\n";
  EXPECT_NE(Refusal("r1.ini", head + "[joint1]\n" + row + "colour = red\n").find("'joint1.colour'"),
            std::string::npos);
  EXPECT_NE(Refusal("r2.ini", head + "[joint1]\nalpha = 0\nd = 0\n").find("'joint1.a'"),
            std::string::npos);
  EXPECT_NE(Refusal("r3.ini", head + "[joint1]\n" + row + "com = 0, 0\n").find("expected 3"),
            std::string::npos);
  EXPECT_NE(Refusal("r4.ini", head + "[joint1]\n" + row + "[joint3]\n" + row).find("[joint3]"),
            std::string::npos);
  EXPECT_NE(Refusal("r5.ini", "[robot]\nconvention = sideways\n").find("'robot.convention'"),
            std::string::npos);
  EXPECT_NE(Refusal("r6.ini", head + "[joint1]\n" + row + "G = 0\n").find("G must be"),
            std::string::npos);
  EXPECT_NE(Refusal("r7.ini", head + "[joint1]\na = 0.3\nalpha = 0\nd = 0\nmass = 1\n"
                                     "inertia = -1, 0.1, 0.1, 0, 0, 0\n")
                .find("principal moments must be >= 0"),
            std::string::npos);
  EXPECT_NE(Refusal("r8.ini", head + "[joint1]\na = 0.3\nalpha = 0\nd = 0\n")
                .find("not positive definite"),
            std::string::npos);
  const std::string urdf =
      "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"><inertial><mass value=\"1\"/>"
      "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"
      "<joint name=\"slide\" type=\"prismatic\"><parent link=\"a\"/><child link=\"b\"/>"
      "<axis xyz=\"1 0 0\"/><limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>"
      "</robot>";
  EXPECT_NE(Refusal("r9.urdf", urdf).find("joint 'slide' is not revolute"), std::string::npos);
  EXPECT_NE(Refusal("r10.urdf", "<robot><oops/></robot>").find("not a URDF"), std::string::npos);
}

}  // namespace
}  // namespace smclab::plant

namespace smclab::plant {
namespace {

// The Kinova Gen3 as written (data/robots/gen3.urdf) against the maker's published figures: at
// q = 0 the arm stands straight up and its reach, from the shoulder axis (joint 2) to the tool
// flange, is Kinova's 902 mm; the moving links weigh 6.49 kg (Kinova's 8.2 kg arm less its
// 1.697 kg base); the ranges and torque limits are the user guide's.
TEST(Robot, TheGen3HasItsPublishedReachMassAndLimits) {
  const RobotDescription d = ReadRobotFile("data/robots/gen3.urdf", {"end_effector_link", {}});
  const RobotModel m(d);
  ASSERT_EQ(m.num_joints(), 7);
  const VecN q0 = VecN::Zero(7);
  const std::vector<Eigen::Isometry3d> T = m.BodyPoses(q0);
  const Eigen::Vector3d flange = (T.back() * d.tool).translation();
  const Eigen::Vector3d shoulder = T[1].translation();
  EXPECT_NEAR(flange.z() - shoulder.z(), 0.902, 1e-3);  // the spec gives whole mm
  // Along the parallel axes of joints 2 and 4 at q = 0 the offsets of Kinova's DH table (d of
  // 11.8 and 12.8 mm, and the wrist's 2 x 0.175 mm) put the flange 24.95 mm off the base axis;
  // its z axis points up, out of the arm.
  EXPECT_NEAR(Eigen::Vector2d(flange.x(), flange.y()).norm(), 0.0249, 5e-4);
  EXPECT_NEAR((T.back() * d.tool).linear().col(2).z(), 1.0, 1e-9);
  double mass = 0.0;
  for (const RobotBody& b : d.bodies) mass += b.mass;
  EXPECT_NEAR(mass + 1.697, 8.2, 0.05);
  EXPECT_EQ(d.bodies[0].tau_max, 39.0);
  EXPECT_EQ(d.bodies[6].tau_max, 9.0);
  EXPECT_EQ(d.bodies[1].q_max, 2.41);
  EXPECT_EQ(d.bodies[3].q_min, -2.66);
  EXPECT_FALSE(std::isfinite(d.bodies[0].q_max));  // continuous
}

}  // namespace
}  // namespace smclab::plant
