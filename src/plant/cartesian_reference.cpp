// Cartesian references (docs/robots.md, "Cartesian references"): a path of the tool frame in
// the world, turned into a joint reference by inverse kinematics on a grid.
#include "smclab/plant/cartesian_reference.hpp"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "smclab/core/atomic_file.hpp"
#include "smclab/core/csv.hpp"
#include "smclab/core/error.hpp"
#include "smclab/core/format.hpp"
#include "smclab/plant/robot_model.hpp"

namespace smclab::plant {

namespace {

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;

}  // namespace

std::string CartesianPath::Where(double t) const {
  return "at t = " + core::FormatNumber("%.6g", t) + " s";
}

LinePath::LinePath(const Eigen::Isometry3d& start, const Eigen::Vector3d& to, double duration)
    : start_(start), delta_(to - start.translation()), T_(duration) {}

CartesianSample LinePath::Eval(double t) const {
  const TimeLaw s = QuinticTimeLaw(t / T_);
  CartesianSample c;
  c.pose = start_;
  c.pose.translation() += s.s * delta_;
  c.velocity.head<3>() = (s.ds / T_) * delta_;
  c.acceleration.head<3>() = (s.dds / (T_ * T_)) * delta_;
  return c;
}

CirclePath::CirclePath(const Eigen::Isometry3d& start, const Eigen::Vector3d& centre,
                       const Eigen::Vector3d& normal, double rate)
    : start_(start), centre_(centre), normal_(normal.normalized()), rate_(rate) {}

CartesianSample CirclePath::Eval(double t) const {
  const Vec3 r = Eigen::AngleAxisd(rate_ * t, normal_) * (start_.translation() - centre_);
  const Vec3 w = rate_ * normal_;
  CartesianSample c;
  c.pose = start_;
  c.pose.translation() = centre_ + r;
  c.velocity.head<3>() = w.cross(r);
  c.acceleration.head<3>() = w.cross(w.cross(r));
  return c;
}

WaypointPath::WaypointPath(std::vector<double> t, std::vector<Eigen::Isometry3d> poses,
                           std::string source)
    : t_(std::move(t)), poses_(std::move(poses)) {
  if (t_.size() < 2 || poses_.size() != t_.size()) {
    throw core::InputError("waypoints '" + source + "': needs at least 2 rows");
  }
  for (std::size_t k = 0; k < t_.size(); ++k) {
    if (!(t_[k] >= 0.0) || (k > 0 && !(t_[k] > t_[k - 1]))) {
      throw core::InputError("waypoints '" + source + "' row " + std::to_string(k + 1) +
                             ": t must be >= 0 and strictly increasing");
    }
  }
}

std::shared_ptr<const WaypointPath> WaypointPath::FromCsv(const std::string& path,
                                                          const Eigen::Isometry3d& start) {
  const std::string text = core::ReadTextFile(path, "waypoints");
  const bool turned = text.rfind("t,x,y,z,qw,qx,qy,qz", 0) == 0;
  std::vector<std::string> header{"t", "x", "y", "z"};
  if (turned) header.insert(header.end(), {"qw", "qx", "qy", "qz"});
  const core::NumericTable table = core::ParseNumericCsv(text, path, header);
  std::vector<double> t;
  std::vector<Eigen::Isometry3d> poses;
  for (std::size_t k = 0; k < table.rows.size(); ++k) {
    const std::vector<double>& row = table.rows[k];
    Eigen::Isometry3d T = start;
    T.translation() = Vec3(row[1], row[2], row[3]);
    if (turned) {
      const Eigen::Quaterniond q(row[4], row[5], row[6], row[7]);
      if (!(std::abs(q.norm() - 1.0) < 1e-6)) {
        throw core::InputError("waypoints '" + path + "' row " + std::to_string(k + 1) +
                               ": the quaternion qw,qx,qy,qz must have norm 1 (has " +
                               core::FormatNumber("%.6g", q.norm()) + ")");
      }
      T.linear() = q.normalized().toRotationMatrix();
    }
    t.push_back(row[0]);
    poses.push_back(T);
  }
  return std::make_shared<WaypointPath>(std::move(t), std::move(poses), path);
}

CartesianSample WaypointPath::Eval(double t) const {
  CartesianSample c;
  if (t <= t_.front() || t >= t_.back()) {
    c.pose = t <= t_.front() ? poses_.front() : poses_.back();
    return c;
  }
  const auto k =
      static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
  const double h = t_[k + 1] - t_[k];
  const TimeLaw s = QuinticTimeLaw((t - t_[k]) / h);
  const Eigen::Isometry3d& a = poses_[k];
  const Eigen::Isometry3d& b = poses_[k + 1];
  const Vec3 dp = b.translation() - a.translation();
  const Vec3 turn = PoseError(b, a).tail<3>();  // log(R_b R_aᵀ), world axes
  c.pose.translation() = a.translation() + s.s * dp;
  const double angle = turn.norm();
  c.pose.linear() = angle > 0.0
                        ? Eigen::Matrix3d(Eigen::AngleAxisd(s.s * angle, turn / angle) * a.linear())
                        : a.linear();
  c.velocity << (s.ds / h) * dp, (s.ds / h) * turn;
  c.acceleration << (s.dds / (h * h)) * dp, (s.dds / (h * h)) * turn;
  return c;
}

std::string WaypointPath::Where(double t) const {
  const std::string at = "at t = " + core::FormatNumber("%.6g", t) + " s";
  for (std::size_t k = 0; k < t_.size(); ++k) {
    if (std::abs(t - t_[k]) < 1e-12) return at + " (waypoint " + std::to_string(k + 1) + ")";
  }
  if (t < t_.front()) return at + " (before waypoint 1)";
  if (t > t_.back()) return at + " (after waypoint " + std::to_string(t_.size()) + ")";
  const auto k = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin());
  return at + " (between waypoints " + std::to_string(k) + " and " + std::to_string(k + 1) + ")";
}

namespace {

using TaskJ = TaskJacobian;
using TaskV = TaskVector;

TaskJ Rows(const Jacobian6& J, int m) { return J.topRows(m); }

/// q̈ = d/dt (J⁺ ẋ) = J⁺(ẍ − J̇ q̇) + (I − J⁺J) J̇ᵀ (J Jᵀ)⁻¹ ẋ, the derivative of the pseudo-inverse
/// of a J of full row rank (its second term, in J's null space, is 0 for m = n).
VecN Acceleration(const RobotModel& model, const VecN& q, const VecN& qd, const TaskJ& J,
                  const TaskV& xd, const TaskV& xdd) {
  const int m = static_cast<int>(J.rows());
  const TaskJ Jd = Rows(model.JacobianDot(q, qd), m);
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6> JJt = J * J.transpose();
  const VecN row = MinimumNormSolve(J, xdd - Jd * qd);
  const VecN y = Jd.transpose() * JJt.ldlt().solve(xd);
  return row + y - MinimumNormSolve(J, J * y);
}

/// Levenberg–Marquardt from q towards `target` (base frame), each step clamped to the limits.
/// Returns the residual's norm at the end.
double Solve(const RobotModel& model, const Eigen::Isometry3d& target, int m, const VecN& q_min,
             const VecN& q_max, double tolerance, VecN* q) {
  double lambda = 1e-6;
  TaskV e = PoseError(target, model.ToolPose(*q)).head(m);
  for (int it = 0; it < 200 && e.norm() > tolerance; ++it) {
    const TaskJ J = Rows(model.Jacobian(*q), m);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6> A = J * J.transpose();
    A.diagonal().array() += lambda * lambda;
    const VecN step = J.transpose() * A.ldlt().solve(e);
    const VecN trial = (*q + step).cwiseMax(q_min).cwiseMin(q_max);
    const TaskV e_trial = PoseError(target, model.ToolPose(trial)).head(m);
    if (e_trial.norm() < e.norm()) {
      *q = trial;
      e = e_trial;
      lambda = std::max(lambda * 0.1, 1e-9);
    } else {
      lambda *= 10.0;
      if (lambda > 1e6) break;  // no step reduces the residual: out of reach or at a limit
    }
  }
  return e.norm();
}

}  // namespace

IkSolution InverseKinematics(const RobotModel& model, const Eigen::Isometry3d& target,
                             const VecN& q0, const VecN& q_min, const VecN& q_max, bool orientation,
                             double tolerance) {
  IkSolution out;
  out.q = q0.cwiseMax(q_min).cwiseMin(q_max);
  out.residual = Solve(model, model.description().base.inverse() * target, orientation ? 6 : 3,
                       q_min, q_max, tolerance, &out.q);
  return out;
}

std::shared_ptr<const Reference> CartesianReference(const RobotModel& model,
                                                    const CartesianPath& path, const VecN& q0,
                                                    const VecN& q_min, const VecN& q_max,
                                                    const InverseKinematicsOptions& opt) {
  const int n = model.num_joints();
  const int m = opt.orientation ? 6 : 3;
  if (n < m) {
    throw core::InputError("a Cartesian reference " +
                           std::string(opt.orientation ? "of the tool's pose needs 6 joints"
                                                       : "of the tool's position needs 3 joints") +
                           ", the arm has " + std::to_string(n));
  }
  const Eigen::Isometry3d base_inv = model.description().base.inverse();
  const Eigen::Matrix3d Rb = base_inv.linear();  // world axes to the base's
  const auto rows = static_cast<std::size_t>(std::ceil(opt.t_final / opt.dt)) + 3;
  std::vector<double> t(rows);
  std::vector<VecN> q(rows), v(rows), a(rows);
  VecN qk = q0;
  for (std::size_t k = 0; k < rows; ++k) {
    t[k] = static_cast<double>(k) * opt.dt;
    const CartesianSample c = path.Eval(t[k]);
    if (k > 0) {  // the start from the last point's motion: the rates then agree with q's steps
      qk = (qk + opt.dt * v[k - 1] + (0.5 * opt.dt * opt.dt) * a[k - 1])
               .cwiseMax(q_min)
               .cwiseMin(q_max);
    }
    const double residual = Solve(model, base_inv * c.pose, m, q_min, q_max, opt.tolerance, &qk);
    if (!(residual <= opt.tolerance)) {
      throw core::InputError("the tool's pose " + path.Where(t[k]) + " is not reached: residual " +
                             core::FormatNumber("%.3g", residual) +
                             " (m and rad) within the joint limits (out of reach, or past a "
                             "limit)");
    }
    const TaskJ J = Rows(model.Jacobian(qk), m);
    const double smallest = Eigen::JacobiSVD<TaskJ>(J).singularValues().minCoeff();
    if (!(smallest >= opt.min_singular)) {
      throw core::InputError("the path passes a singular pose " + path.Where(t[k]) +
                             ": J's smallest singular value is " +
                             core::FormatNumber("%.3g", smallest));
    }
    Vec6 vel, acc;
    vel << Rb * c.velocity.head<3>(), Rb * c.velocity.tail<3>();
    acc << Rb * c.acceleration.head<3>(), Rb * c.acceleration.tail<3>();
    q[k] = qk;
    v[k] = MinimumNormSolve(J, vel.head(m));
    a[k] = Acceleration(model, qk, v[k], J, vel.head(m), acc.head(m));
  }
  return std::make_shared<TableReference>(std::move(t), std::move(q), std::move(v), std::move(a),
                                          "cartesian");
}

}  // namespace smclab::plant
