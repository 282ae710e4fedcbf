#include "smclab/exp/run.hpp"

#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <vector>

#include "plot_script.hpp"
#include "smclab/control/controller_spec.hpp"
#include "smclab/control/law.hpp"
#include "smclab/control/presets.hpp"
#include "smclab/core/atomic_file.hpp"
#include "smclab/core/error.hpp"
#include "smclab/core/format.hpp"
#include "smclab/core/json_text.hpp"
#include "smclab/core/limits.hpp"
#include "smclab/core/switching.hpp"
#include "smclab/core/version.hpp"

namespace smclab::exp {

const core::ParamRegistry& AllParams() {
  // Rebuilt when a law is registered (its keys join the registry). A configuration keeps the
  // registry it was resolved with, so every earlier one stays alive.
  static std::mutex mu;
  static std::vector<std::unique_ptr<const core::ParamRegistry>> built;
  static std::size_t generation = 0;
  std::lock_guard<std::mutex> lock(mu);
  const std::size_t now = control::LawGeneration();
  if (built.empty() || generation != now) {
    auto r = std::make_unique<core::ParamRegistry>();
    plant::RegisterPlantParams(r.get());
    control::RegisterControlParams(r.get());
    sim::RegisterSimParams(r.get());
    metrics::RegisterMetricsParams(r.get());
    built.push_back(std::move(r));
    generation = now;
  }
  return *built.back();
}

core::Config ResolveConfig(const std::string& preset, const std::vector<std::string>& files,
                           const std::vector<std::string>& assignments) {
  return ResolveConfig(preset, "", {}, files, assignments);
}

core::Config ResolveConfig(const std::string& preset, const std::string& row,
                           const std::vector<std::string>& preset_sets,
                           const std::vector<std::string>& files,
                           const std::vector<std::string>& assignments) {
  core::Config config(AllParams());
  control::ApplyPreset(control::FindPreset(preset), &config);
  for (const auto& a : preset_sets) config.MergeAssignment(a, "preset " + preset + " + " + row);
  // A data/... file (gains, scenarios) is found as tables are: from the working folder, else
  // the source tree, else the installed data (plant::ResolveDataPath).
  for (const auto& f : files) config.MergeIniFile(plant::ResolveDataPath(f));
  for (const auto& a : assignments) config.MergeAssignment(a);
  return config;
}

std::string WindowWarning(const core::Config& config) {
  if (config.GetDouble("metrics.window_start") < config.GetDouble("sim.T")) return "";
  // The window holds the last grid point only: its metrics are not after-transient ones.
  return "metrics.window_start = '" + config.GetString("metrics.window_start") + "' (" +
         config.Origin("metrics.window_start") + ") is not before sim.T = '" +
         config.GetString("sim.T") +
         "': the after-transient metrics (rms_window, max_abs_e_window, tv_per_s, hf_ratio, "
         "switch_rate; tune's chatter objective) cover the last output point only";
}

RunSetup BuildRun(const core::Config& config) {
  RunSetup setup{plant::ScenarioFromConfig(config),
                 nullptr,
                 sim::SimOptionsFromConfig(config),
                 metrics::MetricsOptionsFromConfig(config),
                 {}};
  // Keys that are valid alone but meaningless together: refused, echoing what was typed.
  // (The default cut-off is not held against a coarse grid the user chose for another reason:
  // only a cut-off they set is refused.)
  const double nyquist = 0.5 / setup.sim.dt_out;
  if (setup.metrics.hf_cutoff >= nyquist && config.Origin("metrics.hf_cutoff") != "default") {
    throw core::ConfigError("metrics.hf_cutoff", config.GetString("metrics.hf_cutoff"),
                            "must be below the output grid's Nyquist frequency, 1/(2 sim.dt_out) "
                            "= " +
                                core::FormatNumber("%g", nyquist) + " Hz");
  }
  if (setup.scenario.disturbance.has_breakpoints() &&
      setup.sim.t_final * setup.scenario.disturbance.params().rate > setup.sim.max_restarts) {
    throw core::ConfigError(
        "noise.rate", config.GetString("noise.rate"),
        "gives " +
            core::FormatNumber("%g", setup.sim.t_final * setup.scenario.disturbance.params().rate) +
            " disturbance samples over sim.T (each a solver restart), past sim.max_restarts = " +
            config.GetString("sim.max_restarts") + "; lower noise.rate or raise sim.max_restarts");
  }
  if (setup.sim.guard.dwell >= setup.sim.t_final) {
    throw core::ConfigError("switch.dwell", config.GetString("switch.dwell"),
                            "must be shorter than the run, sim.T = " + config.GetString("sim.T") +
                                " s (a dwell that long would freeze the sign for the whole run)");
  }
  // The trajectory is held whole: sim.max_rows caps what is planned, this what the machine has.
  core::CheckFitsInMemory((std::floor(setup.sim.t_final / setup.sim.dt_out) + 1.0) *
                              sim::Trajectory::RowBytes(setup.scenario.num_joints(),
                                                        setup.scenario.arm->model() != nullptr),
                          "sim.dt_out", config.GetString("sim.dt_out"),
                          "the trajectory of sim.T / sim.dt_out output rows",
                          "use a coarser sim.dt_out or a shorter sim.T");
  control::ControllerSpec spec =
      control::ControllerSpecFromConfig(config, setup.scenario.num_joints());
  control::ScalePresetGains(config, setup.scenario, &spec);
  setup.controller = control::MakeController(spec, setup.scenario);
  const plant::Scenario& sc = setup.scenario;
  for (int i = 0; i < sc.num_joints(); ++i) {  // the limits the metrics judge against
    setup.metrics.tau_max.push_back(sc.tau_max[i]);
    setup.metrics.q_min.push_back(sc.q_min[i]);
    setup.metrics.q_max.push_back(sc.q_max[i]);
  }
  setup.warnings = setup.scenario.notes;
  for (std::string& w : control::UnusedControllerKeys(config, spec)) {
    setup.warnings.push_back(std::move(w));
  }
  if (std::string w = WindowWarning(config); !w.empty()) setup.warnings.push_back(w);
  for (std::string& w : SampledLoopWarnings(setup)) setup.warnings.push_back(std::move(w));
  return setup;
}

namespace {

/// plant.joint_limits = enforce: a note per joint that was on a stop (where first, how long in
/// all); the stop holds it there to round-off, so a position within this of a limit is on it.
void StopNotes(const plant::Scenario& sc, const sim::Trajectory& traj,
               std::vector<std::string>* notes) {
  constexpr double kOnStop = 1e-9;  // [rad]
  for (int j = 0; j < sc.num_joints(); ++j) {
    std::size_t first = traj.size();
    double held = 0.0;
    for (std::size_t k = 0; k < traj.size(); ++k) {
      const double q = traj.q[k][j];
      if (!(q >= sc.q_max[j] - kOnStop || q <= sc.q_min[j] + kOnStop)) continue;
      if (first == traj.size()) first = k;
      if (k > 0) held += traj.t[k] - traj.t[k - 1];
    }
    if (first == traj.size()) continue;
    const bool upper = traj.q[first][j] >= sc.q_max[j] - kOnStop;
    notes->push_back(sc.JointLabel(j) + " reached its " + (upper ? "upper" : "lower") + " stop " +
                     core::FormatNumber("%.6g", upper ? sc.q_max[j] : sc.q_min[j]) +
                     " rad at t = " + core::FormatNumber("%.6g", traj.t[first]) + " s and was on " +
                     "its stops for " + core::FormatNumber("%.3g", held) +
                     " s (plant.joint_limits = enforce)");
  }
}

/// A note per joint that went beyond its position limits: where first, how far, how long.
void LimitNotes(const plant::Scenario& sc, const sim::Trajectory& traj, const metrics::Metrics& m,
                std::vector<std::string>* notes) {
  if (sc.joint_limits == plant::JointLimitMode::kEnforce) return StopNotes(sc, traj, notes);
  for (int j = 0; j < sc.num_joints(); ++j) {
    const metrics::JointMetrics& jm = m.joint[static_cast<std::size_t>(j)];
    if (!(jm.limit_excess > 0.0)) continue;
    std::size_t k = 0;
    while (k < traj.size() && traj.q[k][j] <= sc.q_max[j] && traj.q[k][j] >= sc.q_min[j]) ++k;
    const bool upper = k < traj.size() && traj.q[k][j] > sc.q_max[j];
    notes->push_back(
        sc.JointLabel(j) + " went beyond its " + (upper ? "upper" : "lower") + " limit " +
        core::FormatNumber("%.6g", upper ? sc.q_max[j] : sc.q_min[j]) +
        " rad at t = " + core::FormatNumber("%.6g", k < traj.size() ? traj.t[k] : traj.t.back()) +
        " s (by up to " + core::FormatNumber("%.3g", jm.limit_excess) + " rad, for " +
        core::FormatNumber("%.3g", jm.limit_time) +
        " s; plant.joint_limits = stop ends a run there, enforce holds it)");
  }
}

}  // namespace

RunResult Execute(const RunSetup& setup) {
  RunResult r;
  r.sim = sim::Simulate(setup.scenario, *setup.controller, setup.sim);
  if (const plant::RobotModel* model = setup.scenario.arm->model()) {
    sim::AddTaskSpace(*model, &r.sim.trajectory);
  }
  if (r.sim.trajectory.size() >= 2) {
    r.metrics = metrics::ComputeMetrics(r.sim.trajectory, setup.metrics);
    r.has_metrics = true;
    LimitNotes(setup.scenario, r.sim.trajectory, r.metrics, &r.notes);
  }
  sim::IntegrationSummary& sum = r.sim.summary;
  if (const int j = r.has_metrics && sum.ok ? metrics::LostJoint(r.metrics) : -1; j >= 0) {
    sum.ok = false;
    sum.status = sim::RunStatus::kLostReference;
    sum.message =
        setup.scenario.JointLabel(j) + " lost its reference: |e| reached " +
        core::FormatNumber("%.3g", r.metrics.joint[static_cast<std::size_t>(j)].max_abs_e_window) +
        " rad after metrics.window_start = " +
        core::FormatNumber("%g", setup.metrics.window_start) +
        " s (metrics.lost_tol = " + core::FormatNumber("%g", setup.metrics.lost_tol) + " rad)";
  }
  return r;
}

namespace {
nlohmann::ordered_json Num(double x) {
  return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}
}  // namespace

std::string MetricsJson(const core::Config& config, const RunSetup& setup,
                        const RunResult& result) {
  using nlohmann::ordered_json;
  const sim::IntegrationSummary& s = result.sim.summary;
  ordered_json j;
  j["smclab"] = "simulate";
  j["version"] = core::VersionLine();  // which build wrote it
  j["status"] = sim::ToString(s.status);
  j["ok"] = s.ok;
  j["message"] = s.message;
  j["t_end"] = s.t_end;
  j["complete"] = s.ok;
  j["controller"] = setup.controller->name();
  j["seed"] = config.GetString("noise.seed");
  {  // the joints by name and their limits (null where none), for figures
    const plant::Scenario& sc = setup.scenario;
    ordered_json names = ordered_json::array(), lo = ordered_json::array(),
                 hi = ordered_json::array(), tau = ordered_json::array();
    for (int i = 0; i < sc.num_joints(); ++i) {
      names.push_back(sc.JointLabel(i));
      lo.push_back(Num(sc.q_min[i]));
      hi.push_back(Num(sc.q_max[i]));
      tau.push_back(sc.tau_max[i] > 0.0 ? Num(sc.tau_max[i]) : ordered_json(nullptr));
    }
    j["joints"] = {{"names", names}, {"q_min", lo}, {"q_max", hi}, {"tau_max", tau}};
  }
  if (result.has_metrics) {
    const metrics::Metrics& m = result.metrics;
    ordered_json mj;
    mj["window"] = {{"start", m.window_start},
                    {"end", m.window_start + m.window_length},
                    {"length", m.window_length}};
    mj["hf_cutoff_hz"] = m.options.hf_cutoff;
    mj["settle_tol_rad"] = m.options.settle_tol;
    mj["grid_dt"] = m.dt;
    mj["duration"] = m.duration;
    mj["effort"] = m.effort;
    for (std::size_t i = 0; i < m.joint.size(); ++i) {
      ordered_json q;
      for (const metrics::JointMetricField& f : metrics::kJointMetricFields) {
        q[f.name] = Num(m.joint[i].*f.field);
      }
      mj["joint" + std::to_string(i + 1)] = q;
    }
    if (m.has_task) {  // the tool's, in m and rad
      ordered_json t;
      for (const metrics::TaskMetricField& f : metrics::kTaskMetricFields)
        t[f.name] = Num(m.task.*f.field);
      mj["task"] = t;
    }
    j["metrics"] = mj;
  } else {
    j["metrics"] = nullptr;
  }
  const sim::SolverStats& st = s.stats;
  ordered_json solver = {{"method", sim::ToString(setup.sim.solver.method)},
                         {"mode", sim::ToString(setup.sim.mode)},
                         {"switch_mode", sim::ToString(setup.sim.guard.mode)}};
  for (const auto& [name, field] : sim::kSolverCounters) solver[name] = st.*field;
  for (const auto& [name, field] : sim::kSolverTimes) solver[name] = st.*field;
  solver["last_flag"] = s.flag;
  j["solver"] = solver;
  ordered_json cfg = ordered_json::object();
  const std::string& kind = config.GetString("controller.kind");
  for (const auto& [k, v] : config.values()) {
    if (control::IsAnotherLawsKey(k, kind)) continue;  // a registered law's, not this run's
    cfg[k] = {{"value", v}, {"origin", config.Origin(k)}};
  }
  std::vector<std::string> warnings = setup.warnings;
  warnings.insert(warnings.end(), result.notes.begin(), result.notes.end());
  if (!warnings.empty()) j["warnings"] = warnings;
  j["config"] = cfg;
  return core::JsonText(j, 2) + "\n";
}

const core::FieldList<SimulateRequest>& SimulateRequestFields() {
  using R = SimulateRequest;
  static const core::FieldList<R> fields({
      core::ValueField("controller", "controller,c", "preset name (smclab list)", &R::controller),
      core::ListField("config", "config", "INI file; several merge in order, later wins",
                      &R::config),
      core::ListField("set", "set", "key=value, applied after every --config", &R::set),
      core::ValueField("out", "out,o", "output folder (created if missing)", &R::out, false),
      core::FlagField("plot", "plot",
                      "also draw run.png: every joint, with its limits (needs matplotlib)",
                      &R::plot, true),
  });
  return fields;
}

Simulation::Simulation(const SimulateRequest& request) : request_(request), config_(AllParams()) {
  if (request_.controller.empty()) {
    throw core::FieldError("controller", "", "is required (one of the presets in smclab list)");
  }
  config_ = ResolveConfig(request_.controller, request_.config, request_.set);
  setup_ = BuildRun(config_);
  if (!request_.out.empty()) {  // created, locked, its files declared before the run
    outputs_ = core::OutputSet::Folder(request_.out);
    outputs_.Declare(request_.out + "/timeseries.csv");
    outputs_.Declare(request_.out + "/metrics.json");
    if (request_.plot) outputs_.Declare(request_.out + "/run.png");
  }
}

SimulateReport Simulation::Run(const core::StudyHooks& hooks) {
  setup_.sim.progress = hooks.progress;
  setup_.sim.stop = hooks.stop;
  SimulateReport report;
  const auto t0 = std::chrono::steady_clock::now();
  report.result = Execute(setup_);
  report.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report.metrics_json = MetricsJson(config_, setup_, report.result);
  report.warnings = setup_.warnings;
  report.warnings.insert(report.warnings.end(), report.result.notes.begin(),
                         report.result.notes.end());
  if (request_.out.empty()) return report;
  const sim::Trajectory& traj = report.result.sim.trajectory;
  const std::string& out = request_.out;
  const std::string& json = report.metrics_json;
  core::OutputSet::Draw draw;
  if (request_.plot) {
    draw = [&](const auto& staged) { RunPlotScript("plot_run.py", staged(out), hooks.stop); };
  }
  outputs_.Commit({{out + "/timeseries.csv", [&traj](core::OutputSink& o) { traj.WriteCsv(o); }},
                   {out + "/metrics.json", [&json](core::OutputSink& o) { o.Write(json); }}},
                  draw);
  report.written = {out + "/timeseries.csv", out + "/metrics.json"};
  if (request_.plot) report.written.push_back(out + "/run.png");
  return report;
}

}  // namespace smclab::exp
