#include "smclab/plant/reference.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "smclab/core/atomic_file.hpp"
#include "smclab/core/csv.hpp"
#include "smclab/core/error.hpp"

namespace smclab::plant {

RefSample PaperReference::Eval(double t) const {
  constexpr double pi = std::numbers::pi;
  const double c = std::cos(0.5 * t), s = std::sin(0.5 * t);
  RefSample r;
  r.q = Vec2(pi / 2.0 - (pi / 4.0) * c, (pi / 3.0) * s);
  r.qd = Vec2((pi / 8.0) * s, (pi / 6.0) * c);
  r.qdd = Vec2((pi / 16.0) * c, -(pi / 12.0) * s);
  return r;
}

RefSample SetpointReference::Eval(double) const {
  return {q_, VecN::Zero(q_.size()), VecN::Zero(q_.size())};
}

SinusoidReference::SinusoidReference(const VecN& centre, const VecN& amplitude, const VecN& omega,
                                     const VecN& phase)
    : c_(centre), a_(amplitude), w_(omega), p_(phase) {}

RefSample SinusoidReference::Eval(double t) const {
  const int n = static_cast<int>(c_.size());
  RefSample r{VecN(n), VecN(n), VecN(n)};
  for (int i = 0; i < n; ++i) {
    const double arg = w_[i] * t + p_[i];
    const double s = std::sin(arg);
    const double c = std::cos(arg);
    r.q[i] = c_[i] + a_[i] * s;
    r.qd[i] = a_[i] * w_[i] * c;
    r.qdd[i] = -a_[i] * w_[i] * w_[i] * s;
  }
  return r;
}

QuinticReference::QuinticReference(const VecN& q_a, const VecN& q_b, double duration)
    : qa_(q_a), dq_(q_b - q_a), T_(duration) {}

TimeLaw QuinticTimeLaw(double tau) {
  if (!(tau > 0.0)) return {0.0, 0.0, 0.0};
  if (!(tau < 1.0)) return {1.0, 0.0, 0.0};
  return {tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau)),
          30.0 * tau * tau * (1.0 - tau) * (1.0 - tau),
          60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau)};
}

RefSample QuinticReference::Eval(double t) const {
  const TimeLaw s = QuinticTimeLaw(t / T_);
  return {qa_ + s.s * dq_, (s.ds / T_) * dq_, (s.dds / (T_ * T_)) * dq_};
}

namespace {

/// Second derivatives at the rows of the cubic spline through (t, y) with y' = 0 at both ends
/// (the clamped spline; a tridiagonal solve by the Thomas algorithm).
std::vector<double> ClampedSplineCurvature(const std::vector<double>& t,
                                           const std::vector<double>& y) {
  const std::size_t n = t.size();
  std::vector<double> a(n), b(n), c(n), d(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double hl = i > 0 ? t[i] - t[i - 1] : 0.0, hr = i + 1 < n ? t[i + 1] - t[i] : 0.0;
    const double sl = i > 0 ? (y[i] - y[i - 1]) / hl : 0.0;  // slopes; 0 beyond the ends
    const double sr = i + 1 < n ? (y[i + 1] - y[i]) / hr : 0.0;
    a[i] = hl;
    b[i] = 2.0 * (hl + hr);
    c[i] = hr;
    d[i] = 6.0 * (sr - sl);
  }
  for (std::size_t i = 1; i < n; ++i) {  // forward sweep
    const double w = a[i] / b[i - 1];
    b[i] -= w * c[i - 1];
    d[i] -= w * d[i - 1];
  }
  std::vector<double> m(n);
  m[n - 1] = d[n - 1] / b[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) m[i] = (d[i] - c[i] * m[i + 1]) / b[i];
  return m;
}

/// The quintic Hermite basis on s ∈ [0, 1] and its first two derivatives: value, slope and
/// curvature weights of (y0, h v0, h² a0, h² a1, h v1, y1).
struct Quintic {
  std::array<double, 6> f, df, ddf;
  explicit Quintic(double s) {
    const double s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
    f = {1 - 10 * s3 + 15 * s4 - 6 * s5,
         s - 6 * s3 + 8 * s4 - 3 * s5,
         0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5,
         0.5 * s3 - s4 + 0.5 * s5,
         -4 * s3 + 7 * s4 - 3 * s5,
         10 * s3 - 15 * s4 + 6 * s5};
    df = {-30 * s2 + 60 * s3 - 30 * s4,     1 - 18 * s2 + 32 * s3 - 15 * s4,
          s - 4.5 * s2 + 6 * s3 - 2.5 * s4, 1.5 * s2 - 4 * s3 + 2.5 * s4,
          -12 * s2 + 28 * s3 - 15 * s4,     30 * s2 - 60 * s3 + 30 * s4};
    ddf = {-60 * s + 180 * s2 - 120 * s3, -36 * s + 96 * s2 - 60 * s3,
           1 - 9 * s + 18 * s2 - 10 * s3, 3 * s - 12 * s2 + 10 * s3,
           -24 * s + 84 * s2 - 60 * s3,   60 * s - 180 * s2 + 120 * s3};
  }
};

}  // namespace

TableReference::TableReference(std::vector<double> t, std::vector<VecN> q, std::string source)
    : t_(std::move(t)), q_(std::move(q)) {
  const std::size_t rows = t_.size();
  if (rows < 2 || q_.size() != rows) {
    throw core::InputError("reference table '" + source + "': needs at least 2 rows");
  }
  for (std::size_t k = 0; k < rows; ++k) {
    if (!std::isfinite(t_[k]) || t_[k] < 0.0 || (k > 0 && !(t_[k] > t_[k - 1]))) {
      throw core::InputError("reference table '" + source + "' row " + std::to_string(k + 1) +
                             ": t must be >= 0, finite and strictly increasing");
    }
  }
  const auto n = q_.front().size();
  v_.assign(rows, VecN::Zero(n));
  a_.assign(rows, VecN::Zero(n));
  for (Eigen::Index j = 0; j < n; ++j) {
    std::vector<double> y(rows);
    for (std::size_t k = 0; k < rows; ++k) y[k] = q_[k][j];
    const std::vector<double> m = ClampedSplineCurvature(t_, y);
    for (std::size_t k = 0; k + 1 < rows; ++k) {  // the spline's slope at row k; 0 at the last
      const double h = t_[k + 1] - t_[k];
      v_[k][j] = k == 0 ? 0.0 : (y[k + 1] - y[k]) / h - h * (2.0 * m[k] + m[k + 1]) / 6.0;
    }
    for (std::size_t k = 1; k + 1 < rows; ++k) a_[k][j] = m[k];  // 0 at the end rows
  }
}

TableReference::TableReference(std::vector<double> t, std::vector<VecN> q, std::vector<VecN> v,
                               std::vector<VecN> a, std::string name)
    : t_(std::move(t)),
      q_(std::move(q)),
      v_(std::move(v)),
      a_(std::move(a)),
      name_(std::move(name)) {
  const std::size_t rows = t_.size();
  if (rows < 2 || q_.size() != rows || v_.size() != rows || a_.size() != rows) {
    throw core::InputError("reference '" + name_ + "': needs at least 2 rows of q, v and a");
  }
  for (std::size_t k = 1; k < rows; ++k) {
    if (!(t_[k] > t_[k - 1])) {
      throw core::InputError("reference '" + name_ + "': t must be strictly increasing");
    }
  }
}

std::shared_ptr<const TableReference> TableReference::FromCsv(const std::string& path, int joints) {
  std::vector<std::string> header{"t"};
  for (int j = 1; j <= joints; ++j) header.push_back("q" + std::to_string(j));
  const core::NumericTable table =
      core::ParseNumericCsv(core::ReadTextFile(path, "reference table"), path, header);
  std::vector<double> t;
  std::vector<VecN> q;
  for (const auto& row : table.rows) {
    t.push_back(row[0]);
    q.push_back(Eigen::Map<const VecN>(row.data() + 1, joints));
  }
  return std::make_shared<TableReference>(std::move(t), std::move(q), path);
}

RefSample TableReference::Eval(double t) const {
  const auto n = q_.front().size();
  if (t <= t_.front()) return {q_.front(), VecN::Zero(n), VecN::Zero(n)};
  if (t >= t_.back()) return {q_.back(), VecN::Zero(n), VecN::Zero(n)};
  const std::size_t k =
      static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
  const double h = t_[k + 1] - t_[k];
  const Quintic b((t - t_[k]) / h);
  RefSample r{VecN(n), VecN(n), VecN(n)};
  const std::array<double, 6> scale = {1.0, h, h * h, h * h, h, 1.0};
  const std::array<const VecN*, 6> w = {&q_[k], &v_[k], &a_[k], &a_[k + 1], &v_[k + 1], &q_[k + 1]};
  r.q.setZero();
  r.qd.setZero();
  r.qdd.setZero();
  for (std::size_t i = 0; i < 6; ++i) {
    r.q += (b.f[i] * scale[i]) * *w[i];
    r.qd += (b.df[i] * scale[i] / h) * *w[i];
    r.qdd += (b.ddf[i] * scale[i] / (h * h)) * *w[i];
  }
  return r;
}

}  // namespace smclab::plant
