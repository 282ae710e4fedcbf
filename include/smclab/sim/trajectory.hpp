#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "smclab/core/atomic_file.hpp"
#include "smclab/core/types.hpp"
#include "smclab/plant/arm_params.hpp"

namespace smclab::plant {
class RobotModel;
}

namespace smclab::sim {

/// The task-space columns of a trajectory, in their order: the tool frame's position [m] and
/// orientation as a unit quaternion (w, x, y, z) in the world frame at q, then the same at q_d
/// (suffix d, as qd is q_d).
inline constexpr std::array<const char*, 14> kTaskColumns{
    "px", "py", "pz", "ow", "ox", "oy", "oz", "pxd", "pyd", "pzd", "owd", "oxd", "oyd", "ozd"};

/// A per-joint quantity on the output grid: row k holds its n values, stored row-major in one
/// block (rows × n), so a run of any arm costs n doubles per row and quantity.
class JointSeries {
 public:
  using Row = Eigen::Map<const Eigen::VectorXd>;
  explicit JointSeries(int joints = 2) : n_(joints) {}
  int joints() const { return n_; }
  /// Empties the series and sets its width.
  void Reset(int joints) {
    n_ = joints;
    data_.clear();
  }
  std::size_t size() const { return data_.size() / static_cast<std::size_t>(n_); }
  bool empty() const { return data_.empty(); }
  void reserve(std::size_t rows) { data_.reserve(rows * static_cast<std::size_t>(n_)); }
  /// Appends a row of n values (throws std::invalid_argument for another size).
  void push_back(const Eigen::Ref<const Eigen::VectorXd>& v);
  Row operator[](std::size_t k) const { return Row(data_.data() + k * Width(), n_); }
  Row back() const { return (*this)[size() - 1]; }
  /// The rows × n block, row-major (for views without a copy).
  const std::vector<double>& data() const { return data_; }
  bool operator==(const JointSeries& o) const { return n_ == o.n_ && data_ == o.data_; }

  /// Rows in order, for range-for.
  class Iterator {
   public:
    Iterator(const JointSeries* s, std::size_t k) : s_(s), k_(k) {}
    Row operator*() const { return (*s_)[k_]; }
    Iterator& operator++() {
      ++k_;
      return *this;
    }
    bool operator!=(const Iterator& o) const { return k_ != o.k_; }

   private:
    const JointSeries* s_;
    std::size_t k_;
  };
  Iterator begin() const { return {this, 0}; }
  Iterator end() const { return {this, size()}; }

 private:
  std::size_t Width() const { return static_cast<std::size_t>(n_); }
  int n_;
  std::vector<double> data_;
};

/// The closed loop sampled on the uniform output grid t_k = k·dt_out, independent of the
/// integrator's internal steps (so metrics don't depend on the solver).
struct Trajectory {
  std::vector<double> t;
  JointSeries q, qd;          ///< q, q̇
  JointSeries q_ref, qd_ref;  ///< q_d, q̇_d
  JointSeries tau, s, tau_d;  ///< τ, s, τ_d
  /// m1(t), m2(t) (the paper's arm) or m_p(t) (a model file's arm with a payload); else empty.
  std::vector<plant::Masses> m;
  JointSeries w_norm;  ///< Controller::CalcStateNorm: ‖Ŵ(:, j)‖ per joint (0 without a network)
  /// The tool's pose at q and at q_d, kTaskColumns.size() values per row in that order, for an
  /// arm from a model file (AddTaskSpace); empty for the paper's arm.
  std::vector<double> task;
  bool has_task() const { return !task.empty(); }
  /// Row k's task-space values (has_task()).
  const double* task_row(std::size_t k) const { return task.data() + k * kTaskColumns.size(); }

  int joints() const { return q.joints(); }
  std::size_t size() const { return t.size(); }
  /// Which masses the trajectory records: none, the paper's m1, m2, or a payload m_p.
  enum class MassColumns { kNone, kLinks, kPayload };
  /// Empties every column and sets the width n and the mass columns: the paper's link masses, a
  /// payload, or neither.
  void Reset(int joints, bool link_masses, bool payload);
  void Reserve(std::size_t n);
  /// The bytes one output row takes in memory for `joints` joints (time, eight per-joint
  /// series, the masses, the task-space columns when `task`).
  static double RowBytes(int joints, bool task = false) {
    const std::size_t doubles =
        1 + 8 * static_cast<std::size_t>(joints) + (task ? kTaskColumns.size() : 0);
    return static_cast<double>(sizeof(double) * doubles + sizeof(plant::Masses));
  }
  bool has_masses() const { return masses_ == MassColumns::kLinks; }
  bool has_payload() const { return masses_ == MassColumns::kPayload; }
  VecN e(std::size_t k) const { return q_ref[k] - q[k]; }
  /// Every column's name in the CSV's order: t,q1..qn,qd1..qdn,dq1..dqn,dqd1..dqdn,e1..en,
  /// tau1..taun,s1..sn,taud1..taudn[,m1,m2 | ,mp],W1..Wn[,kTaskColumns] (qd = q_d, dq = q̇; m1,
  /// m2 for the paper's arm, mp for a payload, the task-space columns for a model file's arm).
  std::vector<std::string> ColumnNames() const;
  /// CSV with the header ColumnNames(). Numbers in
  /// shortest round-trip form: identical runs give identical bytes. A frozen format
  /// (docs/formats.md, "Run files"); for the paper's arm the header is
  /// t,q1,q2,qd1,qd2,dq1,dq2,dqd1,dqd2,e1,e2,tau1,tau2,s1,s2,taud1,taud2,m1,m2,W1,W2.
  std::string ToCsv() const;
  /// The same bytes, row by row into a sink (no whole-file string).
  void WriteCsv(core::OutputSink& out) const;
  /// The CSV's header line (with its newline).
  std::string CsvHeader() const;

 private:
  MassColumns masses_{MassColumns::kLinks};
};

/// Fills tr->task from q and q_d by the model's forward kinematics, in the world frame
/// (description().base · ToolPose). Each quaternion has w >= 0 in the first row and, after it,
/// the sign nearer the previous row's (q and −q are one rotation), so every column is
/// continuous where the motion is.
void AddTaskSpace(const plant::RobotModel& model, Trajectory* tr);

}  // namespace smclab::sim
