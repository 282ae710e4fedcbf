#include "smclab/exp/workprec.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

#include "plot_script.hpp"
#include "smclab/core/atomic_file.hpp"
#include "smclab/core/csv.hpp"
#include "smclab/core/error.hpp"
#include "smclab/core/format.hpp"
#include "smclab/exp/run.hpp"

namespace smclab::exp {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Settings and tolerances (6 digits), and measured errors and times (3 digits).
std::string Setting(double x) { return core::FormatNumber("%.6g", x); }
std::string Measured(double x) { return core::FormatNumber("%.3g", x); }

constexpr const char* kCaseList =
    "smooth, events, tuned, tanh-eps1e-4, coulomb-eps1e-5, puma560, panda";

/// The settings of a case. The last three are stiff: the committed GA gains (K_v ≈ 500), a
/// robust term tanh(s/ε) with ε = 1e-4 rad/s, Coulomb friction tanh(q̇/ε) with ε = 1e-5 rad/s.
std::vector<std::string> CaseSets(const std::string& c) {
  if (c == "smooth" || c == "tuned") return {"controller.switching=tanh", "plant.coulomb=tanh"};
  if (c == "events") return {"controller.switching=sign", "plant.coulomb=sign"};
  if (c == "tanh-eps1e-4") {
    return {"controller.switching=tanh", "controller.eps=1e-4", "plant.coulomb=tanh"};
  }
  if (c == "coulomb-eps1e-5") {
    return {"controller.switching=tanh", "plant.coulomb=tanh", "plant.coulomb_eps=1e-5"};
  }
  // The six-joint PUMA 560 and the seven-joint Panda of data/scenarios/ with their tuned gains,
  // as continuous smooth loops (the scenarios' 1 kHz sampling would restart every solver at
  // every sample).
  if (c == "puma560" || c == "panda") {
    return {"controller.switching=tanh", "plant.coulomb=tanh", "sim.mode=continuous"};
  }
  throw core::FieldError("cases", c, std::string("must be a list of ") + kCaseList);
}

/// "tuned": the controller's committed gains file; an arm ("puma560", "panda"): its scenario
/// and the controller's gains for it (data/gains/<arm>/, nnbsmc and nnbtsmc).
std::vector<std::string> CaseFiles(const std::string& c, const std::string& controller) {
  const auto shipped = [](const std::string& path) { return plant::ResolveDataPath(path); };
  if (c == "tuned") return {shipped("data/gains/" + controller + ".ini")};
  if (c != "puma560" && c != "panda") return {};
  const std::string gains = shipped("data/gains/" + c + "/" + controller + ".ini");
  if (!std::filesystem::exists(gains)) {
    throw core::FieldError("cases", c,
                           "needs tuned gains for the arm (data/gains/" + c + "/" + controller +
                               ".ini: committed for nnbsmc and nnbtsmc)");
  }
  return {shipped("data/scenarios/" + c + ".ini"), gains};
}

struct Timed {
  sim::SimulationResult result;
  double time_ms{0.0};
};

/// One timed run. A stop signal ends the run in flight at its next output point (the
/// integrators' stop flag) and throws core::Interrupted: nothing is written.
Timed RunTimed(const RunSetup& setup, const std::atomic<bool>* stop) {
  Timed out;
  sim::SimOptions opts = setup.sim;
  opts.stop = stop;
  const auto t0 = std::chrono::steady_clock::now();
  out.result = sim::Simulate(setup.scenario, *setup.controller, opts);
  out.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (stop != nullptr && stop->load()) {
    throw core::Interrupted(
        "stopped during a run (t = " + core::FormatNumber("%.6g", out.result.summary.t_end) +
        " s); nothing written");
  }
  return out;
}

/// A point of the study: its setup, kept to time it again, and its times so far.
struct Point {
  RunSetup setup;
  std::vector<double> times;
};

/// The repeats after the first, interleaved: every point once per pass, so that each point's
/// times span the whole study and a slow spell of a shared machine touches every method alike
/// (consecutive repeats of one point would all fall in it). Then each row's median.
void TimeAgain(const WorkPrecRequest& spec, const core::StudyHooks& hooks,
               std::vector<Point>* points, WorkPrecResult* out, double* done, double total) {
  for (int pass = 1; pass < spec.repeats; ++pass) {
    for (Point& p : *points) {
      p.times.push_back(RunTimed(p.setup, hooks.stop).time_ms);
      if (hooks.progress) {
        hooks.progress(
            {"run", ++*done, total,
             "timing pass " + std::to_string(pass + 1) + " of " + std::to_string(spec.repeats)});
      }
    }
  }
  for (std::size_t i = 0; i < points->size(); ++i) {
    std::vector<double>& t = (*points)[i].times;
    std::sort(t.begin(), t.end());
    out->rows[i].time_ms = t[t.size() / 2];
  }
}

std::vector<std::string> Join(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

VecN RmsOf(const RunSetup& setup, const sim::Trajectory& traj) {
  if (traj.size() < 2) return VecN::Constant(setup.scenario.num_joints(), kInf);
  const metrics::Metrics m = metrics::ComputeMetrics(traj, setup.metrics);
  VecN rms(setup.scenario.num_joints());
  for (Eigen::Index j = 0; j < rms.size(); ++j) rms[j] = m.joint[static_cast<std::size_t>(j)].rms;
  return rms;
}

}  // namespace

double MaxJointError(const sim::Trajectory& run, const sim::Trajectory& ref) {
  if (run.size() != ref.size()) return kInf;
  double worst = 0.0;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    const double e = (run.q[k] - ref.q[k]).cwiseAbs().maxCoeff();
    if (!std::isfinite(e)) return kInf;
    worst = std::max(worst, e);
  }
  return worst;
}

void ValidateWorkPrecision(const WorkPrecRequest& spec) {
  if (spec.cases.empty()) throw core::FieldError("cases", "", "must name a case");
  if (spec.methods.empty()) throw core::FieldError("methods", "", "must name a method");
  for (const std::string& m : spec.methods) {
    if (!core::FindName(sim::kMethodNames, m)) {
      throw core::FieldError("methods", m,
                             "must be a list of " + core::JoinNames(sim::kMethodNames));
    }
  }
  for (double r : spec.rtols) {
    if (!(r >= sim::kMinRtol && r < 1.0)) {
      throw core::FieldError("rtols", Setting(r),
                             "each must be in [1e-14, 1) (below 1e-14 double precision cannot "
                             "meet it)");
    }
  }
  for (double h : spec.steps) {
    if (!(h > 0.0 && h < 1.0)) {
      throw core::FieldError("steps", Setting(h), "each must be in (0, 1) s");
    }
  }
  // Below 1e-14 no method meets a relative tolerance in double precision (unit roundoff
  // 2.2e-16: CVODE stops with CV_TOO_MUCH_ACC), so such a reference is refused here.
  if (!(spec.ref_rtol >= 1e-14 && spec.ref_rtol < 1e-6)) {
    throw core::FieldError("ref_rtol", Setting(spec.ref_rtol),
                           "must be in [1e-14, 1e-6) (below 1e-14 double precision cannot meet "
                           "it; above, the reference is no better than the runs)");
  }
  if (spec.repeats < 1 || spec.repeats > WorkPrecRequest::kMaxRepeats) {
    throw core::FieldError("repeats", std::to_string(spec.repeats),
                           "must be in [1, " + std::to_string(WorkPrecRequest::kMaxRepeats) +
                               "] (timed runs per point; the median is reported)");
  }
  const std::vector<std::string> common = Join(spec.set, {"solver.max_steps=1000000"});
  for (const std::string& c : spec.cases) {
    (void)BuildRun(
        ResolveConfig(spec.controller, CaseFiles(c, spec.controller), Join(CaseSets(c), common)));
  }
}

WorkPrecResult RunWorkPrecision(const WorkPrecRequest& spec, const core::StudyHooks& hooks) {
  ValidateWorkPrecision(spec);
  const std::vector<std::string> common = Join(spec.set, {"solver.max_steps=1000000"});

  WorkPrecResult out;
  std::vector<Point> points;       // in row order
  double total = 0.0, done = 0.0;  // runs, for the progress events
  for (const std::string& m : spec.methods) {
    total += static_cast<double>((m == "rk4" ? spec.steps : spec.rtols).size());
  }
  total *= static_cast<double>(spec.cases.size() * static_cast<std::size_t>(spec.repeats));
  for (const std::string& c : spec.cases) {
    const std::vector<std::string> base = Join(CaseSets(c), common);
    auto setup_for = [&](const std::vector<std::string>& extra) {
      return BuildRun(
          ResolveConfig(spec.controller, CaseFiles(c, spec.controller), Join(base, extra)));
    };
    const std::string rt = "solver.rtol=" + Setting(spec.ref_rtol);
    const std::string at = "solver.atol=" + Setting(spec.ref_rtol * spec.atol_ratio);
    if (hooks.progress) {
      hooks.progress(
          {"run", done, total,
           c + ": reference runs (bdf and dopri5 at rtol " + Setting(spec.ref_rtol) + ")"});
    }
    if (hooks.stop != nullptr && hooks.stop->load()) {
      throw core::Interrupted("stopped before case " + c + "; nothing written");
    }
    const RunSetup ref_setup = setup_for({"solver.method=bdf", rt, at});
    const Timed ref = RunTimed(ref_setup, hooks.stop);
    if (!ref.result.summary.ok) {
      throw std::runtime_error("work-precision reference run (" + c +
                               ", bdf) failed: " + ref.result.summary.message);
    }
    const RunSetup chk_setup = setup_for({"solver.method=dopri5", rt, at});
    const Timed chk = RunTimed(chk_setup, hooks.stop);
    const double floor =
        chk.result.summary.ok ? MaxJointError(chk.result.trajectory, ref.result.trajectory) : kInf;
    out.cases.push_back(c);
    out.floor.push_back(floor);
    const VecN rms_ref = RmsOf(ref_setup, ref.result.trajectory);

    for (const std::string& m : spec.methods) {
      const bool fixed = m == "rk4";
      for (double tol : fixed ? spec.steps : spec.rtols) {
        std::vector<std::string> extra = {"solver.method=" + m};
        if (fixed) {
          extra.push_back("solver.h=" + Setting(tol));
        } else {
          extra.push_back("solver.rtol=" + Setting(tol));
          extra.push_back("solver.atol=" + Setting(tol * spec.atol_ratio));
        }
        if (hooks.stop != nullptr && hooks.stop->load()) {
          throw core::Interrupted("stopped after " + core::FormatNumber("%.0f", done) + " of " +
                                  core::FormatNumber("%.0f", total) + " runs; nothing written");
        }
        RunSetup setup = setup_for(extra);
        const Timed run = RunTimed(setup, hooks.stop);
        WorkPrecRow row;
        row.case_name = c;
        row.method = m;
        row.tol = tol;
        const sim::IntegrationSummary& s = run.result.summary;
        row.ok = s.ok;
        row.status = sim::ToString(s.status);
        row.err_q = s.ok ? MaxJointError(run.result.trajectory, ref.result.trajectory) : kInf;
        row.err_rms =
            s.ok ? (RmsOf(setup, run.result.trajectory) - rms_ref).cwiseAbs().maxCoeff() : kInf;
        row.time_ms = run.time_ms;
        row.steps = s.stats.steps;
        row.rhs = s.stats.rhs_evals + s.stats.jac_rhs_evals;
        row.events = s.stats.events;
        if (hooks.progress) {
          hooks.progress({"run", ++done, total,
                          c + " " + m + (fixed ? " h=" : " rtol=") + Setting(tol) + ": err " +
                              Measured(row.err_q) + " rad, " + Measured(row.time_ms) + " ms" +
                              (s.ok ? "" : " (" + std::string(sim::ToString(s.status)) + ")")});
        }
        out.rows.push_back(row);
        points.push_back({std::move(setup), {run.time_ms}});
      }
    }
  }
  TimeAgain(spec, hooks, &points, &out, &done, total);
  return out;
}

bool ReachesReliably(const WorkPrecResult& r, const WorkPrecRow& row, double target) {
  for (const WorkPrecRow& o : r.rows) {
    if (o.case_name != row.case_name || o.method != row.method || o.tol > row.tol) continue;
    if (!o.ok || !(o.err_q <= target)) return false;
  }
  return true;
}

std::string WorkPrecisionMarkdown(const WorkPrecRequest& spec, const WorkPrecResult& r) {
  std::ostringstream md;
  md << "# Work-precision: " << spec.controller << "\n\n"
     << "Error: largest |q - q_ref| over the output grid and every joint, against CVODE BDF at "
        "rtol "
     << Setting(spec.ref_rtol) << " (atol = rtol * " << Setting(spec.atol_ratio)
     << "). Cost: median wall time of " << spec.repeats
     << " runs (simulation only) and right-hand-side evaluations (Jacobian difference "
        "quotients included). rk4's tolerance column is its fixed step h [s]. A setting reaches "
        "a target when it and every tighter setting of its method do (where events decide, the "
        "error need not fall as the tolerance tightens: a lucky loose point is not one to "
        "choose).\n\n";
  for (std::size_t ci = 0; ci < r.cases.size(); ++ci) {
    const std::string& c = r.cases[ci];
    md << "## " << c << "\n\n"
       << "Reference floor (dopri5 vs BDF, both at rtol " << Setting(spec.ref_rtol)
       << "): " << Measured(r.floor[ci]) << " rad; errors below it are not resolved.\n\n"
       << "Fastest setting per accuracy target:\n\n"
       << "| target max error [rad] | method | rtol or h | error [rad] | time [ms] | RHS evals |\n"
       << "|---|---|---|---|---|---|\n";
    for (double target : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6}) {
      const WorkPrecRow* best = nullptr;
      for (const WorkPrecRow& row : r.rows) {
        if (row.case_name != c || !ReachesReliably(r, row, target)) continue;
        if (best == nullptr || row.time_ms < best->time_ms) best = &row;
      }
      md << "| " << Measured(target) << " | ";
      if (best == nullptr) {
        md << "none reached it | | | | |\n";
      } else {
        md << best->method << " | " << Setting(best->tol) << " | " << Measured(best->err_q) << " | "
           << Measured(best->time_ms) << " | " << best->rhs << " |\n";
      }
    }
    // solver.method = auto against the best fixed method at each accuracy target.
    md << "\nauto against the fastest fixed method reaching the same accuracy (ratios > 1: auto "
          "costs more):\n\n"
       << "| target max error [rad] | fastest fixed | auto time / fixed time | auto RHS / fixed "
          "RHS |\n|---|---|---|---|\n";
    for (double target : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6}) {
      const WorkPrecRow* fixed = nullptr;
      const WorkPrecRow* autom = nullptr;
      for (const WorkPrecRow& row : r.rows) {
        if (row.case_name != c || !ReachesReliably(r, row, target)) continue;
        const WorkPrecRow*& slot = row.method == "auto" ? autom : fixed;
        if (slot == nullptr || row.time_ms < slot->time_ms) slot = &row;
      }
      if (fixed == nullptr || autom == nullptr) continue;
      md << "| " << Measured(target) << " | " << fixed->method << " " << Setting(fixed->tol)
         << " | " << Measured(autom->time_ms / fixed->time_ms) << " | "
         << Measured(static_cast<double>(autom->rhs) / static_cast<double>(fixed->rhs)) << " |\n";
    }
    md << "\nEvery point:\n\n"
       << "| method | rtol or h | status | error [rad] | RMS error [rad] | time [ms] | steps | "
          "RHS evals | events |\n"
       << "|---|---|---|---|---|---|---|---|---|\n";
    for (const WorkPrecRow& row : r.rows) {
      if (row.case_name != c) continue;
      md << "| " << row.method << " | " << Setting(row.tol) << " | " << row.status << " | "
         << Measured(row.err_q) << " | " << Measured(row.err_rms) << " | " << Measured(row.time_ms)
         << " | " << row.steps << " | " << row.rhs << " | " << row.events << " |\n";
    }
    md << "\n";
  }
  return md.str();
}

namespace {

core::FieldList<WorkPrecRequest> MakeWorkPrecFields() {
  using R = WorkPrecRequest;
  using core::ItemsField;
  using core::NumbersField;
  using core::ValueField;
  return core::FieldList<R>({
      ValueField("controller", "controller,c", "preset name", &R::controller),
      ValueField("out", "out,o", "output folder", &R::out, false),
      ItemsField("cases", "cases",
                 "comma list: smooth (tanh robust term and Coulomb) | events (exact signs, "
                 "event-located) | tuned | tanh-eps1e-4 | coulomb-eps1e-5 | puma560 | panda",
                 &R::cases),
      ItemsField("methods", "methods", "comma list of solver.method values", &R::methods),
      NumbersField("rtols", "rtols", "relative tolerances (atol = rtol/100)", &R::rtols),
      NumbersField("steps", "steps", "rk4 fixed steps h [s]", &R::steps),
      ValueField("ref_rtol", "ref-rtol", "reference: CVODE BDF at this rtol", &R::ref_rtol),
      ValueField("repeats", "repeats", "timed runs per point (median)", &R::repeats),
      core::ListField("set", "set", "key=value for every run (e.g. sim.T=5)", &R::set),
      core::FlagField("plots", "no-plots", "skip workprec.png (no matplotlib needed)", &R::plots,
                      false),
  });
}

std::string WorkPrecCsv(const WorkPrecResult& r) {
  core::CsvTable csv({"case", "method", "tol", "ok", "status", "err_q", "err_rms", "time_ms",
                      "steps", "rhs", "events", "floor"});
  for (const WorkPrecRow& row : r.rows) {
    const auto ci = static_cast<std::size_t>(
        std::find(r.cases.begin(), r.cases.end(), row.case_name) - r.cases.begin());
    csv.Row().Text(row.case_name).Text(row.method).Exact(row.tol).Integer(row.ok ? 1 : 0);
    csv.Text(row.status).Number(row.err_q).Number(row.err_rms).Number(row.time_ms);
    csv.Integer(row.steps).Integer(row.rhs).Integer(row.events).Number(r.floor[ci]);
  }
  return csv.ToString();
}

}  // namespace

const core::FieldList<WorkPrecRequest>& WorkPrecRequestFields() {
  static const core::FieldList<WorkPrecRequest> fields = MakeWorkPrecFields();
  return fields;
}

WorkPrecReport WorkPrecision(const WorkPrecRequest& request, const core::StudyHooks& hooks) {
  ValidateWorkPrecision(request);  // every bad input, before anything is written
  core::OutputSet outputs;         // created, locked, its files declared
  const std::string& out = request.out;
  if (!out.empty()) {
    outputs = core::OutputSet::Folder(out);
    outputs.Declare(out + "/workprec.csv");
    outputs.Declare(out + "/workprec.md");
    outputs.DeclareReplaced(out + "/workprec.png");  // drawn from these tables, or gone
  }
  WorkPrecReport report;
  report.result = RunWorkPrecision(request, hooks);
  report.markdown = WorkPrecisionMarkdown(request, report.result);
  report.csv = WorkPrecCsv(report.result);
  if (out.empty()) return report;
  core::OutputSet::Draw draw;
  if (request.plots) {
    draw = [&](const auto& staged) { RunPlotScript("plot_workprec.py", staged(out), hooks.stop); };
  }
  outputs.Commit({{out + "/workprec.csv", report.csv}, {out + "/workprec.md", report.markdown}},
                 draw);
  report.written = {out + "/workprec.csv", out + "/workprec.md"};
  if (request.plots) report.written.push_back(out + "/workprec.png");
  return report;
}

}  // namespace smclab::exp
