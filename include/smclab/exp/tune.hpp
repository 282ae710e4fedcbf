#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "smclab/core/fields.hpp"
#include "smclab/core/limits.hpp"
#include "smclab/core/progress.hpp"
#include "smclab/exp/tuning.hpp"
#include "smclab/tune/ga.hpp"
#include "smclab/tune/nsga2.hpp"
#include "smclab/tune/refine.hpp"

namespace smclab::exp {

/// The scenario set a tuning trains and holds out on when the request names none
/// (docs/tune.md, "Training and held-out scenarios, by default").
inline constexpr const char* kDefaultScenarios = "data/scenarios/tuning_default.csv";
/// The default for an arm from a model file (plant.model), whose masses do not vary: the
/// paper arm's set trains on its mass profiles, which such an arm refuses.
inline constexpr const char* kDefaultArmScenarios = "data/scenarios/tuning_arm.csv";

/// The search a tuning runs (--algorithm).
enum class TuneAlgorithm { kGa, kNsga2 };
inline constexpr core::NameTable<TuneAlgorithm, 2> kTuneAlgorithmNames{
    {{TuneAlgorithm::kGa, "ga"}, {TuneAlgorithm::kNsga2, "nsga2"}}};

/// A tuning as it is asked for, typed (docs/tune.md): what `smclab tune`'s options, the Python
/// keywords of smclab.tune() and the "request" a tuning's history records all are. Its fields
/// are listed once, in TuneRequestFields(): the command line's options and --help, the JSON
/// record, the human-readable command line of a gains file's header and Python's keywords are
/// made from that list. Defaults are the command's.
struct TuneRequest {
  // What is tuned and how it is scored (recorded).
  std::string controller;           ///< --controller: a preset (smclab list).
  std::vector<std::string> config;  ///< --config: INI files, merged in order.
  std::vector<std::string> set;     ///< --set: key=value after the config files.
  std::vector<std::string> bound;   ///< --bound name=lo:hi ("Kv" sets Kv1 and Kv2).
  TuneAlgorithm algorithm{TuneAlgorithm::kGa};
  std::optional<int> population;   ///< Default 40 (GA), 64 (NSGA-II).
  std::optional<int> generations;  ///< Default 50 (GA), 60 (NSGA-II).
  int stall{0};                    ///< GA: stop after this many generations without gain.
  std::uint64_t seed{1};
  tune::GaOptions::Selection selection{tune::GaOptions::Selection::kTournament};
  tune::GaOptions::Crossover crossover{tune::GaOptions::Crossover::kBlend};
  tune::GaOptions::Mutation mutation{tune::GaOptions::Mutation::kGaussian};
  double mutation_prob{0.1};
  double mutation_scale{0.1};
  int elitism{2};
  tune::RefineMethod refine{tune::RefineMethod::kBobyqa};
  int refine_evals{200};
  // The scenarios: none of these set and no --scenarios file means the default set,
  // kDefaultScenarios; any of them set means seeds × profiles (the paper's GA: --train-seeds 1),
  // unset ones at 1 seed from 1 and 10 held out from 1001.
  std::optional<int> train_seeds;
  std::optional<std::uint64_t> train_first;
  std::vector<std::string> train_profiles;  ///< Mass profiles each seed runs with.
  std::optional<int> holdout_seeds;
  std::optional<std::uint64_t> holdout_first;
  std::vector<Objective> objectives;       ///< NSGA-II's objectives, in order.
  std::vector<ObjectiveBound> constraint;  ///< NSGA-II: NAME<=VALUE.
  std::string scenarios;                   ///< --scenarios FILE (replaces the seed options).
  Aggregate aggregate{Aggregate::kMean};
  double w_chatter{0.0};
  double w_effort{0.0};
  double penalty{10.0};
  /// The held-out verdict fails when the held-out mean exceeds this factor × the training score.
  double verdict_factor{1.5};
  // How this run goes (not recorded: they do not change what is found).
  std::string out;  ///< The gains INI; history, checkpoint (and front) beside it.
  bool resume{false};
  bool plots{true};  ///< NSGA-II: draw <stem>.pareto.png.
  /// Stop a candidate early once it provably cannot matter (the same bytes either way).
  bool early_stop{true};
  int threads{0};  ///< 0 = every core.
  long max_runs{core::kDefaultMaxRuns};
};

/// One field of TuneRequest, as every reader and writer sees it.
using TuneField = core::Field<TuneRequest>;
/// Every field, in the order --help lists them.
const core::FieldList<TuneRequest>& TuneRequestFields();
const TuneField* FindTuneField(std::string_view name);

/// The recorded fields as a JSON object (every one, defaults included, so that a later change of
/// a default does not change what an old record means).
std::string TuneRequestJson(const TuneRequest& request);
/// A request from a record's JSON (`source` names it in messages): the fields it holds, the rest
/// at their defaults. Throws core::InputError naming the source and the field (a face that words
/// a bad field itself calls TuneRequestFields().FromJson, which throws core::FieldError).
TuneRequest TuneRequestFromJson(std::string_view json, const std::string& source);
/// "smclab tune --controller nnbsmc ... --out g.ini": the request as the command that asks for
/// it (recorded fields that differ from their default, then --out), for humans.
std::string TuneCommandLine(const TuneRequest& request);
/// How to run the tuned gains: `smclab simulate` with the request's preset, its --config files,
/// the gains file and its --set settings that are no gene's key (e.g. the surface the genes were
/// tuned for), as the gains file's `use:` line gives it.
std::string SimulateCommandLine(const TuneRequest& request,
                                const std::vector<std::string>& gene_keys,
                                const std::string& gains);

/// A request checked and turned into what the search, the problem and the outputs take. Throws
/// std::invalid_argument with one line naming the option (counts, names, seed overlap; the
/// configuration itself is checked by TuningProblem).
struct TunePlan {
  TuneSpec spec;
  double verdict_factor{1.5};
  tune::GaOptions ga;        ///< threads resolved (0 = every core).
  tune::Nsga2Options nsga2;  ///< population, generations, seed, threads.
  tune::RefineMethod refine{tune::RefineMethod::kBobyqa};
  int refine_evals{200};
};
TunePlan PlanTune(const TuneRequest& request);

/// The files of a tuning: the gains INI and, beside it, its history, checkpoint and (NSGA-II)
/// front. A file beside a gains file replaces its ".ini" by the suffix (g.ini → g.history.json)
/// or appends it to any other name (g.v1 → g.v1.history.json), so that two gains files never
/// share a history, a checkpoint or a front.
std::string SiblingPath(const std::string& gains, const std::string& suffix);
std::string CheckpointPathFor(const std::string& gains);
std::string HistoryPathFor(const std::string& gains);
struct TunePaths {
  std::string gains, history, checkpoint;
  std::string front_csv, members_dir, front_png;  ///< NSGA-II.
  explicit TunePaths(const std::string& gains);
};

/// A point whose exact cost the GA tuning's result needs, reported as the tuning scores it: a GA
/// member that ranks (the history records its generation's best, mean and worst; selection
/// reads them), a refinement point, or the result on a held-out scenario. Whatever prunes or
/// schedules the rest, these runs go to the end: bench/tune_floor.cpp prices them.
struct RequiredRun {
  enum class From { kGa, kRefinement, kHeldOut };
  From from{From::kGa};
  std::vector<double> u;  ///< The genes, unit space.
  double cost{0.0};       ///< As the tuning scored it; NaN for a held-out run (scored together).
  std::vector<ScenarioSpec> scenarios;  ///< The runs the cost is made of.
  int generation{-1};                   ///< The GA member's generation (−1 otherwise).
};

/// What a tuning is told while it runs: per generation, the refinement's and held-out scores'
/// progress; the stop flag stops it after the evaluations in flight (the best so far is written);
/// `on_required`, when set, receives each RequiredRun of a GA tuning (NSGA-II reports none).
struct TuneHooks : core::StudyHooks {
  TuneHooks() = default;
  TuneHooks(const core::StudyHooks& hooks) : core::StudyHooks(hooks) {}  // NOLINT: a widening
  std::function<void(const RequiredRun&)> on_required;
};

/// Whether a tuning's gains hold on the scenarios it did not see (docs/tune.md, "Held out, and
/// the verdict"): they fail when a held-out run fails, or when the held-out mean exceeds
/// `factor` × the training score (NSGA-II: any of the knee's objectives over its training
/// value). No held-out scenarios, or a stopped tuning: no verdict.
struct TuneVerdict {
  enum class Outcome { kNone, kPass, kFail };
  Outcome outcome{Outcome::kNone};
  double ratio{0.0};   ///< Held-out over training (the largest, for several objectives).
  double factor{1.5};  ///< What it was judged against.
  int failed{0};       ///< Held-out scenarios whose run failed.
  int scenarios{0};    ///< Held-out scenarios.
  std::string reason;  ///< One line: what was found.
  bool failing() const { return outcome == Outcome::kFail; }
  /// "pass: ..." / "FAIL: ..." / "none: ...", for the header, the terminal and the history.
  std::string Line() const;
};
inline constexpr core::NameTable<TuneVerdict::Outcome, 3> kVerdictNames{
    {{TuneVerdict::Outcome::kNone, "none"},
     {TuneVerdict::Outcome::kPass, "pass"},
     {TuneVerdict::Outcome::kFail, "fail"}}};

/// What a tuning did.
struct TuneReport {
  TuneAlgorithm algorithm{TuneAlgorithm::kGa};
  bool written{false};      ///< The gains file (and its siblings) were written.
  bool interrupted{false};  ///< Stopped: what was written is the best so far.
  TunePaths paths{""};
  double wall_seconds{0.0};
  TuneVerdict verdict;
  // What was written, as values (a face needs not read the files back).
  /// The gains file's keys and values, in its order ("controller.Kv" → "197.8,500").
  std::vector<std::pair<std::string, std::string>> gains;
  std::vector<std::string> comments;  ///< Its "# ..." header lines, without the "# ".
  std::string history_json;           ///< The history file's text.
  std::string front_csv;              ///< NSGA-II: the front's table (<stem>.pareto.csv).
  // The GA.
  tune::GaState state;  ///< generation < 0: stopped before the first generation finished.
  bool stalled{false};
  tune::RefineResult refine;
  Score holdout;
  // NSGA-II.
  tune::Nsga2Result front;                           ///< front.front empty: nothing feasible.
  std::vector<tune::MultiEvaluation> front_holdout;  ///< Per front member, held out.
  int knee{-1};                                      ///< Index into front.front.
  std::vector<double> reference, hypervolume;
  double least_violation{0.0};  ///< With an empty front: the smallest violation seen.
};

/// A tuning, validated before any work: the request planned, the problem built (every key, gene,
/// bound and scenario checked), the outputs checked (not a folder, none of them an input), the
/// checkpoint read and checked when resuming. Throws std::invalid_argument (bad input) with one
/// line. The command line, the Python module and reproduce's --retune all run a tuning through
/// this class, so the same request gives the same files whoever asks.
class Tuning {
 public:
  explicit Tuning(const TuneRequest& request);
  ~Tuning();
  Tuning(const Tuning&) = delete;
  Tuning& operator=(const Tuning&) = delete;

  const TuneRequest& request() const { return request_; }
  const TunePlan& plan() const { return plan_; }
  const TuningProblem& problem() const { return *problem_; }
  const TunePaths& paths() const { return paths_; }
  /// The digest its checkpoints and gains headers carry (docs/formats.md, "Fingerprint").
  std::string fingerprint() const;
  /// Controller keys the request sets that the law does not use (for a warning).
  const std::vector<std::string>& warnings() const { return warnings_; }

  /// Runs it: one writer per gains file (a lock), the search (checkpoint after every
  /// generation), the held-out scores and the files, written together. Interrupted: the best so
  /// far, marked as such. Throws core::WriteError when an output cannot be written.
  TuneReport Run(const TuneHooks& hooks) const;

  class Strategy;  ///< The GA or NSGA-II (src/exp/tuning/campaign.hpp).

 private:
  TuneRequest request_;
  TunePlan plan_;
  TunePaths paths_;
  std::unique_ptr<TuningProblem> problem_;
  std::vector<std::string> warnings_;
  std::unique_ptr<Strategy> strategy_;
};

/// Tuning(request).Run(hooks).
TuneReport Tune(const TuneRequest& request, const TuneHooks& hooks = {});

/// The request a gains file was tuned with: its history's "request", or, for a gains file
/// written before requests were recorded, its "# command: smclab tune ..." line read as the
/// options it holds (docs/formats.md). Throws core::InputError when it records neither.
TuneRequest RecordedRequest(const std::string& gains_path);
/// Reruns the tuning a gains file records (RecordedRequest), its output at `out`, on `threads`
/// (the result does not depend on them): what reproduce --retune does with each committed file.
TuneReport Retune(const std::string& gains_path, const std::string& out, int threads, bool plots,
                  const TuneHooks& hooks = {});
/// The "# ..." header lines of a gains file, without the "# ".
std::vector<std::string> GainsComments(const std::string& gains_path);

/// The knee of a front: normalise each objective to [0, 1] over the front — its logarithm when
/// all its values are positive, since they span decades — and take the member closest
/// (Euclidean) to the ideal point (all zeros). Returns the position in `front`.
int KneePoint(const std::vector<tune::MultiEvaluation>& evaluations, const std::vector<int>& front);

}  // namespace smclab::exp
