// Cartesian references: the joint reference that inverse kinematics makes of a tool path has
// the path as its forward kinematics, and derivatives consistent with the path's, between the
// grid points too; a path the arm cannot follow is refused before the run, saying where.
#include "smclab/plant/cartesian_reference.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>

#include "smclab/core/config.hpp"
#include "smclab/core/error.hpp"
#include "smclab/exp/run.hpp"
#include "smclab/plant/robot_file.hpp"
#include "smclab/plant/robot_model.hpp"

namespace smclab::plant {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;

/// Checks q_d(t) against the path at points off the grid: the pose, the twist J q̇_d and its rate
/// J q̈_d + J̇ q̇_d, and q̇_d, q̈_d against differences of the reference itself.
void ExpectFollows(const RobotModel& m, const Reference& ref, const CartesianPath& path, double T,
                   bool orientation) {
  const int rows = orientation ? 6 : 3;
  for (double t = 0.0013; t < T; t += 0.0371) {
    const RefSample r = ref.Eval(t);
    const CartesianSample c = path.Eval(t);
    const Eigen::Isometry3d T_q = m.description().base * m.ToolPose(r.q);
    ASSERT_LT((T_q.translation() - c.pose.translation()).norm(), 1e-8) << "t = " << t;
    if (orientation) {
      ASSERT_LT(Eigen::AngleAxisd(T_q.linear() * c.pose.linear().transpose()).angle(), 1e-8);
    }
    // the model's twists are in the base's axes, the path's in the world's
    const Eigen::Matrix3d Rw = m.description().base.linear();
    Vec6 v = m.Jacobian(r.q) * Eigen::VectorXd(r.qd);
    Vec6 a = m.Jacobian(r.q) * Eigen::VectorXd(r.qdd) + m.JacobianDotTimesQd(r.q, r.qd);
    v << Rw * v.head<3>(), Rw * v.tail<3>();
    a << Rw * a.head<3>(), Rw * a.tail<3>();
    ASSERT_LT((v - c.velocity).head(rows).norm(), 1e-6) << "t = " << t;
    ASSERT_LT((a - c.acceleration).head(rows).norm(), 1e-4) << "t = " << t;
    constexpr double h = 1e-5;
    const RefSample up = ref.Eval(t + h), down = ref.Eval(t - h);
    ASSERT_LT((r.qd - (up.q - down.q) / (2 * h)).norm(), 1e-6) << "t = " << t;
    ASSERT_LT((r.qdd - (up.qd - down.qd) / (2 * h)).norm(), 1e-4) << "t = " << t;
  }
}

VecN Q(std::initializer_list<double> v) {
  VecN q(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) q[i++] = x;
  return q;
}

TEST(CartesianReference, ALineOnThePumaIsFollowedBetweenTheGridPoints) {
  const RobotModel m(ReadRobotFile("data/robots/puma560.ini"));
  const VecN q0 = Q({0, 0.5, -1, 0, 0.5, 0});
  const LinePath line(m.ToolPose(q0), Eigen::Vector3d(0.5, -0.1, 0.4), 2.0);
  InverseKinematicsOptions opt;
  opt.t_final = 3.0;
  const RobotDescription& d = m.description();
  VecN lo(6), hi(6);
  for (int i = 0; i < 6; ++i) lo[i] = d.bodies[i].q_min, hi[i] = d.bodies[i].q_max;
  const auto ref = CartesianReference(m, line, q0, lo, hi, opt);
  EXPECT_LT((ref->Eval(0.0).q - q0).norm(), 1e-12);  // it starts where the arm is
  ExpectFollows(m, *ref, line, 3.0, true);
  EXPECT_LT((m.ToolPose(ref->Eval(2.5).q).translation() - Eigen::Vector3d(0.5, -0.1, 0.4)).norm(),
            1e-9);
}

// The Panda is redundant (7 joints, 6 rows): the minimum-norm rates, still the path's.
TEST(CartesianReference, ACircleOnTheRedundantPandaWithItsBasePlaced) {
  RobotDescription d = ReadRobotFile("data/robots/panda.ini");
  d.base = Eigen::Translation3d(0.2, -0.1, 0.5) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  const RobotModel m(d);
  const VecN q0 = Q({0, -0.3, 0, -2.2, 0, 2.0, 0.8});
  const Eigen::Isometry3d start = d.base * m.ToolPose(q0);
  const CirclePath circle(start, start.translation() + Eigen::Vector3d(0.1, 0, 0),
                          Eigen::Vector3d(0, 0.3, 1), 1.0);
  InverseKinematicsOptions opt;
  opt.t_final = 6.5;  // a whole turn and more
  VecN lo(7), hi(7);
  for (int i = 0; i < 7; ++i) lo[i] = d.bodies[i].q_min, hi[i] = d.bodies[i].q_max;
  const auto ref = CartesianReference(m, circle, q0, lo, hi, opt);
  ExpectFollows(m, *ref, circle, 6.5, true);
  for (double t = 0.0; t < 6.5; t += 0.01) {
    const VecN q = ref->Eval(t).q;
    for (int i = 0; i < 7; ++i) ASSERT_TRUE(q[i] >= lo[i] && q[i] <= hi[i]) << t;
  }
}

// Waypoints with turns between them; the position alone on a three-joint arm.
TEST(CartesianReference, WaypointsAndThePositionAlone) {
  const RobotModel m(ReadRobotFile("data/robots/ur5e.ini"));
  const VecN q0 = Q({0, -1.2, 1.4, -1.8, -1.57, 0});
  const Eigen::Isometry3d T0 = m.ToolPose(q0);
  Eigen::Isometry3d T1 = T0, T2 = T0;
  T1.translation() += Eigen::Vector3d(0.05, 0.1, -0.05);
  T1.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 1, 0).normalized()) * T0.linear();
  T2.translation() += Eigen::Vector3d(-0.05, 0.15, 0.05);
  const WaypointPath path({0.5, 1.5, 2.5}, {T0, T1, T2}, "test");
  InverseKinematicsOptions opt;
  opt.t_final = 3.0;
  const VecN lo = VecN::Constant(6, -6.28), hi = VecN::Constant(6, 6.28);
  const auto ref = CartesianReference(m, path, q0, lo, hi, opt);
  ExpectFollows(m, *ref, path, 3.0, true);
  EXPECT_LT((m.ToolPose(ref->Eval(1.5).q).matrix() - T1.matrix()).norm(), 1e-9);
  EXPECT_EQ(path.Where(1.0), "at t = 1 s (between waypoints 1 and 2)");
  EXPECT_EQ(path.Where(2.5), "at t = 2.5 s (waypoint 3)");

  RobotDescription three = m.description();
  three.bodies.resize(3);
  const RobotModel m3(three);
  const VecN q3 = Q({0.3, -1.0, 1.2});
  const LinePath line(m3.ToolPose(q3), m3.ToolPose(q3).translation() + Eigen::Vector3d(0, 0.1, 0),
                      1.0);
  opt.orientation = false;
  const VecN lo3 = VecN::Constant(3, -6.28), hi3 = VecN::Constant(3, 6.28);
  ExpectFollows(m3, *CartesianReference(m3, line, q3, lo3, hi3, opt), line, 1.5, false);
  opt.orientation = true;
  EXPECT_THROW(CartesianReference(m3, line, q3, lo3, hi3, opt), core::InputError);
}

std::string ErrorOf(const std::vector<std::string>& sets) {
  try {
    exp::BuildRun(exp::ResolveConfig(
        "nnbsmc", {"data/scenarios/puma560.ini", "data/gains/puma560/nnbsmc.ini"}, sets));
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}

// Out of reach and through a singular pose: refused when the run is built, naming the key,
// where on the path and by how much.
TEST(CartesianReference, APathTheArmCannotFollowIsRefusedSayingWhere) {
  const std::string far = ErrorOf({"ref.kind=cartesian", "ref.to=1.5,0,0.4", "sim.T=3"});
  EXPECT_NE(far.find("'ref.to' = '1.5,0,0.4'"), std::string::npos) << far;
  EXPECT_NE(far.find("is not reached: residual"), std::string::npos) << far;
  EXPECT_NE(far.find("at t = "), std::string::npos) << far;
  // q5 = 0: joints 4 and 6 aligned where the path starts
  const std::string singular =
      ErrorOf({"ref.kind=cartesian", "ref.to=0.5,-0.1,0.4", "plant.q0=0,0.5,-1,0,0,0", "sim.T=3"});
  EXPECT_NE(singular.find("passes a singular pose at t = 0 s"), std::string::npos) << singular;
  const std::string paper = [] {
    try {
      exp::BuildRun(exp::ResolveConfig("nnbsmc", {}, {"ref.kind=cartesian"}));
    } catch (const core::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  EXPECT_NE(paper.find("needs an arm from a model file"), std::string::npos) << paper;
  const std::string bad = ErrorOf({"ref.kind=cartesian", "ref.path=spiral"});
  EXPECT_NE(bad.find("must be one of line, circle, waypoints"), std::string::npos) << bad;
}

// The committed pick-and-place: the Panda's flange through its waypoints under the tuned NN-SMC,
// to a fraction of a millimetre (0.16 mm RMS when this was written), every waypoint reached.
TEST(CartesianReference, ThePandasPickAndPlaceIsTracked) {
  const exp::RunSetup setup = exp::BuildRun(exp::ResolveConfig(
      "nnbsmc", {"data/scenarios/panda_pick_place.ini", "data/gains/panda/nnbsmc.ini"}, {}));
  const exp::RunResult r = exp::Execute(setup);
  ASSERT_TRUE(r.sim.summary.ok) << r.sim.summary.message;
  ASSERT_TRUE(r.metrics.has_task);
  EXPECT_LT(r.metrics.task.position_rms, 5e-4);
  EXPECT_LT(r.metrics.task.orientation_rms, 2e-3);
  const RobotModel& m = *setup.scenario.arm->model();
  for (const double t : {4.5, 11.5}) {  // the pick and the place, at rest
    const VecN qd = setup.scenario.reference->Eval(t).q;
    EXPECT_LT(std::abs(m.ToolPose(qd).translation().z() - 0.42), 1e-9) << t;
  }
}

// A line and a circle on the Panda (its scenario: payload steps, disturbance, 1 kHz sampled,
// torque limits): the joint reference's forward kinematics is the path to 1e-9 m, and NN-SMC
// (the tuned gains) and the task-space law (its hand gains) keep the tool within 1 mm RMS after
// 2 s.
TEST(CartesianReference, ALineAndACircleOnThePandaAreTrackedByBothLaws) {
  const std::vector<std::vector<std::string>> paths = {
      {"ref.path=line", "ref.to=0.45,0.25,0.45", "ref.duration=4"},
      {"ref.path=circle", "ref.circle_centre=0.46442,0.1,0.700388", "ref.circle_rate=0.8"}};
  for (const std::vector<std::string>& path : paths) {
    std::vector<std::string> sets = path;
    sets.insert(sets.end(), {"ref.kind=cartesian", "sim.T=10"});
    for (const char* law : {"nnbsmc", "task-smc"}) {
      std::vector<std::string> files = {"data/scenarios/panda.ini"};
      if (std::string(law) == "nnbsmc") files.push_back("data/gains/panda/nnbsmc.ini");
      const exp::RunSetup setup = exp::BuildRun(exp::ResolveConfig(law, files, sets));
      const RobotModel& m = *setup.scenario.arm->model();
      const auto& ref = *setup.scenario.reference;
      const Eigen::Isometry3d start = m.ToolPose(setup.scenario.q0);
      for (double t = 0.0007; t < 10.0; t += 0.0113) {  // off the inverse kinematics' grid
        const Eigen::Vector3d p = m.ToolPose(ref.Eval(t).q).translation();
        Eigen::Vector3d want;
        if (path[0] == "ref.path=line") {
          const double tau = std::min(t / 4.0, 1.0);
          const double s = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
          want =
              start.translation() + s * (Eigen::Vector3d(0.45, 0.25, 0.45) - start.translation());
        } else {
          const Eigen::Vector3d c(0.46442, 0.1, 0.700388);
          want =
              c + Eigen::AngleAxisd(0.8 * t, Eigen::Vector3d::UnitZ()) * (start.translation() - c);
        }
        ASSERT_LT((p - want).norm(), 1e-9) << path[0] << " t = " << t;
      }
      const exp::RunResult r = exp::Execute(setup);
      ASSERT_TRUE(r.sim.summary.ok) << law << " " << path[0] << ": " << r.sim.summary.message;
      EXPECT_LT(r.metrics.task.position_rms, 1e-3) << law << " " << path[0];
    }
  }
}

}  // namespace
}  // namespace smclab::plant
