#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "smclab/core/fields.hpp"
#include "smclab/core/progress.hpp"
#include "smclab/sim/trajectory.hpp"

namespace smclab::exp {

/// Largest |q − q_ref| over the output grid and both links [rad]; +inf when the grids differ.
double MaxJointError(const sim::Trajectory& run, const sim::Trajectory& reference);

/// A work–precision study (docs/solvers.md): one scenario per case, each method swept
/// over its tolerance (rtol, with atol = rtol · atol_ratio) or, for rk4, its fixed step, and
/// every run compared with a tight-tolerance reference run on the same output grid.
///
/// A work–precision study as it is asked for: `smclab workprec`'s options, its fields listed
/// once in WorkPrecRequestFields(); defaults are the command's.
struct WorkPrecRequest {
  std::string controller{"nnbtsmc"};
  /// Applied to every run of every case (e.g. sim.T=5).
  std::vector<std::string> set;
  /// "smooth": tanh robust term and tanh Coulomb friction (no events at all); "events": exact
  /// signs of the robust term and of Coulomb friction, held as modes and event-located.
  /// "tuned": the committed GA gains (data/gains/<controller>.ini) with tanh switching;
  /// "tanh-eps1e-4", "coulomb-eps1e-5": a steep tanh robust term or Coulomb friction. The last
  /// three are stiff. "puma560", "panda": the n-joint arms' scenarios with their tuned gains.
  std::vector<std::string> cases{"smooth", "events", "tuned", "tanh-eps1e-4", "coulomb-eps1e-5"};
  std::vector<std::string> methods{"auto", "bdf", "adams", "erk", "dopri5", "rosenbrock4", "rk4"};
  std::vector<double> rtols{1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8};
  double atol_ratio{1e-2};  ///< atol = rtol · this (not an option).
  std::vector<double> steps{1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5, 3.125e-5};  ///< rk4's h [s]
  /// The reference: CVODE BDF at this rtol; dopri5 at the same rtol gives the floor (how far
  /// two independent references disagree), below which errors are not resolved.
  double ref_rtol{1e-11};
  int repeats{3};  ///< Timed runs per point, in interleaved passes; the median is reported.
  static constexpr int kMaxRepeats = 1000;  ///< More is a typo, not a measurement.
  /// The output folder (workprec.csv, workprec.md, workprec.png); "" writes nothing.
  std::string out{"results/workprec"};
  bool plots{true};  ///< Draw workprec.png (needs matplotlib).
};
/// Every field of WorkPrecRequest, in the order --help lists them.
const core::FieldList<WorkPrecRequest>& WorkPrecRequestFields();

struct WorkPrecRow {
  std::string case_name;
  std::string method;
  double tol{0.0};  ///< rtol, or h for rk4.
  bool ok{false};
  std::string status;
  double err_q{0.0};    ///< MaxJointError against the reference [rad].
  double err_rms{0.0};  ///< max over links of |RMS_i − RMS_i,ref| [rad].
  double time_ms{0.0};  ///< Median wall time of one run (simulation only, no metrics).
  long steps{0};
  long rhs{0};  ///< RHS evaluations, Jacobian difference quotients included.
  long events{0};
};

struct WorkPrecResult {
  std::vector<WorkPrecRow> rows;
  std::vector<std::string> cases;
  std::vector<double> floor;  ///< Per case: MaxJointError(dopri5 reference, BDF reference).
};

/// Whether `row` reaches max error `target` reliably: it and every tighter setting (smaller
/// rtol or step) of its method in its case finish with err_q <= target. Where events decide
/// (stick or slip, which side of a surface), the error is not monotone in the tolerance, and
/// the fastest point that merely happens to reach a target is not a setting to recommend.
bool ReachesReliably(const WorkPrecResult& result, const WorkPrecRow& row, double target);

/// Throws core::FieldError (a bad field: case, method, tolerance, repeats) or
/// ConfigError/InputError (a bad controller or key) before any run.
void ValidateWorkPrecision(const WorkPrecRequest& request);

/// Runs the study, nothing written; a stop (hooks.stop) ends it after the run in flight with
/// core::Interrupted.
WorkPrecResult RunWorkPrecision(const WorkPrecRequest& request, const core::StudyHooks& hooks = {});

/// What a work–precision study did: its rows, its tables as written, the files written.
struct WorkPrecReport {
  WorkPrecResult result;
  std::string markdown;              ///< workprec.md (also the terminal's).
  std::string csv;                   ///< workprec.csv.
  std::vector<std::string> written;  ///< Paths, in place (empty with out = "").
};

/// The whole study: validated, its output folder created, locked and its targets checked
/// before any run; then the runs; then workprec.csv, workprec.md and, with plots, workprec.png
/// drawn from them by plot_workprec.py, all in place together or none (a stop while drawing
/// throws core::Interrupted).
WorkPrecReport WorkPrecision(const WorkPrecRequest& request, const core::StudyHooks& hooks = {});

/// The markdown summary alone.
std::string WorkPrecisionMarkdown(const WorkPrecRequest& request, const WorkPrecResult& result);

}  // namespace smclab::exp
