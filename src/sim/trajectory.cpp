#include "smclab/sim/trajectory.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <stdexcept>

#include "smclab/plant/robot_model.hpp"

namespace smclab::sim {

void JointSeries::push_back(const Eigen::Ref<const Eigen::VectorXd>& v) {
  if (v.size() != n_) {
    throw std::invalid_argument("a trajectory row of " + std::to_string(v.size()) + " values for " +
                                std::to_string(n_) + " joints");
  }
  data_.insert(data_.end(), v.data(), v.data() + n_);
}

void Trajectory::Reset(int joints, bool link_masses, bool payload) {
  const MassColumns masses = link_masses ? MassColumns::kLinks
                             : payload   ? MassColumns::kPayload
                                         : MassColumns::kNone;
  t.clear();
  for (JointSeries* v : {&q, &qd, &q_ref, &qd_ref, &tau, &s, &tau_d, &w_norm}) v->Reset(joints);
  m.clear();
  task.clear();
  masses_ = masses;
}

void Trajectory::Reserve(std::size_t n) {
  t.reserve(n);
  for (JointSeries* v : {&q, &qd, &q_ref, &qd_ref, &tau, &s, &tau_d, &w_norm}) v->reserve(n);
  if (masses_ != MassColumns::kNone) m.reserve(n);
}

namespace {

/// Shortest round-trip form (std::to_chars), at most 24 characters for a double.
char* Put(char* p, double x) { return std::to_chars(p, p + 32, x).ptr; }
template <typename V>
char* PutAll(char* p, const V& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    *p++ = ',';
    p = Put(p, v[i]);
  }
  return p;
}

/// Row k into buf (at most 10n + 3 numbers of 25 characters), returns its end.
char* FormatRow(const Trajectory& tr, std::size_t k, char* p) {
  p = Put(p, tr.t[k]);
  p = PutAll(p, tr.q[k]);
  p = PutAll(p, tr.q_ref[k]);
  p = PutAll(p, tr.qd[k]);
  p = PutAll(p, tr.qd_ref[k]);
  p = PutAll(p, tr.e(k));
  p = PutAll(p, tr.tau[k]);
  p = PutAll(p, tr.s[k]);
  p = PutAll(p, tr.tau_d[k]);
  if (tr.has_masses()) p = PutAll(p, Vec2(tr.m[k].m1, tr.m[k].m2));
  if (tr.has_payload()) p = PutAll(p, Eigen::Matrix<double, 1, 1>(tr.m[k].payload));
  p = PutAll(p, tr.w_norm[k]);
  if (tr.has_task()) {
    p = PutAll(p, Eigen::Map<const Eigen::Matrix<double, kTaskColumns.size(), 1>>(tr.task_row(k)));
  }
  *p++ = '\n';
  return p;
}

class StringSink final : public core::OutputSink {
 public:
  explicit StringSink(std::string* out) : out_(out) {}
  void Write(const char* data, std::size_t size) override { out_->append(data, size); }

 private:
  std::string* out_;
};

}  // namespace

std::vector<std::string> Trajectory::ColumnNames() const {
  std::vector<std::string> out{"t"};
  const int n = joints();
  for (const char* stem : {"q", "qd", "dq", "dqd", "e", "tau", "s", "taud"}) {
    for (int i = 1; i <= n; ++i) out.push_back(stem + std::to_string(i));
  }
  if (has_masses()) out.insert(out.end(), {"m1", "m2"});
  if (has_payload()) out.push_back("mp");
  for (int i = 1; i <= n; ++i) out.push_back("W" + std::to_string(i));
  if (has_task()) out.insert(out.end(), kTaskColumns.begin(), kTaskColumns.end());
  return out;
}

std::string Trajectory::CsvHeader() const {
  std::string h;
  for (const std::string& c : ColumnNames()) h += (h.empty() ? "" : ",") + c;
  return h + "\n";
}

void Trajectory::WriteCsv(core::OutputSink& out) const {
  out.Write(CsvHeader());
  std::array<char, 25 * (10 * kMaxJoints + 4 + kTaskColumns.size())> row;
  for (std::size_t k = 0; k < size(); ++k) {
    const char* end = FormatRow(*this, k, row.data());
    out.Write(row.data(), static_cast<std::size_t>(end - row.data()));
  }
}

namespace {

/// The tool's position and quaternion (w, x, y, z) at q into out[0..6], the quaternion's sign
/// the one nearer `previous` (w >= 0 when there is none).
void PutPose(const plant::RobotModel& model, const VecN& q, const double* previous, double* out) {
  const Eigen::Isometry3d T = model.description().base * model.ToolPose(q);
  Eigen::Quaterniond e(T.linear());
  const Eigen::Vector4d v(e.w(), e.x(), e.y(), e.z());
  const double dot = previous ? Eigen::Map<const Eigen::Vector4d>(previous + 3).dot(v) : v[0];
  const Eigen::Vector3d p = T.translation();
  const Eigen::Vector4d o = dot < 0.0 ? Eigen::Vector4d(-v) : v;
  std::copy(p.data(), p.data() + 3, out);
  std::copy(o.data(), o.data() + 4, out + 3);
}

}  // namespace

void AddTaskSpace(const plant::RobotModel& model, Trajectory* tr) {
  constexpr std::size_t w = kTaskColumns.size();
  tr->task.assign(tr->size() * w, 0.0);
  for (std::size_t k = 0; k < tr->size(); ++k) {
    double* row = tr->task.data() + k * w;
    const double* before = k > 0 ? row - w : nullptr;
    PutPose(model, tr->q[k], before, row);
    PutPose(model, tr->q_ref[k], before ? before + 7 : nullptr, row + 7);
  }
}

std::string Trajectory::ToCsv() const {
  std::string out;
  out.reserve(100 + size() * 130 * static_cast<std::size_t>(joints()));
  StringSink sink(&out);
  WriteCsv(sink);
  return out;
}

}  // namespace smclab::sim
