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
  throw core::ConfigError("--cases", c, std::string("must be a list of ") + kCaseList);
}

/// "tuned": the controller's committed gains file; an arm ("puma560", "panda"): its scenario
/// and the controller's gains for it (data/gains/<arm>/, nnbsmc and nnbtsmc).
std::vector<std::string> CaseFiles(const std::string& c, const std::string& controller) {
  const auto shipped = [](const std::string& path) { return plant::ResolveDataPath(path); };
  if (c == "tuned") return {shipped("data/gains/" + controller + ".ini")};
  if (c != "puma560" && c != "panda") return {};
  const std::string gains = shipped("data/gains/" + c + "/" + controller + ".ini");
  if (!std::filesystem::exists(gains)) {
    throw core::ConfigError("--cases", c,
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
void TimeAgain(const WorkPrecSpec& spec, std::vector<Point>* points, WorkPrecResult* out,
               double* done, double total) {
  for (int pass = 1; pass < spec.repeats; ++pass) {
    for (Point& p : *points) {
      p.times.push_back(RunTimed(p.setup, spec.stop).time_ms);
      if (spec.progress) {
        spec.progress(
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

void ValidateWorkPrecision(const WorkPrecSpec& spec) {
  if (spec.cases.empty()) throw core::ConfigError("--cases", "", "must name a case");
  if (spec.methods.empty()) throw core::ConfigError("--methods", "", "must name a method");
  for (const std::string& m : spec.methods) {
    if (!core::FindName(sim::kMethodNames, m)) {
      throw core::ConfigError("--methods", m,
                              "must be a list of " + core::JoinNames(sim::kMethodNames));
    }
  }
  for (double r : spec.rtols) {
    if (!(r >= sim::kMinRtol && r < 1.0)) {
      throw core::ConfigError("--rtols", Setting(r),
                              "each must be in [1e-14, 1) (below 1e-14 double precision cannot "
                              "meet it)");
    }
  }
  for (double h : spec.steps) {
    if (!(h > 0.0 && h < 1.0))
      throw core::ConfigError("--steps", Setting(h), "each must be in (0, 1) s");
  }
  // Below 1e-14 no method meets a relative tolerance in double precision (unit roundoff
  // 2.2e-16: CVODE stops with CV_TOO_MUCH_ACC), so such a reference is refused here.
  if (!(spec.ref_rtol >= 1e-14 && spec.ref_rtol < 1e-6)) {
    throw core::ConfigError("--ref-rtol", Setting(spec.ref_rtol),
                            "must be in [1e-14, 1e-6) (below 1e-14 double precision cannot meet "
                            "it; above, the reference is no better than the runs)");
  }
  if (spec.repeats < 1 || spec.repeats > WorkPrecSpec::kMaxRepeats) {
    throw core::ConfigError("--repeats", std::to_string(spec.repeats),
                            "must be in [1, " + std::to_string(WorkPrecSpec::kMaxRepeats) +
                                "] (timed runs per point; the median is reported)");
  }
  const std::vector<std::string> common = Join(spec.sets, {"solver.max_steps=1000000"});
  for (const std::string& c : spec.cases) {
    (void)BuildRun(
        ResolveConfig(spec.controller, CaseFiles(c, spec.controller), Join(CaseSets(c), common)));
  }
}

WorkPrecResult RunWorkPrecision(const WorkPrecSpec& spec) {
  ValidateWorkPrecision(spec);
  const std::vector<std::string> common = Join(spec.sets, {"solver.max_steps=1000000"});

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
    if (spec.progress) {
      spec.progress(
          {"run", done, total,
           c + ": reference runs (bdf and dopri5 at rtol " + Setting(spec.ref_rtol) + ")"});
    }
    if (spec.stop != nullptr && spec.stop->load()) {
      throw core::Interrupted("stopped before case " + c + "; nothing written");
    }
    const RunSetup ref_setup = setup_for({"solver.method=bdf", rt, at});
    const Timed ref = RunTimed(ref_setup, spec.stop);
    if (!ref.result.summary.ok) {
      throw std::runtime_error("work-precision reference run (" + c +
                               ", bdf) failed: " + ref.result.summary.message);
    }
    const RunSetup chk_setup = setup_for({"solver.method=dopri5", rt, at});
    const Timed chk = RunTimed(chk_setup, spec.stop);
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
        if (spec.stop != nullptr && spec.stop->load()) {
          throw core::Interrupted("stopped after " + core::FormatNumber("%.0f", done) + " of " +
                                  core::FormatNumber("%.0f", total) + " runs; nothing written");
        }
        RunSetup setup = setup_for(extra);
        const Timed run = RunTimed(setup, spec.stop);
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
        if (spec.progress) {
          spec.progress({"run", ++done, total,
                         c + " " + m + (fixed ? " h=" : " rtol=") + Setting(tol) + ": err " +
                             Measured(row.err_q) + " rad, " + Measured(row.time_ms) + " ms" +
                             (s.ok ? "" : " (" + std::string(sim::ToString(s.status)) + ")")});
        }
        out.rows.push_back(row);
        points.push_back({std::move(setup), {run.time_ms}});
      }
    }
  }
  TimeAgain(spec, &points, &out, &done, total);
  return out;
}

bool ReachesReliably(const WorkPrecResult& r, const WorkPrecRow& row, double target) {
  for (const WorkPrecRow& o : r.rows) {
    if (o.case_name != row.case_name || o.method != row.method || o.tol > row.tol) continue;
    if (!o.ok || !(o.err_q <= target)) return false;
  }
  return true;
}

std::string WorkPrecisionMarkdown(const WorkPrecSpec& spec, const WorkPrecResult& r) {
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

core::OutputSet WorkPrecisionOutputs(const std::string& out) {
  core::OutputSet set = core::OutputSet::Folder(out);
  set.Declare(out + "/workprec.csv");
  set.Declare(out + "/workprec.md");
  set.DeclareReplaced(out + "/workprec.png");  // drawn from these tables, or gone
  return set;
}

void WriteWorkPrecision(const WorkPrecSpec& spec, const WorkPrecResult& r, core::OutputSet& outputs,
                        bool plots) {
  const std::string& out = outputs.name();
  core::CsvTable csv({"case", "method", "tol", "ok", "status", "err_q", "err_rms", "time_ms",
                      "steps", "rhs", "events", "floor"});
  for (const WorkPrecRow& row : r.rows) {
    const auto ci = static_cast<std::size_t>(
        std::find(r.cases.begin(), r.cases.end(), row.case_name) - r.cases.begin());
    csv.Row().Text(row.case_name).Text(row.method).Exact(row.tol).Integer(row.ok ? 1 : 0);
    csv.Text(row.status).Number(row.err_q).Number(row.err_rms).Number(row.time_ms);
    csv.Integer(row.steps).Integer(row.rhs).Integer(row.events).Number(r.floor[ci]);
  }
  core::OutputSet::Draw draw;
  if (plots) {
    draw = [&](const auto& staged) { RunPlotScript("plot_workprec.py", staged(out), spec.stop); };
  }
  outputs.Commit({{out + "/workprec.csv", csv.ToString()},
                  {out + "/workprec.md", WorkPrecisionMarkdown(spec, r)}},
                 draw);
}

}  // namespace smclab::exp
