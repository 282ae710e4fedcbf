#pragma once

#include <memory>
#include <string>
#include <vector>

#include "smclab/control/controller.hpp"
#include "smclab/core/config.hpp"
#include "smclab/core/fields.hpp"
#include "smclab/core/output_set.hpp"
#include "smclab/core/progress.hpp"
#include "smclab/metrics/metrics.hpp"
#include "smclab/plant/scenario.hpp"
#include "smclab/sim/simulate.hpp"

namespace smclab::exp {

/// Every key smclab accepts: plant.*, mass.*, noise.*, ref.*, controller.*, sim.*, solver.*,
/// switch.*, metrics.*.
const core::ParamRegistry& AllParams();

/// A configuration resolved in the documented order: defaults < preset < config files < --set.
/// Throws ConfigError/InputError for an unknown preset, file or key.
core::Config ResolveConfig(const std::string& preset, const std::vector<std::string>& files,
                           const std::vector<std::string>& assignments);
/// The same with settings that complete the preset (a benchmark row's own: a named
/// configuration as a preset is), applied after it and before the files with the origin
/// "preset P + ROW": on an arm from a model file their gains are read per unit of inertia as
/// the preset's are (controller.gain_scale).
core::Config ResolveConfig(const std::string& preset, const std::string& row,
                           const std::vector<std::string>& preset_sets,
                           const std::vector<std::string>& files,
                           const std::vector<std::string>& assignments);

/// Everything one run needs, built and validated from a configuration before any work.
struct RunSetup {
  plant::Scenario scenario;
  std::unique_ptr<control::Controller> controller;
  sim::SimOptions sim;
  metrics::MetricsOptions metrics;
  /// What the user set that changes nothing (control::UnusedControllerKeys), for a warning on
  /// stderr and metrics.json's "warnings" (absent when empty).
  std::vector<std::string> warnings;
};

/// Throws ConfigError/InputError naming the key, the value and what is allowed.
RunSetup BuildRun(const core::Config& config);
/// A sampled run's velocity loop judged against T_s before it starts (loop_check.cpp): a
/// warning when I + T_s M⁻¹ ∂τ/∂q̇ has an eigenvalue outside the unit circle, naming each joint
/// whose gain alone passes gain·T_s/m_i = 2. Empty for a continuous run or a stable loop.
std::vector<std::string> SampledLoopWarnings(const RunSetup& setup);
/// The warning for a metrics window that starts at or after sim.T (its "after transient"
/// metrics then cover the last output point only), or "".
std::string WindowWarning(const core::Config& config);

/// A finished run: trajectory, solver summary and metrics (metrics only when >= 2 grid points).
struct RunResult {
  sim::SimulationResult sim;
  bool has_metrics{false};
  metrics::Metrics metrics;
  /// What the run found that the user should know: a joint beyond its position limits (when,
  /// how far, how long), for a warning and metrics.json's "warnings".
  std::vector<std::string> notes;
};

/// The run, its metrics and its verdicts: a completed run whose window error passed
/// metrics.lost_tol has status lost-reference (not ok), and a joint beyond its limits a note.
RunResult Execute(const RunSetup& setup);

/// metrics.json: status, metrics with their window and cut-off, solver statistics, the resolved
/// configuration (every key with its value and origin) and the seed. Deterministic: no wall
/// times, keys sorted.
std::string MetricsJson(const core::Config& config, const RunSetup& setup, const RunResult& result);

/// A simulation as it is asked for: `smclab simulate`'s options and the first arguments of
/// smclab.simulate(), its fields listed once in SimulateRequestFields().
struct SimulateRequest {
  std::string controller;           ///< A preset (smclab list) or a registered law.
  std::vector<std::string> config;  ///< INI files, merged in order.
  std::vector<std::string> set;     ///< key=value after the config files.
  std::string out;                  ///< timeseries.csv and metrics.json; "" writes nothing.
  bool plot{false};  ///< Also run.png (experiments/plot_run.py: every joint, its limits).
};
/// Every field of SimulateRequest, in the order --help lists them.
const core::FieldList<SimulateRequest>& SimulateRequestFields();

/// What a simulation did: the run, its metrics.json text, what was written.
struct SimulateReport {
  RunResult result;
  std::string metrics_json;
  std::vector<std::string> warnings;  ///< The setup's (keys that change nothing, ...), the run's.
  std::vector<std::string> written;   ///< timeseries.csv and metrics.json, or none.
  double wall_seconds{0.0};           ///< The run alone.
};

/// One run, validated before any work: the configuration resolved (defaults < preset < files
/// < set), the run built (every key checked) and, with `out`, the output folder created,
/// locked and its two files declared. Throws core::FieldError (no controller) or
/// ConfigError/InputError. The command line and Python run a simulation through this class.
class Simulation {
 public:
  explicit Simulation(const SimulateRequest& request);
  const SimulateRequest& request() const { return request_; }
  const core::Config& config() const { return config_; }
  /// The run as built; a face may replace a part of it before Run() (Python's reference
  /// callable), saying so in setup().warnings.
  RunSetup& setup() { return setup_; }
  /// The run (progress per output point, a stop ends it at the next one: status
  /// "interrupted", what it reached is written, marked incomplete), then timeseries.csv and
  /// metrics.json renamed in together. A failing run is a result (report.result.sim.summary),
  /// not an exception; throws core::WriteError when the files cannot be written.
  SimulateReport Run(const core::StudyHooks& hooks = {});

 private:
  SimulateRequest request_;
  core::Config config_;
  RunSetup setup_;
  core::OutputSet outputs_;
};

}  // namespace smclab::exp
