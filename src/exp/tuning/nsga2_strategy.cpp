// Multi-objective tuning as a campaign strategy (docs/pareto.md): NSGA-II over the problem's
// genes and objectives, every front member scored held out, the knee as the gains file, the
// front as a table and one gains file per member.
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "../plot_script.hpp"
#include "campaign.hpp"
#include "smclab/core/atomic_file.hpp"
#include "smclab/core/csv.hpp"
#include "smclab/core/format.hpp"
#include "smclab/core/json_text.hpp"
#include "smclab/core/parallel.hpp"
#include "smclab/core/version.hpp"
#include "smclab/exp/checkpoint.hpp"

namespace smclab::exp {

int KneePoint(const std::vector<tune::MultiEvaluation>& e, const std::vector<int>& front) {
  if (front.empty()) return -1;
  const std::size_t m = e[front[0]].objectives.size();
  // Objectives spanning decades (RMS from 0.03 to 3 rad, TV from 10 to 10⁵) are compared on a
  // log scale when they are all positive.
  std::vector<bool> logscale(m, true);
  for (int i : front) {
    for (std::size_t k = 0; k < m; ++k) logscale[k] = logscale[k] && e[i].objectives[k] > 0.0;
  }
  auto value = [&](int i, std::size_t k) {
    return logscale[k] ? std::log(e[i].objectives[k]) : e[i].objectives[k];
  };
  std::vector<double> lo(m, std::numeric_limits<double>::infinity()), hi(m, -lo[0]);
  for (int i : front) {
    for (std::size_t k = 0; k < m; ++k) {
      lo[k] = std::min(lo[k], value(i, k));
      hi[k] = std::max(hi[k], value(i, k));
    }
  }
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t p = 0; p < front.size(); ++p) {
    double d = 0.0;
    for (std::size_t k = 0; k < m; ++k) {
      const double span = hi[k] - lo[k];
      const double x = span > 0.0 ? (value(front[p], k) - lo[k]) / span : 0.0;
      d += x * x;
    }
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(p);
    }
  }
  return best;
}

namespace {

std::vector<std::string> ObjectiveNames(const TuneSpec& spec) {
  std::vector<std::string> names;
  for (Objective o : spec.objectives) names.push_back(core::NameOf(kObjectiveNames, o));
  return names;
}

std::string ParetoCsv(const TuningProblem& problem, const TuneReport& o) {
  const auto names = ObjectiveNames(problem.spec());
  std::vector<std::string> columns = {"member"};
  for (const auto& g : problem.genes()) columns.push_back(g.name);
  for (const auto& n : names) columns.push_back(n);
  for (const auto& n : names) columns.push_back("holdout_" + n);
  columns.push_back("holdout_violation");
  columns.push_back("knee");
  core::CsvTable t(columns);
  const tune::Nsga2Result& r = o.front;
  for (std::size_t p = 0; p < r.front.size(); ++p) {
    const int i = r.front[p];
    t.Row().Integer(static_cast<long long>(p));
    for (std::size_t g = 0; g < problem.genes().size(); ++g) {
      t.Exact(problem.genes()[g].Decode(r.population[i][g]));
    }
    for (double v : r.evaluations[i].objectives) t.Number(v);
    const tune::MultiEvaluation& h = o.front_holdout[p];
    const bool held = !h.objectives.empty();  // no held-out scenarios: empty cells
    for (std::size_t k = 0; k < names.size(); ++k)
      t.Number(held ? h.objectives[k] : std::numeric_limits<double>::quiet_NaN());
    t.Number(held ? h.violation : std::numeric_limits<double>::quiet_NaN())
        .Integer(static_cast<int>(p) == o.knee ? 1 : 0);
  }
  return t.ToString();
}

/// Member p's gains file: its genes and, in its header, its training and held-out objectives.
std::vector<std::string> MemberComments(const Campaign& c, const TuneReport& o, std::size_t p) {
  const TuneSpec& spec = c.problem().spec();
  const auto names = ObjectiveNames(spec);
  auto describe = [&](const tune::MultiEvaluation& e) {
    std::string s;
    for (std::size_t k = 0; k < names.size(); ++k) {
      s += (k ? ", " : "") + names[k] + " " + core::FormatNumber("%.6g", e.objectives[k]);
    }
    return s;
  };
  const int i = o.front.front[p];
  const std::vector<ScenarioSpec> held_out = spec.HeldOut();
  const tune::MultiEvaluation& h = o.front_holdout[p];
  const std::vector<std::string> comments = {
      "smclab tune --algorithm nsga2 " +
          std::string(o.interrupted ? "(INTERRUPTED: front so far) " : "") + "controller " +
          spec.preset + ", fingerprint " + c.fingerprint() + ", Pareto member " +
          std::to_string(p) + " of " + std::to_string(o.front.front.size()) +
          (static_cast<int>(p) == o.knee ? " (the knee: closest to the ideal point with each "
                                           "objective's log normalised over the front)"
                                         : ""),
      "command: " + c.CommandLine(),
      "training objectives (" + std::string(core::NameOf(kAggregateNames, spec.aggregate)) +
          " over " + std::to_string(spec.Training().size()) +
          " scenarios): " + describe(o.front.evaluations[i]),
      held_out.empty()
          ? std::string("no held-out scenarios")
          : "held-out objectives over " + std::to_string(held_out.size()) +
                " scenarios: " + describe(h) +
                (h.violation > 0.0
                     ? " (infeasible there: violation " + core::FormatNumber("%.3g", h.violation) +
                           "; a constraint's relative excess, >= 1 for a failed "
                           "run)"
                     : ""),
      "use: " + c.UseLine(c.paths().gains)};
  std::vector<std::string> lines = comments;
  if (static_cast<int>(p) == o.knee && o.verdict.outcome != TuneVerdict::Outcome::kNone) {
    lines.insert(lines.end() - 1, "verdict: " + o.verdict.Line());
  }
  const std::string bounds = OnBoundsLine(c.problem(), o.front.population[o.front.front[p]]);
  if (!bounds.empty()) lines.insert(lines.end() - 1, bounds);
  return lines;
}

/// The knee's gains, the front, its members' gains and the history, together; then the figure.
/// Frozen formats (docs/formats.md): reproduce reads the front and the history's objectives,
/// reference and request.
void WriteFrontFiles(const Campaign& c, TuneReport* out) {
  const TuneReport& o = *out;
  const TunePaths& paths = c.paths();
  std::vector<std::pair<std::string, std::string>> files;
  for (std::size_t p = 0; p < o.front.front.size(); ++p) {
    const std::vector<std::string> comments = MemberComments(c, o, p);
    const std::vector<double>& u = o.front.population[o.front.front[p]];
    const std::string ini = GainsIni(c.problem(), u, comments);
    files.emplace_back(paths.members_dir + "/member_" + std::to_string(p) + ".ini", ini);
    if (static_cast<int>(p) != o.knee) continue;
    files.emplace_back(paths.gains, ini);
    out->gains = GainsAt(c.problem(), u);
    out->comments = comments;
    out->comments.insert(out->comments.begin(), "written by " + core::VersionLine());
  }
  out->front_csv = ParetoCsv(c.problem(), o);
  files.emplace_back(paths.front_csv, out->front_csv);
  nlohmann::ordered_json h;
  nlohmann::ordered_json gens = nlohmann::ordered_json::array();
  for (std::size_t g = 0; g < o.hypervolume.size(); ++g) {
    gens.push_back({{"generation", g}, {"hypervolume", o.hypervolume[g]}});
  }
  h["request"] = nlohmann::ordered_json::parse(TuneRequestJson(c.tuning().request()));
  h["version"] = core::VersionLine();
  h["genes"] = nlohmann::ordered_json::parse(GenesJson(c.problem().genes()));
  h["algorithm"] = "nsga2";
  h["objectives"] = ObjectiveNames(c.problem().spec());
  h["reference"] = o.reference;
  h["generations"] = gens;
  h["front_size"] = o.front.front.size();
  h["evaluations"] = o.front.evaluations_count;
  h["knee"] = o.knee;
  h["complete"] = !o.interrupted;
  h["verdict"] = nlohmann::ordered_json::parse(VerdictJson(o.verdict));
  out->history_json = core::JsonText(h, 2) + "\n";
  files.emplace_back(paths.history, out->history_json);
  core::OutputSet::Draw draw;  // the figure from the staged front, or an earlier one removed
  if (c.tuning().request().plots) {
    draw = [&](const auto& staged) {
      RunPlotScript("plot_pareto.py", staged(paths.front_csv), c.UserStop());
    };
  }
  c.WriteResult(files, draw);
}

class Nsga2Strategy final : public Tuning::Strategy {
 public:
  explicit Nsga2Strategy(const Tuning& t) : tuning_(t) {
    if (t.problem().spec().objectives.empty()) {
      throw core::FieldError("objectives", "", "name at least one");
    }
  }

  std::string Fingerprint() const override {
    return tuning_.problem().Fingerprint(tuning_.plan().nsga2);
  }

  void LoadCheckpoint(const std::string& path) override {
    const tune::Nsga2Options& n = tuning_.plan().nsga2;
    resume_ = ReadNsga2Checkpoint(
        path, Fingerprint(),
        {tuning_.problem().genes().size(), tuning_.problem().spec().objectives.size(), n.population,
         n.generations});
    // The seal shows the file is whole, not that it is true: the front is scored again.
    const tune::Nsga2Result& r = resume_->result;
    const std::vector<std::vector<int>> ranks = tune::NonDominatedSort(r.evaluations);
    const std::vector<int> front = ranks.empty() ? std::vector<int>{} : ranks.front();
    std::vector<tune::MultiEvaluation> now(front.size());
    core::ParallelFor(static_cast<int>(front.size()), n.threads, [&](int i) {
      now[i] = tuning_.problem().EvaluateObjectives(r.population[front[i]]);
    });
    for (std::size_t i = 0; i < front.size(); ++i) {
      const tune::MultiEvaluation& stored = r.evaluations[front[i]];
      const std::string member = "front member " + std::to_string(i) + "'s ";
      for (std::size_t k = 0; k < stored.objectives.size(); ++k) {
        CheckStoredScore(path, member + "objective " + std::to_string(k + 1), stored.objectives[k],
                         now[i].objectives[k]);
      }
      CheckStoredScore(path, member + "violation", stored.violation, now[i].violation);
    }
  }

  void Run(const Campaign& c, TuneReport* o) const override {
    Search(c, o);
    if (o->front.generations_run == 0) return;  // nothing complete to write
    if (o->front.front.empty()) {
      // No candidate met its runs and constraints: no gains to write (the checkpoint stays, so
      // --resume with more generations continues).
      o->least_violation = std::numeric_limits<double>::infinity();
      for (const tune::MultiEvaluation& e : o->front.evaluations) {
        o->least_violation = std::min(o->least_violation, e.violation);
      }
      return;
    }
    ScoreHeldOut(c, o);
    o->knee = KneePoint(o->front.evaluations, o->front.front);
    if (!o->interrupted) {
      o->verdict = JudgeObjectives(
          ObjectiveNames(c.problem().spec()), o->front.evaluations[o->front.front[o->knee]],
          o->front_holdout[o->knee], static_cast<int>(c.problem().spec().HeldOut().size()),
          c.plan().verdict_factor);
    }
    if (!c.root()) return;  // rank 0 writes
    WriteFrontFiles(c, o);
    o->written = true;
  }

 private:
  /// Evaluates a batch on the plan's threads, or across the MPI ranks by index (objectives, then
  /// the violation), so that every rank holds the same population.
  bool MapBatch(const Campaign& c, int n, const std::function<tune::MultiEvaluation(int)>& f,
                std::vector<tune::MultiEvaluation>* out, const std::atomic<bool>* halt) const {
    const std::size_t m = c.problem().spec().objectives.size();
    std::vector<double> all;
    const auto record = [&](int i, double* rec) {
      const tune::MultiEvaluation e = f(i);
      std::copy_n(e.objectives.begin(), m, rec);
      rec[m] = e.violation;
    };
    if (!c.Map(n, static_cast<int>(m) + 1, record, &all, halt)) return false;
    out->assign(static_cast<std::size_t>(n), {});
    for (int i = 0; i < n; ++i) {
      const double* rec = all.data() + static_cast<std::size_t>(i) * (m + 1);
      (*out)[i].objectives.assign(rec, rec + m);
      (*out)[i].violation = rec[m];
    }
    return true;
  }

  void Search(const Campaign& c, TuneReport* o) const {
    const TuningProblem& problem = c.problem();
    tune::Nsga2Options nsga2 = c.plan().nsga2;
    if (resume_) {
      o->reference = resume_->reference;
      o->hypervolume = resume_->hypervolume;
    }
    if (c.cluster().distributed()) {
      nsga2.evaluate_batch = [&](const std::vector<std::vector<double>>& xs,
                                 std::vector<tune::MultiEvaluation>* out) {
        const auto f = [&](int i) { return problem.EvaluateObjectives(xs[i]); };
        return MapBatch(c, static_cast<int>(xs.size()), f, out, c.UserStop());
      };
    }
    const std::size_t m = problem.spec().objectives.size();
    auto on_generation = [&](int g, const tune::Nsga2Result& r) {
      if (o->reference.empty() && !r.front.empty()) {
        // The reference point, fixed for the rest of the run at the first generation with a
        // feasible member (under tight constraints that need not be the first).
        o->reference.assign(m, 0.0);
        for (const auto& e : r.evaluations) {
          if (e.violation > 0.0) continue;
          for (std::size_t k = 0; k < m; ++k) {
            o->reference[k] = std::max(o->reference[k], 1.1 * e.objectives[k]);
          }
        }
      }
      std::vector<std::vector<double>> pts;
      for (int i : r.front) pts.push_back(r.evaluations[i].objectives);
      o->hypervolume.push_back(o->reference.empty() ? 0.0 : tune::Hypervolume(pts, o->reference));
      c.WriteCheckpoint(Nsga2CheckpointJson({r, o->reference, o->hypervolume}, c.fingerprint()));
      c.Progress({"generation", static_cast<double>(g + 1),
                  static_cast<double>(c.plan().nsga2.generations),
                  "front " + std::to_string(r.front.size()) + "  hypervolume " +
                      core::FormatNumber("%.4g", o->hypervolume.back())});
    };
    const auto objective = [&](const std::vector<double>& u) {
      return problem.EvaluateObjectives(u);
    };
    o->front = tune::RunNsga2(objective, static_cast<int>(problem.genes().size()), nsga2,
                              c.SearchStop(), on_generation, resume_ ? &resume_->result : nullptr);
    o->interrupted = o->front.interrupted;
  }

  /// Every front member on the held-out scenarios (to the end, even when stopped: the front is
  /// written with them).
  void ScoreHeldOut(const Campaign& c, TuneReport* o) const {
    const std::vector<ScenarioSpec> held_out = c.problem().spec().HeldOut();
    const int n = static_cast<int>(o->front.front.size());
    o->front_holdout.resize(static_cast<std::size_t>(n));
    c.Progress({"held-out", 0.0, static_cast<double>(n), ""});
    auto score = [&](int p) {
      const std::vector<double>& u = o->front.population[o->front.front[p]];
      return held_out.empty() ? tune::MultiEvaluation{} : c.problem().EvaluateHeldOutObjectives(u);
    };
    if (c.cluster().distributed() && !held_out.empty()) {
      MapBatch(c, n, score, &o->front_holdout, nullptr);
    } else {
      core::ParallelFor(n, c.plan().nsga2.threads, [&](int p) { o->front_holdout[p] = score(p); });
    }
  }

  const Tuning& tuning_;
  std::optional<Nsga2Checkpoint> resume_;
};

}  // namespace

std::unique_ptr<Tuning::Strategy> MakeNsga2Strategy(const Tuning& tuning) {
  return std::make_unique<Nsga2Strategy>(tuning);
}

}  // namespace smclab::exp
