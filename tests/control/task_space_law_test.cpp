// The task-space sliding-mode law (src/control/task_space_law.cpp): on its own model, without
// friction and payload, the tool's surface obeys the reaching law ṡ = −K_d s − K_s tanh(s/ε) at
// any state — on the PUMA and on the redundant Panda, whose null-space damping must not reach
// the tool; the paper's arm is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "smclab/core/error.hpp"
#include "smclab/exp/run.hpp"
#include "smclab/plant/robot_model.hpp"

namespace smclab::control {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;

void ExpectReachingLaw(const std::string& scenario, const std::vector<std::string>& sets) {
  std::vector<std::string> all = {"task-smc.Dn=5"};
  all.insert(all.end(), sets.begin(), sets.end());
  const exp::RunSetup setup = exp::BuildRun(exp::ResolveConfig("task-smc", {scenario}, all));
  const plant::RobotModel& model = *setup.scenario.arm->model();
  plant::RobotDescription d = model.description();
  for (plant::RobotBody& b : d.bodies) b.B = b.Tc_pos = b.Tc_neg = 0.0;  // the law's own model
  const plant::RobotModel frictionless(d);
  const int n = model.num_joints();
  const double Lambda = 60, Kd = 150, Ks = 2, eps = 0.01;  // the law's defaults
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int trial = 0; trial < 20; ++trial) {
    ControlInput in;
    in.t = 0.1 * trial;
    in.ref = setup.scenario.reference->Eval(in.t);
    in.q = in.ref.q;
    in.qdot = in.ref.qd;
    for (int i = 0; i < n; ++i) in.q[i] += u(rng), in.qdot[i] += u(rng);
    in.friction = VecN::Zero(n);
    in.robust_sign = VecN::Ones(n);
    ControlOutput out;
    setup.controller->Calc(in, {}, {}, &out);
    const VecN qdd = frictionless.ForwardDynamics(in.q, in.qdot, out.tau);
    // the surface and the reference acceleration, from the kinematics
    const Eigen::Isometry3d T = model.ToolPose(in.q), Td = model.ToolPose(in.ref.q);
    const Eigen::AngleAxisd turn(Td.linear() * T.linear().transpose());
    Vec6 e;
    e << Td.translation() - T.translation(), turn.axis() * turn.angle();
    const plant::Jacobian6 J = model.Jacobian(in.q), Jd = model.Jacobian(in.ref.q);
    const Vec6 ed = Jd * in.ref.qd - J * in.qdot;
    const Vec6 s = ed + Lambda * e;
    const Vec6 xdd_r =
        Jd * in.ref.qdd + model.JacobianDotTimesQd(in.ref.q, in.ref.qd) + Lambda * ed;
    const Vec6 xdd = J * qdd + model.JacobianDotTimesQd(in.q, in.qdot);
    Vec6 reach;
    for (int i = 0; i < 6; ++i) reach[i] = -Kd * s[i] - Ks * std::tanh(s[i] / eps);
    EXPECT_LT((xdd_r - xdd - reach).norm(), 1e-8 * (1.0 + reach.norm())) << scenario;
    EXPECT_TRUE(out.s.allFinite());
  }
}

TEST(TaskSpaceLaw, TheToolsSurfaceObeysTheReachingLaw) {
  ExpectReachingLaw("data/scenarios/puma560.ini", {});
  ExpectReachingLaw("data/scenarios/panda.ini", {});  // 7 joints: the null space damped
}

TEST(TaskSpaceLaw, ThePapersArmIsRefused) {
  try {
    exp::BuildRun(exp::ResolveConfig("task-smc", {}, {}));
    FAIL() << "the paper's arm was accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("needs an arm from a model file"), std::string::npos);
  }
}

}  // namespace
}  // namespace smclab::control
