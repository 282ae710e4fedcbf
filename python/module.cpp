// smclab._core: the C++ library behind the Python package (python/smclab/__init__.py holds the
// documented API and builds on these). Every entry point runs the same library code as the
// command line — exp::ResolveConfig/BuildRun/Execute/MetricsJson for simulate, exp::Tuning for
// tune, exp::Bench for bench, exp::WorkPrecision for workprec, Reproduce for reproduce — so the
// numbers are the command line's, bit for bit (python/tests). Long calls go through the
// interruptible bridge (bridge.hpp); results are views into the library's memory (views.hpp).
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <mutex>

#include "bridge.hpp"
#include "law.hpp"
#include "loop.hpp"
#include "problem.hpp"
#include "robot.hpp"
#include "smclab/control/controller_spec.hpp"
#include "smclab/control/presets.hpp"
#include "smclab/core/atomic_file.hpp"
#include "smclab/core/error.hpp"
#include "smclab/core/fields.hpp"
#include "smclab/core/parallel.hpp"
#include "smclab/core/version.hpp"
#include "smclab/exp/animate.hpp"
#include "smclab/exp/bench.hpp"
#include "smclab/exp/reproduce.hpp"
#include "smclab/exp/tune.hpp"
#include "smclab/exp/workprec.hpp"
#include "smclab/plant/scenario.hpp"
#include "views.hpp"

namespace py = pybind11;

namespace smclab::python {
namespace {

struct SimRequest {
  std::string controller;
  std::vector<std::string> files, sets;
  py::object reference = py::none();  ///< A Python reference callable, or None.
};

/// presets(), keys(), genes(): what the command line's list and --help print.
void DefineCatalogue(py::module_& m) {
  m.def("presets", [] {
    py::list out;
    for (const control::Preset& p : control::Presets()) {
      out.append(py::dict(py::arg("name") = p.name, py::arg("description") = p.description));
    }
    return out;
  });
  m.def("keys", [] {
    py::list out;
    for (const core::ParamSpec& s : exp::AllParams().specs()) {
      out.append(py::dict(py::arg("key") = s.key, py::arg("default") = s.default_value,
                          py::arg("unit") = s.unit, py::arg("meaning") = s.help));
    }
    return out;
  });
  m.def(
      "genes",
      [](const std::string& controller, const std::vector<std::string>& files,
         const std::vector<std::string>& sets) {
        const core::Config config = exp::ResolveConfig(controller, files, sets);
        py::list out;
        for (const control::Gene& g :
             control::DeclareGenes(control::ControllerSpecFromConfig(config))) {
          out.append(py::dict(py::arg("name") = g.name, py::arg("key") = g.key,
                              py::arg("lo") = g.lo, py::arg("hi") = g.hi, py::arg("log") = g.log));
        }
        return out;
      },
      py::arg("controller"), py::arg("files"), py::arg("sets"));
  m.def("tune_fields", [] {
    py::list out;
    for (const exp::TuneField& f : exp::TuneRequestFields()) out.append(f.name);
    return out;
  });
}

/// The Run class and its columns.
void DefineRun(py::module_& m) {
  py::class_<Run, std::shared_ptr<Run>>(m, "Run")
      .def_property_readonly("ok", [](const Run& r) { return r.result.sim.summary.ok; })
      .def_property_readonly(
          "status",
          [](const Run& r) { return std::string(sim::ToString(r.result.sim.summary.status)); })
      .def_property_readonly("message", [](const Run& r) { return r.result.sim.summary.message; })
      .def_property_readonly("metrics_json", [](const Run& r) { return r.metrics_json; })
      .def_property_readonly("warnings", [](const Run& r) { return r.warnings; })
      .def_property_readonly("controller", [](const Run& r) { return r.controller; })
      .def_property_readonly("kept", [](const Run& r) { return r.kept; })
      .def_property_readonly(
          "size",
          [](const Run& r) { return r.kept == "all" ? r.result.sim.trajectory.size() : r.rows; })
      .def_property_readonly("num_joints",
                             [](const Run& r) {
                               return r.kept == "all" ? r.result.sim.trajectory.joints() : r.joints;
                             })
      .def_property_readonly("columns",
                             [](const Run& r) {
                               if (r.kept == "all") return ColumnNames(r.result.sim.trajectory);
                               std::vector<std::string> names;
                               for (const auto& [c, v] : r.kept_columns) names.push_back(c);
                               return names;
                             })
      .def("column", &Column, py::arg("name"))
      .def("matrix", &Matrix, py::arg("name"));
  m.attr("COLUMNS") = kColumns;
  py::class_<SimRequest>(m, "SimRequest")
      .def(py::init([](std::string c, std::vector<std::string> f, std::vector<std::string> s,
                       py::object ref) {
             return SimRequest{std::move(c), std::move(f), std::move(s), std::move(ref)};
           }),
           py::arg("controller"), py::arg("files"), py::arg("sets"),
           py::arg("reference") = py::none());
}

std::shared_ptr<Run> Simulate(const std::string& controller, const std::vector<std::string>& files,
                              const std::vector<std::string>& sets, const std::string& out,
                              const py::object& reference) {
  const core::RunFilesScope scope;  // this call's inputs and outputs, checked against each other
  Prepared p = Prepare(controller, files, sets, reference, out);  // out: as the command's
  std::shared_ptr<Run> run;
  const bool interrupted = RunInterruptible(
      [&](const std::atomic<bool>* stop, const core::ProgressCallback&) { run = Execute(p, stop); },
      py::none());
  if (interrupted) {
    RaiseInterrupted("simulate stopped at t = " + std::to_string(run->result.sim.summary.t_end) +
                     " s" + (out.empty() ? "" : "; " + out + " holds the run so far"));
  }
  return run;
}

std::vector<std::shared_ptr<Run>> SimulateMany(const std::vector<SimRequest>& requests, int threads,
                                               const std::vector<std::string>& keep,
                                               long max_runs) {
  threads = core::ResolveThreads(threads);
  if (static_cast<long>(requests.size()) > max_runs) {
    throw std::invalid_argument("simulate_many: " + std::to_string(requests.size()) +
                                " configurations, past max_runs = " + std::to_string(max_runs) +
                                "; raise max_runs to run them");
  }
  // Every configuration is resolved and validated first: a bad one is refused before any run,
  // naming its index. Each is then prepared again where it runs, so that a sweep holds the
  // setups of the runs in flight only, not of all of them.
  const auto prepare = [&](std::size_t i) {
    try {
      return Prepare(requests[i].controller, requests[i].files, requests[i].sets,
                     requests[i].reference);
    } catch (const std::invalid_argument& e) {  // the key, the value, what is allowed
      throw std::invalid_argument(std::string(e.what()) + " (configuration " + std::to_string(i) +
                                  ")");
    }
  };
  for (std::size_t i = 0; i < requests.size(); ++i) (void)prepare(i);
  std::vector<std::shared_ptr<Run>> runs(requests.size());
  const bool interrupted = RunInterruptible(
      [&](const std::atomic<bool>* stop, const core::ProgressCallback&) {
        std::exception_ptr first_error;
        std::mutex mu;
        core::ParallelFor(
            static_cast<int>(requests.size()), threads,
            [&](int i) {
              try {
                Prepared p = prepare(static_cast<std::size_t>(i));
                auto run = Execute(p, stop);
                KeepOnly(run.get(), keep);
                runs[i] = std::move(run);
              } catch (...) {  // not across a thread's edge: rethrown below
                std::lock_guard<std::mutex> lock(mu);
                if (!first_error) first_error = std::current_exception();
              }
            },
            stop);
        if (first_error) std::rethrow_exception(first_error);
      },
      py::none());
  if (interrupted) RaiseInterrupted("simulate_many stopped; nothing returned");
  return runs;
}

/// What a tuning did, as a dict (built on the caller's thread, not the worker's).
py::dict TuneDict(const exp::TuneReport& o) {
  py::dict out;
  const bool ga = o.algorithm == exp::TuneAlgorithm::kGa;
  out["algorithm"] = ga ? "ga" : "nsga2";
  out["written"] = o.written;
  out["gains_path"] = o.paths.gains;
  out["history_path"] = o.paths.history;
  out["checkpoint_path"] = o.paths.checkpoint;
  py::dict gains;
  for (const auto& [key, value] : o.gains) gains[py::str(key)] = value;
  out["gains"] = gains;
  out["comments"] = o.comments;
  out["history_json"] = o.history_json;
  out["front_csv_text"] = o.front_csv;
  out["verdict"] =
      py::dict(py::arg("outcome") = core::NameOf(exp::kVerdictNames, o.verdict.outcome),
               py::arg("reason") = o.verdict.reason, py::arg("ratio") = o.verdict.ratio,
               py::arg("factor") = o.verdict.factor, py::arg("failed") = o.verdict.failed,
               py::arg("scenarios") = o.verdict.scenarios);
  if (ga) {
    out["generations"] = o.state.generation + 1;
    out["evaluations"] = o.state.evaluations;
    out["ga_best"] = o.state.best_cost;
    out["refined"] = o.refine.cost;
    out["refine_evaluations"] = o.refine.evaluations;
  } else {
    out["generations"] = o.front.generations_run;
    out["evaluations"] = o.front.evaluations_count;
    out["front_size"] = o.front.front.size();
    out["knee"] = o.knee;
    out["front_csv"] = o.paths.front_csv;
    out["hypervolume"] = o.hypervolume;
    out["least_violation"] = o.least_violation;
  }
  return out;
}

/// tune(request_json, progress): the request as the command's (its fields, a bad one a
/// FieldError in Python's words).
py::dict Tune(const std::string& request_json, const py::object& progress) {
  const core::RunFilesScope scope;  // this call's inputs and outputs, checked against each other
  const exp::TuneRequest request = exp::TuneRequestFields().FromJson(request_json, "smclab.tune");
  const exp::Tuning tuning(request);
  exp::TuneReport o;
  const bool interrupted = RunInterruptible(
      [&](const std::atomic<bool>* stop, const core::ProgressCallback& cb) {
        o = tuning.Run(core::StudyHooks{cb, stop});
      },
      progress);
  if (interrupted) {
    RaiseInterrupted(o.written ? "tune stopped; the best so far is in " + request.out +
                                     " (resume=True continues)"
                               : "tune stopped before the first generation finished; "
                                 "nothing written");
  }
  if (o.algorithm == exp::TuneAlgorithm::kNsga2 && o.front.generations_run > 0 &&
      o.front.front.empty()) {
    throw std::runtime_error("no feasible candidate in " +
                             std::to_string(o.front.evaluations_count) +
                             " evaluations: every one failed a run or a constraint; no gains "
                             "written");
  }
  return TuneDict(o);
}

/// A study's fields as the Python face takes them: name, kind ("value", "list", "flag"), help and
/// the default as JSON text (smclab.fields()).
template <typename R>
py::list FieldsOf(const core::FieldList<R>& fields) {
  static const char* kinds[] = {"value", "list", "flag"};
  const R defaults;
  py::list out;
  for (const core::Field<R>& f : fields) {
    out.append(py::dict(py::arg("name") = f.name, py::arg("kind") = kinds[static_cast<int>(f.kind)],
                        py::arg("help") = f.help,
                        py::arg("default") = core::JsonText(f.json(defaults))));
  }
  return out;
}

/// A study as a Python function `name(request_json, progress)`: the request read through its
/// field list (a bad field is a core::FieldError, raised as ValueError in Python's words), run
/// on the interruptible bridge with the GIL released, its report turned into a dict on the
/// caller's thread. `run` returns that conversion, to be called with the GIL held.
template <typename R, typename Run>
void DefineStudy(py::module_& m, const char* name, const core::FieldList<R>& fields, Run run,
                 const char* interrupted_message) {
  m.def(
      name,
      [&fields, run, name, interrupted_message](const std::string& request_json,
                                                const py::object& progress) {
        const R request = fields.FromJson(request_json, std::string("smclab.") + name);
        std::function<py::dict()> to_dict;
        const bool interrupted = RunInterruptible(
            [&](const std::atomic<bool>* stop, const core::ProgressCallback& cb) {
              const core::RunFilesScope scope;  // inputs and outputs checked against each other
              to_dict = run(request, core::StudyHooks{cb, stop});
            },
            progress);
        if (interrupted) RaiseInterrupted(interrupted_message);
        return to_dict();
      },
      py::arg("request"), py::arg("progress"));
}

void DefineStudies(py::module_& m) {
  m.def(
      "fields",
      [](const std::string& study) {
        if (study == "tune") return FieldsOf(exp::TuneRequestFields());
        if (study == "bench") return FieldsOf(exp::BenchRequestFields());
        if (study == "workprec") return FieldsOf(exp::WorkPrecRequestFields());
        if (study == "reproduce") return FieldsOf(exp::ReproduceRequestFields());
        if (study == "animate") return FieldsOf(exp::AnimateRequestFields());
        throw std::invalid_argument("study '" + study +
                                    "': must be tune, bench, workprec, reproduce or animate");
      },
      py::arg("study"));
  DefineStudy<exp::BenchRequest>(
      m, "bench", exp::BenchRequestFields(),
      [](const exp::BenchRequest& r, const core::StudyHooks& h) {
        const exp::BenchReport report = exp::Bench(r, h);
        return [report] {
          return py::dict(
              py::arg("markdown") = report.markdown, py::arg("runs_csv") = report.runs_csv,
              py::arg("summary_csv") = report.summary_csv, py::arg("written") = report.written);
        };
      },
      "bench stopped between runs; nothing written");
  DefineStudy<exp::WorkPrecRequest>(
      m, "workprec", exp::WorkPrecRequestFields(),
      [](const exp::WorkPrecRequest& r, const core::StudyHooks& h) {
        const exp::WorkPrecReport report = exp::WorkPrecision(r, h);
        return [report] {
          return py::dict(py::arg("markdown") = report.markdown, py::arg("csv") = report.csv,
                          py::arg("written") = report.written);
        };
      },
      "workprec stopped between runs; nothing written");
  DefineStudy<exp::ReproduceRequest>(
      m, "reproduce", exp::ReproduceRequestFields(),
      [](const exp::ReproduceRequest& r, const core::StudyHooks& h) {
        const exp::ReproduceReport report = exp::Reproduce(r, h);
        return [report] {
          return py::dict(py::arg("table") = report.table, py::arg("written") = report.written,
                          py::arg("figures") = report.figures);
        };
      },
      "reproduce stopped between simulations; no table written");
  DefineStudy<exp::AnimateRequest>(
      m, "animate", exp::AnimateRequestFields(),
      [](const exp::AnimateRequest& r, const core::StudyHooks& h) {
        const exp::AnimateReport report = exp::Animate(r, h);
        return [report] {
          return py::dict(py::arg("written") = report.written, py::arg("frames") = report.frames,
                          py::arg("duration") = report.duration);
        };
      },
      "animate stopped while drawing; nothing written");
}

}  // namespace
}  // namespace smclab::python

PYBIND11_MODULE(_core, m) {
  using namespace smclab::python;
  m.doc() = "smclab's C++ library (use the smclab package, not this module)";
  m.attr("VERSION") = smclab::core::Version();
  m.attr("COMMIT") = smclab::core::Commit();
  py::register_exception<smclab::core::WriteError>(m, "WriteError", PyExc_OSError);
  // A bad field of a study's request, in Python's words: the keyword, its value, what is allowed.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const smclab::core::FieldError& e) {
      const std::string words = e.Words([](const std::string& name) { return name; }, "=");
      PyErr_SetString(PyExc_ValueError, words.c_str());
    }
  });
  DefineCatalogue(m);
  DefineRun(m);
  m.def("simulate", &Simulate, py::arg("controller"), py::arg("files"), py::arg("sets"),
        py::arg("out"), py::arg("reference") = py::none());
  m.def("simulate_many", &SimulateMany, py::arg("requests"), py::arg("threads"), py::arg("keep"),
        py::arg("max_runs"));
  m.def("tune", &Tune, py::arg("request"), py::arg("progress"));
  m.def("data_path", &smclab::plant::ResolveDataPath, py::arg("path"));
  DefineStudies(m);
  DefineRobot(m);
  DefineLaws(m);
  DefineLoop(m);
  DefineProblem(m);
}
