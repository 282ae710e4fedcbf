#pragma once

#include <memory>
#include <string>
#include <vector>

#include "smclab/control/controller.hpp"
#include "smclab/core/config.hpp"
#include "smclab/core/output_set.hpp"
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
/// The warning for a metrics window that starts at or after sim.T (its "after transient"
/// metrics then cover the last output point only), or "".
std::string WindowWarning(const core::Config& config);

/// A finished run: trajectory, solver summary and metrics (metrics only when >= 2 grid points).
struct RunResult {
  sim::SimulationResult sim;
  bool has_metrics{false};
  metrics::Metrics metrics;
};

RunResult Execute(const RunSetup& setup);

/// metrics.json: status, metrics with their window and cut-off, solver statistics, the resolved
/// configuration (every key with its value and origin) and the seed. Deterministic: no wall
/// times, keys sorted.
std::string MetricsJson(const core::Config& config, const RunSetup& setup, const RunResult& result);

/// simulate's output folder `out` with its two files declared (timeseries.csv, metrics.json):
/// created when missing, locked, each target checked (core::OutputSet). Before any work.
core::OutputSet RunOutputs(const std::string& out);

/// simulate's two files: timeseries.csv, streamed row by row (no whole-file string), and
/// metrics.json, renamed in together. Throws core::WriteError (nothing renamed in).
void WriteRunFiles(core::OutputSet& outputs, const RunResult& result,
                   const std::string& metrics_json);

}  // namespace smclab::exp
