// smclab._core: the C++ library behind the Python package (python/smclab/__init__.py holds the
// documented API and builds on these). Every entry point runs the same library code as the
// command line — exp::ResolveConfig/BuildRun/Execute/MetricsJson for simulate, ParseTuneArgs and
// RunTuning/RunParetoTuning for tune, PlanBench/RunBench for bench, Reproduce for reproduce — so
// the numbers are the command line's, bit for bit (python/tests).
//
// Long calls run on a worker thread with the GIL released. The calling thread waits, delivers
// progress events to the Python callback (so it runs on the caller's thread, as a notebook
// expects) and polls Python's signal handlers: a Ctrl-C (a notebook's "interrupt kernel") sets
// the library's stop flag, the work ends at its next safe point exactly as under SIGINT, and
// KeyboardInterrupt is raised once it has (with what was written, as the command says it).
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "smclab/control/controller_spec.hpp"
#include "smclab/control/presets.hpp"
#include "smclab/core/atomic_file.hpp"
#include "smclab/core/error.hpp"
#include "smclab/exp/bench.hpp"
#include "smclab/exp/pareto.hpp"
#include "smclab/exp/reproduce.hpp"
#include "smclab/exp/run.hpp"
#include "smclab/exp/tune_args.hpp"
#include "smclab/exp/tuning.hpp"
#include "smclab/tune/ga.hpp"

namespace py = pybind11;

namespace smclab::python {
namespace {

/// Runs `work(stop, progress)` on a worker thread, the GIL released, while this thread delivers
/// progress events to `callback` (None: dropped) and turns a pending Ctrl-C into the stop flag.
/// Returns true when the work was stopped by a Ctrl-C; rethrows what the work threw.
bool RunInterruptible(
    const std::function<void(const std::atomic<bool>*, const core::ProgressCallback&)>& work,
    const py::object& callback) {
  std::atomic<bool> stop{false};
  std::mutex mu;
  std::condition_variable cv;
  std::deque<core::ProgressEvent> events;
  bool done = false;
  std::exception_ptr error;
  const bool want_events = !callback.is_none();
  core::ProgressCallback progress;
  if (want_events) {
    progress = [&](const core::ProgressEvent& e) {
      std::lock_guard<std::mutex> lock(mu);
      events.push_back(e);
      cv.notify_one();
    };
  }
  std::thread worker([&] {
    try {
      work(&stop, progress);
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mu);
    done = true;
    cv.notify_one();
  });
  bool interrupted = false;
  std::exception_ptr callback_error;
  while (true) {
    std::deque<core::ProgressEvent> batch;
    bool finished = false;
    {
      py::gil_scoped_release release;
      std::unique_lock<std::mutex> lock(mu);
      cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return done || !events.empty(); });
      batch.swap(events);
      finished = done;
    }
    for (const core::ProgressEvent& e : batch) {
      if (callback_error) break;
      try {
        callback(py::dict(py::arg("stage") = e.stage, py::arg("done") = e.done,
                          py::arg("total") = e.total, py::arg("detail") = e.detail));
      } catch (...) {  // a raising callback stops the work like a Ctrl-C, then re-raises
        callback_error = std::current_exception();
        stop.store(true);
      }
    }
    if (finished) break;
    if (!interrupted && PyErr_CheckSignals() != 0) {
      PyErr_Clear();  // raised again below, once the work has stopped where it may
      interrupted = true;
      stop.store(true);
    }
  }
  {
    py::gil_scoped_release release;
    worker.join();
  }
  if (callback_error) std::rethrow_exception(callback_error);
  if (error) {
    try {
      std::rethrow_exception(error);
    } catch (const core::Interrupted&) {
      if (!interrupted) throw;
    }
  }
  return interrupted;
}

[[noreturn]] void RaiseInterrupted(const std::string& what) {
  PyErr_SetString(PyExc_KeyboardInterrupt, what.c_str());
  throw py::error_already_set();
}

/// One simulation, kept whole: the columns are NumPy views into its trajectory.
struct Run {
  exp::RunResult result;
  std::string metrics_json;
  std::vector<std::string> warnings;
  std::string controller;
};

constexpr const char* kColumns[] = {"t",    "q1",    "q2",    "qd1", "qd2",  "dq1",  "dq2",
                                    "dqd1", "dqd2",  "e1",    "e2",  "tau1", "tau2", "s1",
                                    "s2",   "taud1", "taud2", "m1",  "m2",   "W1",   "W2"};

/// A read-only NumPy view of n doubles `stride` bytes apart from p, owned by `base`.
py::array ReadOnlyView(const double* p, std::size_t n, std::size_t stride, const py::object& base) {
  py::array a(py::dtype::of<double>(), {static_cast<py::ssize_t>(n)},
              {static_cast<py::ssize_t>(stride)}, p, base);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// Component `c` of a vector of 2-vectors (Vec2, Masses), as a view owned by `base`.
template <typename T>
py::array View(const std::vector<T>& v, int c, const py::object& base) {
  static_assert(sizeof(T) == 2 * sizeof(double), "two doubles per row");
  return ReadOnlyView(reinterpret_cast<const double*>(v.data()) + c, v.size(), sizeof(T), base);
}

py::array Column(const py::object& self, const std::string& name) {
  const Run& run = self.cast<const Run&>();
  const sim::Trajectory& tr = run.result.sim.trajectory;
  if (name == "t") return ReadOnlyView(tr.t.data(), tr.t.size(), sizeof(double), self);
  const auto pair = [&](const auto& v, const char* base_name) -> std::optional<py::array> {
    for (int c = 0; c < 2; ++c) {
      if (name == std::string(base_name) + std::to_string(c + 1)) return View(v, c, self);
    }
    return std::nullopt;
  };
  for (const auto& [vec, base_name] :
       std::initializer_list<std::pair<const std::vector<Vec2>*, const char*>>{{&tr.q, "q"},
                                                                               {&tr.q_ref, "qd"},
                                                                               {&tr.qd, "dq"},
                                                                               {&tr.qd_ref, "dqd"},
                                                                               {&tr.tau, "tau"},
                                                                               {&tr.s, "s"},
                                                                               {&tr.tau_d, "taud"},
                                                                               {&tr.w_norm, "W"}}) {
    if (auto a = pair(*vec, base_name)) return *a;
  }
  if (name == "m1" || name == "m2") return View(tr.m, name == "m1" ? 0 : 1, self);
  if (name == "e1" || name == "e2") {  // computed, as the CSV does: q_d − q (a copy)
    const int c = name == "e1" ? 0 : 1;
    py::array_t<double> a(static_cast<py::ssize_t>(tr.size()));
    auto m = a.mutable_unchecked<1>();
    for (std::size_t k = 0; k < tr.size(); ++k) m(k) = tr.e(k)[c];
    return a;
  }
  std::string names;
  for (const char* c : kColumns) names += (names.empty() ? "" : ", ") + std::string(c);
  throw py::key_error("no column '" + name + "' (columns: " + names + ")");
}

/// A run resolved and built (validated) once, ready to execute: simulate's steps before its
/// run, as the command takes them. Throws what the command reports as bad input.
struct Prepared {
  core::Config config;
  exp::RunSetup setup;
  std::string controller;
};

Prepared Prepare(const std::string& controller, const std::vector<std::string>& files,
                 const std::vector<std::string>& sets) {
  Prepared p{exp::ResolveConfig(controller, files, sets), {}, controller};
  p.setup = exp::BuildRun(p.config);
  return p;
}

/// The run and its metrics.json text, as the command computes them.
std::shared_ptr<Run> Execute(Prepared& p, const std::atomic<bool>* stop) {
  p.setup.sim.stop = stop;
  auto run = std::make_shared<Run>();
  run->result = exp::Execute(p.setup);
  run->metrics_json = exp::MetricsJson(p.config, p.setup, run->result);
  run->warnings = p.setup.warnings;
  run->controller = p.controller;
  return run;
}

struct SimRequest {
  std::string controller;
  std::vector<std::string> files, sets;
};

/// What a tuning did, for the Python dict (built on the caller's thread, not the worker's).
struct TuneSummary {
  std::string algorithm{"ga"};
  bool written{false};
  std::string history_path, checkpoint_path, front_csv;
  int generations{0};
  long evaluations{0};
  double ga_best{0.0}, refined{0.0}, least_violation{0.0};
  long refine_evaluations{0};
  std::size_t front_size{0};
  int knee{-1};
  std::vector<double> hypervolume;
};

/// smclab tune's work (src/cli/tune_command.cpp) without its printing: the same problem, the
/// same output checks and the same library calls, so the files are the command's.
TuneSummary TuneLikeTheCommand(const exp::TuneArgs& args, const std::string& command_line,
                               const std::atomic<bool>* stop, const core::ProgressCallback& cb) {
  const exp::TuningProblem problem(args.spec);
  exp::CheckTuneOutput(args);
  if (args.run.resume && args.algorithm == exp::TuneAlgorithm::kGa) {
    exp::ReadCheckpoint(exp::CheckpointPathFor(args.run.out), problem.Fingerprint(args.run.ga),
                        {problem.genes().size(), args.run.ga.population, args.run.ga.generations});
  }
  const std::string dir = std::filesystem::path(args.run.out).parent_path().string();
  core::PrepareOutputDir(dir.empty() ? "." : dir);
  TuneSummary sum;
  if (args.algorithm == exp::TuneAlgorithm::kNsga2) {
    exp::ParetoRunOptions opt = exp::ParetoOptionsFor(args, command_line);
    opt.stop = stop;
    opt.progress = cb;
    const exp::ParetoOutcome o = exp::RunParetoTuning(problem, opt);
    sum.algorithm = "nsga2";
    sum.written = o.result.generations_run > 0 && !o.result.front.empty();
    sum.front_size = o.result.front.size();
    sum.generations = o.result.generations_run;
    sum.evaluations = o.result.evaluations_count;
    sum.knee = o.knee;
    sum.front_csv = o.csv_path;
    sum.history_path = o.history_path;
    sum.checkpoint_path = o.checkpoint_path;
    sum.hypervolume = o.hypervolume;
    sum.least_violation = o.least_violation;
    if (!sum.written && !(stop && stop->load())) {
      throw std::runtime_error(
          "no feasible candidate in " + std::to_string(o.result.evaluations_count) +
          " evaluations: every one failed a run or a constraint; no gains written");
    }
    return sum;
  }
  exp::TuneRunOptions run = args.run;
  run.stop = stop;
  run.progress = cb;
  run.command_line = command_line;
  const exp::TuneOutcome o = exp::RunTuning(problem, run);
  sum.written = o.state.generation >= 0;
  sum.ga_best = o.state.best_cost;
  sum.generations = o.state.generation + 1;
  sum.evaluations = o.state.evaluations;
  sum.refined = o.refine.cost;
  sum.refine_evaluations = o.refine.evaluations;
  sum.history_path = o.history_path;
  sum.checkpoint_path = o.checkpoint_path;
  return sum;
}

}  // namespace
}  // namespace smclab::python

using namespace smclab;
using namespace smclab::python;

PYBIND11_MODULE(_core, m) {
  m.doc() = "smclab's C++ library (use the smclab package, not this module)";
  py::register_exception<core::WriteError>(m, "WriteError", PyExc_OSError);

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

  py::class_<Run, std::shared_ptr<Run>>(m, "Run")
      .def_property_readonly("ok", [](const Run& r) { return r.result.sim.summary.ok; })
      .def_property_readonly(
          "status",
          [](const Run& r) { return std::string(sim::ToString(r.result.sim.summary.status)); })
      .def_property_readonly("message", [](const Run& r) { return r.result.sim.summary.message; })
      .def_property_readonly("metrics_json", [](const Run& r) { return r.metrics_json; })
      .def_property_readonly("warnings", [](const Run& r) { return r.warnings; })
      .def_property_readonly("controller", [](const Run& r) { return r.controller; })
      .def_property_readonly("size", [](const Run& r) { return r.result.sim.trajectory.size(); })
      .def("column", &Column, py::arg("name"));
  m.attr("COLUMNS") = [] {
    py::list l;
    for (const char* c : kColumns) l.append(c);
    return l;
  }();

  m.def(
      "simulate",
      [](const std::string& controller, const std::vector<std::string>& files,
         const std::vector<std::string>& sets, const std::string& out) {
        Prepared p = Prepare(controller, files, sets);
        bool created = false;
        core::OutputLock lock;  // one writer per output folder, as the command
        if (!out.empty()) {
          created = core::PrepareOutputDir(out);
          lock = core::OutputLock::Folder(out);
        }
        std::shared_ptr<Run> run;
        const bool interrupted = RunInterruptible(
            [&](const std::atomic<bool>* stop, const core::ProgressCallback&) {
              run = Execute(p, stop);
              if (out.empty()) return;
              try {
                exp::WriteRunFiles(out, run->result, run->metrics_json);
              } catch (const core::WriteError&) {
                std::error_code ec;
                if (created) std::filesystem::remove(out, ec);  // ours, and nothing renamed in
                throw;
              }
            },
            py::none());
        if (interrupted) {
          RaiseInterrupted(
              "simulate stopped at t = " + std::to_string(run->result.sim.summary.t_end) + " s" +
              (out.empty() ? "" : "; " + out + " holds the run so far"));
        }
        return run;
      },
      py::arg("controller"), py::arg("files"), py::arg("sets"), py::arg("out"));

  m.def(
      "simulate_many",
      [](const std::vector<SimRequest>& requests, int threads) {
        if (threads < 1)
          throw std::invalid_argument("threads " + std::to_string(threads) + ": must be >= 1");
        // Every configuration is resolved and validated first, once: a bad one is refused
        // before any run, naming its index.
        std::vector<Prepared> prepared;
        prepared.reserve(requests.size());
        for (std::size_t i = 0; i < requests.size(); ++i) {
          try {
            prepared.push_back(
                Prepare(requests[i].controller, requests[i].files, requests[i].sets));
          } catch (const std::invalid_argument& e) {  // the key, the value, what is allowed
            throw std::invalid_argument(std::string(e.what()) + " (configuration " +
                                        std::to_string(i) + ")");
          }
        }
        std::vector<std::shared_ptr<Run>> runs(requests.size());
        const bool interrupted = RunInterruptible(
            [&](const std::atomic<bool>* stop, const core::ProgressCallback&) {
              std::exception_ptr first_error;
              std::mutex mu;
              tune::ParallelFor(
                  static_cast<int>(prepared.size()), threads,
                  [&](int i) {
                    try {
                      runs[i] = Execute(prepared[i], stop);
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
      },
      py::arg("requests"), py::arg("threads"));

  py::class_<SimRequest>(m, "SimRequest")
      .def(py::init([](std::string c, std::vector<std::string> f, std::vector<std::string> s) {
             return SimRequest{std::move(c), std::move(f), std::move(s)};
           }),
           py::arg("controller"), py::arg("files"), py::arg("sets"));

  m.def(
      "tune",
      [](const std::vector<std::string>& argv, const py::object& progress) {
        exp::TuneArgs args = exp::ParseTuneArgs(argv);
        if (args.help || args.list_genes) {
          throw std::invalid_argument("help and list_genes are not tunings (smclab.genes())");
        }
        const std::string command_line = exp::TuneCommandLine(argv);
        TuneSummary sum;
        const bool interrupted = RunInterruptible(
            [&](const std::atomic<bool>* stop, const core::ProgressCallback& cb) {
              sum = TuneLikeTheCommand(args, command_line, stop, cb);
            },
            progress);
        if (interrupted) {
          RaiseInterrupted(sum.written ? "tune stopped; the best so far is in " + args.run.out +
                                             " (resume=True continues)"
                                       : "tune stopped before the first generation finished; "
                                         "nothing written");
        }
        py::dict out;
        out["algorithm"] = sum.algorithm;
        out["written"] = sum.written;
        out["gains_path"] = args.run.out;
        out["history_path"] = sum.history_path;
        out["checkpoint_path"] = sum.checkpoint_path;
        out["generations"] = sum.generations;
        out["evaluations"] = sum.evaluations;
        if (sum.algorithm == "ga") {
          out["ga_best"] = sum.ga_best;
          out["refined"] = sum.refined;
          out["refine_evaluations"] = sum.refine_evaluations;
        } else {
          out["front_size"] = sum.front_size;
          out["knee"] = sum.knee;
          out["front_csv"] = sum.front_csv;
          out["hypervolume"] = sum.hypervolume;
          out["least_violation"] = sum.least_violation;
        }
        return out;
      },
      py::arg("argv"), py::arg("progress"));

  m.def(
      "bench",
      [](exp::BenchSpec spec, const std::string& out, bool plots, const py::object& progress) {
        std::string table;
        const bool interrupted = RunInterruptible(
            [&](const std::atomic<bool>* stop, const core::ProgressCallback& cb) {
              spec.stop = stop;
              spec.progress = cb;
              const std::vector<exp::BenchTask> tasks = exp::PlanBench(spec);
              core::OutputLock lock;
              if (!out.empty()) {
                core::PrepareOutputDir(out);
                lock = core::OutputLock::Folder(out);
              }
              const exp::BenchResult r = exp::RunBench(spec, tasks);
              table = exp::BenchMarkdown(spec, r);
              if (!out.empty()) exp::WriteBench(spec, r, out, plots);
            },
            progress);
        if (interrupted) RaiseInterrupted("bench stopped between runs; nothing written");
        return table;
      },
      py::arg("spec"), py::arg("out"), py::arg("plots"), py::arg("progress"));

  py::class_<exp::BenchSpec>(m, "BenchSpec")
      .def(py::init<>())
      .def_readwrite("suite", &exp::BenchSpec::suite)
      .def_readwrite("only", &exp::BenchSpec::only)
      .def_readwrite("seeds", &exp::BenchSpec::seeds)
      .def_readwrite("first_seed", &exp::BenchSpec::first_seed)
      .def_readwrite("profiles", &exp::BenchSpec::profiles)
      .def_readwrite("switching", &exp::BenchSpec::switching)
      .def_readwrite("tau_max", &exp::BenchSpec::tau_max)
      .def_readwrite("ts", &exp::BenchSpec::ts)
      .def_readwrite("sets", &exp::BenchSpec::sets)
      .def_readwrite("threads", &exp::BenchSpec::threads)
      .def_readwrite("max_runs", &exp::BenchSpec::max_runs);

  py::class_<exp::ReproduceOptions>(m, "ReproduceOptions")
      .def(py::init<>())
      .def_readwrite("out", &exp::ReproduceOptions::out)
      .def_readwrite("retune", &exp::ReproduceOptions::retune)
      .def_readwrite("seeds", &exp::ReproduceOptions::seeds)
      .def_readwrite("plots", &exp::ReproduceOptions::plots)
      .def_readwrite("sets", &exp::ReproduceOptions::sets)
      .def_readwrite("threads", &exp::ReproduceOptions::threads)
      .def_readwrite("max_runs", &exp::ReproduceOptions::max_runs);

  m.def(
      "reproduce",
      [](exp::ReproduceOptions opt, const py::object& progress) {
        std::string table;
        const bool interrupted = RunInterruptible(
            [&](const std::atomic<bool>* stop, const core::ProgressCallback& cb) {
              opt.stop = stop;
              opt.progress = cb;
              table = exp::Reproduce(opt);
            },
            progress);
        if (interrupted) {
          RaiseInterrupted("reproduce stopped between simulations; no table written");
        }
        return table;
      },
      py::arg("options"), py::arg("progress"));
}
