// The campaign driver (docs/tune.md): a tuning validated before any work, then run as one
// writer with a stop flag, progress, checkpoints and the MPI map, whichever search it is.
#include "campaign.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>

#include "smclab/core/atomic_file.hpp"
#include "smclab/core/error.hpp"
#include "smclab/core/format.hpp"
#include "smclab/core/json_text.hpp"
#include "smclab/core/parallel.hpp"
#include "smclab/exp/run.hpp"

namespace smclab::exp {

namespace fs = std::filesystem;

std::string SiblingPath(const std::string& gains, const std::string& suffix) {
  const fs::path p(gains);
  if (p.extension() == ".ini") return fs::path(p).replace_extension(suffix).string();
  return gains + suffix;
}
std::string CheckpointPathFor(const std::string& gains) {
  return SiblingPath(gains, ".checkpoint.json");
}
std::string HistoryPathFor(const std::string& gains) { return SiblingPath(gains, ".history.json"); }

TunePaths::TunePaths(const std::string& g)
    : gains(g),
      history(HistoryPathFor(g)),
      checkpoint(CheckpointPathFor(g)),
      front_csv(SiblingPath(g, ".pareto.csv")),
      members_dir(SiblingPath(g, ".pareto")),
      front_png(SiblingPath(g, ".pareto.png")) {}

namespace {

std::string Profiles(const TuneSpec& spec) {
  if (spec.profiles.empty()) return "";
  std::string out = " x mass profiles";
  for (const auto& p : spec.profiles) out += " " + p;
  return out;
}

/// The output checks of a tuning, before any work: --out given and naming a file. That none of
/// its files is one of its inputs is the output set's check (TuneOutputs), made for every input
/// this run has read.
void CheckOutputs(const TuneRequest& request) {
  const std::string& out = request.out;
  if (out.empty()) throw core::FieldError("out", "", "is required (the gains INI to write)");
  if (fs::is_directory(out) || out.back() == '/') {
    throw core::FieldError("out", out,
                           "is a folder; give the gains file to write, e.g. " +
                               (out.back() == '/' ? out : out + "/") + "gains.ini");
  }
}

}  // namespace

void CheckStoredScore(const std::string& path, const std::string& what, double stored, double now) {
  const bool same = std::isfinite(stored) && std::isfinite(now)
                        ? std::abs(stored - now) <= 1e-9 * std::max(1.0, std::abs(now))
                        : (std::isfinite(stored) == std::isfinite(now));
  if (same) return;
  throw core::InputError("checkpoint '" + path + "': its stored " + what + " (" +
                         core::ShortestNumber(stored) + ") is not what its genes score now (" +
                         core::ShortestNumber(now) +
                         "): the file was edited or written for other inputs; refused (remove "
                         "it to start afresh)");
}

std::string TrainingWhat(const TuneSpec& spec) {
  if (!spec.scenarios_file.empty()) {
    return std::to_string(spec.train_scenarios.size()) + " scenarios of " + spec.scenarios_file;
  }
  return std::to_string(spec.train_seeds.size()) + " seed(s) from " +
         std::to_string(spec.train_seeds.front()) + Profiles(spec);
}

std::string HeldOutWhat(const TuneSpec& spec) {
  if (!spec.scenarios_file.empty()) {
    return std::to_string(spec.holdout_scenarios.size()) + " scenarios of " + spec.scenarios_file;
  }
  return std::to_string(spec.holdout_seeds.size()) + " seeds from " +
         std::to_string(spec.holdout_seeds.front()) + Profiles(spec);
}

std::string TuneVerdict::Line() const {
  const char* head = outcome == Outcome::kPass   ? "pass"
                     : outcome == Outcome::kFail ? "FAIL"
                                                 : "none";
  return std::string(head) + ": " + reason;
}

TuneVerdict JudgeScore(double training, const Score& held_out, double factor) {
  TuneVerdict v;
  v.factor = factor;
  v.scenarios = static_cast<int>(held_out.per_scenario.size());
  if (v.scenarios == 0) {
    v.reason = "no held-out scenarios";
    return v;
  }
  v.failed = held_out.failures;
  v.ratio = training > 0.0 ? held_out.mean / training : std::numeric_limits<double>::infinity();
  std::string why;
  for (const auto& [status, count] : held_out.failure_status) {
    why += (why.empty() ? " (" : ", ") + status + " " + std::to_string(count);
  }
  if (!why.empty()) why += ")";
  v.reason = "held-out mean " + core::FormatNumber("%.6g", held_out.mean) + " = " +
             core::FormatNumber("%.3g", v.ratio) + " x the training score " +
             core::FormatNumber("%.6g", training) + " (at most " + core::ShortestNumber(factor) +
             " x allowed), " + std::to_string(v.failed) + " of " + std::to_string(v.scenarios) +
             " held-out scenarios failed" + why;
  v.outcome = v.failed == 0 && v.ratio <= factor ? TuneVerdict::Outcome::kPass
                                                 : TuneVerdict::Outcome::kFail;
  return v;
}

TuneVerdict JudgeObjectives(const std::vector<std::string>& names,
                            const tune::MultiEvaluation& training,
                            const tune::MultiEvaluation& held_out, int scenarios, double factor) {
  TuneVerdict v;
  v.factor = factor;
  v.scenarios = scenarios;
  if (scenarios == 0 || held_out.objectives.empty()) {
    v.reason = "no held-out scenarios";
    return v;
  }
  v.failed = held_out.violation >= 1.0 ? 1 : 0;  // the objectives then count completed runs only
  std::string worst;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const double t = training.objectives[k], h = held_out.objectives[k];
    const double r = t > 0.0 ? h / t : (h > 0.0 ? std::numeric_limits<double>::infinity() : 1.0);
    if (k == 0 || r > v.ratio) {
      v.ratio = r;
      worst = names[k];
    }
  }
  v.reason =
      "the knee's held-out " + worst + " = " + core::FormatNumber("%.3g", v.ratio) +
      " x its training value (at most " + core::ShortestNumber(factor) +
      " x allowed, the largest over its objectives), " +
      (v.failed ? std::string("a held-out run failed") : std::string("no held-out run failed")) +
      " over " + std::to_string(scenarios) + " scenarios";
  v.outcome = v.failed == 0 && v.ratio <= factor ? TuneVerdict::Outcome::kPass
                                                 : TuneVerdict::Outcome::kFail;
  return v;
}

std::string VerdictJson(const TuneVerdict& v) {
  nlohmann::ordered_json j = {{"outcome", core::NameOf(kVerdictNames, v.outcome)},
                              {"reason", v.reason},
                              {"factor", v.factor},
                              {"failed", v.failed},
                              {"scenarios", v.scenarios}};
  if (v.outcome != TuneVerdict::Outcome::kNone) j["ratio"] = v.ratio;
  return core::JsonText(j);
}

std::string GenesJson(const std::vector<control::Gene>& genes) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const control::Gene& g : genes) {
    out.push_back({{"name", g.name}, {"key", g.key}, {"lo", g.lo}, {"hi", g.hi}, {"log", g.log}});
  }
  return core::JsonText(out);
}

std::string Campaign::UseLine(const std::string& gains) const {
  std::vector<std::string> keys;
  for (const control::Gene& g : problem().genes()) keys.push_back(g.key);
  return SimulateCommandLine(tuning_.request(), keys, gains);
}

std::string ScenariosJson(const std::vector<ScenarioSpec>& scenarios) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const ScenarioSpec& sc : scenarios) {
    // File names only: the resolved paths depend on where the clone is, the bytes must not.
    std::vector<std::string> names;
    for (const std::string& f : sc.files) names.push_back(fs::path(f).filename().string());
    out.push_back({{"seed", sc.seed},
                   {"profile", sc.profile.empty() ? "-" : sc.profile},
                   {"configs", names}});
  }
  return core::JsonText(out);
}

Campaign::Campaign(const Tuning& tuning, const TuneHooks& hooks, std::string fingerprint,
                   core::OutputSet* outputs)
    : tuning_(tuning),
      hooks_(hooks),
      fingerprint_(std::move(fingerprint)),
      outputs_(outputs),
      cluster_(tune::Cluster::Get()),
      t0_(std::chrono::steady_clock::now()) {}

const std::atomic<bool>* Campaign::SearchStop() const {
  return cluster_.distributed() ? &collective_stop_ : hooks_.stop;
}

bool Campaign::Map(int n, int width, const std::function<void(int, double*)>& f,
                   std::vector<double>* all, const std::atomic<bool>* stop) const {
  const bool ok = cluster_.MapAll(n, width, plan().ga.threads, f, all, stop);
  if (!ok) collective_stop_ = true;
  return ok;
}

void Campaign::Progress(const core::ProgressEvent& event) const {
  if (has_progress()) hooks_.progress(event);
}

void Campaign::WriteCheckpoint(const std::string& text) const {
  WriteResult({{paths().checkpoint, text}});
}

void Campaign::WriteResult(const std::vector<std::pair<std::string, std::string>>& files,
                           const core::OutputSet::Draw& draw) const {
  if (root() && outputs_ != nullptr) outputs_->Commit(files, draw);
}

double Campaign::Elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

Tuning::Tuning(const TuneRequest& request)
    : request_(request), plan_(PlanTune(request)), paths_(request.out) {
  problem_ = std::make_unique<TuningProblem>(plan_.spec);
  CheckOutputs(request_);
  warnings_ = control::UnusedControllerKeys(problem_->base(), problem_->base_spec());
  // A short run's window matters to a tuning only through what it scores after the transient.
  const TuneSpec& s = plan_.spec;
  const auto windowed = [](Objective o) {
    return o == Objective::kChatter || o == Objective::kRmsWindow;
  };
  const bool uses_window =
      s.w_chatter > 0.0 || std::any_of(s.objectives.begin(), s.objectives.end(), windowed) ||
      std::any_of(s.constraints.begin(), s.constraints.end(),
                  [&](const ObjectiveBound& b) { return windowed(b.objective); });
  if (std::string w = WindowWarning(problem_->base()); uses_window && !w.empty()) {
    warnings_.push_back(w);
  }
  strategy_ = request_.algorithm == TuneAlgorithm::kNsga2 ? MakeNsga2Strategy(*this)
                                                          : MakeGaStrategy(*this);
  if (request_.resume) strategy_->LoadCheckpoint(paths_.checkpoint);
}

Tuning::~Tuning() = default;

std::string Tuning::fingerprint() const { return strategy_->Fingerprint(); }

namespace {

/// The tuning's files, declared before any work (rank 0): the gains, their history and
/// checkpoint and, for NSGA-II, the front, its members and its figure. One lock for the stem:
/// `g` and `g.ini` share a history and a checkpoint, so they share `g.lock` too.
core::OutputSet TuneOutputs(const TuneRequest& request, const TunePaths& paths) {
  const std::string dir = fs::path(request.out).parent_path().string();
  core::OutputSet set = core::OutputSet::Beside(dir.empty() ? "." : dir,
                                                SiblingPath(paths.gains, ".lock"), request.out);
  for (const std::string* f : {&paths.gains, &paths.history, &paths.checkpoint}) set.Declare(*f);
  if (request.algorithm == TuneAlgorithm::kNsga2) {
    set.Declare(paths.front_csv);
    set.DeclareReplaced(paths.front_png);
    set.DeclareFamily(paths.members_dir, "member_", ".ini");  // a smaller front leaves none
  }
  return set;
}

}  // namespace

TuneReport Tuning::Run(const TuneHooks& hooks) const {
  core::OutputSet outputs;  // rank 0 writes
  if (tune::Cluster::Get().root()) outputs = TuneOutputs(request_, paths_);
  const Campaign campaign(*this, hooks, strategy_->Fingerprint(), &outputs);
  TuneReport report;
  report.algorithm = request_.algorithm;
  report.paths = paths_;
  strategy_->Run(campaign, &report);
  report.wall_seconds = campaign.Elapsed();
  return report;
}

TuneReport Tune(const TuneRequest& request, const TuneHooks& hooks) {
  return Tuning(request).Run(hooks);
}

}  // namespace smclab::exp
