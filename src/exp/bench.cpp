#include "smclab/exp/bench.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>

#include "smclab/core/atomic_file.hpp"
#include "smclab/core/csv.hpp"
#include "smclab/core/error.hpp"
#include "smclab/core/format.hpp"
#include "smclab/core/suggest.hpp"
#include "smclab/exp/run.hpp"
#include "smclab/tune/cluster.hpp"

namespace smclab::exp {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The mass-profile axis. "payload" is the default table (our assumption; paper Fig. 3 lost).
std::vector<std::string> ProfileSets(const std::string& p) {
  if (p == "configured") return {};
  if (p == "constant") return {"mass.profile=constant"};
  if (p == "payload") return {"mass.profile=table", "mass.table=data/mass_profile_default.csv"};
  if (p == "heavy") return {"mass.profile=table", "mass.table=data/mass_profile_heavy.csv"};
  if (p == "sinusoid") return {"mass.profile=sinusoid"};
  throw core::FieldError("profiles", p,
                         "must be a list of constant, payload, heavy, sinusoid, configured");
}

std::vector<std::string> Concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

/// The scenario's time model, as its probe run resolves it: every row runs in it.
struct TimeModel {
  bool sampled{false};
  double Ts{0.0};  ///< The scenario's sample time (sampled), else 0.
};

/// The switching options a benchmark runs when none are asked for: every one the time model
/// gives a meaning.
std::vector<std::string> DefaultSwitching(const TimeModel& tm) {
  if (tm.sampled) return {"exact", "smooth", "sat"};
  return {"exact", "relay", "smooth", "sampled"};
}

/// The switching axis in the scenario's time model, for a configuration whose robust term is
/// `robust` (its own controller.switching). Returns the label and the settings; a configuration
/// without a robust term has nothing to switch and runs as "none". On a sampled scenario every
/// option is realised sampled (the sign, tanh or sat evaluated at the samples and held); a
/// relay's band and the "sampled" option have no meaning there and are refused.
std::pair<std::string, std::vector<std::string>> SwitchingSets(const std::string& option,
                                                               const std::string& robust,
                                                               const TimeModel& tm) {
  const bool none = robust == "none";
  const std::string scenario =
      "the scenario runs sim.mode = sampled at sim.Ts = " + core::ShortestNumber(tm.Ts) +
      " s, so every row does";
  const std::vector<std::string> cont =
      tm.sampled ? std::vector<std::string>{} : std::vector<std::string>{"sim.mode=continuous"};
  if (option == "exact") {
    if (none) return {"none", {}};
    std::vector<std::string> s = {"controller.switching=sign"};
    if (!tm.sampled) s.push_back("switch.mode=filippov");
    return {"exact", Concat(s, cont)};
  }
  if (option == "relay") {
    if (tm.sampled) {
      throw core::FieldError("switching", option,
                             "has no sampled meaning (a sampled controller holds its sign over "
                             "T_s: no band is crossed between samples); " +
                                 scenario + ": take exact, smooth or sat");
    }
    if (none) return {"none", {}};
    return {"relay", Concat({"controller.switching=sign", "switch.mode=hysteresis"}, cont)};
  }
  if (option == "smooth") {
    if (none) return {"none", {}};
    return {"smooth", Concat({"controller.switching=tanh"}, cont)};
  }
  if (option == "sat") {
    if (none) return {"none", {}};
    return {"sat", Concat({"controller.switching=sat"}, cont)};
  }
  if (option == "sampled") {
    if (tm.sampled) {
      throw core::FieldError("switching", option,
                             "is the sampled-data option of a continuous scenario; " + scenario +
                                 " (exact is its sampled sign; --ts is its sample-time axis)");
    }
    std::vector<std::string> s = {"sim.mode=sampled"};
    if (!none) s.insert(s.begin(), "controller.switching=sign");
    return {"sampled", s};
  }
  throw core::FieldError("switching", option,
                         "must be a list of exact, relay, smooth, sat, sampled");
}

core::Config TaskConfig(const BenchTask& t) {
  std::vector<std::string> files = t.files;
  if (!t.gains.empty()) files.push_back(t.gains);
  return ResolveConfig(t.preset, t.config, t.row_sets, files, t.sets);
}

double Mean(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}
double Sd(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = Mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

}  // namespace

namespace {
/// The joints of a row's arm: one arm for the whole matrix, and the paper's mass profiles only
/// for the paper's arm. Throws ConfigError.
int CheckArm(const BenchRequest& spec, const RunSetup& run, const std::string& row,
             const std::vector<BenchTask>& planned) {
  const int n = run.scenario.num_joints();
  if (!planned.empty() && planned.front().joints != n) {
    throw core::FieldError("configs", row,
                           "drives an arm of " + std::to_string(n) + " joints, " +
                               planned.front().config + " one of " +
                               std::to_string(planned.front().joints) +
                               ": a benchmark compares controllers on one arm");
  }
  if (!run.scenario.arm->uses_masses()) {
    for (const std::string& p : spec.profiles) {
      if (p != "configured") {
        throw core::FieldError("profiles", p,
                               "sets the paper's link masses; an arm from a model file "
                               "(plant.model) takes the profile configured");
      }
    }
  }
  return n;
}

}  // namespace

BenchRequest WithArmDefaults(const BenchRequest& request) {
  if (!request.suite.empty() && !request.profiles.empty()) return request;
  BenchRequest r = request;
  const bool arm = ResolveConfig("nnbsmc", r.config, r.set).GetString("plant.model") != "paper";
  if (r.suite.empty()) r.suite = arm ? "data/bench_suite_arm.csv" : "data/bench_suite.csv";
  if (r.profiles.empty()) {
    r.profiles = arm ? std::vector<std::string>{"configured"}
                     : std::vector<std::string>{"constant", "payload", "heavy", "sinusoid"};
  }
  return r;
}

std::vector<BenchTask> PlanBench(const BenchRequest& request) {
  const BenchRequest spec = WithArmDefaults(request);
  return PlanBench(spec, LoadRows(plant::ResolveDataPath(spec.suite), ""));
}

namespace {

/// The request's own checks, before any row is read into a run.
void CheckBenchRequest(const BenchRequest& spec, const std::vector<RowSpec>& rows) {
  RefuseRowDefiningSets(spec.set, "bench", "the suite ({suite}, data/bench_suite.csv)");
  (void)core::ResolveThreads(spec.threads);
  if (spec.seeds < 1) throw core::FieldError("seeds", std::to_string(spec.seeds), "must be >= 1");
  if (spec.max_runs < 1) {
    throw core::FieldError("max_runs", std::to_string(spec.max_runs), "must be >= 1");
  }
  if (spec.profiles.empty()) throw core::FieldError("profiles", "", "must name a profile");
  if (spec.tau_max.empty())
    throw core::FieldError("tau_max", "", "must name a limit ('-': the configuration's own)");
  for (double t : spec.ts) {
    if (!(t > 0.0) || !std::isfinite(t)) {
      throw core::FieldError("ts", core::ShortestNumber(t), "every sample time must be > 0");
    }
  }
  for (const std::string& p : spec.profiles) (void)ProfileSets(p);
  for (const std::string& s : spec.switching) (void)SwitchingSets(s, "sign", TimeModel{});
  std::string names;
  std::vector<std::string> row_names;
  for (const RowSpec& r : rows) {
    names += (names.empty() ? "" : ", ") + r.name;
    row_names.push_back(r.name);
  }
  for (const std::string& n : spec.configs) {
    if (std::none_of(rows.begin(), rows.end(), [&](const RowSpec& r) { return r.name == n; })) {
      throw core::FieldError("configs", n,
                             "must be one of " + names + core::DidYouMean(n, row_names));
    }
  }
  // Limits before work: the matrix is planned whole (an upper bound: options collapse).
  const double kept = spec.configs.empty() ? static_cast<double>(rows.size())
                                           : static_cast<double>(spec.configs.size());
  const double options = static_cast<double>(spec.switching.empty() ? 4 : spec.switching.size()) *
                         static_cast<double>(std::max<std::size_t>(1, spec.ts.size()));
  core::CheckPlannedRuns(kept * options * static_cast<double>(spec.tau_max.size()) *
                             static_cast<double>(spec.profiles.size()) * spec.seeds,
                         spec.max_runs, "seeds", std::to_string(spec.seeds),
                         "configurations × switching options × limits × profiles × seeds");
}

/// One row's sample-time axis in its time model: a sampled scenario's rows run at the
/// requested times (default: its own T_s), a continuous scenario's "sampled" option at them
/// (default 1 ms) and its other options in continuous time (0).
std::vector<double> SampleTimes(const BenchRequest& spec, const std::string& option,
                                const TimeModel& tm) {
  if (tm.sampled) return spec.ts.empty() ? std::vector<double>{tm.Ts} : spec.ts;
  if (option == "sampled") return spec.ts.empty() ? std::vector<double>{1e-3} : spec.ts;
  return {0.0};
}

/// The matrix of one row: its switching options in its scenario's time model, × sample times
/// × limits × profiles × seeds, appended to `tasks`.
void PlanRow(const BenchRequest& spec, const RowSpec& row, const std::string& gains,
             std::vector<BenchTask>* tasks) {
  const std::vector<std::string>& base = spec.set;
  BenchTask probe;
  probe.row_sets = row.sets;
  probe.config = row.name;
  probe.preset = row.preset;
  probe.gains = gains;
  probe.what = row.what;
  probe.sets = base;
  probe.files = spec.config;
  // A controller without a robust term (the baselines, an NN-SMC with switching none) says so
  // through robust_switch(); the switching axis then has nothing to switch.
  const RunSetup probe_run = BuildRun(TaskConfig(probe));
  const bool has_robust = probe_run.controller->robust_switch() != core::SwitchKind::kNone;
  probe.joints = CheckArm(spec, probe_run, row.name, *tasks);
  probe.task = probe_run.scenario.arm->model() != nullptr;
  const TimeModel tm{probe_run.sim.mode == sim::SimOptions::Mode::kSampled, probe_run.sim.Ts};
  const std::string robust = has_robust ? "sign" : "none";
  const std::vector<std::string> options =
      spec.switching.empty() ? DefaultSwitching(tm) : spec.switching;
  if (!tm.sampled && !spec.ts.empty() &&
      std::find(options.begin(), options.end(), "sampled") == options.end()) {
    std::vector<std::string> typed;
    for (double t : spec.ts) typed.push_back(core::ShortestNumber(t));
    throw core::FieldError("ts", core::JoinItems(typed),
                           "has no effect on a continuous scenario without 'sampled' in the "
                           "switching options (the sample-time axis of the sampled option)");
  }
  std::vector<std::string> done;  // options that collapse to one label run once
  for (const std::string& option : options) {
    const auto [base_label, sw_sets] = SwitchingSets(option, robust, tm);
    for (double ts : SampleTimes(spec, option, tm)) {
      for (const std::string& limit : spec.tau_max) {
        std::string label = base_label;
        std::vector<std::string> axis_sets = sw_sets;
        // A sample time other than the time model's own is labelled and set.
        if (ts > 0.0 && ts != (tm.sampled ? tm.Ts : 1e-3)) {
          label += " Ts=" + core::FormatNumber("%g", ts);
        }
        if (ts > 0.0) axis_sets.push_back("sim.Ts=" + core::FormatNumber("%.17g", ts));
        if (!limit.empty()) {
          std::string shown = limit;
          std::replace(shown.begin(), shown.end(), ',', '/');  // the label is a CSV cell
          label += " tau_max=" + shown;
          axis_sets.push_back("plant.tau_max=" + limit);
        }
        if (std::find(done.begin(), done.end(), label) != done.end()) continue;
        done.push_back(label);
        for (const std::string& profile : spec.profiles) {
          for (int k = 0; k < spec.seeds; ++k) {
            BenchTask t = probe;
            t.switching = label;
            t.mode = ts > 0.0 ? "sampled" : "continuous";
            t.ts = ts;
            t.profile = profile;
            t.seed = spec.first_seed + static_cast<std::uint64_t>(k);
            t.sets = Concat(Concat(Concat(base, ProfileSets(profile)), axis_sets),
                            {"noise.seed=" + std::to_string(t.seed)});
            if (k == 0) (void)BuildRun(TaskConfig(t));  // bad keys fail here, before any run
            tasks->push_back(std::move(t));
          }
        }
      }
    }
  }
}

}  // namespace

std::vector<BenchTask> PlanBench(const BenchRequest& request, const std::vector<RowSpec>& rows) {
  const BenchRequest spec = WithArmDefaults(request);
  CheckBenchRequest(spec, rows);
  std::vector<BenchTask> tasks;
  for (const RowSpec& row : rows) {
    if (!spec.configs.empty() &&
        std::find(spec.configs.begin(), spec.configs.end(), row.name) == spec.configs.end()) {
      continue;
    }
    std::string gains;
    if (!row.gains.empty()) {
      gains = plant::ResolveDataPath(row.gains);
      if (!fs::exists(gains)) {
        throw core::InputError("gains file '" + row.gains + "' of configuration " + row.name +
                               " in " + spec.suite + " is missing");
      }
    }
    PlanRow(spec, row, gains, &tasks);
  }
  return tasks;
}

namespace {
/// A run's identity: which cell of the matrix it is.
/// The metrics a run's record keeps, NaN for a failed run.
void SetMetrics(const metrics::Metrics* from, int joints, bool task, metrics::Metrics* to) {
  const std::vector<double> v = metrics::MetricValues(from, joints);
  to->joint.assign(static_cast<std::size_t>(joints), metrics::JointMetrics{});
  std::size_t k = 0;
  for (const metrics::JointMetricField& f : metrics::kJointMetricFields) {
    for (metrics::JointMetrics& j : to->joint) j.*f.field = v[k++];
  }
  to->effort = v[k];
  to->has_task = task;
  if (!task) return;
  const std::vector<double> t = metrics::TaskMetricValues(from);
  k = 0;
  for (const metrics::TaskMetricField& f : metrics::kTaskMetricFields) to->task.*f.field = t[k++];
}

BenchRun RunOf(const BenchTask& t) {
  BenchRun b;
  b.config = t.config;
  b.preset = t.preset;
  b.switching = t.switching;
  b.mode = t.mode;
  b.ts = t.ts;
  b.profile = t.profile;
  b.seed = t.seed;
  return b;
}
}  // namespace

BenchRun RunBenchTask(const BenchTask& t) {
  const RunSetup setup = BuildRun(TaskConfig(t));
  const RunResult r = Execute(setup);
  BenchRun b = RunOf(t);
  b.ok = r.sim.summary.ok && r.has_metrics;
  b.status = sim::ToString(r.sim.summary.status);
  const sim::SolverStats& st = r.sim.summary.stats;
  b.steps = st.steps;
  b.rhs = st.rhs_evals + st.jac_rhs_evals;
  b.events = st.events;
  // A run that completed but lost its reference keeps its metrics (how far it lost it); it is
  // a failure in the means.
  const bool measured =
      r.has_metrics && (b.ok || r.sim.summary.status == sim::RunStatus::kLostReference);
  SetMetrics(measured ? &r.metrics : nullptr, setup.scenario.num_joints(), t.task, &b.m);
  for (metrics::JointMetrics& j : b.m.joint) {
    // Never settled counts as the whole run (stated in bench.md).
    if (measured && std::isnan(j.settling_time)) j.settling_time = r.metrics.duration;
  }
  return b;
}

namespace {
/// A per-joint metric summed over the joints in joint order (from the first joint's value, so
/// that the paper's two joints give a + b), and its mean over them.
double JointSum(const std::vector<metrics::JointMetrics>& j, double metrics::JointMetrics::*f) {
  double sum = j.front().*f;
  for (std::size_t k = 1; k < j.size(); ++k) sum += j[k].*f;
  return sum;
}
double JointMean(const std::vector<metrics::JointMetrics>& j, double metrics::JointMetrics::*f) {
  return JointSum(j, f) / static_cast<double>(j.size());
}
}  // namespace

BenchResult Summarize(const std::vector<BenchTask>& tasks, std::vector<BenchRun> runs) {
  BenchResult out;
  out.joints = tasks.empty() ? 2 : tasks.front().joints;
  out.task = !tasks.empty() && tasks.front().task;
  const auto n = static_cast<std::size_t>(out.joints);
  using JM = metrics::JointMetrics;
  std::map<std::pair<std::string, std::string>, std::size_t> index;
  std::vector<std::vector<const BenchRun*>> groups;
  out.runs = std::move(runs);
  for (std::size_t i = 0; i < out.runs.size(); ++i) {
    const BenchRun& r = out.runs[i];
    const auto key = std::make_pair(r.config, r.switching);
    auto it = index.find(key);
    if (it == index.end()) {
      it = index.emplace(key, groups.size()).first;
      groups.emplace_back();
      BenchSummary s;
      s.config = r.config;
      s.switching = r.switching;
      s.mode = r.mode;
      s.ts = r.ts;
      s.what = tasks[i].what;
      out.summary.push_back(s);
    }
    groups[it->second].push_back(&r);
  }
  for (std::size_t g = 0; g < groups.size(); ++g) {
    BenchSummary& s = out.summary[g];
    std::vector<std::vector<double>> rms(n);
    std::vector<double> tv, hf, flips, effort, settle, steps, rhs, events, sat, task;
    std::map<std::string, std::vector<double>> by_profile;
    s.peak = 0.0;
    for (const BenchRun* r : groups[g]) {
      ++s.runs;
      steps.push_back(static_cast<double>(r->steps));
      rhs.push_back(static_cast<double>(r->rhs));
      events.push_back(static_cast<double>(r->events));
      if (!r->ok) {
        ++s.failed;
        continue;
      }
      const auto& j = r->m.joint;
      for (std::size_t i = 0; i < n; ++i) rms[i].push_back(j[i].rms);
      tv.push_back(JointSum(j, &JM::tv_per_s));
      hf.push_back(JointMean(j, &JM::hf_ratio));
      flips.push_back(JointMean(j, &JM::switch_rate));
      effort.push_back(r->m.effort);
      if (r->m.has_task) task.push_back(r->m.task.position_rms);
      settle.push_back(JointMean(j, &JM::settling_time));
      double worst_sat = 0.0;
      for (const JM& jm : j) {
        s.peak = std::max(s.peak, jm.peak_tau);
        s.beyond = std::max(s.beyond, jm.limit_excess);
        worst_sat = std::max(worst_sat, jm.sat_share);
      }
      sat.push_back(worst_sat);
      by_profile[r->profile].push_back(JointMean(j, &JM::rms));
    }
    for (std::size_t i = 0; i < n; ++i) {
      s.rms.push_back(Mean(rms[i]));
      s.rms_sd.push_back(Sd(rms[i]));
    }
    s.rms_worst_profile = by_profile.empty() ? kNaN : 0.0;
    for (const auto& [p, v] : by_profile)
      s.rms_worst_profile = std::max(s.rms_worst_profile, Mean(v));
    s.tv = Mean(tv);
    s.hf = Mean(hf);
    s.flips = Mean(flips);
    s.effort = Mean(effort);
    s.settle = Mean(settle);
    s.steps = Mean(steps);
    s.rhs = Mean(rhs);
    s.events = Mean(events);
    s.sat = Mean(sat);
    if (out.task) s.task_position = Mean(task);
  }
  // Pareto front in (mean RMS over the links, TV/s), lower better in both, among the rows of
  // one time model: a sampled row and a continuous one compare implementations, not laws.
  for (BenchSummary& a : out.summary) {
    if (a.failed == a.runs) continue;
    const double ya = Mean(a.rms);
    a.pareto = std::none_of(out.summary.begin(), out.summary.end(), [&](const BenchSummary& b) {
      if (&b == &a || b.failed == b.runs || b.mode != a.mode || b.ts != a.ts) return false;
      const double yb = Mean(b.rms);
      return yb <= ya && b.tv <= a.tv && (yb < ya || b.tv < a.tv);
    });
  }
  return out;
}

namespace {

// A run as a fixed record of doubles, so that ranks can exchange them (tune::Cluster): ok, the
// status, the metrics in metrics::MetricColumns' order, the solver's counts. Every field is a
// double or an integer below 2^53, so the round trip is exact: one process and K ranks give the
// same bytes.
int RecordSize(int joints, bool task) {
  const std::size_t metrics =
      metrics::MetricColumns(joints).size() + (task ? metrics::kTaskMetricFields.size() : 0);
  return 2 + static_cast<int>(metrics) + 3;
}

void Pack(const BenchRun& b, double* r) {
  const auto st = core::FindName(sim::kRunStatusNames, b.status);
  r[0] = b.ok ? 1.0 : 0.0;
  r[1] = st ? static_cast<double>(*st) : -1.0;
  int k = 2;
  for (double v : metrics::MetricValues(&b.m, static_cast<int>(b.m.joint.size()))) r[k++] = v;
  if (b.m.has_task) {
    for (double v : metrics::TaskMetricValues(&b.m)) r[k++] = v;
  }
  r[k++] = static_cast<double>(b.steps);
  r[k++] = static_cast<double>(b.rhs);
  r[k++] = static_cast<double>(b.events);
}

BenchRun Unpack(const BenchTask& t, const double* r) {
  BenchRun b = RunOf(t);
  b.ok = r[0] != 0.0;
  b.status = r[1] < 0 ? "other" : sim::ToString(static_cast<sim::RunStatus>(r[1]));
  int k = 2;
  b.m.joint.assign(static_cast<std::size_t>(t.joints), metrics::JointMetrics{});
  for (const metrics::JointMetricField& f : metrics::kJointMetricFields) {
    for (metrics::JointMetrics& j : b.m.joint) j.*f.field = r[k++];
  }
  b.m.effort = r[k++];
  b.m.has_task = t.task;
  if (t.task) {
    for (const metrics::TaskMetricField& f : metrics::kTaskMetricFields) b.m.task.*f.field = r[k++];
  }
  b.steps = static_cast<long>(r[k++]);
  b.rhs = static_cast<long>(r[k++]);
  b.events = static_cast<long>(r[k++]);
  return b;
}

}  // namespace

BenchResult RunBench(const BenchRequest& spec, const core::StudyHooks& hooks) {
  return RunBench(spec, PlanBench(spec), hooks);
}

BenchResult RunBench(const BenchRequest& request, const std::vector<BenchTask>& tasks,
                     const core::StudyHooks& hooks) {
  const BenchRequest spec = WithArmDefaults(request);
  const int threads = core::ResolveThreads(spec.threads);
  const int record =
      tasks.empty() ? RecordSize(2, false) : RecordSize(tasks.front().joints, tasks.front().task);
  const tune::Cluster& cluster = tune::Cluster::Get();
  const double total = static_cast<double>(tasks.size());
  const std::string where = "on " + std::to_string(cluster.size()) + " rank(s) x " +
                            std::to_string(threads) + " thread(s)";
  if (hooks.progress) hooks.progress({"run", 0.0, total, where});
  std::atomic<long> done{0};  // this rank's: under MPI each rank counts what it ran
  std::vector<double> all;
  const bool complete = cluster.MapAll(
      static_cast<int>(tasks.size()), record, threads,
      [&](int i, double* rec) {
        const BenchTask& t = tasks[static_cast<std::size_t>(i)];
        Pack(RunBenchTask(t), rec);
        const long finished = ++done;
        if (hooks.progress) {
          hooks.progress(
              {"run", static_cast<double>(finished), total,
               t.config + " " + t.switching + " " + t.profile + " seed " + std::to_string(t.seed)});
        }
      },
      &all, hooks.stop);
  if (!complete) {
    throw core::Interrupted("stopped after " + std::to_string(done.load()) + " of " +
                            std::to_string(tasks.size()) +
                            " runs (on this rank); nothing written: a benchmark is the whole "
                            "matrix");
  }
  std::vector<BenchRun> runs;
  runs.reserve(tasks.size());
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    runs.push_back(Unpack(tasks[i], all.data() + i * static_cast<std::size_t>(record)));
  }
  return Summarize(tasks, std::move(runs));
}

}  // namespace smclab::exp
