#pragma once
// Results as Python sees them: one simulation kept whole, its columns NumPy views into it.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <atomic>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "smclab/core/config.hpp"
#include "smclab/exp/run.hpp"

namespace smclab::python {

/// One simulation, kept whole: the columns are NumPy views into its trajectory.
struct Run {
  exp::RunResult result;
  std::string metrics_json;
  std::vector<std::string> warnings;
  std::string controller;
  /// What a sweep kept (simulate_many's keep): "all", or "metrics" — the trajectory dropped, the
  /// configuration left out of metrics_json — with `kept_columns` the columns asked for, copied.
  std::string kept{"all"};
  std::map<std::string, std::vector<double>> kept_columns;
  int joints{0};        ///< The arm's joints (kept when the trajectory is dropped).
  std::size_t rows{0};  ///< Rows of the trajectory, likewise.
};

/// Drops what `keep` ("all", "metrics" or column names) does not keep from a finished run.
void KeepOnly(Run* run, const std::vector<std::string>& keep);

/// The columns of timeseries.csv for the paper's arm, in its order.
extern const std::vector<std::string> kColumns;
/// The columns of a run's timeseries.csv (sized by its arm's joints), in its order.
std::vector<std::string> ColumnNames(const sim::Trajectory& tr);

/// Column `name` of the Run `self` as a read-only view owned by it (no copy; e1 ... en are
/// computed, as the CSV computes them). Throws KeyError naming the columns.
pybind11::array Column(const pybind11::object& self, const std::string& name);
/// A per-joint series of the Run `self` ("q", "qd" (q_d), "dq", "dqd", "tau", "s", "taud", "W")
/// as a read-only (N, n) view owned by it; None for another name.
pybind11::object Matrix(const pybind11::object& self, const std::string& name);

/// A run resolved and built (validated) once, ready to execute: the command's exp::Simulation
/// (with `out`, its output folder created, locked and declared). Throws what the command
/// reports as bad input.
struct Prepared {
  std::unique_ptr<exp::Simulation> simulation;
  std::string controller;
  exp::RunSetup& setup() { return simulation->setup(); }
};
/// `reference`: None, or a Python callable (q, qd, qdd) = ref(t) that replaces the configured
/// reference (a warning says so in the run's record).
Prepared Prepare(const std::string& controller, const std::vector<std::string>& files,
                 const std::vector<std::string>& sets,
                 const pybind11::object& reference = pybind11::none(), const std::string& out = "");
/// The run and its metrics.json text, as the command computes them (and, with an `out`, its
/// two files written as the command writes them).
std::shared_ptr<Run> Execute(Prepared& p, const std::atomic<bool>* stop);

}  // namespace smclab::python
