#include "smclab/metrics/metrics.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <unsupported/Eigen/FFT>
#include <vector>

namespace smclab::metrics {

namespace {

double HighFrequencyRatio(const std::vector<double>& x, double dt, double cutoff) {
  const std::size_t n = x.size();
  if (n < 4) return 0.0;
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(n);
  // Zero-padded to a power of two: kissfft is O(N·p) for a large prime factor p of N (a 20 s
  // run on a 1 ms grid has N = 18001 = 47·383 in the window). Padding samples the same spectrum
  // more finely; the energy ratio is that of the window's DTFT.
  std::size_t m = 1;
  while (m < n) m <<= 1;
  // One FFT object (and so one cached kissfft plan per size) and buffers per thread, reused by
  // every run: a tuning or benchmark thread computes thousands of same-length spectra. The half
  // spectrum of the real input is all the ratio needs.
  thread_local Eigen::FFT<double> fft;
  thread_local std::vector<double> centred;
  thread_local std::vector<std::complex<double>> spec;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  centred.assign(m, 0.0);
  for (std::size_t k = 0; k < n; ++k) centred[k] = x[k] - mean;
  fft.fwd(spec, centred);
  double total = 0.0, high = 0.0;
  for (std::size_t k = 1; k <= m / 2; ++k) {
    const double f = static_cast<double>(k) / (static_cast<double>(m) * dt);
    const double e = std::norm(spec[k]);
    total += e;
    if (f > cutoff) high += e;
  }
  return total > 0.0 ? high / total : 0.0;
}

double LimitOf(const std::vector<double>& v, int i, double none) {
  return static_cast<std::size_t>(i) < v.size() ? v[static_cast<std::size_t>(i)] : none;
}

/// Joint i's use of its limits: time at the actuator limit, the peak against it, how far and
/// how long beyond the position limits.
void Limits(const sim::Trajectory& traj, const MetricsOptions& opt, int i, JointMetrics* jm) {
  const double inf = std::numeric_limits<double>::infinity();
  const double tau_max = LimitOf(opt.tau_max, i, 0.0);
  const double lo = LimitOf(opt.q_min, i, -inf), hi = LimitOf(opt.q_max, i, inf);
  const bool saturates = tau_max > 0.0 && std::isfinite(tau_max);
  jm->peak_ratio = saturates ? jm->peak_tau / tau_max : std::numeric_limits<double>::quiet_NaN();
  long at_limit = 0;
  const std::size_t n = traj.size();
  for (std::size_t k = 0; k < n; ++k) {
    const double q = traj.q[k][i];
    const double beyond = std::max({q - hi, lo - q, 0.0});
    jm->limit_excess = std::max(jm->limit_excess, beyond);
    if (k == 0) continue;
    if (beyond > 0.0) jm->limit_time += traj.t[k] - traj.t[k - 1];
    if (saturates && std::abs(traj.tau[k][i]) >= tau_max * (1.0 - 1e-9)) ++at_limit;
  }
  jm->sat_share = n > 1 ? static_cast<double>(at_limit) / static_cast<double>(n - 1) : 0.0;
}

/// The tool's position and orientation errors over the window from row w0 (the RMS over rows
/// k >= max(w0, 1), as rms_window).
TaskMetrics TaskSpace(const sim::Trajectory& traj, std::size_t w0) {
  TaskMetrics tm;
  double sum_p = 0.0, sum_o = 0.0;
  const std::size_t n = traj.size();
  for (std::size_t k = w0; k < n; ++k) {
    const double* r = traj.task_row(k);
    const double ep =
        (Eigen::Map<const Eigen::Vector3d>(r + 7) - Eigen::Map<const Eigen::Vector3d>(r)).norm();
    const Eigen::Quaterniond a(r[3], r[4], r[5], r[6]), d(r[10], r[11], r[12], r[13]);
    const double eo = a.angularDistance(d);
    tm.position_max = std::max(tm.position_max, ep);
    tm.orientation_max = std::max(tm.orientation_max, eo);
    if (k == 0) continue;
    sum_p += ep * ep;
    sum_o += eo * eo;
  }
  const auto rows = static_cast<double>(n - std::max<std::size_t>(w0, 1));
  tm.position_rms = std::sqrt(sum_p / rows);
  tm.orientation_rms = std::sqrt(sum_o / rows);
  return tm;
}

}  // namespace

int LostJoint(const Metrics& m) {
  for (std::size_t j = 0; j < m.joint.size(); ++j) {
    if (!(m.joint[j].max_abs_e_window <= m.options.lost_tol)) return static_cast<int>(j);
  }
  return -1;
}

Metrics ComputeMetrics(const sim::Trajectory& traj, const MetricsOptions& opt) {
  const std::size_t n = traj.size();
  if (n < 2) throw std::invalid_argument("metrics need at least two grid points");
  Metrics m;
  m.options = opt;
  m.duration = traj.t.back() - traj.t.front();
  m.dt = traj.t[1] - traj.t[0];
  std::size_t w0 = 0;
  while (w0 < n && traj.t[w0] < opt.window_start - 1e-12) ++w0;
  if (w0 + 2 > n) w0 = n - 2;
  m.window_start = traj.t[w0];
  m.window_length = traj.t.back() - traj.t[w0];

  const int joints = traj.joints();
  m.joint.assign(static_cast<std::size_t>(joints), JointMetrics{});
  for (int i = 0; i < joints; ++i) {
    JointMetrics& jm = m.joint[static_cast<std::size_t>(i)];
    double sum = 0.0, sum_w = 0.0;
    std::size_t last_out = n;  // last k with |e| >= settle_tol
    for (std::size_t k = 0; k < n; ++k) {
      const double e = traj.q_ref[k][i] - traj.q[k][i];  // Trajectory::e
      const double ae = std::abs(e);
      if (k >= 1) sum += e * e;
      if (k >= w0 && k >= 1) sum_w += e * e;
      jm.max_abs_e = std::max(jm.max_abs_e, ae);
      if (k >= w0) jm.max_abs_e_window = std::max(jm.max_abs_e_window, ae);
      if (ae >= opt.settle_tol) last_out = k;
      jm.peak_tau = std::max(jm.peak_tau, std::abs(traj.tau[k][i]));
    }
    jm.rms = std::sqrt(sum / static_cast<double>(n - 1));
    jm.rms_window = std::sqrt(sum_w / static_cast<double>(n - std::max<std::size_t>(w0, 1)));
    if (last_out == n) {
      jm.settling_time = traj.t.front();
    } else if (last_out + 1 < n) {
      jm.settling_time = traj.t[last_out + 1];
    } else {
      jm.settling_time = std::numeric_limits<double>::quiet_NaN();
    }

    double tv = 0.0;
    long flips = 0;
    double last_sign = 0.0;
    std::vector<double> tau_w;
    tau_w.reserve(n - w0);
    for (std::size_t k = w0; k < n; ++k) {
      tau_w.push_back(traj.tau[k][i]);
      if (k > w0) tv += std::abs(traj.tau[k][i] - traj.tau[k - 1][i]);
      const double s = traj.s[k][i];
      const double sg = (s > 0.0) - (s < 0.0);
      if (sg != 0.0) {
        if (last_sign != 0.0 && sg != last_sign) ++flips;
        last_sign = sg;
      }
    }
    jm.tv_per_s = m.window_length > 0 ? tv / m.window_length : 0.0;
    jm.switch_rate = m.window_length > 0 ? static_cast<double>(flips) / m.window_length : 0.0;
    jm.hf_ratio = HighFrequencyRatio(tau_w, m.dt, opt.hf_cutoff);
    Limits(traj, opt, i, &jm);
  }

  if (traj.has_task()) {
    m.has_task = true;
    m.task = TaskSpace(traj, w0);
  }
  for (std::size_t k = 1; k < n; ++k) {
    const double dt = traj.t[k] - traj.t[k - 1];
    m.effort += 0.5 * dt * (traj.tau[k].squaredNorm() + traj.tau[k - 1].squaredNorm());
  }
  return m;
}

void RegisterMetricsParams(core::ParamRegistry* r) {
  r->Add({"metrics.window_start", "2", "s",
          "start of the after-transient window for rms_window and the chattering metrics"});
  r->Add({"metrics.settle_tol", "0.01", "rad", "settling: |e_i| stays below this"});
  r->Add({"metrics.hf_cutoff", "5", "Hz", "cut-off of the high-frequency energy ratio of tau"});
  r->Add({"metrics.lost_tol", "1", "rad",
          "a run whose |e| passes this after metrics.window_start lost its reference (status "
          "lost-reference)"});
}

MetricsOptions MetricsOptionsFromConfig(const core::Config& c) {
  MetricsOptions o;
  o.window_start = c.GetDouble("metrics.window_start", core::Range::NonNegative());
  o.settle_tol = c.GetDouble("metrics.settle_tol", core::Range::Positive());
  o.hf_cutoff = c.GetDouble("metrics.hf_cutoff", core::Range::Positive());
  o.lost_tol = c.GetDouble("metrics.lost_tol", core::Range::Positive());
  return o;
}

std::vector<std::string> MetricColumns(int joints, const std::string& prefix,
                                       const std::string& suffix) {
  std::vector<std::string> out;
  for (const JointMetricField& f : kJointMetricFields) {
    for (int j = 1; j <= joints; ++j) {
      out.push_back(prefix + f.column + std::to_string(j) + suffix);
    }
  }
  out.push_back(prefix + "effort" + suffix);
  return out;
}

std::vector<double> MetricValues(const Metrics* m, int joints) {
  std::vector<double> out;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const JointMetricField& f : kJointMetricFields) {
    for (int j = 0; j < joints; ++j) {
      const bool have = m != nullptr && static_cast<std::size_t>(j) < m->joint.size();
      out.push_back(have ? m->joint[static_cast<std::size_t>(j)].*f.field : nan);
    }
  }
  out.push_back(m != nullptr ? m->effort : nan);
  return out;
}

std::vector<std::string> TaskMetricColumns() {
  std::vector<std::string> out;
  for (const TaskMetricField& f : kTaskMetricFields) out.push_back(std::string("task_") + f.name);
  return out;
}

std::vector<double> TaskMetricValues(const Metrics* m) {
  std::vector<double> out;
  const bool have = m != nullptr && m->has_task;
  for (const TaskMetricField& f : kTaskMetricFields)
    out.push_back(have ? m->task.*f.field : std::numeric_limits<double>::quiet_NaN());
  return out;
}

}  // namespace smclab::metrics
