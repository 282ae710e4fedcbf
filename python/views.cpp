#include "views.hpp"

#include <algorithm>
#include <array>
#include <nlohmann/json.hpp>
#include <optional>

#include "law.hpp"

namespace py = pybind11;

namespace smclab::python {

const std::vector<std::string> kColumns = {"t",    "q1",    "q2",    "qd1", "qd2",  "dq1",  "dq2",
                                           "dqd1", "dqd2",  "e1",    "e2",  "tau1", "tau2", "s1",
                                           "s2",   "taud1", "taud2", "m1",  "m2",   "W1",   "W2"};

namespace {

/// A read-only NumPy view of n doubles `stride` bytes apart from p, owned by `base`.
py::array ReadOnlyView(const double* p, std::size_t n, std::size_t stride, const py::object& base) {
  py::array a(py::dtype::of<double>(), {static_cast<py::ssize_t>(n)},
              {static_cast<py::ssize_t>(stride)}, p, base);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// One of the masses (m1, m2, payload) over the run, as a view owned by `base`.
py::array View(const std::vector<plant::Masses>& v, double plant::Masses::*field,
               const py::object& base) {
  const double* first = v.empty() ? nullptr : &(v.front().*field);
  return ReadOnlyView(first, v.size(), sizeof(plant::Masses), base);
}

/// Joint c of a per-joint series, as a view owned by `base`.
py::array View(const sim::JointSeries& v, int c, const py::object& base) {
  return ReadOnlyView(v.data().data() + c, v.size(),
                      static_cast<std::size_t>(v.joints()) * sizeof(double), base);
}

/// The per-joint series of a trajectory and their column stems, in the CSV's order.
std::array<std::pair<const sim::JointSeries*, const char*>, 8> Series(const sim::Trajectory& tr) {
  return {{{&tr.q, "q"},
           {&tr.q_ref, "qd"},
           {&tr.qd, "dq"},
           {&tr.qd_ref, "dqd"},
           {&tr.tau, "tau"},
           {&tr.s, "s"},
           {&tr.tau_d, "taud"},
           {&tr.w_norm, "W"}}};
}

/// The index of a task-space column (sim::kTaskColumns) in a trajectory that has them, or -1.
int TaskColumn(const sim::Trajectory& tr, const std::string& name) {
  if (!tr.has_task()) return -1;
  for (std::size_t c = 0; c < sim::kTaskColumns.size(); ++c)
    if (name == sim::kTaskColumns[c]) return static_cast<int>(c);
  return -1;
}

/// The joint (0-based) a column name "<stem><j>" names, or -1.
int JointIn(const std::string& name, const std::string& stem, int joints) {
  if (name.rfind(stem, 0) != 0 || name.size() == stem.size()) return -1;
  const std::string digits = name.substr(stem.size());
  if (digits.find_first_not_of("0123456789") != std::string::npos || digits[0] == '0') return -1;
  const int j = std::stoi(digits);
  return j >= 1 && j <= joints ? j - 1 : -1;
}

/// Row k of column `name` (a name ColumnNames lists).
double ColumnValue(const sim::Trajectory& tr, const std::string& name, std::size_t k, int n) {
  if (name == "t") return tr.t[k];
  for (const auto& [vec, stem] : Series(tr)) {
    const int j = JointIn(name, stem, n);
    if (j >= 0) return (*vec)[k][j];
  }
  if (name == "m1") return tr.m[k].m1;
  if (name == "m2") return tr.m[k].m2;
  if (name == "mp") return tr.m[k].payload;
  if (const int c = TaskColumn(tr, name); c >= 0) return tr.task_row(k)[c];
  const int j = JointIn(name, "e", n);
  return tr.q_ref[k][j] - tr.q[k][j];
}

}  // namespace

std::vector<std::string> ColumnNames(const sim::Trajectory& tr) { return tr.ColumnNames(); }

py::array Column(const py::object& self, const std::string& name) {
  const Run& run = self.cast<const Run&>();
  if (run.kept != "all") {
    const auto it = run.kept_columns.find(name);
    if (it != run.kept_columns.end()) {
      return ReadOnlyView(it->second.data(), it->second.size(), sizeof(double), self);
    }
    std::string names;
    for (const auto& [c, v] : run.kept_columns) names += (names.empty() ? "" : ", ") + c;
    throw py::key_error("no column '" + name + "': this sweep kept " +
                        (names.empty() ? std::string("metrics only") : "the columns " + names) +
                        " (simulate_many's keep)");
  }
  const sim::Trajectory& tr = run.result.sim.trajectory;
  const int n = tr.joints();
  if (name == "t") return ReadOnlyView(tr.t.data(), tr.t.size(), sizeof(double), self);
  for (const auto& [vec, stem] : Series(tr)) {
    const int j = JointIn(name, stem, n);
    if (j >= 0) return View(*vec, j, self);
  }
  if (tr.has_masses() && (name == "m1" || name == "m2")) {
    return View(tr.m, name == "m1" ? &plant::Masses::m1 : &plant::Masses::m2, self);
  }
  if (tr.has_payload() && name == "mp") return View(tr.m, &plant::Masses::payload, self);
  if (const int c = TaskColumn(tr, name); c >= 0) {
    return ReadOnlyView(tr.task.data() + c, tr.size(), sim::kTaskColumns.size() * sizeof(double),
                        self);
  }
  if (const int j = JointIn(name, "e", n); j >= 0) {  // computed, as the CSV does: q_d − q
    py::array_t<double> a(static_cast<py::ssize_t>(tr.size()));
    auto m = a.mutable_unchecked<1>();
    for (std::size_t k = 0; k < tr.size(); ++k) m(k) = tr.q_ref[k][j] - tr.q[k][j];
    return a;
  }
  std::string names;
  for (const std::string& c : ColumnNames(tr)) names += (names.empty() ? "" : ", ") + c;
  throw py::key_error("no column '" + name + "' (columns: " + names + ")");
}

void KeepOnly(Run* run, const std::vector<std::string>& keep) {
  if (keep.size() == 1 && keep[0] == "all") return;
  const sim::Trajectory& tr = run->result.sim.trajectory;
  const bool metrics_only = keep.size() == 1 && keep[0] == "metrics";
  if (!metrics_only) {
    const std::vector<std::string> names = ColumnNames(tr);
    for (const std::string& c : keep) {
      if (std::find(names.begin(), names.end(), c) == names.end()) {
        std::string all;
        for (const std::string& n : names) all += (all.empty() ? "" : ", ") + n;
        throw std::invalid_argument("keep: no column '" + c + "' (columns: " + all + ")");
      }
      std::vector<double>& v = run->kept_columns[c];
      v.resize(tr.size());
      const int n = tr.joints();
      for (std::size_t k = 0; k < tr.size(); ++k) v[k] = ColumnValue(tr, c, k, n);
    }
  }
  run->joints = tr.joints();
  run->rows = tr.size();
  run->result.sim.trajectory = sim::Trajectory();
  auto j = nlohmann::json::parse(run->metrics_json);
  j.erase("config");
  run->metrics_json = j.dump();
  run->kept = "metrics";
}

/// A per-joint series as an (N, n) array view ("q" → q, "qd" → q_d, ...), or None.
py::object Matrix(const py::object& self, const std::string& name) {
  const Run& run = self.cast<const Run&>();
  const sim::Trajectory& tr = run.result.sim.trajectory;
  for (const auto& [vec, stem] : Series(tr)) {
    if (name != stem) continue;
    const auto rows = static_cast<py::ssize_t>(vec->size());
    const auto cols = static_cast<py::ssize_t>(vec->joints());
    py::array a(
        py::dtype::of<double>(), {rows, cols},
        {cols * static_cast<py::ssize_t>(sizeof(double)), static_cast<py::ssize_t>(sizeof(double))},
        vec->data().data(), self);
    py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
    return a;
  }
  return py::none();
}

Prepared Prepare(const std::string& controller, const std::vector<std::string>& files,
                 const std::vector<std::string>& sets, const py::object& reference,
                 const std::string& out) {
  Prepared p{std::make_unique<exp::Simulation>(exp::SimulateRequest{controller, files, sets, out}),
             controller};
  if (!reference.is_none()) {
    py::gil_scoped_acquire gil;  // simulate_many prepares on its worker threads
    exp::RunSetup& setup = p.setup();
    setup.scenario.reference = MakePythonReference(reference, setup.scenario.num_joints());
    setup.warnings.push_back("the reference is a Python callable (" +
                             std::string(py::repr(reference)) + "): ref.kind = '" +
                             p.simulation->config().GetString("ref.kind") +
                             "' and the other ref.* keys are not used");
  }
  return p;
}

std::shared_ptr<Run> Execute(Prepared& p, const std::atomic<bool>* stop) {
  exp::SimulateReport report = p.simulation->Run({{}, stop});
  auto run = std::make_shared<Run>();
  run->result = std::move(report.result);
  run->metrics_json = std::move(report.metrics_json);
  run->warnings = std::move(report.warnings);
  run->controller = p.controller;
  return run;
}

}  // namespace smclab::python
