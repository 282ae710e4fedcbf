#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "smclab/control/controller_spec.hpp"
#include "smclab/core/config.hpp"
#include "smclab/core/limits.hpp"
#include "smclab/metrics/metrics.hpp"
#include "smclab/sim/options.hpp"
#include "smclab/sim/simulate.hpp"
#include "smclab/tune/ga.hpp"
#include "smclab/tune/nsga2.hpp"

namespace smclab::exp {

/// One scenario a candidate is scored on: a noise seed, a mass profile ("" = the configured one)
/// and configuration files merged after the tuning's own (before its --set), e.g.
/// data/scenarios/practical.ini.
struct ScenarioSpec {
  std::uint64_t seed{1};
  std::string profile;
  std::vector<std::string> files;
  bool operator==(const ScenarioSpec&) const = default;
};

/// Training and held-out scenario sets read from a --scenarios file: CSV lines
/// `set,first_seed,seeds,profiles,configs` (set = train | holdout; profiles and configs
/// space-separated, '-' for none); each line is seeds × profiles × (its configs merged together).
/// Throws core::InputError naming the file, line and field.
struct ScenarioSets {
  std::vector<ScenarioSpec> train, holdout;
};
ScenarioSets LoadScenarioSets(const std::string& path, long max_runs = core::kDefaultMaxRuns);

/// How a candidate's costs over its training scenarios become one (--aggregate).
enum class Aggregate { kMean, kWorst };
inline constexpr core::NameTable<Aggregate, 2> kAggregateNames{
    {{Aggregate::kMean, "mean"}, {Aggregate::kWorst, "worst"}}};

/// Objectives of multi-objective tuning (--objectives) and what --constraint may bound, each
/// aggregated over the scenarios like the cost: rms = RMS₁ + RMS₂ (the paper's), chatter =
/// TV(τ₁)/s + TV(τ₂)/s after the transient window, peak_tau = max over joints of peak |τ|,
/// effort = ∫τᵀτ dt, rms_window = max over joints of the RMS over the window [window_start, T]
/// (docs/practical.md: RMS₁, RMS₂ for t ≥ 2 s). rms_spread = the largest over the smallest rms of
/// the scenarios, whatever --aggregate says: 1 when the gains track alike everywhere, 1.25 when
/// e.g. the sampled, saturated scenario costs 25 % more RMS than the continuous one.
enum class Objective { kRms, kChatter, kPeakTau, kEffort, kRmsWindow, kRmsSpread };
inline constexpr core::NameTable<Objective, 6> kObjectiveNames{
    {{Objective::kRms, "rms"},
     {Objective::kChatter, "chatter"},
     {Objective::kPeakTau, "peak_tau"},
     {Objective::kEffort, "effort"},
     {Objective::kRmsWindow, "rms_window"},
     {Objective::kRmsSpread, "rms_spread"}}};

/// A constraint on an aggregated objective (--constraint rms<=0.1): a candidate above its bound
/// is infeasible by (value − bound)/bound, judged by constrained domination, not a penalty that
/// shapes the front.
struct ObjectiveBound {
  Objective objective{Objective::kRms};
  double bound{0.0};  ///< > 0.
};

/// What to tune and how to score it (docs/design.md, "Tuning"): "simulate and score" over
/// training scenarios. Made from a TuneRequest by PlanTune (exp/tune.hpp).
struct TuneSpec {
  std::string preset;
  std::vector<std::string> config_files;
  std::vector<std::string> sets;
  std::vector<std::string> bounds;  ///< --bound name=lo:hi ("Kv" sets Kv1 and Kv2)
  std::vector<std::uint64_t> train_seeds{1};
  std::vector<std::uint64_t> holdout_seeds;
  /// Mass profiles (values of mass.profile) each seed is run with; empty = the configured one.
  /// Training and held-out scenarios are seeds × profiles.
  std::vector<std::string> profiles;
  /// --scenarios FILE: the sets, replacing seeds × profiles (empty = not given).
  std::string scenarios_file;
  std::vector<ScenarioSpec> train_scenarios, holdout_scenarios;
  Aggregate aggregate{Aggregate::kMean};
  /// --algorithm nsga2: the objectives, in the order given.
  std::vector<Objective> objectives;
  std::vector<ObjectiveBound> constraints;  ///< --algorithm nsga2 --constraint NAME<=VALUE
  /// The training and held-out scenarios: the file's, else seeds × profiles (profile-major).
  std::vector<ScenarioSpec> Training() const;
  /// `seeds` × the mass profiles, profile-major.
  std::vector<ScenarioSpec> SeedsTimesProfiles(const std::vector<std::uint64_t>& seeds) const;
  std::vector<ScenarioSpec> HeldOut() const;
  double w_chatter{0.0};  ///< Weight on TV(τ1) + TV(τ2) per second [rad per N·m/s].
  double w_effort{0.0};   ///< Weight on ∫τᵀτ dt.
  double penalty{10.0};   ///< Cost of a failed run: penalty·(1 + unfinished fraction).
  /// The largest weight or penalty a tuning takes (w_chatter, w_effort, penalty).
  static constexpr double kMaxCostWeight = 1e6;
};

/// Score of one candidate over a scenario set.
struct Score {
  double mean{0}, stddev{0};
  double worst{0};  ///< The largest per-scenario cost.
  int failures{0};
  std::vector<double> per_scenario;
  /// Failed scenarios by status ("event-budget", "cvode-failure", ...), for the summary.
  std::map<std::string, int> failure_status;
};

/// The objective the GA and NLopt minimise, bound to a configuration. Immutable after
/// construction (validates everything then, and runs nothing), thread-safe.
///
/// Text is read once, at construction: the base controller spec, and one scenario with its
/// simulation and metric options per training seed × profile. A candidate u is then typed all
/// the way: each gene writes Decode(u_i) into a copy of the base spec (Gene::Write), and
/// MakeController builds it on each prepared scenario. Assignments() is the same candidate as
/// text, for the gains file; scoring the file read back gives the same cost (tested).
class TuningProblem {
 public:
  /// Throws ConfigError/InputError/std::invalid_argument for a bad preset, key, gene or bound.
  explicit TuningProblem(TuneSpec spec);

  const std::vector<control::Gene>& genes() const { return genes_; }
  const TuneSpec& spec() const { return spec_; }
  /// The joints of the tuned arm, and the score's name: "RMS1+RMS2" for the paper's arm,
  /// "RMS1+...+RMSn" for n joints.
  int joints() const;
  std::string ScoreName() const;
  /// The base configuration (preset, files, sets) with no gene applied.
  const core::Config& base() const { return base_; }
  /// The controller of the base configuration, as built once.
  const control::ControllerSpec& base_spec() const { return base_spec_; }

  /// The base spec with the genes at unit-space point u written in.
  control::ControllerSpec SpecAt(const std::vector<double>& u) const;
  /// "--set" assignments that put the genes at unit-space point u into a configuration.
  std::vector<std::string> Assignments(const std::vector<double>& u) const;
  /// Unit-space point of the base configuration's own gains (clamped into the bounds).
  std::vector<double> BaseGenes() const;
  /// Cost over the training scenarios (their mean). A failed run is penalised, never thrown.
  tune::Evaluation Evaluate(const std::vector<double>& u) const;
  /// The same with the training scenarios run on `threads` threads: the same cost, bit for bit
  /// (each scenario's run is its own; they are aggregated in order). What the refinement, whose
  /// NLopt methods propose one point at a time, runs on.
  tune::Evaluation EvaluateParallel(const std::vector<double>& u, int threads) const;
  /// The same, stopping as soon as `may_stop` says a candidate whose cost is at least the lower
  /// bound reached so far cannot matter (exact early termination, docs/tune.md): the scenarios
  /// run side by side in rounds of simulated time, and between rounds the aggregate of their
  /// tracking sums — Σ e² only grows, so √(Σ e²/N) never exceeds the RMS it ends at — is
  /// offered. A candidate that runs to the end gets exactly Evaluate(u).
  tune::Evaluation Evaluate(const std::vector<double>& u, const tune::StopCheck& may_stop) const;
  /// Scores per scenario, seeds × profiles (in parallel on `threads`), their mean and sample
  /// standard deviation.
  Score ScoreOn(const std::vector<double>& u, const std::vector<std::uint64_t>& seeds,
                int threads = 1) const;
  /// The same over explicit scenarios (e.g. TuneSpec::HeldOut()).
  /// `on_done`, when given, is called (under a lock) with the count of scenarios finished.
  Score ScoreOnScenarios(const std::vector<double>& u, const std::vector<ScenarioSpec>& scenarios,
                         int threads = 1, const std::function<void(int done)>& on_done = {}) const;
  /// ScoreOnScenarios over the held-out scenarios (TuneSpec::HeldOut()), whose cases the problem
  /// built once with the training ones.
  Score ScoreHeldOut(const std::vector<double>& u, int threads = 1,
                     const std::function<void(int done)>& on_done = {}) const;
  /// Cost of one scenario (a noise seed, and a mass profile unless empty): RMS1 + RMS2
  /// (+ weights); sets *failed.
  double ScenarioCost(const std::vector<double>& u, std::uint64_t seed, bool* failed,
                      const std::string& profile = "", std::string* status = nullptr) const;

  /// Multi-objective: the objectives over the training scenarios (aggregated like the cost), and
  /// the violation: 0 when every run completed, else 1 + the largest unfinished share of T (the
  /// objectives are then those of the completed runs, or the penalty if none did).
  tune::MultiEvaluation EvaluateObjectives(const std::vector<double>& u) const;
  /// The same over other scenarios.
  tune::MultiEvaluation EvaluateObjectivesOn(const std::vector<double>& u,
                                             const std::vector<ScenarioSpec>& scenarios) const;
  /// The same over the held-out scenarios, built once.
  tune::MultiEvaluation EvaluateHeldOutObjectives(const std::vector<double>& u) const;

  /// A stable digest of everything that determines the GA's generations: configuration, genes
  /// and bounds, training seeds, cost weights, GA operators and seed (not the thread count, not
  /// the number of generations).
  std::string Fingerprint(const tune::GaOptions& ga) const;
  /// The same for NSGA-II ("nsga2-" + the digest), with what decides its generations.
  std::string Fingerprint(const tune::Nsga2Options& nsga2) const;

 private:
  /// One scenario to score on: a noise seed and a mass profile, built from text once.
  struct Case {
    ScenarioSpec spec;
    control::ControllerSpec controller;  ///< The scenario's own base (its files may set keys).
    plant::Scenario scenario;
    sim::SimOptions sim;
    metrics::MetricsOptions metrics;
    bool held_out{false};  ///< Judged by the stated arm limits; training by half of them.
  };
  /// `spec` with the genes at unit-space point u written in.
  control::ControllerSpec WithGenes(const std::vector<double>& u,
                                    control::ControllerSpec spec) const;
  Case BuildCase(const ScenarioSpec& scenario) const;
  std::vector<Case> BuildCases(const std::vector<ScenarioSpec>& scenarios) const;
  /// Cost of candidate u on a prepared case.
  tune::MultiEvaluation CasesObjectives(const std::vector<double>& u,
                                        const std::vector<Case>& cases) const;
  double CaseCost(const std::vector<double>& u, const Case& c, bool* failed,
                  std::string* status) const;
  Score ScoreCases(const std::vector<double>& u, const std::vector<Case>& cases, int threads,
                   const std::function<void(int done)>& on_done) const;
  class CaseRun;  ///< One case's run in progress (problem.cpp).

  TuneSpec spec_;
  core::Config base_;
  /// An arm from a model file under a sampled controller with torque limits: a candidate that
  /// holds a joint at its limit more than kMaxSatShare of the samples, or whose torque varies
  /// faster than kMaxTvPerLimit · τ_max per second on a joint, fails (docs/tune.md, "Gains a
  /// robot would take"); training holds it to half of each (kTrainingMargin), so that the
  /// winner, which the RMS pushes to the bound, keeps to it on other noise. The paper's arm is
  /// scored as the paper scores it.
  bool arm_limits_{false};
  static constexpr double kMaxSatShare = 0.01;
  static constexpr double kMaxTvPerLimit = 10.0;  ///< [1/s]
  static constexpr double kTrainingMargin = 0.5;
  /// How far a finished run is past those limits (0 within them), and which it passed.
  double ArmLimitExcess(const sim::TrackingSums& tracking, const Case& c, std::string* which) const;
  control::ControllerSpec base_spec_;
  std::vector<control::Gene> genes_;
  std::vector<Case> train_;    ///< Profiles × training seeds, profile-major.
  std::vector<Case> holdout_;  ///< The held-out scenarios, in TuneSpec::HeldOut()'s order.
};

/// The INI file `smclab simulate --config FILE` takes: the tuned controller.* values (17
/// significant digits, so a rerun gives the tuned score exactly) after comment lines. A frozen
/// format (docs/formats.md, "Gains files"): every committed and user's gains file is one.
/// "on a bound: Kv1 = 500 (upper), Lambda2 = 20 (upper); ..." for the genes of `u` within
/// kOnBoundTol of a bound of the box (in the unit space the search runs in), with the hint to
/// widen the box or score a practical objective; "" when none is.
std::string OnBoundsLine(const TuningProblem& problem, const std::vector<double>& u);
inline constexpr double kOnBoundTol = 1e-6;

/// The keys and values of the gains at `u`, in the order GainsIni writes them.
std::vector<std::pair<std::string, std::string>> GainsAt(const TuningProblem& problem,
                                                         const std::vector<double>& u);
std::string GainsIni(const TuningProblem& problem, const std::vector<double>& u,
                     const std::vector<std::string>& comments);

}  // namespace smclab::exp
