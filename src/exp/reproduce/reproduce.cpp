// smclab reproduce (docs/reproduce.md): the paper's rows and the practical part planned and
// checked, retuned on request, run, and written as one result.
#include <cctype>
#include <filesystem>

#include "../plot_script.hpp"
#include "internal.hpp"
#include "smclab/core/atomic_file.hpp"
#include "smclab/core/error.hpp"
#include "smclab/core/limits.hpp"
#include "smclab/exp/run.hpp"

namespace smclab::exp {

namespace fs = std::filesystem;
using namespace repro;

namespace {

constexpr const char* kTables[] = {"table3.csv",
                                   "table3.md",
                                   "report.md",
                                   "practical.csv",
                                   "practical_fronts.csv",
                                   "practical_comparison.csv"};

/// Every row's configuration validated before anything is written (without the gains files a
/// retune is about to write), and the plan's size against --max-runs.
void CheckPlan(const Plan& plan, const Practical& practical, const ReproduceOptions& opt) {
  core::CheckPlannedRuns(static_cast<double>(plan.rows.size() + practical.plan.rows.size() +
                                             practical.continuous.rows.size()) *
                             (1.0 + opt.seeds),
                         opt.max_runs, "seeds", std::to_string(opt.seeds),
                         "rows × (1 + seeds), paper and practical parts");
  for (const Plan* pl : {&plan, &practical.plan, &practical.continuous}) {
    for (std::size_t i = 0; i < pl->rows.size(); ++i) {
      BuildRun(RowConfig(*pl, i, opt, {}, /*with_gains=*/!opt.retune));
    }
  }
}

/// The result's files, declared before any work: the series of the paper's rows, the tables
/// and the report; an earlier run's series and figures not in this result are removed with it.
core::OutputSet DeclareResult(const Plan& plan, const ReproduceOptions& opt) {
  core::OutputSet set = core::OutputSet::Folder(opt.out);
  for (const RowSpec& row : plan.rows) set.Declare(opt.out + "/series/" + row.name + ".csv");
  for (const char* f : kTables) set.Declare(opt.out + "/" + f);
  set.DeclareFamily(opt.out + "/series", "", ".csv");
  for (char d = '1'; d <= '9'; ++d) {  // figN*.png|pdf (plot_paper.py, plot_practical.py)
    for (const char* ext : {".png", ".pdf"})
      set.DeclareFamily(opt.out, std::string("fig") + d, ext);
  }
  return set;
}

/// Every file of the result lands together or none does (a full disk half way must not leave
/// new series beside an old table): the series stream in, the tables are strings, the figures
/// are drawn from the staged copies.
void WriteResult(core::OutputSet& outputs, const Plan& plan, const std::vector<RowResult>& res,
                 const std::vector<std::pair<std::string, std::string>>& tables,
                 const ReproduceOptions& opt) {
  std::vector<core::StreamedFile> files;
  for (std::size_t i = 0; i < plan.rows.size(); ++i) {
    const sim::Trajectory& traj = res[i].traj;
    files.push_back({opt.out + "/series/" + plan.rows[i].name + ".csv",
                     [&traj](core::OutputSink& o) { traj.WriteCsv(o); }});
  }
  for (const auto& table : tables) {  // (clang 14 cannot capture a structured binding)
    const std::string& text = table.second;
    files.push_back({table.first, [&text](core::OutputSink& o) { o.Write(text); }});
  }
  core::OutputSet::Draw draw;
  if (opt.plots) {
    draw = [&](const auto& staged) {
      RunPlotScript("plot_paper.py", staged(opt.out), opt.stop);
      RunPlotScript("plot_practical.py", staged(opt.out), opt.stop);
    };
  }
  outputs.Commit(files, draw);
}

}  // namespace

ReproduceReport Reproduce(const ReproduceRequest& request, const core::StudyHooks& hooks) {
  ReproduceOptions opt;
  static_cast<ReproduceRequest&>(opt) = request;
  opt.threads = core::ResolveThreads(request.threads);
  opt.progress = hooks.progress;
  opt.stop = hooks.stop;
  if (opt.seeds < 1) throw core::FieldError("seeds", std::to_string(opt.seeds), "must be >= 1");
  if (opt.max_runs < 1) {
    throw core::FieldError("max_runs", std::to_string(opt.max_runs), "must be >= 1");
  }
  RefuseRowDefiningSets(opt.set, "reproduce", "data/reproduce_rows.csv");
  const Plan plan = PlanRows(opt);
  Practical practical = PlanPractical(opt);
  CheckPlan(plan, practical, opt);
  core::OutputSet outputs = DeclareResult(plan, opt);  // created, locked, one writer
  double retune_seconds = 0.0;
  if (opt.retune) {
    core::PrepareOutputDir(opt.out + "/gains");
    std::vector<std::string> retuned;
    retune_seconds = RetuneRows(plan, opt, &retuned);
    retune_seconds += RetuneRows(practical.plan, opt, &retuned);
  }
  RunCounter count{
      opt, static_cast<double>(plan.rows.size() + practical.plan.rows.size()) * (1.0 + opt.seeds) +
               static_cast<double>(practical.continuous.rows.size())};
  const std::vector<RowResult> res = RunRows(plan, opt, &count);
  practical.res = RunRows(practical.plan, opt, &count);
  ReproduceOptions once = opt;  // the continuous-time counterparts: the main run only
  once.seeds = 0;
  practical.cont = RunRows(practical.continuous, once, &count);
  std::vector<FrontPoint> front_points;
  const std::vector<FrontComparison> fronts = CompareFronts(practical, opt, &front_points);
  const std::string md = Table3Markdown(plan.rows, res, opt.seeds, opt.first_seed);
  const Results results{plan.rows, res};
  const double T = res[0].has_metrics ? res[0].m.duration : 0.0;
  WriteResult(outputs, plan, res,
              {{opt.out + "/table3.csv", Table3Csv(plan.rows, res, opt.seeds)},
               {opt.out + "/table3.md", md},
               {opt.out + "/report.md", ReportRun(plan, results, opt, retune_seconds, md) +
                                            ReportClaims(results, RowConfig(plan, 0, opt, {})) +
                                            ReportDifferences(results, opt.seeds, T) +
                                            ReportPractical(practical, fronts, opt)},
               {opt.out + "/practical.csv", PracticalCsv(practical, opt.seeds)},
               {opt.out + "/practical_fronts.csv", FrontsCsv(front_points)},
               {opt.out + "/practical_comparison.csv", ComparisonCsv(fronts)}},
              opt);
  ReproduceReport report;
  report.table = md;
  for (const char* f : kTables) report.written.push_back(opt.out + "/" + f);
  for (const RowSpec& row : plan.rows) {
    report.written.push_back(opt.out + "/series/" + row.name + ".csv");
  }
  report.figures = opt.plots;
  return report;
}

namespace {

core::FieldList<ReproduceRequest> MakeReproduceFields() {
  using R = ReproduceRequest;
  using core::FlagField;
  using core::ValueField;
  return core::FieldList<R>({
      ValueField("out", "out,o", "output folder", &R::out, false),
      FlagField("retune", "retune",
                "rerun every tuning first (the commands recorded in data/gains/*.ini)", &R::retune,
                true),
      ValueField("seeds", "seeds",
                 "robustness: noise seeds per row, from 2001 (held out from tuning)", &R::seeds),
      FlagField("plots", "no-plots", "skip the figures (no matplotlib needed)", &R::plots, false),
      core::ListField("set", "set",
                      "key=value applied to every row (e.g. sim.T=5 for a quick look)", &R::set),
      ValueField("threads", "threads", "threads (0 = all cores)", &R::threads, false),
      ValueField("max_runs", "max-runs",
                 "largest number of runs planned before the first (docs/reliability.md)",
                 &R::max_runs, false),
  });
}

}  // namespace

const core::FieldList<ReproduceRequest>& ReproduceRequestFields() {
  static const core::FieldList<ReproduceRequest> fields = MakeReproduceFields();
  return fields;
}

}  // namespace smclab::exp
