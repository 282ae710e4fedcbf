// The benchmark's tables: bench.md, bench_runs.csv and bench.csv from a result
// (include/smclab/exp/bench.hpp).
#include <sstream>

#include "smclab/core/csv.hpp"
#include "smclab/core/format.hpp"
#include "smclab/exp/bench.hpp"

namespace smclab::exp {

std::string BenchMarkdown(const BenchRequest& request, const BenchResult& r) {
  const BenchRequest spec = WithArmDefaults(request);
  std::ostringstream md;
  std::string profiles, options;
  for (const auto& p : spec.profiles) profiles += (profiles.empty() ? "" : ", ") + p;
  for (const auto& s : spec.switching) options += (options.empty() ? "" : ", ") + s;
  if (options.empty()) options = "every option of the scenario's time model";
  md << "# Controller benchmark\n\n"
     << "Matrix: " << spec.seeds << " noise seed(s) from " << spec.first_seed << " x profiles ("
     << profiles << ") x switching (" << options << ")";
  if (!spec.set.empty()) {
    md << "; settings:";
    for (const auto& s : spec.set) md << " " << s;
  }
  const bool two = r.joints == 2;  // the paper's arm keeps its words: "links"
  md << ".\nMeans over the runs that completed (failures counted, left out). RMS: whole run "
        "(the paper's). TV/s: total variation of tau per second, "
     << (two ? "both links summed" : "summed over the joints") << ", after the "
     << "transient. HF: share of tau's energy above the metrics cut-off, mean of the "
     << (two ? "links" : "joints") << ". flips/s: sign changes of s on the output grid. "
     << "Settling: mean of the " << (two ? "links; a link" : "joints; a joint")
     << " that never settles counts as the whole run. Solver cost: steps and RHS evaluations "
        "(Jacobian difference quotients included) per run. sat: the most saturated joint's share "
        "of the run at its actuator limit. beyond q: the largest excess over a position limit. "
     << (r.task ? "tool RMS: the tool frame origin's distance from its reference, RMS after the "
                  "transient. "
                : "")
     << "Time model: the row's "
        "(continuous, or sampled at T_s with zero-order hold); every row runs its scenario's "
        "own. P: on the Pareto front of (mean RMS, TV/s) among the rows of its time model.\n\n"
     << "| configuration | switching | time model | ok/runs |";
  for (int j = 1; j <= r.joints; ++j) md << " RMS" << j << " [rad] |";
  md << " worst profile [rad] |" << (r.task ? " tool RMS [mm] |" : "")
     << " TV/s [N·m/s] | HF | flips/s | effort | settling [s] | peak tau "
        "[N·m] | sat [%] | beyond q [rad] | steps | RHS | events | P |\n"
     << "|---|---|---|---|";
  for (int j = 1; j <= r.joints; ++j) md << "---|";
  if (r.task) md << "---|";
  md << "---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const BenchSummary& s : r.summary) {
    md << "| " << s.config << " | " << s.switching << " | "
       << (s.mode == "sampled" ? "sampled " + core::FormatNumber("%g", s.ts * 1e3) + " ms" : s.mode)
       << " | " << (s.runs - s.failed) << "/" << s.runs << " |";
    for (std::size_t j = 0; j < s.rms.size(); ++j) {
      md << " " << core::FormatNumber("%.4g", s.rms[j]) << " ± "
         << core::FormatNumber("%.2g", s.rms_sd[j]) << " |";
    }
    md << " " << core::FormatNumber("%.4g", s.rms_worst_profile) << " | ";
    if (r.task) md << core::FormatNumber("%.4g", 1e3 * s.task_position) << " | ";
    md << core::FormatNumber("%.4g", s.tv) << " | " << core::FormatNumber("%.3g", s.hf) << " | "
       << core::FormatNumber("%.3g", s.flips) << " | " << core::FormatNumber("%.3g", s.effort)
       << " | " << core::FormatNumber("%.3g", s.settle) << " | "
       << core::FormatNumber("%.3g", s.peak) << " | " << core::FormatNumber("%.3g", 100.0 * s.sat)
       << " | " << core::FormatNumber("%.3g", s.beyond) << " | "
       << core::FormatNumber("%.0f", s.steps) << " | " << core::FormatNumber("%.0f", s.rhs) << " | "
       << core::FormatNumber("%.0f", s.events) << " | " << (s.pareto ? "P" : "") << " |\n";
  }
  return md.str();
}

std::pair<std::string, std::string> BenchCsvTables(const BenchResult& r) {
  std::vector<std::string> columns = {"config",  "preset", "switching", "mode",  "Ts",
                                      "profile", "seed",   "ok",        "status"};
  for (const std::string& c : metrics::MetricColumns(r.joints)) columns.push_back(c);
  if (r.task) {
    for (const std::string& c : metrics::TaskMetricColumns()) columns.push_back(c);
  }
  for (const char* c : {"steps", "rhs", "events"}) columns.push_back(c);
  core::CsvTable runs(columns);
  for (const BenchRun& b : r.runs) {
    runs.Row().Text(b.config).Text(b.preset).Text(b.switching).Text(b.mode).Number(b.ts);
    runs.Text(b.profile);
    runs.Integer(static_cast<long long>(b.seed)).Integer(b.ok ? 1 : 0).Text(b.status);
    for (double v : metrics::MetricValues(&b.m, r.joints)) runs.Number(v);
    if (r.task) {
      for (double v : metrics::TaskMetricValues(&b.m)) runs.Number(v);
    }
    runs.Integer(b.steps).Integer(b.rhs).Integer(b.events);
  }
  std::vector<std::string> sum_columns = {"config", "switching", "mode", "Ts", "runs", "failed"};
  for (int j = 1; j <= r.joints; ++j) {
    sum_columns.push_back("rms" + std::to_string(j));
    sum_columns.push_back("rms" + std::to_string(j) + "_sd");
  }
  sum_columns.push_back("rms_worst_profile");
  if (r.task) sum_columns.push_back("task_position_rms");
  for (const char* c : {"tv", "hf", "switch_rate", "effort", "settle", "peak_tau", "sat", "beyond",
                        "steps", "rhs", "events", "pareto"}) {
    sum_columns.push_back(c);
  }
  core::CsvTable sum(sum_columns);
  for (const BenchSummary& s : r.summary) {
    sum.Row().Text(s.config).Text(s.switching).Text(s.mode).Number(s.ts);
    sum.Integer(s.runs).Integer(s.failed);
    for (std::size_t j = 0; j < s.rms.size(); ++j) sum.Number(s.rms[j]).Number(s.rms_sd[j]);
    sum.Number(s.rms_worst_profile);
    if (r.task) sum.Number(s.task_position);
    for (double v : {s.tv, s.hf, s.flips, s.effort, s.settle, s.peak, s.sat, s.beyond, s.steps,
                     s.rhs, s.events}) {
      sum.Number(v);
    }
    sum.Integer(s.pareto ? 1 : 0);
  }
  return {runs.ToString(), sum.ToString()};
}

}  // namespace smclab::exp
