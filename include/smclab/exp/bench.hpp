#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "smclab/core/fields.hpp"
#include "smclab/core/limits.hpp"
#include "smclab/core/progress.hpp"
#include "smclab/exp/study_rows.hpp"
#include "smclab/metrics/metrics.hpp"

namespace smclab::exp {

/// The controller benchmark (docs/bench.md): every configuration of a suite
/// (data/bench_suite.csv: presets and tuned gains) over a scenario matrix
///   noise seeds × mass profiles × switching options,
/// scored on tracking (RMS per link), chattering (TV/s, HF energy ratio, sgn(s) flips/s), effort,
/// settling time and solver cost (steps, RHS evaluations, events). Deterministic: the outputs
/// depend on the suite, the matrix and `set` only, never on the thread or rank count.
///
/// A benchmark as it is asked for: `smclab bench`'s options and smclab.bench()'s keywords. Its
/// fields are listed once, in BenchRequestFields(); defaults are the command's.
struct BenchRequest {
  /// The rows; empty = the arm's default: data/bench_suite.csv on the paper's arm,
  /// data/bench_suite_arm.csv (the rows that take any arm) on an arm from a model file.
  std::string suite;
  std::vector<std::string> configs;  ///< Configuration names to keep; empty = all.
  int seeds{3};
  std::uint64_t first_seed{3001};  ///< Held out from tuning (training 1, held-out 1001-1010).
  /// constant | payload (the default table) | heavy (data/mass_profile_heavy.csv) | sinusoid:
  /// the paper's arm's link masses; configured: the configuration's own (an arm from a model
  /// file, whose masses do not vary, takes only this one). Empty = the arm's default: all four
  /// of the paper's on its arm, configured on a model-file arm.
  std::vector<std::string> profiles;
  /// Configuration files for every run (e.g. an arm's scenario, data/scenarios/puma560.ini),
  /// after the preset and before a row's gains file.
  std::vector<std::string> config;
  /// How the robust term's sign is treated, in the scenario's own time model (docs/bench.md).
  /// A continuous scenario: exact (the exact sign as Filippov sliding) | relay (a relay with
  /// hysteresis band switch.hysteresis) | smooth (tanh, the configuration's controller.eps) |
  /// sat | sampled (the exact sign in a sampled-data controller with zero-order hold, at the
  /// sample times `ts`). A sampled scenario (sim.mode = sampled): exact | smooth | sat, each
  /// evaluated at the samples and held; relay and sampled have no meaning there and are
  /// refused. Empty (the default) = every option of the time model: exact, relay, smooth,
  /// sampled, or exact, smooth, sat. A configuration without a robust term runs "none" once in
  /// place of exact/relay/smooth/sat.
  std::vector<std::string> switching;
  /// Actuator-limit axis: values of plant.tau_max ("150,65"); "" = the configuration's own. A
  /// value other than "" is appended to the switching label ("smooth tau_max=150/65"), so each
  /// is a row of its own in the summary.
  std::vector<std::string> tau_max{""};
  /// Controller sample times [s]: of the "sampled" option on a continuous scenario (default
  /// 1 ms), of every row on a sampled one (default its own sim.Ts). A time other than the
  /// default is in the label ("sampled Ts=0.002", "exact Ts=0.002").
  std::vector<double> ts;
  std::vector<std::string> set;          ///< key=value for every run (e.g. sim.T=5).
  int threads{0};                        ///< 0 = every core.
  long max_runs{core::kDefaultMaxRuns};  ///< Refuse a larger matrix before any run.
  /// The output folder (bench_runs.csv, bench.csv, bench.md, pareto.png); "" writes nothing.
  std::string out{"results/bench"};
  bool plots{true};  ///< Draw pareto.png (needs matplotlib).
};
/// Every field of BenchRequest, in the order --help lists them.
const core::FieldList<BenchRequest>& BenchRequestFields();

/// One run of the matrix.
struct BenchRun {
  std::string config, preset, switching, profile;
  std::string mode;  ///< The time model it ran in: continuous | sampled.
  double ts{0.0};    ///< Its controller sample time [s] (sampled), else 0.
  std::uint64_t seed{0};
  bool ok{false};
  std::string status;
  /// The run's per-joint metrics and effort (NaN when it failed); a joint that never settles
  /// has the whole run as its settling time (bench.md says so).
  metrics::Metrics m;
  long steps{0}, rhs{0}, events{0};
};

/// One configuration × switching option, over seeds × profiles (failed runs are counted and left
/// out of the means).
struct BenchSummary {
  std::string config, switching, what;
  std::string mode;  ///< continuous | sampled: the rows' time model (one per row).
  double ts{0.0};    ///< [s], sampled; 0 continuous.
  int runs{0}, failed{0};
  std::vector<double> rms, rms_sd;  ///< Per joint: mean and deviation over the runs.
  double rms_worst_profile{0.0};
  double tv{0.0};  ///< Mean over runs of TV/s summed over the joints [N·m/s].
  /// Means over runs of the joints' mean (HF ratio, flips/s, settling) and the largest |τ|.
  double hf{0.0}, flips{0.0}, effort{0.0}, settle{0.0}, peak{0.0};
  double steps{0.0}, rhs{0.0}, events{0.0};
  /// Mean over runs of the largest joint's share of the run at its actuator limit, and the
  /// largest distance any joint went beyond its position limits [rad].
  double sat{0.0}, beyond{0.0};
  /// Mean over runs of the tool's position RMS over the metrics window [m] (an arm from a model
  /// file; NaN for the paper's).
  double task_position{std::numeric_limits<double>::quiet_NaN()};
  /// Not dominated in (mean RMS over links, TV/s) by a row of the same time model (mode, T_s).
  bool pareto{false};
};

struct BenchResult {
  int joints{2};               ///< Of the arm every run drives.
  bool task{false};            ///< The arm has a tool (a model file's): task-space metrics.
  std::vector<BenchRun> runs;  ///< In matrix order: config, switching, profile, seed.
  std::vector<BenchSummary> summary;
};

/// The runs of the matrix in order, each as (config name, preset, gains file, sets), for
/// distributing the work (MPI).
struct BenchTask {
  std::string config, preset, gains, switching, profile, what;
  std::string mode{"continuous"};  ///< The time model the run is in (BenchRun::mode).
  double ts{0.0};
  std::uint64_t seed{0};
  /// The row's own settings (the suite's sets column): they complete its preset (origin
  /// "preset P + NAME", read per unit of inertia on a model-file arm, before the files).
  std::vector<std::string> row_sets;
  std::vector<std::string> sets;   ///< The request's, the profile's and the axes' settings.
  std::vector<std::string> files;  ///< BenchRequest::config.
  int joints{2};                   ///< The arm's.
  bool task{false};                ///< The arm is a model file's: its runs have task metrics.
};
/// The request with its arm's defaults filled in (an empty suite or profile list; see the
/// fields), as every function here reads it.
BenchRequest WithArmDefaults(const BenchRequest& request);
/// The matrix, checked: throws core::FieldError (a bad field), ConfigError/InputError (a bad
/// suite, key or file) before any run.
std::vector<BenchTask> PlanBench(const BenchRequest& request);
/// The same on rows already read (request.suite names them in messages).
std::vector<BenchTask> PlanBench(const BenchRequest& request, const std::vector<RowSpec>& rows);
BenchRun RunBenchTask(const BenchTask& task);
BenchResult Summarize(const std::vector<BenchTask>& tasks, std::vector<BenchRun> runs);

/// The matrix run, nothing written (a stop: core::Interrupted).
BenchResult RunBench(const BenchRequest& request, const core::StudyHooks& hooks = {});
/// The same on tasks PlanBench(request) already made.
BenchResult RunBench(const BenchRequest& request, const std::vector<BenchTask>& tasks,
                     const core::StudyHooks& hooks = {});

/// What a benchmark did: its result, its tables as written, the files written.
struct BenchReport {
  BenchResult result;
  std::string markdown;               ///< bench.md.
  std::string runs_csv, summary_csv;  ///< bench_runs.csv, bench.csv.
  std::vector<std::string> written;   ///< Paths, in place (empty with out = "").
};

/// The whole study: planned and checked (the request, the suite, every key, the output folder:
/// created when missing, locked, each target checked) before any run, then the matrix, then
/// bench_runs.csv, bench.csv, bench.md and, with plots, pareto.png drawn from them by
/// plot_bench.py, all in place together or none (a stop while drawing throws
/// core::Interrupted); without plots an earlier pareto.png goes. Under MPI every rank runs its
/// share and rank 0 writes. The command line and Python both run a benchmark through this call.
BenchReport Bench(const BenchRequest& request, const core::StudyHooks& hooks = {});

std::string BenchMarkdown(const BenchRequest& request, const BenchResult& result);
/// bench_runs.csv (one row per run) and bench.csv (one per configuration and switching option).
std::pair<std::string, std::string> BenchCsvTables(const BenchResult& result);

}  // namespace smclab::exp
