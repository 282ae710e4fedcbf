// The tuning problem of a request (exp::PlanTune, as `tune` plans it) as an object any optimiser
// can drive: decision vectors in the genes' own units (K_v in N·m·s/rad, ...), bounds, the
// training cost (or, with objectives, the objectives) of exp::TuningProblem — the same numbers
// the GA minimises — one candidate at a time or a batch on smclab's threads.
#include "problem.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <memory>

#include "bridge.hpp"
#include "smclab/core/parallel.hpp"
#include "smclab/exp/tune.hpp"
#include "smclab/exp/tuning.hpp"

namespace py = pybind11;

namespace smclab::python {
namespace {

class Problem {
 public:
  explicit Problem(const exp::TuneRequest& r)
      : plan_(exp::PlanTune(r)),
        problem_(std::make_shared<const exp::TuningProblem>(plan_.spec)),
        threads_(std::max(1, plan_.ga.threads)) {}

  std::size_t dimension() const { return problem_->genes().size(); }
  std::size_t nobj() const {
    return plan_.spec.objectives.empty() ? 1 : plan_.spec.objectives.size();
  }
  std::pair<std::vector<double>, std::vector<double>> Bounds() const {
    std::vector<double> lo, hi;
    for (const control::Gene& g : problem_->genes()) {
      lo.push_back(g.lo);
      hi.push_back(g.hi);
    }
    return {lo, hi};
  }
  py::list Genes() const {
    py::list out;
    for (const control::Gene& g : problem_->genes()) {
      out.append(py::dict(py::arg("name") = g.name, py::arg("key") = g.key, py::arg("lo") = g.lo,
                          py::arg("hi") = g.hi, py::arg("log") = g.log));
    }
    return out;
  }
  std::vector<std::string> ObjectiveNames() const {
    if (plan_.spec.objectives.empty()) return {problem_->ScoreName()};
    std::vector<std::string> names;
    for (exp::Objective o : plan_.spec.objectives) names.push_back(NameOf(exp::kObjectiveNames, o));
    return names;
  }
  /// The fitness of one decision vector: [cost] or the objectives.
  std::vector<double> Fitness(const std::vector<double>& x) const {
    const std::vector<double> u = Unit(x);
    py::gil_scoped_release release;  // a Python law's calls take it back
    return FitnessAt(u, threads_);
  }
  /// pygmo's batch_fitness: decision vectors concatenated, fitness vectors concatenated; the
  /// candidates on smclab's threads (the same numbers as one at a time, in order).
  std::vector<double> BatchFitness(const std::vector<double>& dvs) const {
    const std::size_t d = dimension(), m = nobj();
    if (d == 0 || dvs.size() % d != 0) {
      throw std::invalid_argument("batch_fitness: " + std::to_string(dvs.size()) +
                                  " values are not whole decision vectors of " + std::to_string(d));
    }
    const std::size_t count = dvs.size() / d;
    std::vector<std::vector<double>> units;
    for (std::size_t i = 0; i < count; ++i) {
      units.push_back(Unit(std::vector<double>(dvs.begin() + static_cast<long>(i * d),
                                               dvs.begin() + static_cast<long>((i + 1) * d))));
    }
    std::vector<double> out(count * m);
    const bool interrupted = RunInterruptible(
        [&](const std::atomic<bool>* stop, const core::ProgressCallback&) {
          core::ParallelFor(
              static_cast<int>(count), threads_,
              [&](int i) {
                const std::vector<double> f = FitnessAt(units[static_cast<std::size_t>(i)], 1);
                std::copy(f.begin(), f.end(), out.begin() + static_cast<long>(i * m));
              },
              stop);
        },
        py::none());
    if (interrupted) RaiseInterrupted("batch_fitness stopped; nothing returned");
    return out;
  }
  /// The key=value assignments of decision vector x: what a gains file would set.
  std::vector<std::string> Assignments(const std::vector<double>& x) const {
    return problem_->Assignments(Unit(x));
  }

 private:
  std::vector<double> Unit(const std::vector<double>& x) const {
    const auto& genes = problem_->genes();
    if (x.size() != genes.size()) {
      throw std::invalid_argument("x has " + std::to_string(x.size()) +
                                  " values; the problem has " + std::to_string(genes.size()) +
                                  " genes");
    }
    std::vector<double> u(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (!(x[i] >= genes[i].lo && x[i] <= genes[i].hi)) {
        throw std::invalid_argument("x[" + std::to_string(i) + "] (" + genes[i].name +
                                    ") = " + std::to_string(x[i]) + ": must be in [" +
                                    std::to_string(genes[i].lo) + ", " +
                                    std::to_string(genes[i].hi) + "]");
      }
      u[i] = genes[i].Encode(x[i]);
    }
    return u;
  }
  std::vector<double> FitnessAt(const std::vector<double>& u, int threads) const {
    if (!plan_.spec.objectives.empty()) return problem_->EvaluateObjectives(u).objectives;
    return {problem_->EvaluateParallel(u, threads).cost};
  }

  exp::TunePlan plan_;
  std::shared_ptr<const exp::TuningProblem> problem_;
  int threads_;
};

}  // namespace

void DefineProblem(py::module_& m) {
  py::class_<Problem>(m, "Problem")
      .def("fitness", &Problem::Fitness, py::arg("x"))
      .def("batch_fitness", &Problem::BatchFitness, py::arg("dvs"))
      .def("get_bounds", &Problem::Bounds)
      .def("get_nobj", &Problem::nobj)
      .def("assignments", &Problem::Assignments, py::arg("x"))
      .def_property_readonly("dimension", &Problem::dimension)
      .def_property_readonly("genes", &Problem::Genes)
      .def_property_readonly("objective_names", &Problem::ObjectiveNames);
  m.def(
      "problem",
      [](const std::string& request_json) {
        return Problem(exp::TuneRequestFields().FromJson(request_json, "smclab.problem"));
      },
      py::arg("request"));
}

}  // namespace smclab::python
