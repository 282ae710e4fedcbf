#pragma once
// The reproduction's inside (src/exp/reproduce/): the plan of its rows, their runs and what is
// made from them. Not part of the public API (include/smclab/exp/reproduce.hpp is).

#include <atomic>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "smclab/core/config.hpp"
#include "smclab/exp/reproduce.hpp"
#include "smclab/metrics/metrics.hpp"
#include "smclab/sim/simulate.hpp"

namespace smclab::exp {

/// A reproduction as it runs: the request with its threads resolved (>= 1) and the hooks.
struct ReproduceOptions : ReproduceRequest {
  core::ProgressCallback progress;
  const std::atomic<bool>* stop{nullptr};
};

}  // namespace smclab::exp

namespace smclab::exp::repro {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// "Reaches the trajectory": |e_i| stays within this for good (the paper's "reach the desired
/// trajectory in less than 1 second"; it gives no tolerance, 0.05 rad ≈ 3° is ours).
constexpr double kReachTol = 0.05;

// ---- The plan ----

/// The study as planned: the rows, and where each row's gains come from (the committed file,
/// or the retuned one under out/gains; empty for the preset's hand gains), and the scenario
/// files every row takes after its gains (the practical part's data/scenarios/practical.ini).
struct Plan {
  std::vector<RowSpec> rows;
  std::vector<std::string> gains_path;
  std::vector<std::string> scenario_files;
};

/// Where a retune writes a committed gains file: data/gains/X → out/gains/X.
std::string RetunedPath(const ReproduceOptions& opt, const std::string& committed_relative);
/// The rows of `rows_csv` with the paper's values of `paper_csv` (none when empty) and where each
/// row's gains come from.
Plan PlanRows(const ReproduceOptions& opt, const std::string& rows_csv = "data/reproduce_rows.csv",
              const std::string& paper_csv = "data/paper_table3.csv");
/// Row i's configuration: its preset, its gains file, the plan's scenario files, its settings,
/// the command line's, `extra`.
core::Config RowConfig(const Plan& plan, std::size_t i, const ReproduceOptions& opt,
                       const std::vector<std::string>& extra, bool with_gains = true);
/// Reruns the tuning each gains file records, its output moved to the plan's path (one tuning
/// per file). Returns the wall time.
double RetuneRows(const Plan& plan, const ReproduceOptions& opt, std::vector<std::string>* retuned);

// ---- The runs ----

struct RowResult {
  sim::Trajectory traj;
  sim::IntegrationSummary summary;
  bool has_metrics{false};
  metrics::Metrics m;
  double reach{kNaN};  // max over links of the reach time
  // Robustness over the seeds: per metric, mean and sample standard deviation, and the largest.
  std::map<std::string, std::pair<double, double>> robust;
  std::map<std::string, double> robust_max;
  int robust_failures{0};
};

/// The simulations of the whole study counted as one: every RunRows call ticks the same count,
/// so the command line shows one bar with one ETA.
struct RunCounter {
  const ReproduceOptions& opt;
  double total{0.0};
  std::atomic<long> done{0};
  void Tick(const std::string& what);
};

/// The main run of every row (the paper scenario, kept whole for the figures) and its
/// robustness over opt.seeds noise seeds held out from tuning.
std::vector<RowResult> RunRows(const Plan& plan, const ReproduceOptions& opt, RunCounter* count);

/// The rows' results looked up by name; NaN for a row that is not in the table.
struct Results {
  const std::vector<RowSpec>& rows;
  const std::vector<RowResult>& res;
  int Index(const std::string& name) const {
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (rows[i].name == name) return static_cast<int>(i);
    }
    return -1;
  }
  const RowResult* Find(const std::string& name) const {
    const int i = Index(name);
    return i < 0 ? nullptr : &res[i];
  }
  double Rms(const std::string& name, int j) const {
    const RowResult* r = Find(name);
    return r ? r->m.joint[j].rms : kNaN;
  }
  /// "rms1", "rms2", "rms" (their sum), "tv" (TV(τ1)/s + TV(τ2)/s), "reach".
  double Metric(const std::string& name, const std::string& metric) const {
    const RowResult* r = Find(name);
    if (r == nullptr) return kNaN;
    if (metric == "rms1") return r->m.joint[0].rms;
    if (metric == "rms2") return r->m.joint[1].rms;
    if (metric == "rms") return r->m.joint[0].rms + r->m.joint[1].rms;
    if (metric == "tv") return r->m.joint[0].tv_per_s + r->m.joint[1].tv_per_s;
    if (metric == "reach") return r->reach;
    return kNaN;
  }
  /// Is the difference of the robustness means bigger than twice the larger deviation?
  std::string Separated(const std::string& a, const std::string& b, const std::string& k) const {
    const RowResult *ra = Find(a), *rb = Find(b);
    if (ra == nullptr || rb == nullptr) return "–";
    const auto ia = ra->robust.find(k), ib = rb->robust.find(k);
    if (ia == ra->robust.end() || ib == rb->robust.end()) return "–";
    const double d = std::abs(ia->second.first - ib->second.first);
    const double s = std::max(ia->second.second, ib->second.second);
    return d > 2.0 * s ? "yes" : "no";
  }
};

// ---- The paper part's tables and report ----

std::string Table3Csv(const std::vector<RowSpec>& rows, const std::vector<RowResult>& res, int S);
std::string Table3Markdown(const std::vector<RowSpec>& rows, const std::vector<RowResult>& res,
                           int S, std::uint64_t first_seed);
std::string ReportRun(const Plan& plan, const Results& r, const ReproduceOptions& opt,
                      double retune_seconds, const std::string& table_md);
std::string ReportClaims(const Results& r, const core::Config& base);
std::string ReportDifferences(const Results& r, int S, double T);
/// "NNBTSMCWGA rms1 0.0304 < NNBSMC 0.08333 (holds)", one per check.
std::string ChecksText(const Claim& claim, const ClaimVerdict& v);

// ---- The practical part: the paper's rows on a digital controller driving limited motors ----

constexpr const char* kPracticalScenario = "data/scenarios/practical.ini";
/// The weighted-sum (RMS-only) GA's results the fronts are compared with: one tuning per preset
/// over the same scenarios, its last population in <preset>.checkpoint.json.
constexpr const char* kPracticalGaDir = "data/pareto/practical/ga";
/// "Tracks in the practical scenario": RMS over the window (t >= 2 s) at most this per link...
constexpr double kPracticalWindowRms = 0.01;
/// ...and the whole-run RMS₁ + RMS₂ within this factor of the same gains' continuous-time value.
constexpr double kPracticalRatio = 1.25;

struct Practical {
  Plan plan;        ///< The rows with the practical scenario file.
  Plan continuous;  ///< The same rows and gains without it.
  std::vector<RowResult> res, cont;
};

Practical PlanPractical(const ReproduceOptions& opt);
/// Whole-run RMS₁+RMS₂ in the practical scenario over the continuous-time one.
double PracticalRatio(const Practical& p, std::size_t i);
bool PracticalTracks(const Practical& p, std::size_t i);

/// One front (or the GA's results) of one surface in the objectives of its tuning.
struct FrontPoint {
  std::string row, source;  ///< source: "nsga2" (a front member) or "ga" (mapped GA result).
  int member{-1};
  double rms{kNaN}, chatter{kNaN};
  bool knee{false}, feasible{true};
};
struct FrontComparison {
  std::string row, preset, gains;
  int members{0};
  double hv_front{kNaN}, hv_ga{kNaN};
  int ga_points{0}, ga_feasible{0}, ga_dominated{0};
  /// The lowest rms of each set and the chatter that comes with it (every GA point, feasible
  /// or not: what the RMS-only GA buys its tracking with).
  double front_rms{kNaN}, front_chatter{kNaN}, ga_rms{kNaN}, ga_chatter{kNaN};
  std::string skipped;  ///< Why the GA comparison was not made (empty when it was).
};

/// The fronts of the practical rows whose gains are an NSGA-II knee, and, for each, the
/// weighted-sum GA's last population (plus its refined best) mapped into the front's objectives
/// on the front's training scenarios, compared by hypervolume against the front's reference
/// point. GA points that fail a run or a constraint of the front count for nothing, as
/// infeasible members do in the front's own hypervolume.
std::vector<FrontComparison> CompareFronts(const Practical& p, const ReproduceOptions& opt,
                                           std::vector<FrontPoint>* points);

std::string PracticalCsv(const Practical& p, int S);
std::string FrontsCsv(const std::vector<FrontPoint>& points);
std::string ComparisonCsv(const std::vector<FrontComparison>& fronts);
/// The report's practical section: the table, the fronts against the GA, the claims again.
std::string ReportPractical(const Practical& p, const std::vector<FrontComparison>& fronts,
                            const ReproduceOptions& opt);

}  // namespace smclab::exp::repro
