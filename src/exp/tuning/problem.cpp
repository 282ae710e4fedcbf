// The tuning problem: a candidate's genes written into a typed controller spec and scored on
// prepared scenarios (docs/design.md, "Tuning").
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>

#include "smclab/core/error.hpp"
#include "smclab/core/format.hpp"
#include "smclab/core/parallel.hpp"
#include "smclab/core/version.hpp"
#include "smclab/exp/run.hpp"
#include "smclab/exp/tuning.hpp"

namespace smclab::exp {

namespace {

/// Applies one --bound; returns the indices of the genes it bounds.
std::vector<std::size_t> ApplyBound(const std::string& text, std::vector<control::Gene>* genes) {
  const auto eq = text.find('='), colon = text.find(':', eq == std::string::npos ? 0 : eq);
  if (eq == std::string::npos || colon == std::string::npos) {
    throw core::FieldError("bound", text, "must be name=lo:hi, e.g. Kv=1:400");
  }
  const std::string name = text.substr(0, eq);
  const auto lo = core::ParseDouble(text.substr(eq + 1, colon - eq - 1));
  const auto hi = core::ParseDouble(text.substr(colon + 1));
  if (!lo || !hi) {
    throw core::FieldError("bound", text, "lo and hi must be finite numbers");
  }
  if (!(*lo < *hi)) {
    throw core::FieldError("bound", text, "lo must be below hi");
  }
  std::vector<std::size_t> matched;
  std::string names;
  for (std::size_t i = 0; i < genes->size(); ++i) {
    control::Gene& g = (*genes)[i];
    names += (names.empty() ? "" : ", ") + g.name;
    // A per-joint gene's name is its base and the joint's number (Kv1, Kv12; a registered
    // law's k1_1): the base alone bounds every joint.
    std::string base = g.name;
    while (!base.empty() && std::isdigit(static_cast<unsigned char>(base.back()))) base.pop_back();
    if (!base.empty() && base.back() == '_') base.pop_back();
    const bool base_match = g.component >= 0 && base == name;
    if (g.name != name && !base_match) continue;
    matched.push_back(i);
    if (!g.domain.Contains(*lo) || !g.domain.Contains(*hi)) {
      throw core::FieldError("bound", text,
                             "" + g.name + " (" + g.key + ") must be " + g.domain.Describe());
    }
    if (g.log && !(*lo > 0.0)) {
      throw core::FieldError("bound", text,
                             "" + g.name + " is searched on a log scale, lo must be > 0");
    }
    g.lo = *lo;
    g.hi = *hi;
  }
  if (matched.empty()) {
    throw core::FieldError(
        "bound", text, "unknown gene '" + name + "' for this controller (genes: " + names + ")");
  }
  return matched;
}

/// A per-joint metric summed (the objectives of RMS and chattering: RMS1 + RMS2 + ... in joint
/// order) or its largest value over the joints.
double SumOverJoints(const metrics::Metrics& m, double metrics::JointMetrics::*f) {
  double sum = 0.0;
  for (const metrics::JointMetrics& j : m.joint) sum += j.*f;
  return sum;
}
double MaxOverJoints(const metrics::Metrics& m, double metrics::JointMetrics::*f) {
  double most = -std::numeric_limits<double>::infinity();
  for (const metrics::JointMetrics& j : m.joint) most = std::max(most, j.*f);
  return most;
}

}  // namespace

TuningProblem::TuningProblem(TuneSpec spec)
    : spec_(std::move(spec)), base_(ResolveConfig(spec_.preset, spec_.config_files, spec_.sets)) {
  // Every key of the base configuration checked (not only the controller's), its arm built once.
  const RunSetup base_run = BuildRun(base_);
  base_spec_ = control::ControllerSpecFromConfig(base_, base_run.scenario.num_joints());
  genes_ = control::DeclareGenes(base_spec_);
  control::ScaleGeneBounds(base_, base_run.scenario, &genes_);  // before the user's, absolute
  std::vector<std::string> bounded_by(genes_.size());           // a gene bounded twice: refused
  for (const auto& b : spec_.bounds) {
    for (std::size_t i : ApplyBound(b, &genes_)) {
      if (!bounded_by[i].empty()) {
        throw core::FieldError("bound", b,
                               genes_[i].name + " is bounded already by {bound} '" + bounded_by[i] +
                                   "'; give each gene one bound");
      }
      bounded_by[i] = b;
    }
  }
  if (spec_.train_seeds.empty()) throw std::invalid_argument("tuning needs a training seed");
  // Bounded, so that a weighted score stays finite (a checkpoint holds it as a number) and a
  // failed run's penalty keeps its meaning: worse than any run that finishes.
  const auto check = [](const char* field, double v, bool positive) {
    if (!(positive ? v > 0.0 : v >= 0.0) || !(v <= TuneSpec::kMaxCostWeight)) {
      throw core::FieldError(field, core::ShortestNumber(v),
                             std::string("must be a number in ") + (positive ? "(0, " : "[0, ") +
                                 core::ShortestNumber(TuneSpec::kMaxCostWeight) + "]");
    }
  };
  check("w_chatter", spec_.w_chatter, false);
  check("w_effort", spec_.w_effort, false);
  check("penalty", spec_.penalty, true);
  train_ = BuildCases(spec_.Training());   // every profile and scenario file builds
  holdout_ = BuildCases(spec_.HeldOut());  // once: the GA's winner and every front member
  for (Case& c : holdout_) c.held_out = true;
  // The base gains as a run of the base configuration has them (a preset's read per unit of
  // the arm's inertia, control::ScalePresetGains): where the search starts.
  control::ScalePresetGains(base_, base_run.scenario, &base_spec_);
  arm_limits_ = !base_run.scenario.arm->uses_masses() && base_run.scenario.saturates() &&
                base_run.sim.mode == sim::SimOptions::Mode::kSampled;
  for (const ScenarioSpec& h : spec_.HeldOut()) {
    for (const Case& t : train_) {
      if (h == t.spec) {
        throw std::invalid_argument("held-out scenario (seed " + std::to_string(h.seed) +
                                    ") is also a training scenario");
      }
    }
  }
  // Both corners of the box and the base gains must build (catches a bad bound now).
  (void)control::MakeController(SpecAt(std::vector<double>(genes_.size(), 0.0)),
                                train_.front().scenario);
  (void)control::MakeController(SpecAt(std::vector<double>(genes_.size(), 1.0)),
                                train_.front().scenario);
  (void)control::MakeController(base_spec_, train_.front().scenario);
}

TuningProblem::Case TuningProblem::BuildCase(const ScenarioSpec& sc) const {
  std::vector<std::string> sets = spec_.sets;
  sets.push_back("noise.seed=" + std::to_string(sc.seed));
  if (!sc.profile.empty()) sets.push_back("mass.profile=" + sc.profile);
  std::vector<std::string> files = spec_.config_files;
  files.insert(files.end(), sc.files.begin(), sc.files.end());
  const core::Config config = ResolveConfig(spec_.preset, files, sets);
  // The scenario first: the controller takes its joint count from the arm already built (a
  // model file is read once per case).
  plant::Scenario scenario = plant::ScenarioFromConfig(config);
  control::ControllerSpec controller =
      control::ControllerSpecFromConfig(config, scenario.num_joints());
  Case c{sc, std::move(controller), std::move(scenario), sim::SimOptionsFromConfig(config),
         metrics::MetricsOptionsFromConfig(config)};
  // A scenario file may set controller keys (e.g. saturated_adaptation), not other genes.
  const std::vector<control::Gene> genes = control::DeclareGenes(c.controller);
  bool same = genes.size() == genes_.size();
  for (std::size_t i = 0; same && i < genes.size(); ++i) same = genes[i].name == genes_[i].name;
  if (!same) {
    throw core::InputError("scenario files '" + (sc.files.empty() ? "" : sc.files.front()) +
                           "': change the controller's genes (its kind, surface or switching); "
                           "a scenario may set the plant, the simulation and controller options");
  }
  return c;
}

std::vector<TuningProblem::Case> TuningProblem::BuildCases(
    const std::vector<ScenarioSpec>& scenarios) const {
  std::vector<Case> cases;
  for (const ScenarioSpec& sc : scenarios) cases.push_back(BuildCase(sc));
  return cases;
}

control::ControllerSpec TuningProblem::WithGenes(const std::vector<double>& u,
                                                 control::ControllerSpec spec) const {
  for (std::size_t i = 0; i < genes_.size(); ++i) genes_[i].Write(genes_[i].Decode(u[i]), &spec);
  return spec;
}

int TuningProblem::joints() const { return base_spec_.joints; }

std::string TuningProblem::ScoreName() const {
  const int n = joints();
  return n == 2 ? "RMS1+RMS2" : n == 1 ? "RMS1" : "RMS1+...+RMS" + std::to_string(n);
}

control::ControllerSpec TuningProblem::SpecAt(const std::vector<double>& u) const {
  return WithGenes(u, base_spec_);
}

std::vector<std::string> TuningProblem::Assignments(const std::vector<double>& u) const {
  std::map<std::string, std::vector<std::string>> joints;  // key → one value per joint
  std::vector<std::string> out;
  for (std::size_t i = 0; i < genes_.size(); ++i) {
    const control::Gene& g = genes_[i];
    const std::string v = core::FormatNumber("%.17g", g.Decode(u[i]));
    if (g.component < 0) {
      out.push_back(g.key + "=" + v);
    } else {
      std::vector<std::string>& values = joints[g.key];
      if (values.size() <= static_cast<std::size_t>(g.component)) values.resize(g.component + 1);
      values[static_cast<std::size_t>(g.component)] = v;
    }
  }
  for (const auto& [k, values] : joints) {
    std::string list;
    for (const std::string& v : values) list += (list.empty() ? "" : ",") + v;
    out.push_back(k + "=" + list);
  }
  return out;
}

std::vector<double> TuningProblem::BaseGenes() const {
  std::vector<double> u;
  for (const control::Gene& g : genes_) u.push_back(g.Encode(g.Read(base_spec_)));
  return u;
}

/// One case's run, advanced in rounds: its controller and its simulation (score only unless
/// the cost needs the metrics), the lower bound of its cost so far, and its cost at the end.
class TuningProblem::CaseRun {
 public:
  CaseRun(const TuningProblem& p, const std::vector<double>& u, const Case& c)
      : p_(p),
        c_(c),
        full_(p.spec_.w_chatter != 0.0 || p.spec_.w_effort != 0.0),
        controller_(control::MakeController(p.WithGenes(u, c.controller), c.scenario)),
        sim_(c.scenario, *controller_, Options(c, full_)) {}

  void AdvanceTo(double t) { sim_.AdvanceTo(t); }
  bool done() const { return sim_.done(); }
  /// RMS₁ + RMS₂ of the tracking so far over the whole run's grid: never above the final RMS,
  /// and so never above the cost of a run that finishes (the weights add non-negative terms);
  /// nor above the penalty, the least a run that fails costs.
  double LowerBound() const {
    const sim::TrackingSums& tr = sim_.tracking();
    const double n = static_cast<double>(sim_.grid_points());
    double sum = 0.0;
    for (Eigen::Index j = 0; j < tr.sum_sq.size(); ++j) sum += std::sqrt(tr.sum_sq[j] / n);
    return std::min(sum, p_.spec_.penalty);
  }

  /// Runs to the end: RMS1 + RMS2 (+ weights), or the penalty of a failed run (*failed set).
  double Cost(bool* failed, std::string* status) {
    const sim::SimulationResult r = sim_.Finish();
    const double T = c_.sim.t_final;
    bool scored = false;  // the run finished with at least one grid point to score
    double cost = 0.0;
    if (!full_) {
      // Score only: RMS1 + RMS2 from the tracking sums on the same grid, equal to simulate's
      // metric bit for bit, with no trajectory and no second controller evaluation per point.
      scored = r.summary.ok && r.tracking.n >= 1;
      const VecN rms = r.tracking.Rms();
      for (Eigen::Index j = 0; j < rms.size(); ++j) cost += rms[j];  // in joint order
    } else {
      scored = r.summary.ok && r.trajectory.size() >= 2;
      if (scored) {
        const metrics::Metrics m = metrics::ComputeMetrics(r.trajectory, c_.metrics);
        cost = SumOverJoints(m, &metrics::JointMetrics::rms);
        cost += p_.spec_.w_chatter * SumOverJoints(m, &metrics::JointMetrics::tv_per_s);
        cost += p_.spec_.w_effort * m.effort;
      }
    }
    if (!scored) {
      *failed = true;
      if (status) *status = sim::ToString(r.summary.status);
      // Graded so that the GA still sees which failures got further.
      return p_.spec_.penalty * (1.0 + (T - r.summary.t_end) / T);
    }
    if (!std::isfinite(cost)) {
      *failed = true;
      if (status) *status = "non-finite-cost";
      return 2.0 * p_.spec_.penalty;
    }
    if (p_.arm_limits_) {
      std::string which;
      if (const double excess = p_.ArmLimitExcess(r.tracking, c_, &which); excess > 0.0) {
        *failed = true;
        if (status) *status = which;
        return p_.spec_.penalty * (1.0 + std::min(1.0, excess));  // graded: how far past
      }
    }
    *failed = false;
    return cost;
  }

 private:
  static sim::SimOptions Options(const Case& c, bool full) {
    sim::SimOptions o = c.sim;
    o.record_trajectory = full;
    return o;
  }
  const TuningProblem& p_;
  const Case& c_;
  bool full_;
  std::unique_ptr<control::Controller> controller_;
  sim::Simulation sim_;
};

double TuningProblem::ArmLimitExcess(const sim::TrackingSums& tr, const Case& c,
                                     std::string* which) const {
  if (tr.samples < 2) return 0.0;
  const double T = c.sim.t_final;
  const double f = c.held_out ? 1.0 : kTrainingMargin;
  const double max_share = f * kMaxSatShare;
  double excess = 0.0;
  for (int i = 0; i < c.scenario.num_joints(); ++i) {
    const double limit = c.scenario.tau_max[i];
    if (!(limit > 0.0)) continue;
    const double share = tr.at_limit[i] / static_cast<double>(tr.samples);
    if (share > max_share) {
      excess += (share - max_share) / max_share;
      *which = "saturated";
    }
    const double rate = tr.tv[i] / T, bound = f * kMaxTvPerLimit * limit;
    if (rate > bound) {
      excess += (rate - bound) / bound;
      if (which->empty()) *which = "chattering";
    }
  }
  return excess;
}

double TuningProblem::CaseCost(const std::vector<double>& u, const Case& c, bool* failed,
                               std::string* status) const {
  return CaseRun(*this, u, c).Cost(failed, status);
}

tune::MultiEvaluation TuningProblem::CasesObjectives(const std::vector<double>& u,
                                                     const std::vector<Case>& cases) const {
  constexpr std::size_t kAll = kObjectiveNames.size();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::array<double, kAll> agg{};  // every objective, aggregated over the completed runs
  tune::MultiEvaluation e;
  int completed = 0;
  double rms_lo = 0.0, rms_hi = 0.0;  // for rms_spread
  for (const Case& c : cases) {
    const auto controller = control::MakeController(WithGenes(u, c.controller), c.scenario);
    const sim::SimulationResult r = sim::Simulate(c.scenario, *controller, c.sim);
    if (!r.summary.ok || r.trajectory.size() < 2) {
      const double T = c.sim.t_final;
      e.violation = std::max(e.violation, 1.0 + (T - r.summary.t_end) / T);
      continue;
    }
    const metrics::Metrics mt = metrics::ComputeMetrics(r.trajectory, c.metrics);
    std::array<double, kAll> v{};
    v[static_cast<int>(Objective::kRms)] = SumOverJoints(mt, &metrics::JointMetrics::rms);
    v[static_cast<int>(Objective::kChatter)] = SumOverJoints(mt, &metrics::JointMetrics::tv_per_s);
    v[static_cast<int>(Objective::kPeakTau)] = MaxOverJoints(mt, &metrics::JointMetrics::peak_tau);
    v[static_cast<int>(Objective::kEffort)] = mt.effort;
    v[static_cast<int>(Objective::kRmsWindow)] =
        MaxOverJoints(mt, &metrics::JointMetrics::rms_window);
    const double rms = v[static_cast<int>(Objective::kRms)];
    rms_lo = completed == 0 ? rms : std::min(rms_lo, rms);
    rms_hi = completed == 0 ? rms : std::max(rms_hi, rms);
    for (std::size_t k = 0; k < kAll; ++k) {
      agg[k] = spec_.aggregate == Aggregate::kWorst
                   ? (completed == 0 ? v[k] : std::max(agg[k], v[k]))
                   : agg[k] + v[k];
    }
    ++completed;
  }
  agg[static_cast<int>(Objective::kRmsSpread)] =
      rms_lo > 0.0 ? rms_hi / rms_lo : (rms_hi > 0.0 ? kInf : 1.0);
  for (std::size_t k = 0; k < kAll; ++k) {
    double& a = agg[k];
    if (completed == 0) {
      a = spec_.penalty;
    } else if (k == static_cast<std::size_t>(Objective::kRmsSpread)) {
      // a ratio, not a sum: not divided by the count
    } else if (spec_.aggregate == Aggregate::kMean) {
      a /= completed;
    }
    if (!std::isfinite(a)) {
      a = spec_.penalty;
      e.violation = std::max(e.violation, 1.0);
    }
  }
  for (Objective o : spec_.objectives) e.objectives.push_back(agg[static_cast<int>(o)]);
  if (completed > 0) {  // constraints count only when the runs themselves succeeded
    for (const ObjectiveBound& b : spec_.constraints) {
      const double x = agg[static_cast<int>(b.objective)];
      if (x > b.bound) e.violation += (x - b.bound) / b.bound;
    }
  }
  return e;
}

tune::MultiEvaluation TuningProblem::EvaluateObjectives(const std::vector<double>& u) const {
  return CasesObjectives(u, train_);
}

tune::MultiEvaluation TuningProblem::EvaluateObjectivesOn(
    const std::vector<double>& u, const std::vector<ScenarioSpec>& scenarios) const {
  return CasesObjectives(u, BuildCases(scenarios));
}

double TuningProblem::ScenarioCost(const std::vector<double>& u, std::uint64_t seed, bool* failed,
                                   const std::string& profile, std::string* status) const {
  return CaseCost(u, BuildCase({seed, profile, {}}), failed, status);
}

tune::Evaluation TuningProblem::Evaluate(const std::vector<double>& u) const {
  tune::Evaluation e;
  for (const Case& c : train_) {
    bool failed = false;
    const double cost = CaseCost(u, c, &failed, nullptr);
    e.cost = spec_.aggregate == Aggregate::kWorst ? std::max(e.cost, cost) : e.cost + cost;
    e.failed = e.failed || failed;
  }
  if (spec_.aggregate == Aggregate::kMean) e.cost /= static_cast<double>(train_.size());
  return e;
}

tune::Evaluation TuningProblem::EvaluateParallel(const std::vector<double>& u, int threads) const {
  std::vector<double> cost(train_.size());
  std::vector<char> failed(train_.size(), 0);
  core::ParallelFor(static_cast<int>(train_.size()), threads, [&](int k) {
    bool f = false;
    cost[k] = CaseCost(u, train_[k], &f, nullptr);
    failed[k] = f;
  });
  tune::Evaluation e;  // aggregated in order, as Evaluate does
  for (std::size_t k = 0; k < train_.size(); ++k) {
    e.cost = spec_.aggregate == Aggregate::kWorst ? std::max(e.cost, cost[k]) : e.cost + cost[k];
    e.failed = e.failed || failed[k];
  }
  if (spec_.aggregate == Aggregate::kMean) e.cost /= static_cast<double>(train_.size());
  return e;
}

tune::Evaluation TuningProblem::Evaluate(const std::vector<double>& u,
                                         const tune::StopCheck& may_stop) const {
  if (!may_stop) return Evaluate(u);
  std::vector<std::unique_ptr<CaseRun>> runs;
  for (const Case& c : train_) runs.push_back(std::make_unique<CaseRun>(*this, u, c));
  std::vector<double> cost(train_.size(), 0.0);
  std::vector<char> finished(train_.size(), 0);
  tune::Evaluation e;
  const bool worst = spec_.aggregate == Aggregate::kWorst;
  const double T = train_.front().sim.t_final;
  // Rounds of simulated time, doubling from T/64: the tracking error of a run is mostly its
  // transient, so the bound is close to the cost after the first rounds.
  for (double t = T / 64.0;; t = std::min(T, 2.0 * t)) {
    double bound = 0.0;  // aggregated as the cost is, in the same order
    for (std::size_t k = 0; k < runs.size(); ++k) {
      if (!finished[k]) {
        runs[k]->AdvanceTo(t);
        if (runs[k]->done()) {
          bool failed = false;
          cost[k] = runs[k]->Cost(&failed, nullptr);
          finished[k] = 1;
          e.failed = e.failed || failed;
        }
      }
      const double v = finished[k] ? cost[k] : runs[k]->LowerBound();
      bound = worst ? std::max(bound, v) : bound + v;
    }
    if (!worst) bound /= static_cast<double>(runs.size());
    if (std::all_of(finished.begin(), finished.end(), [](char f) { return f != 0; })) {
      e.cost = bound;  // every case finished: the exact cost, as Evaluate(u) computes it
      return e;
    }
    if (may_stop(bound)) return {bound, false, true};
  }
}

Score TuningProblem::ScoreOn(const std::vector<double>& u, const std::vector<std::uint64_t>& seeds,
                             int threads) const {
  return ScoreOnScenarios(u, spec_.SeedsTimesProfiles(seeds), threads);
}

Score TuningProblem::ScoreOnScenarios(const std::vector<double>& u,
                                      const std::vector<ScenarioSpec>& scenarios, int threads,
                                      const std::function<void(int)>& on_done) const {
  return ScoreCases(u, BuildCases(scenarios), threads, on_done);
}

Score TuningProblem::ScoreHeldOut(const std::vector<double>& u, int threads,
                                  const std::function<void(int)>& on_done) const {
  return ScoreCases(u, holdout_, threads, on_done);
}

tune::MultiEvaluation TuningProblem::EvaluateHeldOutObjectives(const std::vector<double>& u) const {
  return CasesObjectives(u, holdout_);
}

Score TuningProblem::ScoreCases(const std::vector<double>& u, const std::vector<Case>& cases,
                                int threads, const std::function<void(int)>& on_done) const {
  Score s;
  const std::size_t n = cases.size();
  s.per_scenario.resize(n);
  std::vector<char> failed(n, 0);
  std::vector<std::string> status(n);
  std::mutex mu;
  int done = 0;
  core::ParallelFor(static_cast<int>(n), threads, [&](int i) {
    bool f = false;
    s.per_scenario[i] = CaseCost(u, cases[i], &f, &status[i]);
    failed[i] = f;
    if (on_done) {
      std::lock_guard<std::mutex> lock(mu);
      on_done(++done);
    }
  });
  for (std::size_t i = 0; i < n; ++i) {
    s.mean += s.per_scenario[i];
    s.worst = std::max(s.worst, s.per_scenario[i]);
    s.failures += failed[i];
    if (failed[i]) ++s.failure_status[status[i]];
  }
  if (n > 0) s.mean /= static_cast<double>(n);
  for (double v : s.per_scenario) s.stddev += (v - s.mean) * (v - s.mean);
  if (n > 1) s.stddev = std::sqrt(s.stddev / static_cast<double>(n - 1));
  return s;
}

namespace {
/// section → key → value of the gains at u, sorted as the INI holds them.
std::map<std::string, std::map<std::string, std::string>> GainSections(
    const TuningProblem& problem, const std::vector<double>& u) {
  std::map<std::string, std::map<std::string, std::string>> sections;
  for (const auto& a : problem.Assignments(u)) {
    const auto eq = a.find('='), dot = a.find('.');
    sections[a.substr(0, dot)][a.substr(dot + 1, eq - dot - 1)] = a.substr(eq + 1);
  }
  return sections;
}
}  // namespace

std::string OnBoundsLine(const TuningProblem& problem, const std::vector<double>& u) {
  std::string list;
  int count = 0;
  const std::vector<control::Gene>& genes = problem.genes();
  for (std::size_t i = 0; i < genes.size() && i < u.size(); ++i) {
    const bool lower = u[i] <= kOnBoundTol, upper = u[i] >= 1.0 - kOnBoundTol;
    if (!lower && !upper) continue;
    list += (list.empty() ? "" : ", ") + genes[i].name + " = " +
            core::FormatNumber("%.6g", lower ? genes[i].lo : genes[i].hi) +
            (lower ? " (lower)" : " (upper)");
    ++count;
  }
  if (count == 0) return "";
  return "on a bound: " + std::to_string(count) + " of " + std::to_string(genes.size()) +
         " genes (" + list +
         "); the score may improve beyond the box: widen it (--bound NAME=LO:HI) or score a "
         "practical objective (docs/practical.md)";
}

std::vector<std::pair<std::string, std::string>> GainsAt(const TuningProblem& problem,
                                                         const std::vector<double>& u) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [sec, kv] : GainSections(problem, u)) {
    for (const auto& [k, v] : kv) out.emplace_back(sec + "." + k, v);
  }
  return out;
}

std::string GainsIni(const TuningProblem& problem, const std::vector<double>& u,
                     const std::vector<std::string>& comments) {
  std::string out = "# written by " + core::VersionLine() + "\n";
  for (const auto& c : comments) out += "# " + c + "\n";
  for (const auto& [sec, kv] : GainSections(problem, u)) {
    out += "[" + sec + "]\n";
    for (const auto& [k, v] : kv) out += k + " = " + v + "\n";
  }
  return out;
}

}  // namespace smclab::exp
