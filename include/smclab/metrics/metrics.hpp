#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "smclab/core/config.hpp"
#include "smclab/sim/trajectory.hpp"

namespace smclab::metrics {

/// Where and how the metrics look (docs/design.md §4). Every number is reported with these.
struct MetricsOptions {
  double window_start{2.0};  ///< The "after transient" window is [window_start, T] [s].
  double settle_tol{0.01};   ///< Settling: |e_i| stays below this [rad].
  double hf_cutoff{5.0};     ///< High-frequency energy ratio: share of τ's energy above [Hz].
  double lost_tol{1.0};  ///< A run whose |e| passes this in the window lost its reference [rad].
  /// The plant's limits per joint, from the scenario (exp::BuildRun); empty or infinite = none:
  /// the actuator limit |τ| <= tau_max [N·m] and the position limits [rad].
  std::vector<double> tau_max, q_min, q_max;
};

/// Per-joint metrics over the output grid t_k, k = 1..N.
struct JointMetrics {
  double rms{0};               ///< sqrt((1/N) Σ e_k²), k = 1..N: the paper's RMS.
  double rms_window{0};        ///< RMS over the window [window_start, T].
  double max_abs_e{0};         ///< max |e_k| over the run [rad].
  double max_abs_e_window{0};  ///< max |e_k| over the window [rad].
  double settling_time{0};     ///< First t after which |e| < settle_tol for good; NaN if never.
  double peak_tau{0};          ///< max |τ_k| over the run [N·m].
  double tv_per_s{0};          ///< Chattering: Σ|τ_{k+1} − τ_k| / window length, [N·m/s].
  double hf_ratio{0};          ///< Chattering: energy of (τ − mean τ) above hf_cutoff / total.
  double switch_rate{0};       ///< Sign changes of s per second on the grid, in the window [1/s].
  /// Share of the run's grid intervals k = 1..N whose τ_k is at the actuator limit (|τ_k| >=
  /// τ_max·(1 − 1e-9)); 0 without a limit.
  double sat_share{0};
  double peak_ratio{0};    ///< peak_tau / τ_max (NaN without a limit).
  double limit_excess{0};  ///< Largest distance beyond the position limits over the run [rad].
  double limit_time{0};    ///< Time beyond them (grid intervals k = 1..N ending there) [s].
};

/// One per-joint metric: its name in metrics.json and the Python result, the stem of its table
/// columns (rms → rms1, rms2; settling_time → settle1, settle2) and the field.
struct JointMetricField {
  const char* name;
  const char* column;
  double JointMetrics::*field;
};

/// Every per-joint metric, in the order every output lists them: the one list metrics.json,
/// the Python bindings, the tables of bench and reproduce (JointMetricColumns) and the MPI
/// records go through, so that a new metric is one line here.
inline constexpr std::array<JointMetricField, 13> kJointMetricFields{{
    {"rms", "rms", &JointMetrics::rms},
    {"rms_window", "rms_window", &JointMetrics::rms_window},
    {"max_abs_e", "max_e", &JointMetrics::max_abs_e},
    {"max_abs_e_window", "max_e_window", &JointMetrics::max_abs_e_window},
    {"settling_time", "settle", &JointMetrics::settling_time},
    {"peak_tau", "peak_tau", &JointMetrics::peak_tau},
    {"tv_per_s", "tv", &JointMetrics::tv_per_s},
    {"hf_ratio", "hf", &JointMetrics::hf_ratio},
    {"switch_rate", "switch_rate", &JointMetrics::switch_rate},
    {"sat_share", "sat", &JointMetrics::sat_share},
    {"peak_ratio", "peak_ratio", &JointMetrics::peak_ratio},
    {"limit_excess", "limit_excess", &JointMetrics::limit_excess},
    {"limit_time", "limit_time", &JointMetrics::limit_time},
}};

/// The tool's tracking in task space (an arm from a model file: Trajectory::task), over the
/// window [window_start, T] as rms_window is.
struct TaskMetrics {
  double position_rms{0};     ///< sqrt(mean ‖p_d − p‖²) [m].
  double position_max{0};     ///< max ‖p_d − p‖ [m].
  double orientation_rms{0};  ///< sqrt(mean θ²), θ the angle of the rotation R_dᵀ R [rad].
  double orientation_max{0};  ///< max θ [rad].
};

/// Each task-space metric: its name in metrics.json, the Python result and the bench tables'
/// columns (task_<name>), and the field.
struct TaskMetricField {
  const char* name;
  double TaskMetrics::*field;
};
inline constexpr std::array<TaskMetricField, 4> kTaskMetricFields{{
    {"position_rms", &TaskMetrics::position_rms},
    {"position_max", &TaskMetrics::position_max},
    {"orientation_rms", &TaskMetrics::orientation_rms},
    {"orientation_max", &TaskMetrics::orientation_max},
}};

struct Metrics {
  std::vector<JointMetrics> joint;  ///< One per joint of the arm.
  bool has_task{false};             ///< The trajectory had task-space columns.
  TaskMetrics task;
  double effort{0};         ///< ∫ τᵀτ dt over the run (trapezoid) [N²·m²·s].
  double duration{0};       ///< T covered by the trajectory [s].
  double window_start{0};   ///< Effective window start [s].
  double window_length{0};  ///< [s]
  double dt{0};             ///< Grid spacing [s]; switch_rate can't see above 1/(2 dt).
  MetricsOptions options;
};

/// The first joint whose window error passed options.lost_tol (the run lost its reference), or
/// −1.
int LostJoint(const Metrics& m);

/// Metrics of a trajectory with at least two grid points (throws std::invalid_argument
/// otherwise). A window that starts past the end is clamped to the last two points.
Metrics ComputeMetrics(const sim::Trajectory& traj, const MetricsOptions& options);

/// The table columns of the per-joint metrics of an arm of `joints` joints, metric by metric and
/// joint by joint: rms1, rms2, rms_window1, ..., switch_rate2 for the paper's arm; then "effort".
/// (`prefix`/`suffix` around each, e.g. "continuous_" or "_mean".)
std::vector<std::string> MetricColumns(int joints = 2, const std::string& prefix = "",
                                       const std::string& suffix = "");
/// The values of MetricColumns(joints) in its order (NaN for a run without metrics when `m` is
/// null).
std::vector<double> MetricValues(const Metrics* m, int joints = 2);

/// The task-space metrics' table columns, task_position_rms ... task_orientation_max
/// (kTaskMetricFields' order), and their values (NaN where `m` is null or has none).
std::vector<std::string> TaskMetricColumns();
std::vector<double> TaskMetricValues(const Metrics* m);

void RegisterMetricsParams(core::ParamRegistry* registry);
MetricsOptions MetricsOptionsFromConfig(const core::Config& config);

}  // namespace smclab::metrics
