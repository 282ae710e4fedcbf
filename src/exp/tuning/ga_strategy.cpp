// The paper's search as a campaign strategy: the GA (checkpoint after every generation), NLopt's
// refinement of its best, the held-out score, and the gains file with its history.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>

#include "campaign.hpp"
#include "smclab/core/atomic_file.hpp"
#include "smclab/core/format.hpp"
#include "smclab/core/json_text.hpp"
#include "smclab/core/version.hpp"
#include "smclab/exp/checkpoint.hpp"

namespace smclab::exp {

namespace {

/// The gains INI (with its provenance comments) and the history JSON, both atomically. Frozen
/// formats (docs/formats.md): retune reads the history's "request", reproduce the header.
void WriteGaFiles(const Campaign& c, TuneReport* out) {
  const TuneReport& o = *out;
  const TuneSpec& spec = c.problem().spec();
  const TunePlan& plan = c.plan();
  nlohmann::ordered_json res;
  res["controller"] = spec.preset;
  res["complete"] = !o.interrupted;
  res["ga_best"] = o.state.best_cost;
  res["generations_run"] = o.state.generation + 1;
  res["stalled"] = o.stalled;
  res["refine"] = {{"method", tune::ToString(plan.refine)},
                   {"evaluations", o.refine.evaluations},
                   {"status", o.refine.status},
                   {"improved", o.refine.improved},
                   {"cost", o.refine.cost}};
  res["training_scenarios"] = nlohmann::ordered_json::parse(ScenariosJson(spec.Training()));
  res["training_score"] = o.refine.cost;
  res["holdout"] = {{"scenarios", nlohmann::ordered_json::parse(ScenariosJson(spec.HeldOut()))},
                    {"mean", o.holdout.mean},
                    {"worst", o.holdout.worst},
                    {"stddev", o.holdout.stddev},
                    {"failures", o.holdout.failures},
                    {"per_scenario", o.holdout.per_scenario}};
  long failures = 0;
  for (const auto& h : o.state.history) failures += h.failures;
  res["failures_during_ga"] = failures;
  res["verdict"] = nlohmann::ordered_json::parse(VerdictJson(o.verdict));

  char score[64];
  std::snprintf(score, sizeof score, "%.6g", o.refine.cost);
  const bool weighted = spec.w_chatter > 0 || spec.w_effort > 0;
  std::vector<std::string> comments = {
      "smclab tune " + std::string(o.interrupted ? "(INTERRUPTED: best so far) " : "") +
          "controller " + spec.preset + ", fingerprint " + c.fingerprint(),
      "command: " + c.CommandLine(),
      "training score (" + std::string(NameOf(kAggregateNames, spec.aggregate)) + " " +
          c.problem().ScoreName() + std::string(weighted ? " + weights" : "") + " over " +
          TrainingWhat(spec) + "): " + score,
  };
  if (!o.interrupted && !spec.HeldOut().empty()) {
    char held[160];
    std::snprintf(held, sizeof held, "%.6g +- %.3g, worst %.6g (%d failed)", o.holdout.mean,
                  o.holdout.stddev, o.holdout.worst, o.holdout.failures);
    comments.push_back("held-out score over " + HeldOutWhat(spec) + ": " + held);
    comments.push_back("verdict: " + o.verdict.Line());
  }
  if (std::string b = OnBoundsLine(c.problem(), o.refine.x); !b.empty()) {
    comments.push_back(std::move(b));
  }
  comments.push_back("use: " + c.UseLine(c.paths().gains));
  nlohmann::ordered_json history;
  history["request"] = nlohmann::ordered_json::parse(TuneRequestJson(c.tuning().request()));
  history["version"] = core::VersionLine();
  history["genes"] = nlohmann::ordered_json::parse(GenesJson(c.problem().genes()));
  history["generations"] = GenerationsJson(o.state);
  history["result"] = res;
  const std::string history_json = core::JsonText(history, 2) + "\n";
  c.WriteResult({{c.paths().gains, GainsIni(c.problem(), o.refine.x, comments)},
                 {c.paths().history, history_json}});
  out->gains = GainsAt(c.problem(), o.refine.x);
  out->comments = comments;
  out->comments.insert(out->comments.begin(), "written by " + core::VersionLine());
  out->history_json = history_json;
}

class GaStrategy final : public Tuning::Strategy {
 public:
  explicit GaStrategy(const Tuning& t) : tuning_(t) {}

  std::string Fingerprint() const override {
    return tuning_.problem().Fingerprint(tuning_.plan().ga);
  }

  void LoadCheckpoint(const std::string& path) override {
    const tune::GaOptions& ga = tuning_.plan().ga;
    resume_ = ReadCheckpoint(path, Fingerprint(),
                             {tuning_.problem().genes().size(), ga.population, ga.generations});
    // The seal shows the file is whole, not that it is true: its best is scored again.
    CheckStoredScore(path, "best cost", resume_->best_cost,
                     tuning_.problem().EvaluateParallel(resume_->best_x, ga.threads).cost);
  }

  void Run(const Campaign& c, TuneReport* o) const override {
    Search(c, o);
    if (o->state.generation < 0) {
      o->interrupted = true;
      return;  // nothing complete to write
    }
    const TuneSpec& spec = c.problem().spec();
    const std::vector<ScenarioSpec> held_out = spec.HeldOut();
    if (!o->interrupted && !held_out.empty()) {
      const double total = static_cast<double>(held_out.size());
      c.Progress({"held-out", 0.0, total, ""});
      o->holdout = c.problem().ScoreHeldOut(o->refine.x, c.plan().ga.threads, [&](int done) {
        c.Progress({"held-out", static_cast<double>(done), total, ""});
      });
      o->verdict = JudgeScore(o->refine.cost, o->holdout, c.plan().verdict_factor);
      for (const ScenarioSpec& sc : held_out) {
        c.Required({RequiredRun::From::kHeldOut, o->refine.x, std::nan(""), {sc}});
      }
    }
    if (c.root()) {
      WriteGaFiles(c, o);
      o->written = true;
    }
  }

 private:
  /// The GA, then the refinement of its best unless it was stopped.
  void Search(const Campaign& c, TuneReport* o) const {
    const TuningProblem& problem = c.problem();
    const TunePlan& plan = c.plan();
    const long evals_before = resume_ ? resume_->evaluations : 0;
    tune::GaCallbacks cb;
    cb.stop = c.SearchStop();
    if (c.cluster().distributed()) {
      // Every rank runs the same GA; each generation's evaluations are dealt over the ranks and
      // gathered on all of them, so every rank holds the same state.
      cb.map = [&c](int n, const std::function<tune::Evaluation(int)>& f,
                    std::vector<tune::Evaluation>* out) {
        std::vector<double> all;
        const auto record = [&](int i, double* rec) {
          const tune::Evaluation e = f(i);
          rec[0] = e.cost;
          rec[1] = e.failed ? 1.0 : (e.stopped ? 2.0 : 0.0);
        };
        if (!c.Map(n, 2, record, &all, c.UserStop())) return false;
        out->resize(static_cast<std::size_t>(n));
        for (int i = 0; i < n; ++i) {
          (*out)[i] = {all[2 * i], all[2 * i + 1] == 1.0, all[2 * i + 1] == 2.0};
        }
        return true;
      };
    }
    const std::vector<ScenarioSpec> train = problem.spec().Training();
    cb.on_generation = [&](const tune::GaState& s) {
      // The members that rank: the first `elitism` of a later generation are copies, looked up.
      const std::size_t first = s.generation > 0 ? static_cast<std::size_t>(plan.ga.elitism) : 0;
      for (std::size_t i = first; i < s.population.size(); ++i) {
        if (std::isfinite(s.cost[i]))
          c.Required({RequiredRun::From::kGa, s.population[i], s.cost[i], train, s.generation});
      }
      c.WriteCheckpoint(CheckpointJson(s, c.fingerprint()));
      if (!c.has_progress()) return;
      const double el = c.Elapsed();
      const double rate = el > 0 ? (s.evaluations - evals_before) / el : 0.0;
      char detail[128];
      std::snprintf(detail, sizeof detail, "best %.6g  failures %d  %.1f eval/s", s.best_cost,
                    s.history.back().failures, rate);
      c.Progress({"generation", static_cast<double>(s.generation + 1),
                  static_cast<double>(plan.ga.generations), detail});
    };
    const auto objective = [&problem](const std::vector<double>& u) { return problem.Evaluate(u); };
    if (c.tuning().request().early_stop) {
      cb.stoppable = [&problem](const std::vector<double>& u, const tune::StopCheck& may_stop) {
        return problem.Evaluate(u, may_stop);
      };
    }
    // The configuration's own gains (the preset's hand defaults) are individual 0.
    const tune::GaResult gar = tune::RunGa(objective, static_cast<int>(problem.genes().size()),
                                           plan.ga, cb, resume_, {problem.BaseGenes()});
    o->state = gar.state;
    o->stalled = gar.stalled;
    if (o->state.generation < 0) return;
    o->refine.x = o->state.best_x;
    o->refine.cost = o->state.best_cost;
    o->refine.status = "skipped";
    if (!gar.interrupted) {
      // NLopt proposes one point at a time: each is scored with its scenarios on the threads.
      const double total = static_cast<double>(plan.refine_evals);
      const std::string what = std::string(tune::ToString(plan.refine)) + " from the GA's best";
      if (plan.refine != tune::RefineMethod::kNone) c.Progress({"refine", 0.0, total, what});
      long done = 0;
      double best = o->state.best_cost;
      const auto refine_objective = [&](const std::vector<double>& u) {
        const tune::Evaluation e = problem.EvaluateParallel(u, plan.ga.threads);
        c.Required({RequiredRun::From::kRefinement, u, e.cost, train});
        best = std::min(best, e.cost);
        c.Progress({"refine", static_cast<double>(++done), total,
                    "best " + core::FormatNumber("%.6g", best)});
        return e;
      };
      o->refine = tune::Refine(refine_objective, o->state.best_x, o->state.best_cost, plan.refine,
                               plan.refine_evals, c.UserStop());
    }
    o->interrupted = gar.interrupted || c.Stopped();
  }

  const Tuning& tuning_;
  std::optional<tune::GaState> resume_;
};

}  // namespace

std::unique_ptr<Tuning::Strategy> MakeGaStrategy(const Tuning& tuning) {
  return std::make_unique<GaStrategy>(tuning);
}

}  // namespace smclab::exp
