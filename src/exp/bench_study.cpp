// The benchmark as a study: its request's fields (the command's options, Python's keywords) and
// the whole job — plan, outputs, matrix, files — in one call (include/smclab/exp/bench.hpp).
#include <cmath>

#include "plot_script.hpp"
#include "smclab/core/output_set.hpp"
#include "smclab/exp/bench.hpp"
#include "smclab/tune/cluster.hpp"

namespace smclab::exp {

namespace {

core::FieldList<BenchRequest> MakeBenchFields() {
  using R = BenchRequest;
  using core::FlagField;
  using core::ItemsField;
  using core::ListField;
  using core::ValueField;
  return core::FieldList<R>({
      ValueField("out", "out,o", "output folder", &R::out, false),
      ValueField("suite", "suite",
                 "configurations: CSV name,preset,gains,sets,what (default: data/bench_suite.csv; "
                 "on an arm from a model file data/bench_suite_arm.csv)",
                 &R::suite),
      ItemsField("configs", "configs", "comma list of suite names to run (default: all)",
                 &R::configs),
      ValueField("seeds", "seeds", "noise seeds per scenario", &R::seeds),
      ValueField("first_seed", "first-seed", "first noise seed (held out from tuning)",
                 &R::first_seed),
      ItemsField("profiles", "profiles",
                 "comma list: constant | payload (default table) | heavy | sinusoid | configured "
                 "(the configuration's own; the only one, and the default, for an arm from a model "
                 "file; default on the paper's arm: constant,payload,heavy,sinusoid)",
                 &R::profiles),
      ListField("config", "config",
                "INI file(s) for every run, e.g. an arm's scenario data/scenarios/puma560.ini",
                &R::config),
      ItemsField("switching", "switching",
                 "comma list, in the scenario's time model: exact (event-located sign) | relay "
                 "(hysteresis) | smooth (tanh) | sat | sampled (ZOH at --ts); a sampled scenario: "
                 "exact | smooth | sat (default: every option of the time model)",
                 &R::switching),
      ItemsField("tau_max", "tau-max",
                 "actuator-limit axis: values of plant.tau_max separated by '/', '-' for the "
                 "configuration's own (e.g. -/150,65)",
                 &R::tau_max, '/', "-"),
      core::NumbersField("ts", "ts",
                         "sample-time axis [s], comma list: of the sampled option (default 1e-3), "
                         "of every row on a sampled scenario (default: its sim.Ts)",
                         &R::ts),
      ListField("set", "set", "key=value for every run (e.g. sim.T=5)", &R::set),
      ValueField("threads", "threads", "threads (0 = all cores)", &R::threads, false),
      ValueField("max_runs", "max-runs",
                 "largest number of runs planned before the first (docs/reliability.md)",
                 &R::max_runs, false),
      FlagField("plots", "no-plots", "skip pareto.png and joints.png (no matplotlib needed)",
                &R::plots, false),
  });
}

/// bench's output folder with its files declared: created when missing, locked, each target
/// checked.
core::OutputSet BenchOutputs(const std::string& out) {
  core::OutputSet set = core::OutputSet::Folder(out);
  for (const char* f : {"/bench_runs.csv", "/bench.csv", "/bench.md"}) set.Declare(out + f);
  for (const char* f : {"/pareto.png", "/joints.png"}) {
    set.DeclareReplaced(out + f);  // drawn from these tables, or gone
  }
  return set;
}

}  // namespace

const core::FieldList<BenchRequest>& BenchRequestFields() {
  static const core::FieldList<BenchRequest> fields = MakeBenchFields();
  return fields;
}

BenchReport Bench(const BenchRequest& asked, const core::StudyHooks& hooks) {
  const BenchRequest request = WithArmDefaults(asked);
  const std::vector<BenchTask> tasks = PlanBench(request);  // every bad input, before any work
  const bool root = tune::Cluster::Get().root();
  const bool write = root && !request.out.empty();
  core::OutputSet outputs;  // created, locked, its files declared (rank 0 writes)
  if (write) outputs = BenchOutputs(request.out);
  BenchReport report;
  report.result = RunBench(request, tasks, hooks);
  report.markdown = BenchMarkdown(request, report.result);
  std::tie(report.runs_csv, report.summary_csv) = BenchCsvTables(report.result);
  if (!write) return report;
  const std::string& out = request.out;
  core::OutputSet::Draw draw;
  if (request.plots) {
    draw = [&](const auto& staged) { RunPlotScript("plot_bench.py", staged(out), hooks.stop); };
  }
  outputs.Commit({{out + "/bench_runs.csv", report.runs_csv},
                  {out + "/bench.csv", report.summary_csv},
                  {out + "/bench.md", report.markdown}},
                 draw);
  report.written = {out + "/bench_runs.csv", out + "/bench.csv", out + "/bench.md"};
  if (request.plots) {
    report.written.push_back(out + "/pareto.png");
    report.written.push_back(out + "/joints.png");
  }
  return report;
}

}  // namespace smclab::exp
