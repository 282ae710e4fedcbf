#include "smclab/exp/reproduce.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "smclab/control/presets.hpp"
#include "smclab/core/atomic_file.hpp"
#include "smclab/core/csv.hpp"
#include "smclab/core/error.hpp"
#include "smclab/core/format.hpp"
#include "smclab/exp/pareto.hpp"
#include "smclab/exp/plot_script.hpp"
#include "smclab/exp/run.hpp"
#include "smclab/exp/tune_args.hpp"
#include "smclab/exp/tuning.hpp"
#include "smclab/tune/ga.hpp"

#ifndef SMCLAB_SOURCE_DIR
#define SMCLAB_SOURCE_DIR "."
#endif

namespace smclab::exp {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// "Reaches the trajectory": |e_i| stays within this for good (the paper's "reach the desired
/// trajectory in less than 1 second"; it gives no tolerance, 0.05 rad ≈ 3° is ours).
constexpr double kReachTol = 0.05;

std::vector<std::string> SplitOn(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream is(s);
  while (std::getline(is, item, sep)) out.push_back(item);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The "# ..." comment lines of a gains file.
std::vector<std::string> Comments(const std::string& path) {
  std::vector<std::string> out;
  std::istringstream is(ReadWholeFile(path));
  std::string line;
  while (std::getline(is, line)) {
    if (line.rfind("# ", 0) == 0) out.push_back(line.substr(2));
  }
  return out;
}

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

/// What the Filippov row says about the relay row's chattering, from its numbers.
std::string FilippovSentence(const RowResult* f, double tv_relay) {
  if (f == nullptr || !f->has_metrics) return "";
  const double tv = f->m.joint[0].tv_per_s + f->m.joint[1].tv_per_s;
  const sim::SolverStats& st = f->summary.stats;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                " With the same gains and the sign as ideal Filippov sliding (row "
                "NNBTSMCWGA-filippov, no band) the total variation is %.4g N·m/s (%.2g× the "
                "relay's), with %ld located events and %.3g s / %.3g s of %.3g s on the sliding "
                "surfaces s_1 = 0 / s_2 = 0.",
                tv, tv / tv_relay, st.events_robust, st.t_sliding1, st.t_sliding2,
                f->summary.t_end);
  std::string out = buf;
  if (tv < 0.3 * tv_relay) {
    out += " The chattering is the relay's: in continuous time the law slides on its surfaces.";
  } else {
    out +=
        " Most of it remains without any band: the equivalent control that would hold the "
        "surfaces leaves [−1, 1] most of the time (sliding is short), so s keeps crossing zero "
        "transversally — this chattering belongs to the continuous-time law with these gains "
        "(a small b against the disturbance, the terminal surface's steep σ' near e = 0), not "
        "to the relay model.";
  }
  return out;
}

double ReachTime(const sim::Trajectory& tr) {
  double worst = 0.0;
  for (int i = 0; i < 2; ++i) {
    std::size_t last = tr.size();
    for (std::size_t k = 0; k < tr.size(); ++k) {
      if (std::abs(tr.e(k)[i]) > kReachTol) last = k;
    }
    if (last + 1 >= tr.size() && last != tr.size()) return kNaN;
    worst = std::max(worst, last == tr.size() ? 0.0 : tr.t[last + 1]);
  }
  return worst;
}

/// The robustness statistics' metrics by the names table3.csv gives them.
std::vector<std::pair<std::string, double>> RobustnessMetrics(const metrics::Metrics& m) {
  return {{"rms1", m.joint[0].rms},
          {"rms2", m.joint[1].rms},
          {"tv1", m.joint[0].tv_per_s},
          {"tv2", m.joint[1].tv_per_s},
          {"hf1", m.joint[0].hf_ratio},
          {"hf2", m.joint[1].hf_ratio},
          {"sw1", m.joint[0].switch_rate},
          {"sw2", m.joint[1].switch_rate},
          {"effort", m.effort},
          {"peak1", m.joint[0].peak_tau},
          {"peak2", m.joint[1].peak_tau},
          {"settle1", m.joint[0].settling_time},
          {"settle2", m.joint[1].settling_time},
          {"win1", m.joint[0].rms_window},
          {"win2", m.joint[1].rms_window}};
}

std::string PlusMinus(const RowResult& r, const std::string& k, const char* fmt) {
  const auto it = r.robust.find(k);
  if (it == r.robust.end()) return "–";
  return core::FormatOrDash(fmt, it->second.first) + " ± " +
         core::FormatOrDash(fmt, it->second.second);
}

}  // namespace

std::vector<RowSpec> LoadRows(const std::string& rows_csv, const std::string& paper_csv) {
  std::map<std::string, std::pair<double, double>> paper;
  if (!paper_csv.empty()) {
    // First column is text, so not core::ReadNumericCsv.
    std::ifstream pin(paper_csv);
    if (!pin) throw core::InputError("table '" + paper_csv + "': cannot be opened for reading");
    std::string line;
    bool header = false;
    while (std::getline(pin, line)) {
      if (line.empty() || line[0] == '#') continue;
      if (!header) {
        header = true;
        continue;
      }
      const auto cells = SplitOn(line, ',');
      const auto a1 = cells.size() == 3 ? core::ParseDouble(cells[1]) : std::nullopt;
      const auto a2 = cells.size() == 3 ? core::ParseDouble(cells[2]) : std::nullopt;
      if (!a1 || !a2) throw core::InputError("table '" + paper_csv + "': bad line '" + line + "'");
      paper[cells[0]] = {*a1, *a2};
    }
  }
  std::ifstream in(rows_csv, std::ios::binary);
  if (!in) throw core::InputError("table '" + rows_csv + "': cannot be opened for reading");
  std::stringstream text;
  text << in.rdbuf();
  std::vector<RowSpec> rows = ParseRows(text.str(), rows_csv);
  for (RowSpec& r : rows) {
    if (const auto it = paper.find(r.name); it != paper.end()) {
      r.paper1 = it->second.first;
      r.paper2 = it->second.second;
    }
  }
  return rows;
}

std::vector<RowSpec> ParseRows(const std::string& text, const std::string& name) {
  std::vector<RowSpec> rows;
  std::istringstream in(text);
  std::string line;
  bool header = false;
  int n = 0;
  const auto bad = [&](const std::string& what) {
    return core::InputError("table '" + name + "' line " + std::to_string(n) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();  // a file saved with CRLF
    if (line.empty() || line[0] == '#') continue;
    // The cells go into CSV, Markdown and JSON outputs and into the report's prose: control
    // bytes (a NUL, a stray CR) would corrupt them.
    if (std::any_of(line.begin(), line.end(),
                    [](char ch) { return static_cast<unsigned char>(ch) < 0x20 && ch != '\t'; })) {
      throw bad("control character in the line");
    }
    if (!header) {
      header = true;
      if (line != "name,preset,gains,sets,what") {
        throw bad("the header must be name,preset,gains,sets,what, not '" + line + "'");
      }
      continue;
    }
    const auto c = SplitOn(line, ',');
    if (c.size() != 5) throw bad("expected 5 fields name,preset,gains,sets,what");
    RowSpec r;
    r.name = c[0];
    // A name is a CSV cell, a Markdown cell and a file name (figures, gains): letters, digits
    // and - _ . + only.
    if (r.name.empty() || !std::all_of(r.name.begin(), r.name.end(), [](char ch) {
          return std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' ||
                 ch == '.' || ch == '+';
        })) {
      throw bad("name '" + r.name + "' must be letters, digits and - _ . + only");
    }
    if (std::any_of(rows.begin(), rows.end(), [&](const RowSpec& o) { return o.name == r.name; })) {
      throw bad("name '" + r.name + "' appears twice");
    }
    r.preset = c[1];
    if (std::none_of(control::Presets().begin(), control::Presets().end(),
                     [&](const control::Preset& p) { return p.name == r.preset; })) {
      std::string names;
      for (const control::Preset& p : control::Presets()) {
        names += (names.empty() ? "" : ", ") + p.name;
      }
      throw bad("preset '" + r.preset + "' must be one of " + names);
    }
    if (c[2].empty()) throw bad("gains must be a file or '-'");
    r.gains = c[2] == "-" ? "" : c[2];
    if (c[3] != "-") {
      for (const auto& s : SplitOn(c[3], ' ')) {
        if (s.empty()) continue;
        if (s.find('=') == std::string::npos || s.front() == '=') {
          throw bad("setting '" + s + "' must be key=value");
        }
        r.sets.push_back(s);
      }
    }
    r.what = c[4];
    if (r.what.find('|') != std::string::npos) throw bad("what must not contain '|' (Markdown)");
    rows.push_back(std::move(r));
  }
  if (!header) throw core::InputError("table '" + name + "': no header line");
  return rows;
}

namespace {

/// The study as planned: the rows, and where each row's gains come from (the committed file,
/// or the retuned one under out/gains; empty for the preset's hand gains), and the scenario
/// files every row takes after its gains (the practical part's data/scenarios/practical.ini).
struct Plan {
  std::vector<RowSpec> rows;
  std::vector<std::string> gains_path;
  std::vector<std::string> scenario_files;
};

/// Where a retune writes a committed gains file: data/gains/X → out/gains/X.
std::string RetunedPath(const ReproduceOptions& opt, const std::string& committed_relative) {
  const std::string prefix = "data/gains/";
  const std::string rel = committed_relative.rfind(prefix, 0) == 0
                              ? committed_relative.substr(prefix.size())
                              : fs::path(committed_relative).filename().string();
  return opt.out + "/gains/" + rel;
}

Plan PlanRows(const ReproduceOptions& opt, const std::string& rows_csv = "data/reproduce_rows.csv",
              const std::string& paper_csv = "data/paper_table3.csv") {
  Plan plan;
  plan.rows = LoadRows(plant::ResolveDataPath(rows_csv),
                       paper_csv.empty() ? "" : plant::ResolveDataPath(paper_csv));
  plan.gains_path.resize(plan.rows.size());
  for (std::size_t i = 0; i < plan.rows.size(); ++i) {
    const RowSpec& row = plan.rows[i];
    if (row.gains.empty()) continue;
    const std::string committed = plant::ResolveDataPath(row.gains);
    if (!fs::exists(committed)) {
      throw core::InputError("gains file '" + row.gains + "' for row " + row.name +
                             " is missing (run smclab reproduce --retune, or smclab tune)");
    }
    plan.gains_path[i] = opt.retune ? RetunedPath(opt, row.gains) : committed;
  }
  return plan;
}

/// Row i's configuration: its preset, its gains file, the plan's scenario files, its settings,
/// the command line's, `extra`.
core::Config RowConfig(const Plan& plan, std::size_t i, const ReproduceOptions& opt,
                       const std::vector<std::string>& extra, bool with_gains = true) {
  std::vector<std::string> files;
  if (with_gains && !plan.gains_path[i].empty()) files.push_back(plan.gains_path[i]);
  files.insert(files.end(), plan.scenario_files.begin(), plan.scenario_files.end());
  std::vector<std::string> sets = plan.rows[i].sets;
  sets.insert(sets.end(), opt.sets.begin(), opt.sets.end());
  sets.insert(sets.end(), extra.begin(), extra.end());
  return ResolveConfig(plan.rows[i].preset, files, sets);
}

/// The arguments after "smclab tune" of the command a gains file records ("# command: smclab
/// tune ..."); empty when it records none.
std::vector<std::string> RecordedTuneCommand(const std::string& gains_path) {
  const std::string prefix = "command: smclab tune ";
  std::vector<std::string> args;
  for (const auto& c : Comments(gains_path)) {
    if (c.rfind(prefix, 0) != 0) continue;
    for (const std::string& a : SplitOn(c.substr(prefix.size()), ' ')) {
      if (!a.empty()) args.push_back(a);
    }
    break;
  }
  return args;
}

/// Reruns, in-process, the tuning each gains file records ("command: smclab tune ..."), with
/// its output moved to the plan's path and this run's threads (the result does not depend on
/// them). Returns the wall time.
double RetuneRows(const Plan& plan, const ReproduceOptions& opt,
                  std::vector<std::string>* retuned) {
  const auto t0 = std::chrono::steady_clock::now();
  // One tuning per gains file: rows that share one (NNBTSMCWGA and its Filippov twin, the
  // practical part's paper-gains rows) share it.
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < plan.rows.size(); ++i) {
    bool seen = plan.rows[i].gains.empty() ||
                std::find(retuned->begin(), retuned->end(), plan.gains_path[i]) != retuned->end();
    for (std::size_t k : todo) seen = seen || plan.gains_path[k] == plan.gains_path[i];
    if (!seen) todo.push_back(i);
  }
  int done = 0;
  const int total = static_cast<int>(todo.size());
  for (std::size_t i : todo) {
    const RowSpec& row = plan.rows[i];
    const std::string committed = plant::ResolveDataPath(row.gains);
    const std::vector<std::string> args = RecordedTuneCommand(committed);
    if (args.empty()) {
      throw core::InputError("gains file '" + committed +
                             "' records no 'command: smclab tune' line");
    }
    TuneArgs parsed = ParseTuneArgs(args);
    parsed.run.out = plan.gains_path[i];
    parsed.run.ga.threads = opt.threads;
    parsed.run.stop = opt.stop;
    parsed.run.command_line = "smclab tune";
    for (std::size_t k = 0; k < args.size(); ++k) {
      const bool out_value = k > 0 && (args[k - 1] == "--out" || args[k - 1] == "-o");
      parsed.run.command_line += " " + (out_value ? plan.gains_path[i] : args[k]);
    }
    if (opt.progress) {
      opt.progress({"retune", static_cast<double>(done), static_cast<double>(total),
                    row.name + ": " + parsed.run.command_line});
    }
    const TuningProblem problem(parsed.spec);
    core::PrepareOutputDir(fs::path(plan.gains_path[i]).parent_path().string());
    bool interrupted = false;
    if (parsed.algorithm == TuneAlgorithm::kNsga2) {
      ParetoRunOptions po;
      po.nsga2 = parsed.nsga2;
      po.nsga2.threads = opt.threads;
      po.out = plan.gains_path[i];
      po.plots = opt.plots && parsed.plots;
      po.command_line = parsed.run.command_line;
      po.stop = opt.stop;
      const ParetoOutcome o = RunParetoTuning(problem, po);
      interrupted = o.interrupted;
      if (o.result.front.empty()) {
        throw std::runtime_error("retuning for row " + row.name + " found no feasible gains");
      }
    } else {
      interrupted = RunTuning(problem, parsed.run).interrupted;
    }
    if (interrupted) {
      throw core::Interrupted("stopped while retuning row " + row.name + " (its checkpoint is " +
                              "beside " + plan.gains_path[i] + "); no table or report written");
    }
    retuned->push_back(plan.gains_path[i]);
    ++done;
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// The main run of every row (the paper scenario, kept whole for the figures) and its
/// robustness over opt.seeds noise seeds held out from tuning.
std::vector<RowResult> RunRows(const Plan& plan, const ReproduceOptions& opt) {
  const std::size_t n = plan.rows.size();
  std::vector<RowResult> res(n);
  const int S = opt.seeds;
  const double total = static_cast<double>(n) * (1 + S);
  std::atomic<long> done{0};
  auto tick = [&](const std::string& what) {
    const long finished = ++done;
    if (opt.progress) opt.progress({"run", static_cast<double>(finished), total, what});
  };
  auto check_stop = [&](bool complete) {
    if (!complete) {
      throw core::Interrupted("stopped after " + std::to_string(done.load()) + " of " +
                              core::FormatNumber("%.0f", total) +
                              " simulations; no table, report or figure written");
    }
  };
  check_stop(tune::ParallelFor(
      static_cast<int>(n), opt.threads,
      [&](int i) {
        const RunResult r = Execute(BuildRun(RowConfig(plan, i, opt, {})));
        res[i].traj = r.sim.trajectory;
        res[i].summary = r.sim.summary;
        res[i].has_metrics = r.has_metrics;
        res[i].m = r.metrics;
        res[i].reach = ReachTime(r.sim.trajectory);
        tick(plan.rows[i].name);
      },
      opt.stop));
  std::vector<std::vector<std::pair<std::string, double>>> flat(n * S);
  std::vector<char> failed(n * S, 0);
  check_stop(tune::ParallelFor(
      static_cast<int>(n) * S, opt.threads,
      [&](int k) {
        const std::size_t i = k / S;
        const std::uint64_t seed = opt.first_seed + static_cast<std::uint64_t>(k % S);
        const RunResult r =
            Execute(BuildRun(RowConfig(plan, i, opt, {"noise.seed=" + std::to_string(seed)})));
        tick(plan.rows[i].name + " seed " + std::to_string(seed));
        if (!r.sim.summary.ok || !r.has_metrics) {
          failed[k] = 1;
          return;
        }
        flat[k] = RobustnessMetrics(r.metrics);
      },
      opt.stop));
  for (std::size_t i = 0; i < n; ++i) {
    std::map<std::string, std::vector<double>> vals;
    for (int s = 0; s < S; ++s) {
      const std::size_t k = i * S + s;
      res[i].robust_failures += failed[k];
      for (const auto& [name, v] : flat[k]) {
        if (std::isfinite(v)) vals[name].push_back(v);
      }
    }
    for (const auto& [name, v] : vals) {
      double mean = 0.0, var = 0.0;
      for (double x : v) mean += x;
      mean /= v.size();
      for (double x : v) var += (x - mean) * (x - mean);
      res[i].robust[name] = {mean, v.size() > 1 ? std::sqrt(var / (v.size() - 1)) : 0.0};
      res[i].robust_max[name] = *std::max_element(v.begin(), v.end());
    }
  }
  return res;
}

/// table3.csv: every row's metrics, solver cost and robustness statistics.
std::string Table3Csv(const std::vector<RowSpec>& rows, const std::vector<RowResult>& res, int S) {
  std::string csv =
      "row,what,gains,paper_rms1,paper_rms2,rms1,rms2,ratio1,ratio2,rms_window1,rms_window2,"
      "tv1,tv2,hf1,hf2,switch_rate1,switch_rate2,effort,peak_tau1,peak_tau2,settle1,settle2,"
      "reach,events,steps,status,seeds,seed_failures";
  for (const char* k : {"rms1", "rms2", "tv1", "tv2", "hf1", "hf2", "sw1", "sw2", "effort"}) {
    csv += std::string(",") + k + "_mean," + k + "_std";
  }
  csv += "\n";
  auto num10 = [](double x) {
    return std::isnan(x) ? std::string() : core::FormatOrDash("%.10g", x);
  };
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const RowSpec& r = rows[i];
    const RowResult& o = res[i];
    const auto& m = o.m;
    csv += r.name + "," + r.what + "," + (r.gains.empty() ? "hand" : r.gains) + "," +
           num10(r.paper1) + "," + num10(r.paper2) + "," + num10(m.joint[0].rms) + "," +
           num10(m.joint[1].rms) + "," + num10(m.joint[0].rms / r.paper1) + "," +
           num10(m.joint[1].rms / r.paper2) + "," + num10(m.joint[0].rms_window) + "," +
           num10(m.joint[1].rms_window) + "," + num10(m.joint[0].tv_per_s) + "," +
           num10(m.joint[1].tv_per_s) + "," + num10(m.joint[0].hf_ratio) + "," +
           num10(m.joint[1].hf_ratio) + "," + num10(m.joint[0].switch_rate) + "," +
           num10(m.joint[1].switch_rate) + "," + num10(m.effort) + "," +
           num10(m.joint[0].peak_tau) + "," + num10(m.joint[1].peak_tau) + "," +
           num10(m.joint[0].settling_time) + "," + num10(m.joint[1].settling_time) + "," +
           num10(o.reach) + "," + std::to_string(o.summary.stats.events) + "," +
           std::to_string(o.summary.stats.steps) + "," + sim::ToString(o.summary.status) + "," +
           std::to_string(S) + "," + std::to_string(o.robust_failures);
    for (const char* k : {"rms1", "rms2", "tv1", "tv2", "hf1", "hf2", "sw1", "sw2", "effort"}) {
      const auto it = o.robust.find(k);
      csv += "," + (it == o.robust.end() ? std::string() : num10(it->second.first)) + "," +
             (it == o.robust.end() ? std::string() : num10(it->second.second));
    }
    csv += "\n";
  }
  return csv;
}

/// table3.md: Table 3 side by side, tracking against chattering, robustness.
std::string Table3Markdown(const std::vector<RowSpec>& rows, const std::vector<RowResult>& res,
                           int S, std::uint64_t first_seed) {
  const double T = res[0].has_metrics ? res[0].m.duration : 0.0;
  const double w0 = res[0].has_metrics ? res[0].m.window_start : 0.0;
  std::string md;
  md +=
      "## Table 3, side by side (paper scenario, noise seed 1, T = " + core::FormatOrDash("%g", T) +
      " s)\n\n";
  md += "| row | paper RMS link 1 | ours | ratio | paper RMS link 2 | ours | ratio |\n";
  md += "|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& m = res[i].m;
    md += "| " + rows[i].name + " | " + core::FormatOrDash("%.4g", rows[i].paper1) + " | " +
          core::FormatOrDash("%.4g", m.joint[0].rms) + " | " +
          core::FormatOrDash("%.2f", m.joint[0].rms / rows[i].paper1) + " | " +
          core::FormatOrDash("%.4g", rows[i].paper2) + " | " +
          core::FormatOrDash("%.4g", m.joint[1].rms) + " | " +
          core::FormatOrDash("%.2f", m.joint[1].rms / rows[i].paper2) + " |\n";
  }
  md +=
      "\nRMS in rad over the whole run, the paper's definition. Rows without a paper value are "
      "not in the paper.\n\n";
  md += "### Tracking against chattering (same runs; chattering over t >= " +
        core::FormatOrDash("%g", w0) + " s)\n\n";
  md +=
      "| row | TV(τ1)/s | TV(τ2)/s | HF ratio τ1 | HF ratio τ2 | flips/s 1 | flips/s 2 | "
      "events | ∫τᵀτ dt | peak τ1 | peak τ2 | reach (s) | settle 1 (s) | settle 2 (s) |\n";
  md += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& m = res[i].m;
    md += "| " + rows[i].name + " | " + core::FormatOrDash("%.3g", m.joint[0].tv_per_s) + " | " +
          core::FormatOrDash("%.3g", m.joint[1].tv_per_s) + " | " +
          core::FormatOrDash("%.2g", m.joint[0].hf_ratio) + " | " +
          core::FormatOrDash("%.2g", m.joint[1].hf_ratio) + " | " +
          core::FormatOrDash("%.3g", m.joint[0].switch_rate) + " | " +
          core::FormatOrDash("%.3g", m.joint[1].switch_rate) + " | " +
          std::to_string(res[i].summary.stats.events) + " | " +
          core::FormatOrDash("%.4g", m.effort) + " | " +
          core::FormatOrDash("%.3g", m.joint[0].peak_tau) + " | " +
          core::FormatOrDash("%.3g", m.joint[1].peak_tau) + " | " +
          core::FormatOrDash("%.3g", res[i].reach) + " | " +
          core::FormatOrDash("%.3g", m.joint[0].settling_time) + " | " +
          core::FormatOrDash("%.3g", m.joint[1].settling_time) + " |\n";
  }
  md +=
      "\nTV: total variation of τ per second [N·m/s]; HF ratio: share of the mean-removed τ's "
      "energy above " +
      core::FormatOrDash("%g", res[0].m.options.hf_cutoff) +
      " Hz; flips: sign changes of s on the 1 ms grid; events: sign flips located by the "
      "solver (robust term and Coulomb stick–slip); reach: time after which |e_i| <= " +
      core::FormatOrDash("%g", kReachTol) + " rad on both links for good; settle: |e_i| < " +
      core::FormatOrDash("%g", res[0].m.options.settle_tol) + " rad for good ('–' = never).\n\n";
  md += "### Robustness: mean ± standard deviation over " + std::to_string(S) + " noise seeds (" +
        std::to_string(first_seed) + "–" + std::to_string(first_seed + S - 1) +
        ", held out from tuning)\n\n";
  md +=
      "| row | RMS link 1 | RMS link 2 | TV(τ1)/s | TV(τ2)/s | HF τ1 | HF τ2 | ∫τᵀτ dt | "
      "failed |\n|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    md += "| " + rows[i].name + " | " + PlusMinus(res[i], "rms1", "%.4g") + " | " +
          PlusMinus(res[i], "rms2", "%.4g") + " | " + PlusMinus(res[i], "tv1", "%.3g") + " | " +
          PlusMinus(res[i], "tv2", "%.3g") + " | " + PlusMinus(res[i], "hf1", "%.2g") + " | " +
          PlusMinus(res[i], "hf2", "%.2g") + " | " + PlusMinus(res[i], "effort", "%.4g") + " | " +
          std::to_string(res[i].robust_failures) + " |\n";
  }
  return md;
}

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

/// What was run, each row's gains and where they came from, the tables and the figures.
std::string ReportRun(const Plan& plan, const Results& r, const ReproduceOptions& opt,
                      double retune_seconds, const std::string& table_md) {
  const int S = opt.seeds;
  std::string rep;
  rep += "# smclab reproduction of the paper's Table 3 and Figures 3–9\n\n";
  rep +=
      "*Terminal and Backstepping Sliding Mode Control with Genetic Algorithms for Robot "
      "Manipulators*: two-link arm, time-varying link masses, friction and bounded random "
      "disturbance; RBF-network sliding-mode controllers tuned by a genetic algorithm.\n\n";
  rep += "## What was run\n\n";
  const core::Config base = RowConfig(plan, 0, opt, {});
  rep += "- Scenario: T = " + base.GetString("sim.T") + " s, output grid " +
         base.GetString("sim.dt_out") + " s, masses `" + base.GetString("mass.profile") + "` (" +
         base.GetString("mass.table") +
         "; **our assumption**, the paper's Figure 3 is "
         "lost), disturbance `" +
         base.GetString("noise.kind") + "` uniform |τ_d,i| <= " + base.GetString("noise.bound") +
         " N·m at " + base.GetString("noise.rate") +
         " Hz (**our assumption**: the paper gives only the bound), friction F_v = " +
         base.GetString("plant.Fv") + ", F_c = " + base.GetString("plant.Fc") +
         " with stick–slip Coulomb (`plant.coulomb = " + base.GetString("plant.coulomb") +
         "`), q(0) = q̇(0) = 0.\n";
  rep += "- Main runs use noise seed " + base.GetString("noise.seed") +
         " (the seed the gains were tuned on); robustness uses seeds " +
         std::to_string(opt.first_seed) + "–" + std::to_string(opt.first_seed + S - 1) +
         ", which no tuning saw.\n";
  rep += "- Solver: `solver.method = " + base.GetString("solver.method") +
         "` (auto: ARKODE's explicit Dormand–Prince 5(4), CVODE BDF where the run is stiff), "
         "rtol " +
         base.GetString("solver.rtol") + ", atol " + base.GetString("solver.atol") +
         "; exact signs held as modes with located roots. The robust sgn(s) is, per row, either "
         "ideal Filippov sliding (`switch.mode = filippov`: the equivalent control holds s_i = "
         "0, events at entry and exit only) or a relay with hysteresis band " +
         base.GetString("switch.hysteresis") +
         " rad/s (`switch.mode = hysteresis`, the rows that model the paper's chattering); "
         "disturbance samples and mass breakpoints are stop times.\n";
  if (!opt.sets.empty()) {
    rep += "- Settings given on the command line for every row:";
    for (const auto& s : opt.sets) rep += " `" + s + "`";
    rep += "\n";
  }
  if (opt.retune) {
    rep +=
        "- Gains were **retuned** for this run (the commands recorded in data/gains/, output "
        "in gains/), which took " +
        core::FormatOrDash("%.0f", retune_seconds) + " s.\n";
  }
  rep +=
      "\nGains of each row:\n\n| row | preset | gains | what | solver (steps, RHS, events, "
      "status) |\n|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < plan.rows.size(); ++i) {
    const auto& st = r.res[i].summary.stats;
    rep += "| " + plan.rows[i].name + " | " + plan.rows[i].preset + " | " +
           (plan.rows[i].gains.empty() ? std::string("hand (smclab list)")
                                       : "`" + plan.rows[i].gains + "`") +
           " | " + plan.rows[i].what + " | " + std::to_string(st.steps) + ", " +
           std::to_string(st.rhs_evals + st.jac_rhs_evals) + ", " + std::to_string(st.events) +
           ", " + std::string(sim::ToString(r.res[i].summary.status)) + " |\n";
  }
  rep += "\nWhere the tuned gains came from (from each file's header):\n\n";
  for (std::size_t i = 0; i < plan.rows.size(); ++i) {
    if (plan.gains_path[i].empty()) continue;
    rep += "- `" + plan.rows[i].gains + "`:";
    for (const auto& c : Comments(plan.gains_path[i])) {
      if (c.rfind("use:", 0) == 0) continue;
      rep += "\n  - " + c;
    }
    rep += "\n";
  }
  rep += "\n" + table_md + "\n";
  rep += "## Figures\n\n";
  const std::vector<std::pair<std::string, std::string>> figs = {
      {"fig3_masses", "Fig. 3 — link masses m1(t), m2(t) (our assumed profile)"},
      {"fig4_tracking", "Fig. 4 — joint-angle tracking per link"},
      {"fig5_transient", "Fig. 5 — the transient, first 3 s"},
      {"fig6_velocity", "Fig. 6 — angular-velocity tracking"},
      {"fig7_errors", "Fig. 7 — tracking errors"},
      {"fig8_torques", "Fig. 8 — control torques of the smooth controllers"},
      {"fig9_nnbtsmcwga_torques", "Fig. 9 — NNBTSMCWGA's torques (exact sign)"},
      {"fig10_rms_vs_chattering",
       "Fig. 10 (not in the paper) — RMS against chattering, every row"}};
  if (opt.plots) {
    for (const auto& [f, cap] : figs) {
      rep += "![" + cap + "](" + f + ".png)\n\n*" + cap + "* (" + f + ".pdf)\n\n";
    }
  } else {
    rep += "(figures not drawn: --no-plots)\n\n";
  }

  return rep;
}

}  // namespace

const std::vector<Claim>& PaperClaims() {
  using R = Relation;
  static const std::vector<Claim> claims = {
      {"NNBTSMCWGA tracks best",
       "lowest RMS in Table 3",
       " on both links",
       {{"NNBTSMCWGA", "rms1", R::kLess, 1.0, "NNBSMC", 0.0},
        {"NNBTSMCWGA", "rms1", R::kLess, 1.0, "NNBSMCWGA", 0.0},
        {"NNBTSMCWGA", "rms1", R::kLess, 1.0, "NNBBTSMCWGA", 0.0},
        {"NNBTSMCWGA", "rms2", R::kLess, 1.0, "NNBSMC", 0.0},
        {"NNBTSMCWGA", "rms2", R::kLess, 1.0, "NNBSMCWGA", 0.0},
        {"NNBTSMCWGA", "rms2", R::kLess, 1.0, "NNBBTSMCWGA", 0.0}}},
      {"NNBTSMCWGA's torque chatters (Fig. 9), NNBBTSMCWGA's does not",
       "",
       "",
       {{"NNBTSMCWGA", "tv", R::kGreater, 3.0, "NNBBTSMCWGA", 0.0}}},
      {"The GA improves on hand gains",
       "",
       " for all three surfaces",
       {{"NNBSMCWGA", "rms1", R::kLess, 1.0, "NNBSMC", 0.0},
        {"NNBSMCWGA", "rms2", R::kLess, 1.0, "NNBSMC", 0.0},
        {"NNBTSMCWGA", "rms", R::kLess, 1.0, "NNBTSMC", 0.0},
        {"NNBBTSMCWGA", "rms", R::kLess, 1.0, "NNBBTSMC", 0.0}}},
      {"The proposed controllers reach the trajectory in less than 1 second",
       "|e_i| <= 0.05 rad for good, our tolerance",
       "",
       {{"NNBTSMCWGA", "reach", R::kLess, 1.0, "", 1.0},
        {"NNBBTSMCWGA", "reach", R::kLess, 1.0, "", 1.0}}},
  };
  return claims;
}

ClaimVerdict CheckClaim(const Claim& claim, const MetricLookup& value) {
  ClaimVerdict v;
  int held = 0;
  for (const Check& c : claim.checks) {
    CheckResult r;
    r.lhs = value(c.row, c.metric);
    r.rhs = c.other.empty() ? c.bound : c.factor * value(c.other, c.metric);
    r.holds = c.relation == Relation::kLess ? r.lhs < r.rhs : r.lhs > r.rhs;  // NaN: false
    held += r.holds ? 1 : 0;
    v.checks.push_back(r);
  }
  const int n = static_cast<int>(claim.checks.size());
  v.outcome = held == n && n > 0 ? ClaimOutcome::kConfirmed
              : held > 0         ? ClaimOutcome::kPartly
                                 : ClaimOutcome::kNotConfirmed;
  return v;
}

namespace {

/// "NNBTSMCWGA rms1 0.0304 < NNBSMC 0.08333 (holds)", one per check.
std::string ChecksText(const Claim& claim, const ClaimVerdict& v) {
  std::string out;
  for (std::size_t k = 0; k < claim.checks.size(); ++k) {
    const Check& c = claim.checks[k];
    const CheckResult& r = v.checks[k];
    const std::string rel = std::string(" ") + core::NameOf(kRelationNames, c.relation) + " ";
    std::string rhs = c.other.empty()
                          ? core::FormatOrDash("%.4g", c.bound)
                          : (c.factor != 1.0 ? core::FormatOrDash("%g", c.factor) + " × " : "") +
                                c.other + " " + core::FormatOrDash("%.4g", r.rhs / c.factor);
    out += std::string(k == 0 ? "" : "; ") + c.row + " " + c.metric + " " +
           core::FormatOrDash("%.4g", r.lhs) + rel + rhs +
           (r.holds ? " (holds)" : " (does not hold)");
  }
  return out;
}

/// The paper's claims (PaperClaims) checked on these results, each with its numbers.
std::string ReportClaims(const Results& r, const core::Config& base) {
  const MetricLookup value = [&](const std::string& row, const std::string& metric) {
    return r.Metric(row, metric);
  };
  const std::vector<Claim>& claims = PaperClaims();
  // What each claim's line says besides its checks: the numbers behind it, and caveats.
  const std::vector<std::function<std::string()>> notes = {
      [&] {
        return "our RMS link 1 / link 2: NNBTSMCWGA " +
               core::FormatOrDash("%.4g", r.Rms("NNBTSMCWGA", 0)) + " / " +
               core::FormatOrDash("%.4g", r.Rms("NNBTSMCWGA", 1)) + ", NNBSMCWGA " +
               core::FormatOrDash("%.4g", r.Rms("NNBSMCWGA", 0)) + " / " +
               core::FormatOrDash("%.4g", r.Rms("NNBSMCWGA", 1)) + ", NNBBTSMCWGA " +
               core::FormatOrDash("%.4g", r.Rms("NNBBTSMCWGA", 0)) + " / " +
               core::FormatOrDash("%.4g", r.Rms("NNBBTSMCWGA", 1)) + ", NNBSMC " +
               core::FormatOrDash("%.4g", r.Rms("NNBSMC", 0)) + " / " +
               core::FormatOrDash("%.4g", r.Rms("NNBSMC", 1)) +
               ". Difference to NNBSMCWGA larger than 2σ over the seeds: link 1 " +
               r.Separated("NNBTSMCWGA", "NNBSMCWGA", "rms1") + ", link 2 " +
               r.Separated("NNBTSMCWGA", "NNBSMCWGA", "rms2") + ".";
      },
      [&] {
        const double tv = r.Metric("NNBTSMCWGA", "tv"), tv_b = r.Metric("NNBBTSMCWGA", "tv");
        const RowResult* t = r.Find("NNBTSMCWGA");
        return "total variation of τ per second (both links) " + core::FormatOrDash("%.4g", tv) +
               " against " + core::FormatOrDash("%.4g", tv_b) + " N·m/s, " +
               core::FormatOrDash("%.1f", tv / tv_b) + "×; NNBTSMCWGA's solver located " +
               std::to_string(t ? t->summary.stats.events_robust : 0) +
               " flips of sgn(s). NNBTSMCWGA's sign is modelled as a relay with a hysteresis "
               "band of " +
               base.GetString("switch.hysteresis") +
               " rad/s, a choice the paper does not make explicit (its Simulink solver made one "
               "implicitly); the chattering's amplitude and frequency depend on it." +
               FilippovSentence(r.Find("NNBTSMCWGA-filippov"), tv);
      },
      [&] {
        return "RMS1 + RMS2, hand → GA: linear " +
               core::FormatOrDash("%.4g", r.Metric("NNBSMC", "rms")) + " → " +
               core::FormatOrDash("%.4g", r.Metric("NNBSMCWGA", "rms")) + ", terminal " +
               core::FormatOrDash("%.4g", r.Metric("NNBTSMC", "rms")) + " → " +
               core::FormatOrDash("%.4g", r.Metric("NNBTSMCWGA", "rms")) + ", backstepping " +
               core::FormatOrDash("%.4g", r.Metric("NNBBTSMC", "rms")) + " → " +
               core::FormatOrDash("%.4g", r.Metric("NNBBTSMCWGA", "rms")) +
               ". Our hand gains are ours, not the paper's (it gives none), so the size of the "
               "gain is not comparable.";
      },
      [&] {
        return "NNBTSMCWGA " + core::FormatOrDash("%.3g", r.Metric("NNBTSMCWGA", "reach")) +
               " s, NNBBTSMCWGA " + core::FormatOrDash("%.3g", r.Metric("NNBBTSMCWGA", "reach")) +
               " s (NNBSMC with hand gains: " +
               core::FormatOrDash("%.3g", r.Metric("NNBSMC", "reach")) + " s).";
      }};
  std::string rep = "## The paper's claims, checked\n\n";
  for (std::size_t i = 0; i < claims.size(); ++i) {
    const Claim& c = claims[i];
    const ClaimVerdict v = CheckClaim(c, value);
    rep += std::to_string(i + 1) + ". **\"" + c.quote + "\"**" +
           (c.scope.empty() ? "" : " (" + c.scope + ")") + ": ";
    rep += std::string("**") + core::NameOf(kClaimOutcomeNames, v.outcome) + "**" +
           (v.outcome == ClaimOutcome::kConfirmed ? c.all_hold : "");
    rep += " — " + (i < notes.size() ? notes[i]() : std::string()) +
           "\n   Checked: " + ChecksText(c, v) + ".\n";
  }
  return rep + "\n";
}

/// Where our numbers and the paper's differ, and why (errata, assumptions, what the GA does).
std::string ReportDifferences(const Results& r, int S, double T) {
  std::string rep;
  rep += "## Where our numbers and the paper's differ, and why\n\n";
  rep +=
      "- **The mass profile is lost** (Figure 3): ours is an assumption (Lewis's masses plus "
      "a carried payload). The payload's timing and size change the error the network must "
      "absorb, so no RMS of ours can be expected to match the paper's digits.\n";
  rep +=
      "- **The GA settings, neuron count, centres, widths and gain bounds are unstated** "
      "(E5). Ours: population 40, 50 generations, tournament selection, BLX-0.5 crossover, "
      "Gaussian mutation, elitism 2, then 200 BOBYQA evaluations; 7 neurons. A tuned gain "
      "set is the optimum of *our* objective on *our* scenario.\n";
  rep +=
      "- **E1** — (20)'s V_m term: irrelevant to the control law (22), which never evaluates "
      "f(X); the network learns the true f.\n";
  rep +=
      "- **E2** — (27) as printed lacks sgn(e); the literal surface has a second stable "
      "equilibrium e* = −[(1+λ)Λ]^{−1/(1−φ)}. NNBBTSMCWGA (literal) against "
      "NNBBTSMCWGA-odd: RMS link 1 " +
      core::FormatOrDash("%.4g", r.Rms("NNBBTSMCWGA", 0)) + " vs " +
      core::FormatOrDash("%.4g", r.Rms("NNBBTSMCWGA-odd", 0)) + ", link 2 " +
      core::FormatOrDash("%.4g", r.Rms("NNBBTSMCWGA", 1)) + " vs " +
      core::FormatOrDash("%.4g", r.Rms("NNBBTSMCWGA-odd", 1)) +
      ". With tuned gains (large (1+λ)Λ) "
      "the offset |e*| is small, so the two surfaces perform alike; the offset is real and "
      "shown by the tests with smaller gains.\n";
  {
    // Ideal sliding on (16) from e(0) = e0 with s = 0 from t = 0: e(t) = (e0^{1−φ} −
    // Λ(1−φ)t)^{1/(1−φ)} until it reaches 0, so ∫e² dt = e0^{3−φ}/(Λ(3−φ)) and
    // RMS = sqrt(e0^{3−φ} / (T Λ (3−φ))), smallest for Λ → 1 and φ → 0 under the paper's bounds.
    const double e0 = M_PI / 4.0;
    const double Tn = T > 0 ? T : 20.0;
    const double floor0 = std::sqrt(std::pow(e0, 3.0) / (Tn * 3.0));
    const double floor1 = std::sqrt(std::pow(e0, 2.0) / (Tn * 2.0));
    rep +=
        "- **E3** — with the paper's bounds Λ, φ ∈ (0, 1), ideal sliding on (16) from "
        "e1(0) = π/4 gives RMS_1 = sqrt(e0^{3−φ}/(TΛ(3−φ))) >= " +
        core::FormatOrDash("%.4f", floor0) + " rad (Λ → 1, φ → 0; " +
        core::FormatOrDash("%.4f", floor1) +
        " rad for φ → 1) over T = " + core::FormatOrDash("%g", Tn) +
        " s, before any reaching phase: the paper's 0.0133 rad is out of reach "
        "under its own bounds. Our GA within those bounds (row NNBTSMCWGA-paper-bounds) "
        "reaches RMS_1 = " +
        core::FormatOrDash("%.4g", r.Rms("NNBTSMCWGA-paper-bounds", 0)) +
        " rad; with our wider bounds (Λ up to 20) NNBTSMCWGA reaches " +
        core::FormatOrDash("%.4g", r.Rms("NNBTSMCWGA", 0)) +
        " rad. Neither reaches 0.0133: the transient from "
        "π/4 alone costs more than that.\n";
  }
  {
    auto peak = [&](const std::string& name) {
      const int i = r.Index(name);
      return i < 0 ? kNaN : std::max(r.res[i].m.joint[0].peak_tau, r.res[i].m.joint[1].peak_tau);
    };
    const int pb = r.Index("NNBTSMCWGA-paper-bounds");
    rep +=
        "- **The paper's objective is RMS alone, and the GA exploits it**: the tuned gains sit "
        "at the edges of their bounds (K_v at or near its upper bound of 500 for NNBSMCWGA, "
        "NNBTSMCWGA, NNBBTSMCWGA and NNBBTSMCWGA-odd) "
        "and buy their RMS with peak torques of " +
        core::FormatOrDash("%.3g", peak("NNBSMCWGA")) + " (NNBSMCWGA), " +
        core::FormatOrDash("%.3g", peak("NNBTSMCWGA")) + " (NNBTSMCWGA) and " +
        core::FormatOrDash("%.3g", peak("NNBBTSMCWGA")) +
        " N·m (NNBBTSMCWGA) in the first tenth of a second, "
        "against " +
        core::FormatOrDash("%.3g", peak("NNBSMC")) +
        " N·m with hand gains. The paper reports no "
        "torque magnitudes; `smclab tune --w-effort` and `--w-chatter` put a price on them.\n";
    if (pb >= 0 && r.res[pb].robust_failures > 0) {
      rep += "- NNBTSMCWGA-paper-bounds failed on " + std::to_string(r.res[pb].robust_failures) +
             " of " + std::to_string(S) +
             " held-out seeds: its gains chatter so fast that the "
             "run exceeds the event budget (switch.max_events) before the end; a tuned gain "
             "that only works on its training noise shows up here, as it should.\n";
    }
  }
  rep +=
      "- **E4** — the singular term φΛ|e|^{φ−1}ė is never evaluated by the controllers; the "
      "surfaces are finite at e = 0.\n";
  rep +=
      "- The paper's link-2 RMS for NNBTSMCWGA (5.7·10⁻⁴ rad) is far below what the 10 Hz "
      "±1 N·m disturbance lets any of our controllers reach, including the exact-model oracle "
      "(computed-torque: " +
      core::FormatOrDash("%.3g", r.Rms("computed-torque", 1)) +
      " rad); with another "
      "disturbance spectrum the numbers would differ.\n";
  return rep;
}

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

Practical PlanPractical(const ReproduceOptions& opt) {
  Practical p;
  p.plan = PlanRows(opt, "data/reproduce_practical_rows.csv", "");
  p.continuous = p.plan;
  p.plan.scenario_files = {plant::ResolveDataPath(kPracticalScenario)};
  return p;
}

/// Whole-run RMS₁+RMS₂ in the practical scenario over the continuous-time one.
double PracticalRatio(const Practical& p, std::size_t i) {
  const auto& a = p.res[i].m;
  const auto& b = p.cont[i].m;
  return (a.joint[0].rms + a.joint[1].rms) / (b.joint[0].rms + b.joint[1].rms);
}

bool PracticalTracks(const Practical& p, std::size_t i) {
  const RowResult& r = p.res[i];
  return r.has_metrics && p.cont[i].has_metrics && r.summary.ok &&
         r.m.joint[0].rms_window <= kPracticalWindowRms &&
         r.m.joint[1].rms_window <= kPracticalWindowRms && PracticalRatio(p, i) <= kPracticalRatio;
}

std::string PracticalCsv(const Practical& p, int S) {
  auto num10 = [](double x) {
    return std::isnan(x) ? std::string() : core::FormatOrDash("%.10g", x);
  };
  std::string csv =
      "row,gains,rms1,rms2,rms_window1,rms_window2,continuous_rms1,continuous_rms2,ratio,tv1,tv2,"
      "peak_tau1,peak_tau2,reach,status,tracks,seeds,seed_failures,worst_rms_window1,"
      "worst_rms_window2\n";
  for (std::size_t i = 0; i < p.plan.rows.size(); ++i) {
    const RowSpec& row = p.plan.rows[i];
    const RowResult& r = p.res[i];
    const auto& m = r.m;
    auto worst = [&](const char* k) {
      const auto it = r.robust_max.find(k);
      return it == r.robust_max.end() ? kNaN : it->second;
    };
    csv += row.name + "," + (row.gains.empty() ? "hand" : row.gains) + "," + num10(m.joint[0].rms) +
           "," + num10(m.joint[1].rms) + "," + num10(m.joint[0].rms_window) + "," +
           num10(m.joint[1].rms_window) + "," + num10(p.cont[i].m.joint[0].rms) + "," +
           num10(p.cont[i].m.joint[1].rms) + "," + num10(PracticalRatio(p, i)) + "," +
           num10(m.joint[0].tv_per_s) + "," + num10(m.joint[1].tv_per_s) + "," +
           num10(m.joint[0].peak_tau) + "," + num10(m.joint[1].peak_tau) + "," + num10(r.reach) +
           "," + sim::ToString(r.summary.status) + "," + (PracticalTracks(p, i) ? "1" : "0") + "," +
           std::to_string(S) + "," + std::to_string(r.robust_failures) + "," +
           num10(worst("win1")) + "," + num10(worst("win2")) + "\n";
  }
  return csv;
}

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
                                           std::vector<FrontPoint>* points) {
  std::vector<FrontComparison> out;
  for (std::size_t i = 0; i < p.plan.rows.size(); ++i) {
    const RowSpec& row = p.plan.rows[i];
    const std::string& gains = p.plan.gains_path[i];
    if (gains.empty()) continue;
    const std::string csv_path = SiblingPath(gains, ".pareto.csv");
    const std::string hist_path = HistoryPathFor(gains);
    if (!fs::exists(csv_path) || !fs::exists(hist_path)) continue;  // not a front's knee
    FrontComparison fc;
    fc.row = row.name;
    fc.preset = row.preset;
    fc.gains = row.gains;
    // The front as written: objectives by name, the knee flag.
    std::string header;
    {
      std::ifstream in(csv_path);
      std::getline(in, header);
    }
    const core::NumericTable t = core::ReadNumericCsv(csv_path, SplitOn(header, ','));
    auto col = [&](const std::string& name) {
      const auto it = std::find(t.header.begin(), t.header.end(), name);
      if (it == t.header.end()) {
        throw core::InputError("front '" + csv_path + "': no column '" + name + "'");
      }
      return static_cast<std::size_t>(it - t.header.begin());
    };
    const std::size_t c_rms = col("rms"), c_ch = col("chatter"), c_knee = col("knee");
    const nlohmann::json h = nlohmann::json::parse(ReadWholeFile(hist_path));
    const std::vector<std::string> names = h.at("objectives").get<std::vector<std::string>>();
    const std::vector<double> reference = h.at("reference").get<std::vector<double>>();
    if (names != std::vector<std::string>{"rms", "chatter"}) {
      throw core::InputError("front '" + csv_path +
                             "': the practical part compares fronts of "
                             "objectives rms,chatter");
    }
    std::vector<std::vector<double>> front;
    std::vector<tune::MultiEvaluation> front_e;
    for (std::size_t k = 0; k < t.rows.size(); ++k) {
      const auto& r = t.rows[k];
      front.push_back({r[c_rms], r[c_ch]});
      front_e.push_back({{r[c_rms], r[c_ch]}, 0.0});
      points->push_back(
          {row.name, "nsga2", static_cast<int>(k), r[c_rms], r[c_ch], r[c_knee] == 1.0, true});
    }
    fc.members = static_cast<int>(front.size());
    for (const auto& q : front) {
      if (!(q[0] >= fc.front_rms)) {
        fc.front_rms = q[0];
        fc.front_chatter = q[1];
      }
    }
    fc.hv_front = tune::Hypervolume(front, reference);
    // The GA's results, scored like the front's candidates.
    const std::string ga_ini =
        plant::ResolveDataPath(std::string(kPracticalGaDir) + "/" + row.preset + ".ini");
    const std::string ga_ckpt = CheckpointPathFor(ga_ini);
    const std::vector<std::string> front_command = RecordedTuneCommand(gains);
    if (!opt.sets.empty()) {
      fc.skipped = "--set changes the scenarios the front was scored on";
    } else if (!fs::exists(ga_ini) || !fs::exists(ga_ckpt)) {
      fc.skipped = "no GA tuning in " + std::string(kPracticalGaDir);
    } else if (front_command.empty()) {
      fc.skipped = "the front's gains file records no command";
    }
    if (!fc.skipped.empty()) {
      out.push_back(fc);
      continue;
    }
    const TuningProblem problem(ParseTuneArgs(front_command).spec);
    const std::vector<control::Gene>& genes = problem.genes();
    std::vector<std::vector<double>> us;
    const nlohmann::json cp = nlohmann::json::parse(ReadWholeFile(ga_ckpt));
    for (const auto& x : cp.at("population")) us.push_back(x.get<std::vector<double>>());
    {  // the refined best, from the GA's gains file
      const control::ControllerSpec spec =
          control::ControllerSpecFromConfig(ResolveConfig(row.preset, {ga_ini}, {}));
      std::vector<double> u;
      for (const control::Gene& g : genes) u.push_back(g.Encode(g.Read(spec)));
      us.push_back(u);
    }
    for (const auto& u : us) {
      bool inside = u.size() == genes.size();
      for (double x : u) inside = inside && x >= 0.0 && x <= 1.0;
      if (!inside) {
        throw core::InputError("GA checkpoint '" + ga_ckpt + "': a member is not " +
                               std::to_string(genes.size()) + " genes in [0, 1]");
      }
    }
    std::vector<tune::MultiEvaluation> ge(us.size());
    if (!tune::ParallelFor(
            static_cast<int>(us.size()), opt.threads,
            [&](int k) { ge[k] = problem.EvaluateObjectives(us[k]); }, opt.stop)) {
      throw core::Interrupted("stopped while scoring the GA against the front of " + row.name +
                              "; no table, report or figure written");
    }
    std::vector<std::vector<double>> feasible;
    for (std::size_t k = 0; k < ge.size(); ++k) {
      const bool ok = ge[k].violation <= 0.0;
      points->push_back({row.name, "ga", static_cast<int>(k), ge[k].objectives[0],
                         ge[k].objectives[1], k + 1 == ge.size(), ok});
      if (ok) feasible.push_back(ge[k].objectives);
      if (!(ge[k].objectives[0] >= fc.ga_rms)) {
        fc.ga_rms = ge[k].objectives[0];
        fc.ga_chatter = ge[k].objectives[1];
      }
      // Of the feasible GA points, those a front member Pareto-dominates (an infeasible one is
      // dominated by every feasible point by definition: not counted, it says nothing).
      bool dominated = false;
      for (const auto& f : front_e) dominated = dominated || (ok && tune::Dominates(f, ge[k]));
      fc.ga_dominated += dominated ? 1 : 0;
    }
    fc.ga_points = static_cast<int>(ge.size());
    fc.ga_feasible = static_cast<int>(feasible.size());
    fc.hv_ga = tune::Hypervolume(feasible, reference);
    out.push_back(fc);
  }
  return out;
}

std::string FrontsCsv(const std::vector<FrontPoint>& points) {
  std::string csv = "row,source,member,rms,chatter,knee,feasible\n";
  for (const FrontPoint& q : points) {
    csv += q.row + "," + q.source + "," + std::to_string(q.member) + "," +
           core::FormatOrDash("%.10g", q.rms) + "," + core::FormatOrDash("%.10g", q.chatter) + "," +
           (q.knee ? "1" : "0") + "," + (q.feasible ? "1" : "0") + "\n";
  }
  return csv;
}

std::string ComparisonCsv(const std::vector<FrontComparison>& fronts) {
  std::string csv =
      "row,gains,members,hv_front,front_rms,front_chatter,ga_points,ga_feasible,ga_dominated,"
      "hv_ga,ga_rms,ga_chatter,skipped\n";
  auto num = [](double x) {
    return std::isnan(x) ? std::string() : core::FormatOrDash("%.10g", x);
  };
  for (const FrontComparison& f : fronts) {
    csv += f.row + "," + f.gains + "," + std::to_string(f.members) + "," + num(f.hv_front) + "," +
           num(f.front_rms) + "," + num(f.front_chatter) + "," + std::to_string(f.ga_points) + "," +
           std::to_string(f.ga_feasible) + "," + std::to_string(f.ga_dominated) + "," +
           num(f.hv_ga) + "," + num(f.ga_rms) + "," + num(f.ga_chatter) + "," + f.skipped + "\n";
  }
  return csv;
}

/// The report's practical section: the table, the fronts against the GA, the claims again.
std::string ReportPractical(const Practical& p, const std::vector<FrontComparison>& fronts,
                            const ReproduceOptions& opt) {
  const int S = opt.seeds;
  const Results r{p.plan.rows, p.res};
  const double w0 = p.res[0].has_metrics ? p.res[0].m.window_start : 0.0;
  std::string rep =
      "## Practical part: the rows on a digital controller driving limited motors\n\n";
  rep += "The same rows in the practical scenario (`" + std::string(kPracticalScenario) +
         "`: a 1 kHz sampled controller with zero-order hold, actuator limits of 150 and 65 N·m — "
         "twice each joint's largest static gravity load — and the RBF weights frozen while a "
         "joint saturates), noise seed 1; *continuous* is the same gains in the paper scenario. "
         "The paper has no such experiment. The *WGA rows' gains were tuned for these conditions "
         "(`data/gains/practical/`, each file records its command): NSGA-II — a genetic algorithm, "
         "not the paper's weighted one — over the paper and the practical scenario, two noise "
         "seeds each, worst case, RMS against chattering, constrained to RMS₁+RMS₂ <= 0.15, window "
         "RMS <= 0.009 per link and a spread <= 1.2 between scenarios; the gains are the front's "
         "knee. The *-paper-gains rows are the paper-scenario GA gains of data/gains/ moved here. "
         "**Tracks** = RMS over t >= " +
         core::FormatOrDash("%g", w0) + " s <= " + core::FormatOrDash("%g", kPracticalWindowRms) +
         " rad on each link and whole-run RMS₁+RMS₂ within " +
         core::FormatOrDash("%g", kPracticalRatio) + "× the continuous value.\n\n";
  rep += "| row | RMS 1 | RMS 2 | RMS 1, t >= " + core::FormatOrDash("%g", w0) +
         " s | RMS 2, t >= " + core::FormatOrDash("%g", w0) +
         " s | continuous RMS 1+2 | ratio | TV(τ1)/s | TV(τ2)/s | peak τ1 | peak τ2 | worst of " +
         std::to_string(S) + " seeds, t >= " + core::FormatOrDash("%g", w0) + " s | tracks |\n";
  rep += "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < p.plan.rows.size(); ++i) {
    const auto& m = p.res[i].m;
    const auto& c = p.cont[i].m;
    const RowResult& res = p.res[i];
    double worst = kNaN;
    if (res.robust_max.count("win1") && res.robust_max.count("win2")) {
      worst = std::max(res.robust_max.at("win1"), res.robust_max.at("win2"));
    }
    const bool failed = !res.summary.ok || !res.has_metrics;
    rep += "| " + p.plan.rows[i].name + " | " + core::FormatOrDash("%.4g", m.joint[0].rms) + " | " +
           core::FormatOrDash("%.4g", m.joint[1].rms) + " | " +
           core::FormatOrDash("%.3g", m.joint[0].rms_window) + " | " +
           core::FormatOrDash("%.3g", m.joint[1].rms_window) + " | " +
           core::FormatOrDash("%.4g", c.joint[0].rms + c.joint[1].rms) + " | " +
           core::FormatOrDash("%.2f", PracticalRatio(p, i)) + " | " +
           core::FormatOrDash("%.3g", m.joint[0].tv_per_s) + " | " +
           core::FormatOrDash("%.3g", m.joint[1].tv_per_s) + " | " +
           core::FormatOrDash("%.3g", m.joint[0].peak_tau) + " | " +
           core::FormatOrDash("%.3g", m.joint[1].peak_tau) + " | " +
           core::FormatOrDash("%.3g", worst) +
           (res.robust_failures ? " (" + std::to_string(res.robust_failures) + " failed)" : "") +
           " | " +
           (failed ? std::string("no (") + sim::ToString(res.summary.status) + ")"
                   : (PracticalTracks(p, i) ? "yes" : "no")) +
           " |\n";
  }
  rep += "\nAll rows in practical.csv; RMS in rad, TV in N·m/s, torques in N·m.\n\n";

  rep += "### Fronts of the three surfaces, and the weighted-sum GA\n\n";
  if (opt.plots) {
    rep +=
        "![Fig. 11 — RMS against chattering: the NSGA-II fronts of the three surfaces and the "
        "GA's results in the same objectives](fig11_practical_fronts.png)\n\n";
  }
  rep +=
      "Each surface's front (training objectives: worst over the four tuning scenarios) against "
      "the RMS-only GA tuned over the same scenarios (`" +
      std::string(kPracticalGaDir) +
      "/`): its last population and its refined best, scored in the front's objectives and "
      "constraints. Hypervolume against the front's reference point (1.1 × the worst feasible "
      "value of each objective in the front's first generation that had a feasible member); GA "
      "points that fail a constraint add nothing, as infeasible candidates do in the front's. "
      "*Lowest RMS* is each set's smallest worst-case RMS₁+RMS₂ with the chattering (TV/s) it "
      "comes with, feasible or not.\n\n";
  rep +=
      "| row | front members | front hypervolume | front: lowest RMS (TV/s) | GA points | "
      "feasible | feasible and dominated by the front | GA hypervolume | GA: lowest RMS (TV/s) "
      "|\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  auto lowest = [](double rms, double tv) {
    return core::FormatOrDash("%.4g", rms) + " (" + core::FormatOrDash("%.3g", tv) + ")";
  };
  for (const FrontComparison& f : fronts) {
    rep += "| " + f.row + " | " + std::to_string(f.members) + " | " +
           core::FormatOrDash("%.4g", f.hv_front) + " | " + lowest(f.front_rms, f.front_chatter) +
           " | " +
           (f.skipped.empty()
                ? std::to_string(f.ga_points) + " | " + std::to_string(f.ga_feasible) + " | " +
                      std::to_string(f.ga_dominated) + " | " + core::FormatOrDash("%.4g", f.hv_ga) +
                      " | " + lowest(f.ga_rms, f.ga_chatter)
                : "– | – | – | – | not compared: " + f.skipped) +
           " |\n";
  }
  rep += "\n";

  rep += "### The paper's claims, under these conditions\n\n";
  const MetricLookup value = [&](const std::string& row, const std::string& metric) {
    return r.Metric(row, metric);
  };
  const std::vector<Claim>& claims = PaperClaims();
  for (std::size_t i = 0; i < claims.size(); ++i) {
    const ClaimVerdict v = CheckClaim(claims[i], value);
    rep += std::to_string(i + 1) + ". \"" + claims[i].quote + "\": **" +
           core::NameOf(kClaimOutcomeNames, v.outcome) +
           "** in the practical scenario. Checked: " + ChecksText(claims[i], v) + ".\n";
  }
  rep += "\n";
  return rep;
}

}  // namespace

std::string Reproduce(const ReproduceOptions& opt) {
  if (opt.seeds < 1) {
    throw std::invalid_argument("--seeds " + std::to_string(opt.seeds) + ": must be >= 1");
  }
  RefuseRowDefiningSets(opt.sets, "reproduce", "data/reproduce_rows.csv");
  const Plan plan = PlanRows(opt);
  Practical practical = PlanPractical(opt);
  core::CheckPlannedRuns(static_cast<double>(plan.rows.size() + practical.plan.rows.size() +
                                             practical.continuous.rows.size()) *
                             (1.0 + opt.seeds),
                         opt.max_runs, "--seeds", std::to_string(opt.seeds),
                         "rows × (1 + seeds), paper and practical parts");
  // Validate every row's configuration before anything is written (without the gains files
  // a retune is about to write).
  for (const Plan* pl : {&plan, static_cast<const Plan*>(&practical.plan),
                         static_cast<const Plan*>(&practical.continuous)}) {
    for (std::size_t i = 0; i < pl->rows.size(); ++i) {
      BuildRun(RowConfig(*pl, i, opt, {}, /*with_gains=*/!opt.retune));
    }
  }
  core::PrepareOutputDir(opt.out);
  const core::OutputLock lock = core::OutputLock::Folder(opt.out);  // one writer per folder
  core::PrepareOutputDir(opt.out + "/series");
  double retune_seconds = 0.0;
  if (opt.retune) {
    core::PrepareOutputDir(opt.out + "/gains");
    std::vector<std::string> retuned;
    retune_seconds = RetuneRows(plan, opt, &retuned);
    retune_seconds += RetuneRows(practical.plan, opt, &retuned);
  }
  const std::vector<RowResult> res = RunRows(plan, opt);
  practical.res = RunRows(practical.plan, opt);
  ReproduceOptions once = opt;  // the continuous-time counterparts: the main run only
  once.seeds = 0;
  practical.cont = RunRows(practical.continuous, once);
  std::vector<FrontPoint> front_points;
  const std::vector<FrontComparison> fronts = CompareFronts(practical, opt, &front_points);
  // Every file of the result lands together or none does (a full disk half way must not leave
  // new series beside an old table): the series stream in, the tables are strings.
  const std::string md = Table3Markdown(plan.rows, res, opt.seeds, opt.first_seed);
  const Results results{plan.rows, res};
  const double T = res[0].has_metrics ? res[0].m.duration : 0.0;
  std::vector<std::pair<std::string, std::string>> tables = {
      {opt.out + "/table3.csv", Table3Csv(plan.rows, res, opt.seeds)},
      {opt.out + "/table3.md", md},
      {opt.out + "/report.md", ReportRun(plan, results, opt, retune_seconds, md) +
                                   ReportClaims(results, RowConfig(plan, 0, opt, {})) +
                                   ReportDifferences(results, opt.seeds, T) +
                                   ReportPractical(practical, fronts, opt)},
      {opt.out + "/practical.csv", PracticalCsv(practical, opt.seeds)},
      {opt.out + "/practical_fronts.csv", FrontsCsv(front_points)},
      {opt.out + "/practical_comparison.csv", ComparisonCsv(fronts)}};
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
  core::WriteStreamsAtomic(files);
  // Figures of an earlier run in this folder would sit beside tables they were not drawn from
  // (with --no-plots, or when plotting fails half way): ours are removed first, by name; nothing
  // else in the folder is touched.
  for (const auto& e : fs::directory_iterator(opt.out)) {
    const std::string name = e.path().filename().string();
    const std::string ext = e.path().extension().string();
    if (name.rfind("fig", 0) == 0 && (ext == ".png" || ext == ".pdf") &&
        std::isdigit(static_cast<unsigned char>(name.size() > 3 ? name[3] : 'x'))) {
      RemoveStaleFigure(e.path().string());
    }
  }
  if (opt.plots) {
    RunPlotScript("plot_paper.py", opt.out);
    RunPlotScript("plot_practical.py", opt.out);
  }
  return md;
}

}  // namespace smclab::exp
