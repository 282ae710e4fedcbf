// The task-space outputs of an arm from a model file: the tool's pose at q and at q_d in the
// trajectory and timeseries.csv, and the position and orientation metrics over the window.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "smclab/exp/run.hpp"
#include "smclab/metrics/metrics.hpp"
#include "smclab/plant/robot_file.hpp"
#include "smclab/plant/robot_model.hpp"
#include "smclab/sim/trajectory.hpp"

namespace smclab::sim {
namespace {

Eigen::Vector3d At(const double* r) { return Eigen::Vector3d(r[0], r[1], r[2]); }
Eigen::Quaterniond Quat(const double* r) { return Eigen::Quaterniond(r[3], r[4], r[5], r[6]); }

// A PUMA run: each row's task columns are the model's tool pose (placed by plant.base) at that
// row's q and q_d, the quaternions unit and continuous, and the metrics what the rows give.
TEST(TaskSpace, ThePumaRunRecordsTheToolPoseAtQAndQd) {
  const exp::RunSetup setup = exp::BuildRun(
      exp::ResolveConfig("nnbsmc", {"data/scenarios/puma560.ini", "data/gains/puma560/nnbsmc.ini"},
                         {"sim.T=3", "metrics.window_start=1", "plant.base=0.1,0.2,0.3,0,0,0.5"}));
  const exp::RunResult r = exp::Execute(setup);
  ASSERT_TRUE(r.sim.summary.ok) << r.sim.summary.message;
  const Trajectory& tr = r.sim.trajectory;
  ASSERT_TRUE(tr.has_task());
  const plant::RobotModel& m = *setup.scenario.arm->model();
  double max_p = 0.0, max_o = 0.0;
  for (std::size_t k = 0; k < tr.size(); ++k) {
    const double* row = tr.task_row(k);
    const Eigen::Isometry3d T = m.description().base * m.ToolPose(tr.q[k]);
    const Eigen::Isometry3d Td = m.description().base * m.ToolPose(tr.q_ref[k]);
    ASSERT_LT((At(row) - T.translation()).norm(), 1e-15);
    ASSERT_LT((At(row + 7) - Td.translation()).norm(), 1e-15);
    ASSERT_LT((Quat(row).toRotationMatrix() - T.linear()).norm(), 1e-14);
    ASSERT_LT((Quat(row + 7).toRotationMatrix() - Td.linear()).norm(), 1e-14);
    ASSERT_NEAR(Quat(row).norm(), 1.0, 1e-15);
    if (k > 0) {  // the sign nearer the previous row's
      ASSERT_GE(Quat(row).coeffs().dot(Quat(tr.task_row(k - 1)).coeffs()), 0.0);
      ASSERT_GE(Quat(row + 7).coeffs().dot(Quat(tr.task_row(k - 1) + 7).coeffs()), 0.0);
    }
    if (tr.t[k] >= 1.0 - 1e-12) {
      max_p = std::max(max_p, (T.translation() - Td.translation()).norm());
      max_o = std::max(max_o, Eigen::AngleAxisd(Td.linear().transpose() * T.linear()).angle());
    }
  }
  ASSERT_TRUE(r.metrics.has_task);
  EXPECT_NEAR(r.metrics.task.position_max, max_p, 1e-15);
  EXPECT_NEAR(r.metrics.task.orientation_max, max_o, 1e-9);
  EXPECT_LE(r.metrics.task.position_rms, r.metrics.task.position_max);
  EXPECT_GT(r.metrics.task.position_rms, 0.0);
  // timeseries.csv carries them, named, after the weights
  const std::string header = tr.CsvHeader();
  EXPECT_NE(header.find(",W6,px,py,pz,ow,ox,oy,oz,pxd,pyd,pzd,owd,oxd,oyd,ozd\n"),
            std::string::npos);
  // the paper's arm has no tool: neither columns nor task metrics
  const exp::RunResult paper =
      exp::Execute(exp::BuildRun(exp::ResolveConfig("nnbsmc", {}, {"sim.T=0.5"})));
  EXPECT_FALSE(paper.sim.trajectory.has_task());
  EXPECT_FALSE(paper.metrics.has_task);
  EXPECT_EQ(paper.sim.trajectory.CsvHeader().find("px"), std::string::npos);
}

// One joint δ behind its reference, the others on it: the tool is turned by exactly δ about
// that joint's axis, and its origin is where the pose at q puts it.
TEST(TaskSpace, OneJointBehindByDeltaTurnsTheToolByDelta) {
  const plant::RobotModel m(plant::ReadRobotFile("data/robots/panda.ini"));
  Trajectory tr;
  tr.Reset(7, false, false);
  constexpr double delta = 0.01;
  VecN q(7);
  q << 0.1, -0.4, 0.2, -2.0, 0.3, 1.6, 0.7;
  VecN qd = q;
  qd[3] += delta;
  for (int k = 0; k < 5; ++k) {
    tr.t.push_back(0.5 * k);
    tr.q.push_back(q);
    tr.q_ref.push_back(qd);
    for (JointSeries* v : {&tr.qd, &tr.qd_ref, &tr.tau, &tr.s, &tr.tau_d, &tr.w_norm})
      v->push_back(VecN::Zero(7));
  }
  AddTaskSpace(m, &tr);
  metrics::MetricsOptions opt;
  opt.window_start = 0.0;
  const metrics::Metrics met = metrics::ComputeMetrics(tr, opt);
  EXPECT_NEAR(met.task.orientation_max, delta, 1e-13);
  EXPECT_NEAR(met.task.orientation_rms, delta, 1e-13);
  const double dp = (m.ToolPose(qd).translation() - m.ToolPose(q).translation()).norm();
  EXPECT_NEAR(met.task.position_max, dp, 1e-15);
  EXPECT_NEAR(met.task.position_rms, dp, 1e-15);
  // to first order, |J_v column 4| δ
  const double first_order = m.Jacobian(q).block<3, 1>(0, 3).norm() * delta;
  EXPECT_NEAR(dp, first_order, 1e-4 * delta);
}

}  // namespace
}  // namespace smclab::sim
