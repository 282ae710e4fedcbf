// smclab robot: what a model file describes — its joints, limits, masses, and M(q), g(q), the
// tool pose and Jacobian at a pose. A face over exp::DescribeRobot: the options are
// exp::RobotRequestFields().
#include <cmath>
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "exit_for.hpp"
#include "request_args.hpp"
#include "smclab/exp/robot.hpp"

namespace smclab::cli {

namespace {

std::string Limit(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return std::isfinite(x) ? buf : "-";
}

/// The tool frame's pose, its Jacobian and the manipulability at the report's pose.
void DescribeKinematics(const exp::RobotReport& r) {
  const Eigen::Vector3d p = r.tool_pose.translation();
  const Eigen::Quaterniond e(r.tool_pose.linear());
  std::printf("tool frame in the base frame: position %.6f %.6f %.6f m, ", p.x(), p.y(), p.z());
  std::printf("quaternion (w x y z) %.6f %.6f %.6f %.6f\n", e.w(), e.x(), e.y(), e.z());
  std::printf("R =\n");
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) std::printf(" %10.6f", r.tool_pose.linear()(i, j));
    std::printf("\n");
  }
  std::printf("J(q), the tool frame's, base axes: rows vx vy vz [m/rad], wx wy wz [-]\n");
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < r.jacobian.cols(); ++j) std::printf(" %10.4f", r.jacobian(i, j));
    std::printf("\n");
  }
  std::printf("manipulability sqrt(det(J J^T)) %.6g%s\n", r.manipulability,
              r.manipulability < 1e-6 ? " (a singular pose)" : "");
}

void Describe(const exp::RobotReport& r) {
  const plant::RobotDescription& d = r.description;
  double total = 0.0;
  for (const auto& b : d.bodies) total += b.mass;
  std::printf("%s (%s): %d revolute joints, %.4g kg moving, gravity %g %g %g m/s^2\n",
              d.name.empty() ? "robot" : d.name.c_str(), d.source.c_str(), r.joints, total,
              d.gravity.x(), d.gravity.y(), d.gravity.z());
  if (!d.tip_link.empty()) {
    std::printf("chain: link '%s' to link '%s' (plant.tip names another end)\n",
                d.root_link.c_str(), d.tip_link.c_str());
  }
  std::printf("%-3s %-22s %10s %10s %10s %10s %9s %10s\n", "#", "joint", "q_min", "q_max", "qd_max",
              "tau_max", "mass", "armature");
  int k = 0;
  for (const auto& b : d.bodies) {
    std::printf("%-3d %-22s %10s %10s %10s %10s %9.4g %10.4g\n", ++k, b.name.c_str(),
                Limit(b.q_min).c_str(), Limit(b.q_max).c_str(), Limit(b.qd_max).c_str(),
                Limit(b.tau_max).c_str(), b.mass, b.G * b.G * b.Jm + b.armature);
  }
  if (!d.tip_link.empty() && d.bodies.size() > 1 && d.bodies.back().mass < 0.05 * total) {
    std::printf(
        "the last joint, %d '%s', moves %.4g kg (a gripper's joint? plant.tip or "
        "plant.lock end the arm before it)\n",
        k, d.bodies.back().name.c_str(), d.bodies.back().mass);
  }
  for (const std::string& note : d.notes)
    std::fprintf(stderr, "smclab robot: warning: %s\n", note.c_str());
  const MatN& M = r.mass_matrix;
  const VecN& g = r.gravity;
  std::printf("\nat q =");
  for (int i = 0; i < r.q.size(); ++i) std::printf(" %g", r.q[i]);
  std::printf(" rad:\nM(q) [kg m^2]\n");
  for (int i = 0; i < M.rows(); ++i) {
    for (int j = 0; j < M.cols(); ++j) std::printf(" %10.4f", M(i, j));
    std::printf("\n");
  }
  std::printf("g(q) [N m] (the torque that holds the arm still)\n");
  for (int i = 0; i < g.size(); ++i) std::printf(" %10.4f", g[i]);
  std::printf("\n");
  DescribeKinematics(r);
}

}  // namespace

int RobotCommand(int argc, char** argv) {
  const RequestArgs<exp::RobotRequest> args("robot", exp::RobotRequestFields(),
                                            {{"help,h", "show this help"}});
  try {
    const auto parsed = args.Parse(std::vector<std::string>(argv + 1, argv + argc));
    if (parsed.Has("help")) {
      std::cout << "usage: smclab robot --model FILE [--q q1,...,qn] [--set plant.tip=LINK ...]\n\n"
                << args.Help();
      return kExitOk;
    }
    Describe(exp::DescribeRobot(parsed.request));
  } catch (...) {
    return ExitForCurrentException("robot", args.infos());
  }
  return kExitOk;
}

}  // namespace smclab::cli
